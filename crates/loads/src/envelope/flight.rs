//! Flying one case: the trimmed aircraft under the FCS (100 Hz frames, the runner holding the
//! surfaces between frames), the case's pilot, gust field and recorder.

use super::cases::{CaseKind, TurbulenceAxes};
use super::error::EnvelopeError;
use super::options::{fnv1a, splitmix64, EnvelopeOptions};
use super::pilots::{CasePilot, HandsOff, PitchPilot, RollPilot, YawPilot};
use super::point::PreparedPoint;
use super::recorder::{CaseRecorder, Peak, StationPeaks};
use super::result::{CaseResult, Exceedance, GustInfo, TurbulenceInfo, TurbulenceLoad};
use aircraft::dynamics::gust::{DiscreteGustField, FrozenPathGust, GustField, NoGust, PathLine};
use aircraft::fcs::config::ActuatorsFile;
use aircraft::fcs::{FcsConfig, FlightControlSystem, Switchable};
use aircraft::runner::{self, frame_step, Recorder};
use aircraft::simulation::{default_step, Simulation};
use aircraft::structure::Component;
use atmos::cs25::{DesignSpeed, ProfileAlleviation};
use std::time::Instant;

/// The FCS and actuator files every case flies with.
#[derive(Debug, Clone, Copy)]
pub struct FcsFiles<'a> {
    /// The flight-control file.
    pub fcs: &'a FcsConfig,
    /// The actuators.
    pub acts: &'a ActuatorsFile,
}

/// Length of one runner call of a manoeuvre (s): the pilot's `done` is checked between calls.
pub const CHUNK_S: f64 = 0.5;

/// Where a discrete gust starts: this far ahead of the CG along the flight path at `t = 0` (m).
pub const GUST_LEAD_M: f64 = 60.0;

/// Time flown after the whole aircraft has left a discrete gust (s): the short-period and
/// wing-bending peaks come within it.
pub const GUST_TAIL_S: f64 = 2.5;

/// Length of the aircraft behind its CG that a gust must pass (m), generous.
pub const AIRCRAFT_AFT_M: f64 = 80.0;

/// Fly `pilot` on point `pp` with the `engaged` laws through `gust`, recording into `rec`,
/// until the pilot is done or `max_s`. Returns the time flown.
#[allow(clippy::too_many_arguments)]
pub fn fly<P: CasePilot, G: GustField + ?Sized>(
    pp: &PreparedPoint,
    files: FcsFiles<'_>,
    pilot: P,
    engaged: &[Switchable],
    gust: &G,
    rec: &mut CaseRecorder,
    max_s: f64,
    chunk_s: f64,
    seed: u64,
) -> Result<f64, aircraft::AircraftError> {
    let t = &pp.trim;
    let mut fcs = FlightControlSystem::new(
        files.fcs,
        files.acts,
        &pp.model,
        &t.controls,
        &t.x,
        pilot,
        seed,
    )?;
    for &law in engaged {
        fcs.engage(law, true)?;
    }
    let frame = fcs.clock().dt_s();
    let dt = frame_step(Some(frame), default_step(&pp.model, t.tas_m_s));
    let spf = (frame / dt).round() as usize;
    let mut sim = Simulation::new(pp.model.clone(), t.x.clone(), dt)?;
    let mut u = t.controls;
    let chunk_frames = ((chunk_s / frame).round() as usize).max(1);
    let total_frames = (max_s / frame).round() as usize;
    let mut flown = 0;
    while flown < total_frames {
        let n = chunk_frames.min(total_frames - flown);
        let mut recs: [&mut dyn Recorder; 1] = [rec];
        runner::run(&mut sim, gust, &mut fcs, &u, spf, spf * n, &mut recs)?;
        flown += n;
        u = *sim.last_controls();
        if fcs.pilot_mut().done(sim.t()) {
            break;
        }
    }
    Ok(sim.t())
}

/// The seed of a case: `splitmix64(seed ^ fnv1a(id))`.
pub fn case_seed(seed: u64, id: &str) -> u64 {
    splitmix64(seed ^ fnv1a(id))
}

