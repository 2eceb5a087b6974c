//! Robust-analysis machinery on loops with known answers, and bad input (no aircraft needed).

use lti::{Complex, DiscreteStateSpace, TransferFunction};
use pilot::PilotParams;
use pvs::robust::analysis::{parse_population, DEFAULT_POPULATION_JSON};
use pvs::robust::bounds::{compute_bounds, BoundsConfig, Evaluator};
use pvs::robust::linear_loop::discrete_eval;
use pvs::robust::stability::{assess, LoopStability, StabilityGrid};
use pvs::robust::ParamBox;

const DT: f64 = 0.01;

/// Unity negative feedback around `L(s) = k / ((τ s + 1)(s + 1)^m)`, sampled with a ZOH at
/// `DT`; the uncertain parameter is `τ`. Output: `|T| = |L/(1 + L)|`.
struct Lag {
    k: f64,
    m: usize,
    omega: Vec<f64>,
    grid: StabilityGrid,
}

impl Lag {
    fn new(k: f64, m: usize) -> Self {
        Self {
            k,
            m,
            omega: lti::logspace(0.01, 100.0, 201),
            grid: StabilityGrid::new(DT, 1e-3, 800, &[]),
        }
    }

    fn open_loop(&self, tau: f64) -> DiscreteStateSpace {
        let mut den = vec![tau, 1.0];
        for _ in 0..self.m {
            den = lti::poly::mul(&den, &[1.0, 1.0]);
        }
        TransferFunction::new(vec![self.k], den)
            .to_ss()
            .unwrap()
            .c2d_zoh(DT)
            .unwrap()
    }

    /// Closed-loop poles' largest modulus (`A − B C`, the loop has no feed-through).
    fn closed_loop_radius(&self, tau: f64) -> f64 {
        let l = self.open_loop(tau);
        let a = &l.a - &l.b * &l.c;
        a.complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }
}

impl Evaluator for Lag {
    type Point = DiscreteStateSpace;

    fn n_outputs(&self) -> usize {
        1
    }

    fn omega_rad_s(&self) -> &[f64] {
        &self.omega
    }

    fn prepare(&self, x: &[f64]) -> DiscreteStateSpace {
        self.open_loop(x[0])
    }

    fn sigma(&self, pt: &DiscreteStateSpace, k: usize, out: &mut [f64]) {
        let l = discrete_eval(pt, self.omega[k]).unwrap()[(0, 0)];
        out[0] = (l / (1.0 + l)).norm();
    }

    fn stability(&self, pt: &DiscreteStateSpace) -> LoopStability {
        let rd = |w: f64| {
            let d = 1.0 + discrete_eval(pt, w).unwrap()[(0, 0)];
            (d, d.norm())
        };
        assess(&self.grid, 0, |i| rd(self.grid.omega_rad_s[i]), rd)
    }
}

fn tau_box() -> ParamBox {
    ParamBox::new(vec!["tau_s".into()], vec![0.75], vec![1.0], vec![1.5]).unwrap()
}

fn cfg() -> BoundsConfig {
    BoundsConfig {
        corners: 2,
        interior: 30,
        seed: 7,
        refine_evals: 16,
        margin_refine_evals: 16,
    }
}

/// `k/((τs+1)(s+1))` with k = 2: characteristic polynomial `τ s² + (τ + 1) s + 3`, every
/// coefficient positive for τ > 0, so stable over the whole box (and, sampled at 100 Hz with
/// poles near −1.5 ± 1.3i /s, still well inside the unit circle).
#[test]
fn first_order_lag_box_is_stable_everywhere() {
    let lag = Lag::new(2.0, 1);
    let b = compute_bounds(&lag, &tau_box(), &cfg());
    assert_eq!(b.samples, 33);
    assert!(b.stable_everywhere(), "{:?}", b.unstable);
    assert!(b.nominal_stability.is_stable());
    assert!(b.worst.margin > 0.5, "{:?}", b.worst);
    // independent check: the closed loop's eigenvalues at the box's edges and nominal
    for tau in [0.75, 1.0, 1.5] {
        assert!(lag.closed_loop_radius(tau) < 1.0);
    }
    // the margin of a SISO loop is min |1 + L|; at DC |1 + L| = 3, so the minimum is below
    assert!(b.worst.margin <= 3.0 + 1e-12);
    // |T| at low frequency → k/(1 + k) = 2/3 for every τ
    let lo = 20.0 * (2.0f64 / 3.0).log10();
    assert!((b.outputs[0].upper_db[0] - lo).abs() < 1e-3);
    assert!((b.outputs[0].lower_db[0] - lo).abs() < 1e-3);
}

