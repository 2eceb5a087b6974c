//! Upper and lower bounds of closed-loop singular values over a parameter box, by dense seeded
//! sampling refined by a local search at each frequency; and the worst-case stability margin.
//!
//! # Sampling
//!
//! Sample 0 is the nominal point `δ = 0`; samples `1..=corners` are vertices of the box
//! (`δ_j = ±1`, each sign drawn); the next `interior` samples are uniform in `[−1, 1]^d`.
//! Sample `i` draws from its own ChaCha8 stream (`seed`, stream `i`), so a sample does not
//! depend on which thread evaluates it: the bounds are the same bits for any thread count.
//! Every sample's loop is tested by the Nyquist criterion ([`super::stability`]); an unstable
//! (or unresolved and not stable by eigenvalues) sample is reported and left out of the bounds
//! (an unstable loop's "frequency response" is no steady-state response).
//!
//! # Refinement
//!
//! At each frequency and for each output, the upper bound is pushed up (the lower down) by a
//! coordinate pattern search in `δ` started from the best sample: steps `±h` on each coordinate
//! that can move the result ([`Evaluator::refinable`]), clamped to the box; a step that
//! improves is kept; when a sweep improves nothing `h` halves, from 1/2 to 1/64, within
//! `refine_evals` evaluations. The loop must stay stable: the end of the path of improving
//! steps is tested (a resolved Nyquist test, no eigenvalue fallback), and if it is not stable
//! the path is bisected back to its last stable point (the start, a stable sample, at worst). The worst-case stability margin is refined the same way (minimised).
//! [`OutputBounds::sampled_upper_db`] / `sampled_lower_db` keep the bounds before refinement, so
//! that the report says how far the refinement moved them.

use super::stability::LoopStability;
use super::ParamBox;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

/// A parametric loop whose singular values are bounded.
pub trait Evaluator: Sync {
    /// A parameter point prepared for evaluation (e.g. discretised pilot models).
    type Point: Send;
    /// Number of bounded outputs.
    fn n_outputs(&self) -> usize;
    /// The analysis frequencies (rad/s).
    fn omega_rad_s(&self) -> &[f64];
    /// Prepare the physical point `x`.
    fn prepare(&self, x: &[f64]) -> Self::Point;
    /// Prepare `x` knowing `prev` was prepared at `x_prev` (the refinement moves one
    /// coordinate at a time; an evaluator may reuse what did not change).
    fn prepare_from(&self, _prev: &Self::Point, _x_prev: &[f64], x: &[f64]) -> Self::Point {
        self.prepare(x)
    }
    /// Singular value (absolute) of every output at frequency index `k`, into `out`.
    fn sigma(&self, pt: &Self::Point, k: usize, out: &mut [f64]);
    /// The Nyquist test of the loop at `pt`.
    fn stability(&self, pt: &Self::Point) -> LoopStability;
    /// A cheaper stability check for the refinement's steps: `true` only if the loop at `pt` is
    /// provably stable (default: [`Self::stability`]).
    fn stable_on_grid(&self, pt: &Self::Point) -> bool {
        self.stability(pt).is_stable()
    }
    /// Decide an unresolved Nyquist test exactly (closed-loop eigenvalues); `None` if not
    /// available.
    fn stable_by_eigenvalues(&self, _x: &[f64]) -> Option<bool> {
        None
    }
    /// Whether coordinate `j` can move the result (the refinement skips the others).
    fn refinable(&self, _j: usize) -> bool {
        true
    }
}

/// Sampling and refinement settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundsConfig {
    /// Vertices sampled (random signs).
    pub corners: usize,
    /// Uniform interior samples.
    pub interior: usize,
    /// Seed of the sample streams.
    pub seed: u64,
    /// Evaluations allowed per refined bound (0: no refinement).
    pub refine_evals: usize,
    /// Evaluations allowed for refining the worst stability margin (0: none).
    pub margin_refine_evals: usize,
}

impl Default for BoundsConfig {
    fn default() -> Self {
        Self {
            corners: 192,
            interior: 320,
            seed: 19,
            refine_evals: 96,
            margin_refine_evals: 160,
        }
    }
}