/// The CS 25.341(a)(6) profile alleviation of the options.
fn profile(o: &EnvelopeOptions) -> Result<ProfileAlleviation, EnvelopeError> {
    Ok(ProfileAlleviation::new(o.r1, o.r2, o.zmo_m)?)
}

/// Fly `case` at `pp` and reduce it to a [`CaseResult`].
pub fn run_case(
    pp: &PreparedPoint,
    case: CaseKind,
    files: FcsFiles<'_>,
    o: &EnvelopeOptions,
) -> Result<CaseResult, EnvelopeError> {
    let start = Instant::now();
    let id = format!("{}/{}", pp.point.name, case.label());
    let seed = case_seed(o.seed, &id);
    let statistics = matches!(case, CaseKind::Turbulence { .. });
    let mut rec = CaseRecorder::new(&pp.model, statistics)?;
    let root = rec
        .recovery()
        .root(Component::WingRight)
        .ok_or_else(|| EnvelopeError::range("stations", "none", "a right-wing root station"))?;
    if statistics {
        rec = rec.with_series(root);
    }
    let until = rec.count_until.clone();
    let full = files.fcs.pitch.law.nz_max_g - 1.0;
    let mut gust_info = None;
    let mut turb = None;
    let flown = match case {
        CaseKind::PitchUp | CaseKind::PitchDown | CaseKind::PitchChecked => {
            let (stick, target) = if case == CaseKind::PitchDown {
                (-1.0, o.negative_n_g)
            } else {
                (1.0, o.limit_n_g)
            };
            let p = PitchPilot::new(stick, target, case == CaseKind::PitchChecked, until);
            fly(pp, files, p, &[], &NoGust, &mut rec, 40.0, CHUNK_S, seed)?
        }
        CaseKind::Roll { n_g } => {
            let stick = ((n_g - 1.0) / full).clamp(-1.0, 1.0);
            fly(
                pp,
                files,
                RollPilot::new(stick),
                &[],
                &NoGust,
                &mut rec,
                40.0,
                CHUNK_S,
                seed,
            )?
        }
        CaseKind::Yaw => {
            let p = YawPilot {
                pedal: 1.0,
                hold_s: 6.0,
            };
            fly(pp, files, p, &[], &NoGust, &mut rec, 20.0, CHUNK_S, seed)?
        }
        CaseKind::Gust { h_m, up } => {
            let fam = atmos::cs25::gust_family(
                pp.point.alt_m.max(0.0),
                &[h_m],
                &profile(o)?,
                DesignSpeed::Vc,
            )?;
            let mut g = fam.gusts[0];
            if !up {
                g.u_ds_tas_mps = -g.u_ds_tas_mps;
                g.u_ds_eas_mps = -g.u_ds_eas_mps;
            }
            let l = pp.model.layout();
            let x0 = &pp.trim.x;
            let path = PathLine::new([x0[l.pos] + GUST_LEAD_M, x0[l.pos + 1], x0[l.pos + 2]], 0.0);
            let field = DiscreteGustField { gust: g, path };
            // The field's largest vertical velocity along the path (every 0.1 m over 2H).
            let n = (20.0 * h_m).ceil() as usize;
            let peak = (0..=n)
                .map(|k| {
                    let s = k as f64 * 0.1;
                    -field.velocity_ned(
                        0.0,
                        [x0[l.pos] + GUST_LEAD_M + s, x0[l.pos + 1], x0[l.pos + 2]],
                    )[2]
                })
                .fold(0.0, |a: f64, v| if v.abs() > a.abs() { v } else { a });
            gust_info = Some(GustInfo {
                h_m,
                u_ds_eas_mps: g.u_ds_eas_mps.abs(),
                u_ds_tas_mps: g.u_ds_tas_mps.abs(),
                peak_input_tas_mps: peak,
            });
            let dur = (GUST_LEAD_M + 2.0 * h_m + AIRCRAFT_AFT_M) / pp.trim.tas_m_s + GUST_TAIL_S;
            fly(
                pp,
                files,
                HandsOff { end_s: dur },
                &[],
                &field,
                &mut rec,
                dur,
                dur,
                seed,
            )?
        }
        CaseKind::Turbulence { axes } => {
            let alt = pp.point.alt_m.max(0.0);
            let u_sigma = atmos::cs25::design_turbulence_intensity_tas_mps(
                alt,
                &profile(o)?,
                DesignSpeed::Vc,
            )?;
            let sigma_run = o.turbulence_fraction * u_sigma;
            let (gust, sigma_gust) = turbulence_field(
                pp,
                axes,
                sigma_run,
                o.turbulence_s,
                o.turbulence_rate_hz,
                seed,
            )?;
            let laws = [Switchable::Autothrottle, Switchable::HeightHold];
            let dur = o.turbulence_s;
            let t = fly(
                pp,
                files,
                HandsOff { end_s: dur },
                &laws,
                &gust,
                &mut rec,
                dur,
                dur,
                seed,
            )?;
            turb = Some(turbulence_info(
                &rec, root, t, sigma_run, sigma_gust, u_sigma,
            ));
            t
        }
    };
    let mut peaks = rec.peaks.clone();
    if let Some(ti) = &turb {
        // The case's envelope values are the limit loads, with the correlated loads of the
        // equal-probability ellipse: at the bending limit the torsion is P_1g,t ± ρ U_σ Ā_t.
        for (k, p) in peaks.iter_mut().enumerate() {
            let tl = &ti.loads[k];
            let rho = ti.rho_bending_torsion[k];
            for q in 0..3 {
                let mk = |sign: f64| {
                    let mut at = [tl[0].p_1g, tl[1].p_1g, tl[2].p_1g];
                    at[q] += sign * ti.u_sigma_tas_mps * tl[q].a_bar;
                    if q == 1 {
                        at[2] += sign * rho * ti.u_sigma_tas_mps * tl[2].a_bar;
                    } else if q == 2 {
                        at[1] += sign * rho * ti.u_sigma_tas_mps * tl[1].a_bar;
                    }
                    Peak {
                        value: at[q],
                        t_s: f64::NAN,
                        at,
                    }
                };
                p[q] = StationPeaks {
                    max: mk(1.0),
                    min: mk(-1.0),
                };
            }
        }
    }
    for p in peaks.iter_mut().flatten() {
        for pk in [&mut p.max, &mut p.min] {
            if !pk.t_s.is_finite() {
                pk.t_s = -1.0;
            }
        }
    }
    Ok(CaseResult {
        id,
        point: pp.point.name.clone(),
        point_index: pp.index,
        case,
        family: case.family(),
        nz_range_g: rec.nz_range,
        flown_s: flown,
        counted_until_s: rec.count_until.get().min(flown),
        peaks,
        one_g: rec.first.clone(),
        gust: gust_info,
        turbulence: turb,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

/// The CS 25.341(b) von Kármán field (L = 762 m, rms `sigma_run` m/s on every axis it has)
/// laid along the flight path of `pp` from its trimmed position, `duration_s` (+5 s) of flight
/// at the trim speed sampled at `rate_hz`, with the axes `axes` kept (the others zero); and
/// the realised rms over the length flown of the component the Ā refer to (w; v for the
/// lateral runs).
pub fn turbulence_field(
    pp: &PreparedPoint,
    axes: TurbulenceAxes,
    sigma_run: f64,
    duration_s: f64,
    rate_hz: f64,
    seed: u64,
) -> Result<(FrozenPathGust, f64), EnvelopeError> {
    let spec = atmos::TurbulenceSpec::cs25(sigma_run)?;
    let method = atmos::Method::Fft(Default::default());
    let tas = pp.trim.tas_m_s;
    let req = atmos::FieldRequest::for_time(
        tas,
        duration_s + 5.0,
        rate_hz,
        seed,
        method,
        atmos::DEFAULT_MEMORY_BUDGET_BYTES,
    )?;
    let full_field = atmos::generate(&spec, method, &req)?;
    let keep = match axes {
        TurbulenceAxes::Vertical => [false, false, true],
        TurbulenceAxes::Lateral => [false, true, false],
        TurbulenceAxes::All => [true, true, true],
    };
    let ax = [atmos::Axis::U, atmos::Axis::V, atmos::Axis::W];
    let samples: [Vec<f64>; 3] = std::array::from_fn(|i| {
        let s = full_field.samples(ax[i]);
        if keep[i] {
            s.to_vec()
        } else {
            vec![0.0; s.len()]
        }
    });
    let ref_axis = if axes == TurbulenceAxes::Lateral {
        1
    } else {
        2
    };
    let n_flown = ((duration_s * tas / full_field.dx_m()).ceil() as usize)
        .min(samples[ref_axis].len())
        .max(1);
    let r = &samples[ref_axis][..n_flown];
    let mean = r.iter().sum::<f64>() / n_flown as f64;
    let sigma_gust = (r.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n_flown as f64).sqrt();
    let field = atmos::FrozenField::from_samples(
        full_field.start_m(),
        full_field.dx_m(),
        samples,
        full_field.is_periodic(),
    )?;
    let l = pp.model.layout();
    let x0 = &pp.trim.x;
    let gust = FrozenPathGust {
        field,
        path: PathLine::new([x0[l.pos], x0[l.pos + 1], x0[l.pos + 2]], 0.0),
    };
    Ok((gust, sigma_gust))
}

/// Reduce a turbulence record: `Ā = σ_load/σ_gust`, `N₀` = up-crossings of `P_1g` per second,
/// limit loads `P_1g ± U_σ Ā`, the bending–torsion correlation and the root bending's
/// exceedance curve (counted against Rice's `N(y) = N₀ exp(−(y − ȳ)²/(2σ²))`).
fn turbulence_info(
    rec: &CaseRecorder,
    root: usize,
    duration_s: f64,
    sigma_run: f64,
    sigma_gust: f64,
    u_sigma: f64,
) -> TurbulenceInfo {
    let mo = rec.moments.as_ref().expect("statistics recorder");
    let co = rec.co_bt.as_ref().expect("statistics recorder");
    let loads: Vec<[TurbulenceLoad; 3]> = mo
        .iter()
        .zip(&rec.first)
        .map(|(m, p1)| {
            std::array::from_fn(|q| {
                let a_bar = m[q].sigma() / sigma_gust;
                TurbulenceLoad {
                    p_1g: p1[q],
                    mean: m[q].mean,
                    sigma: m[q].sigma(),
                    a_bar,
                    n0_per_s: m[q].up_crossings as f64 / duration_s,
                    limit_max: p1[q] + u_sigma * a_bar,
                    limit_min: p1[q] - u_sigma * a_bar,
                }
            })
        })
        .collect();
    let rho: Vec<f64> = mo
        .iter()
        .zip(co)
        .map(|(m, c)| {
            let n = m[1].n.max(1) as f64;
            let d = m[1].sigma() * m[2].sigma();
            if d > 0.0 {
                (c / n) / d
            } else {
                0.0
            }
        })
        .collect();
    let rl = &loads[root][1];
    let series = rec.series.as_ref().map(|s| &s.1);
    let root_exceedance = (0..=8)
        .map(|i| {
            let k = 0.5 * i as f64;
            let level = rl.p_1g + k * rl.sigma;
            let counted = series.map_or(0, |s| {
                s.windows(2)
                    .filter(|w| w[0][1] <= level && w[1][1] > level)
                    .count()
            });
            Exceedance {
                level,
                k_sigma: k,
                counted_per_s: counted as f64 / duration_s,
                rice_per_s: rl.n0_per_s
                    * (-(level - rl.mean).powi(2) / (2.0 * rl.sigma * rl.sigma)).exp(),
            }
        })
        .collect();
    TurbulenceInfo {
        duration_s,
        sigma_run_mps: sigma_run,
        sigma_gust_mps: sigma_gust,
        u_sigma_tas_mps: u_sigma,
        loads,
        rho_bending_torsion: rho,
        root_exceedance,
    }
}