/// `k/((τs+1)(s+1)²)` with k = 10: by Routh, `τ s³ + (2τ+1) s² + (τ+2) s + 11` is stable iff
/// `(2τ + 1)(τ + 2) > 11 τ`, i.e. `2τ + 5 + 2/τ > 11`, false for every τ in [0.75, 1.5]
/// (largest 9.33 at τ = 1.5). Every sample must be reported unstable, with one pair of
/// closed-loop poles outside the unit circle, as the eigenvalues say.
#[test]
fn lag_loop_beyond_routh_is_unstable_everywhere() {
    let lag = Lag::new(10.0, 2);
    let bx = tau_box();
    let b = compute_bounds(&lag, &bx, &cfg());
    assert_eq!(b.unstable_count, b.samples);
    assert_eq!(b.nominal_stability.unstable_poles, 2);
    for u in &b.unstable {
        assert_eq!(u.stability.unstable_poles, 2);
        assert!(lag.closed_loop_radius(u.x[0]) > 1.0);
    }
}

/// A zero-width box gives upper = lower = nominal exactly.
#[test]
fn zero_width_box_on_a_known_loop() {
    let lag = Lag::new(2.0, 1);
    let bx = ParamBox::point(vec!["tau_s".into()], vec![1.0]).unwrap();
    let b = compute_bounds(&lag, &bx, &cfg());
    let o = &b.outputs[0];
    for k in 0..o.nominal_db.len() {
        assert!((o.upper_db[k] - o.nominal_db[k]).abs() <= 1e-9);
        assert!((o.lower_db[k] - o.nominal_db[k]).abs() <= 1e-9);
    }
    // and the nominal against the closed form of the continuous loop at low frequency
    // (ZOH and continuous agree to O(ωT))
    let w = b.omega_rad_s[0];
    let s = Complex::new(0.0, w);
    let l = 2.0 / ((s + 1.0) * (s + 1.0));
    let exact = 20.0 * (l / (1.0 + l)).norm().log10();
    assert!((o.nominal_db[0] - exact).abs() < 1e-3);
}

/// The bounds are the same bits whatever the number of threads.
#[test]
fn same_bounds_for_any_thread_count() {
    let lag = Lag::new(2.0, 1);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| compute_bounds(&lag, &tau_box(), &cfg()))
    };
    let (one, two) = (run(1), run(2));
    let strip = |mut b: pvs::robust::Bounds| {
        b.seconds = [0.0; 3];
        b
    };
    assert_eq!(strip(one), strip(two));
}

fn population_with(edit: impl Fn(&mut serde_json::Value)) -> pilot::population::Population {
    let mut v: serde_json::Value = serde_json::from_str(DEFAULT_POPULATION_JSON).unwrap();
    edit(&mut v);
    parse_population(&v.to_string()).unwrap()
}

#[test]
fn bad_populations_are_named() {
    let typical = PilotParams::typical();
    // the real panel's population is usable
    let pop = parse_population(DEFAULT_POPULATION_JSON).unwrap();
    for task in ["a", "b"] {
        let b = ParamBox::pilot(&pop, task, &typical).unwrap();
        assert_eq!(b.dim(), 30);
        // the equalisation constants are not identified by the panel: held at the typical pilot
        assert!(
            b.fixed.contains(&"pitch.tau_l_s".to_string()),
            "{:?}",
            b.fixed
        );
        assert!(!b.fixed.contains(&"pitch.k_e_per_deg".to_string()));
    }
    // a missing identified parameter
    let p = population_with(|v| {
        v["tasks"]["a"]["pitch"]
            .as_object_mut()
            .unwrap()
            .remove("k_e_per_deg");
    });
    let e = ParamBox::pilot(&p, "a", &typical).unwrap_err().to_string();
    assert!(e.contains("pitch.k_e_per_deg is missing"), "{e}");
    assert!(!e.contains('\n'));
    // q1 > q3
    let p = population_with(|v| {
        v["tasks"]["b"]["roll"]["tau_s"]["q1"] = serde_json::json!(0.3);
    });
    let e = ParamBox::pilot(&p, "b", &typical).unwrap_err().to_string();
    assert!(
        e.contains("roll.tau_s") && e.contains("q1 = 0.3 > q3"),
        "{e}"
    );
    // a box reaching an unstable pilot (negative neuromuscular damping at q1)
    let p = population_with(|v| {
        v["tasks"]["a"]["pitch"]["zeta_n"]["q1"] = serde_json::json!(-0.05);
    });
    let e = ParamBox::pilot(&p, "a", &typical).unwrap_err().to_string();
    assert!(
        e.contains("unstable pilot model") && e.contains("pitch.zeta_n") && e.contains("-0.05"),
        "{e}"
    );
    // an unknown task
    let e = ParamBox::pilot(&pop, "c", &typical)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no task 'c'"), "{e}");
}