/// Bounds of one output on the analysis grid (dB of the singular value).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputBounds {
    /// At the nominal point.
    pub nominal_db: Vec<f64>,
    /// Lower bound (refined).
    pub lower_db: Vec<f64>,
    /// Upper bound (refined).
    pub upper_db: Vec<f64>,
    /// Lower bound of the samples alone.
    pub sampled_lower_db: Vec<f64>,
    /// Upper bound of the samples alone.
    pub sampled_upper_db: Vec<f64>,
}

impl OutputBounds {
    /// Largest upward move of the upper bound by the refinement (dB).
    pub fn max_upper_move_db(&self) -> f64 {
        self.upper_db
            .iter()
            .zip(&self.sampled_upper_db)
            .map(|(a, b)| a - b)
            .fold(0.0, f64::max)
    }

    /// Largest downward move of the lower bound by the refinement (dB).
    pub fn max_lower_move_db(&self) -> f64 {
        self.lower_db
            .iter()
            .zip(&self.sampled_lower_db)
            .map(|(a, b)| b - a)
            .fold(0.0, f64::max)
    }
}

/// A sampled point whose loop is not stable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnstableSample {
    /// Sample index.
    pub index: usize,
    /// Its physical parameters.
    pub x: Vec<f64>,
    /// The Nyquist test.
    pub stability: LoopStability,
}

/// The worst (smallest) stability margin found over the box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstMargin {
    /// Refined margin `min σ_min(I + L)`.
    pub margin: f64,
    /// Its frequency (rad/s).
    pub omega_rad_s: f64,
    /// The smallest margin among the samples alone.
    pub sampled_margin: f64,
    /// Normalised coordinates of the worst point.
    pub delta: Vec<f64>,
    /// Physical parameters of the worst point.
    pub x: Vec<f64>,
}

/// Everything [`compute_bounds`] finds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bounds {
    /// The analysis frequencies (rad/s).
    pub omega_rad_s: Vec<f64>,
    /// Per output.
    pub outputs: Vec<OutputBounds>,
    /// Number of samples (nominal, corners, interior).
    pub samples: usize,
    /// Samples whose loop is stable.
    pub stable_samples: usize,
    /// Samples whose Nyquist test was unresolved and was decided by eigenvalues.
    pub decided_by_eigenvalues: usize,
    /// Unstable samples (at most the first 20).
    pub unstable: Vec<UnstableSample>,
    /// Total number of unstable samples.
    pub unstable_count: usize,
    /// Nominal loop's stability.
    pub nominal_stability: LoopStability,
    /// Worst stability margin over the stable samples, refined.
    pub worst: WorstMargin,
    /// Refined points refused because the loop there was not (provably) stable.
    pub refined_discarded: usize,
    /// Evaluations spent by the refinement.
    pub refine_evaluations: usize,
    /// Wall time of the sampling, the refinement of the bounds and of the margin (s).
    pub seconds: [f64; 3],
}

impl Bounds {
    /// Whether every sampled and refined loop was stable.
    pub fn stable_everywhere(&self) -> bool {
        self.unstable_count == 0
    }
}

/// Normalised coordinates of sample `i` (see the module docs).
pub fn sample_delta(cfg: &BoundsConfig, dim: usize, i: usize) -> Vec<f64> {
    if i == 0 {
        return vec![0.0; dim];
    }
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    rng.set_stream(i as u64);
    if i <= cfg.corners {
        (0..dim)
            .map(|_| if rng.random::<bool>() { 1.0 } else { -1.0 })
            .collect()
    } else {
        (0..dim).map(|_| rng.random_range(-1.0..=1.0)).collect()
    }
}

fn db(v: f64) -> f64 {
    20.0 * v.log10()
}

struct Sampled {
    sigma: Vec<f64>,
    stability: LoopStability,
    stable: bool,
    by_eig: bool,
}

/// Pattern search on `δ` (see the module docs): maximise `sign · f(δ)` within `budget`
/// evaluations. The improving steps form a path from `start`; its end must satisfy `accept`
/// (the loop is stable there), else the path is searched backwards by bisection for its last
/// accepted point (`start` itself is accepted). Returns the chosen `δ`, its value, the
/// evaluations used and the number of `accept` calls that refused.
fn pattern_search(
    start: &[f64],
    f0: f64,
    sign: f64,
    active: &[usize],
    budget: usize,
    mut f: impl FnMut(&[f64]) -> f64,
    mut accept: impl FnMut(&[f64]) -> bool,
) -> (Vec<f64>, f64, usize, usize) {
    let mut d = start.to_vec();
    let mut best = f0;
    let mut evals = 0;
    let mut h = 0.5;
    let mut path: Vec<(Vec<f64>, f64)> = vec![(d.clone(), f0)];
    while h >= 1.0 / 64.0 && evals < budget {
        let mut improved = false;
        'coords: for &j in active {
            for s in [1.0, -1.0] {
                if evals >= budget {
                    break 'coords;
                }
                let old = d[j];
                let cand = (old + s * h).clamp(-1.0, 1.0);
                if cand == old {
                    continue;
                }
                d[j] = cand;
                let v = f(&d);
                evals += 1;
                if sign * (v - best) > 0.0 && v.is_finite() {
                    best = v;
                    improved = true;
                    path.push((d.clone(), v));
                    break;
                }
                d[j] = old;
            }
        }
        if !improved {
            h *= 0.5;
        }
    }
    if path.len() == 1 {
        return (d, best, evals, 0);
    }
    // last accepted point of the path: the end if accepted, else bisect on the index
    let mut refused = 0;
    let last = path.len() - 1;
    if accept(&path[last].0) {
        let (d, v) = path.swap_remove(last);
        return (d, v, evals, 0);
    }
    refused += 1;
    let (mut good, mut bad) = (0usize, last);
    while bad - good > 1 {
        let mid = (good + bad) / 2;
        if accept(&path[mid].0) {
            good = mid;
        } else {
            refused += 1;
            bad = mid;
        }
    }
    let (d, v) = path.swap_remove(good);
    (d, v, evals, refused)
}

/// Bounds of `eval`'s singular values over `bx` (see the module docs).
pub fn compute_bounds<E: Evaluator>(eval: &E, bx: &ParamBox, cfg: &BoundsConfig) -> Bounds {
    let dim = bx.dim();
    let n_out = eval.n_outputs();
    let omega = eval.omega_rad_s().to_vec();
    let nk = omega.len();
    let n_samples = 1 + cfg.corners + cfg.interior;
    let t0 = std::time::Instant::now();
    let stable_of = |x: &[f64], s: &LoopStability| -> (bool, bool) {
        if s.resolved {
            (s.unstable_poles == 0, false)
        } else {
            (eval.stable_by_eigenvalues(x).unwrap_or(false), true)
        }
    };
    let sampled: Vec<Sampled> = (0..n_samples)
        .into_par_iter()
        .map(|i| {
            let x = bx.to_physical(&sample_delta(cfg, dim, i));
            let pt = eval.prepare(&x);
            let stability = eval.stability(&pt);
            let (stable, by_eig) = stable_of(&x, &stability);
            let mut sigma = vec![0.0; n_out * nk];
            let mut buf = vec![0.0; n_out];
            for k in 0..nk {
                eval.sigma(&pt, k, &mut buf);
                for o in 0..n_out {
                    sigma[o * nk + k] = buf[o];
                }
            }
            Sampled {
                sigma,
                stability,
                stable,
                by_eig,
            }
        })
        .collect();
    // sampled extremes over the stable samples (ties: lowest index)
    let mut hi = vec![(f64::NEG_INFINITY, 0usize); n_out * nk];
    let mut lo = vec![(f64::INFINITY, 0usize); n_out * nk];
    let mut unstable = Vec::new();
    let mut unstable_count = 0;
    let (mut worst, mut worst_i) = (f64::INFINITY, 0usize);
    for (i, s) in sampled.iter().enumerate() {
        if !s.stable {
            unstable_count += 1;
            if unstable.len() < 20 {
                unstable.push(UnstableSample {
                    index: i,
                    x: bx.to_physical(&sample_delta(cfg, dim, i)),
                    stability: s.stability,
                });
            }
            continue;
        }
        if s.stability.margin < worst {
            worst = s.stability.margin;
            worst_i = i;
        }
        for (j, &v) in s.sigma.iter().enumerate() {
            if v > hi[j].0 {
                hi[j] = (v, i);
            }
            if v < lo[j].0 {
                lo[j] = (v, i);
            }
        }
    }
    let stable_samples = n_samples - unstable_count;
    let t_sampling = t0.elapsed().as_secs_f64();
    let decided_by_eigenvalues = sampled.iter().filter(|s| s.by_eig).count();
    let nominal = &sampled[0];
    // refinement: one task per (output, frequency, direction)
    let active: Vec<usize> = (0..dim)
        .filter(|&j| bx.varies(j) && eval.refinable(j))
        .collect();
    let tasks: Vec<(usize, usize, f64)> = (0..n_out)
        .flat_map(|o| (0..nk).flat_map(move |k| [(o, k, 1.0), (o, k, -1.0)]))
        .collect();
    // a refinement step must keep the loop provably stable (resolved Nyquist test; no
    // eigenvalue fallback: an unresolved step is refused)
    let stable_at = |d: &[f64]| eval.stable_on_grid(&eval.prepare(&bx.to_physical(d)));
    let refined: Vec<(Vec<f64>, f64, usize, usize)> = tasks
        .par_iter()
        .map(|&(o, k, sign)| {
            let (v0, i0) = if sign > 0.0 {
                hi[o * nk + k]
            } else {
                lo[o * nk + k]
            };
            let start = sample_delta(cfg, dim, i0);
            if cfg.refine_evals == 0 || active.is_empty() || !v0.is_finite() {
                return (start, v0, 0, 0);
            }
            let mut buf = vec![0.0; n_out];
            let mut x = vec![0.0; dim];
            let x0 = bx.to_physical(&start);
            // the last prepared point: a step changes one coordinate
            let mut cache = (eval.prepare(&x0), x0);
            pattern_search(
                &start,
                v0,
                sign,
                &active,
                cfg.refine_evals,
                |d| {
                    bx.to_physical_into(d, &mut x);
                    let pt = eval.prepare_from(&cache.0, &cache.1, &x);
                    eval.sigma(&pt, k, &mut buf);
                    cache.1.copy_from_slice(&x);
                    cache.0 = pt;
                    buf[o]
                },
                stable_at,
            )
        })
        .collect();
    let refined_discarded = refined.iter().map(|r| r.3).sum();
    let refine_evaluations = refined.iter().map(|r| r.2).sum();
    let mut outputs = Vec::with_capacity(n_out);
    for o in 0..n_out {
        let mut ob = OutputBounds {
            nominal_db: Vec::with_capacity(nk),
            lower_db: Vec::with_capacity(nk),
            upper_db: Vec::with_capacity(nk),
            sampled_lower_db: Vec::with_capacity(nk),
            sampled_upper_db: Vec::with_capacity(nk),
        };
        for k in 0..nk {
            let j = o * nk + k;
            ob.nominal_db.push(db(nominal.sigma[j]));
            ob.sampled_upper_db.push(db(hi[j].0));
            ob.sampled_lower_db.push(db(lo[j].0));
            ob.upper_db.push(db(refined[2 * j].1.max(hi[j].0)));
            ob.lower_db.push(db(refined[2 * j + 1].1.min(lo[j].0)));
        }
        outputs.push(ob);
    }
    let t_refine = t0.elapsed().as_secs_f64() - t_sampling;
    // worst margin, refined (minimised)
    let worst_start = sample_delta(cfg, dim, worst_i);
    let margin_of = |d: &[f64]| -> (f64, f64, bool) {
        let x = bx.to_physical(d);
        let s = eval.stability(&eval.prepare(&x));
        (s.margin, s.margin_omega_rad_s, s.is_stable())
    };
    let (wd, wm, _, _) = if cfg.margin_refine_evals > 0 && !active.is_empty() && worst.is_finite() {
        pattern_search(
            &worst_start,
            worst,
            -1.0,
            &active,
            cfg.margin_refine_evals,
            |d| {
                let (m, _, stable) = margin_of(d);
                // stay among stable loops: an unstable one does not count as a smaller margin
                if stable {
                    m
                } else {
                    f64::INFINITY
                }
            },
            |_| true,
        )
    } else {
        (worst_start.clone(), worst, 0, 0)
    };
    let (_, w_at, _) = margin_of(&wd);
    let worst = WorstMargin {
        margin: wm,
        omega_rad_s: w_at,
        sampled_margin: worst,
        x: bx.to_physical(&wd),
        delta: wd,
    };
    Bounds {
        omega_rad_s: omega,
        outputs,
        samples: n_samples,
        stable_samples,
        decided_by_eigenvalues,
        unstable,
        unstable_count,
        nominal_stability: nominal.stability,
        worst,
        refined_discarded,
        refine_evaluations,
        seconds: [
            t_sampling,
            t_refine,
            t0.elapsed().as_secs_f64() - t_sampling - t_refine,
        ],
    }
}
