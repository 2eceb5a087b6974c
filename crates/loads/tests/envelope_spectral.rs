//! Ā of the wing-root bending in vertical von Kármán turbulence at the Table 1 point: from a
//! 300 s time-domain run of the nonlinear flexible aircraft and from the linearised aircraft in
//! the frequency domain (`loads::envelope::spectral`), controls held at trim in both (the FCS is
//! not in the frequency-domain loop).

mod envelope_common;

use aircraft::runner::recorder::{TimeHistory, TimeHistoryOptions};
use aircraft::runner::{self, Recorder};
use aircraft::simulation::{default_step, Simulation};
use aircraft::structure::Component;
use envelope_common::setup;
use loads::envelope::flight::{case_seed, run_case, turbulence_field, FcsFiles};
use loads::envelope::spectral::vertical_a_bar;
use loads::envelope::{CaseKind, EnvelopeOptions, TurbulenceAxes};

#[test]
fn time_and_frequency_domain_a_bar_agree_within_10_percent_at_the_root() {
    let s = setup();
    let pp = &s.table1;
    let t_rec = 300.0;
    let sigma = 5.0;
    let (gust, sigma_gust) = turbulence_field(
        pp,
        TurbulenceAxes::Vertical,
        sigma,
        t_rec,
        100.0,
        case_seed(2014, "spectral"),
    )
    .unwrap();
    let dt = default_step(&pp.model, pp.trim.tas_m_s);
    let mut sim = Simulation::new(pp.model.clone(), pp.trim.x.clone(), dt).unwrap();
    let mut hist = TimeHistory::new(
        &pp.model,
        50.0,
        TimeHistoryOptions {
            n_states: 0,
            loads: true,
        },
    )
    .unwrap();
    let steps = (t_rec / dt).round() as usize;
    let mut ctl = pp.trim.controls;
    let mut recs: [&mut dyn Recorder; 1] = [&mut hist];
    runner::run(
        &mut sim,
        &gust,
        &mut ctl,
        &pp.trim.controls,
        1,
        steps,
        &mut recs,
    )
    .unwrap();
    let root = hist.recovery().unwrap().root(Component::WingRight).unwrap();
    let loads = hist.loads.as_ref().unwrap();
    let col = &loads.header[1 + 5 * root + 1];
    assert!(col.ends_with("_bending_ea_nm"), "{col}");
    let b = loads.column(col).unwrap();
    let mean = b.iter().sum::<f64>() / b.len() as f64;
    let sd = (b.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / b.len() as f64).sqrt();
    let a_time = sd / sigma_gust;
    let spec = atmos::TurbulenceSpec::cs25(sigma).unwrap();
    let f = vertical_a_bar(&pp.model, &pp.trim, &spec, t_rec).unwrap();
    // The closed loop (FCS, autothrottle and height hold), streamwise bending, for the record.
    let o = EnvelopeOptions::default();
    let files = FcsFiles {
        fcs: &s.fcs,
        acts: &s.acts,
    };
    let c = run_case(
        pp,
        CaseKind::Turbulence {
            axes: TurbulenceAxes::Vertical,
        },
        files,
        &o,
    )
    .unwrap();
    let t = c.turbulence.unwrap();
    eprintln!(
        "root bending (elastic axis), controls held: Ā time {a_time:.5e}, frequency {:.5e} \
         ({:+.1} %; {} slabs, {} states, ω ≥ {:.4} rad/s), N0 frequency {:.3}/s; σ_gust {sigma_gust:.3} m/s; \
         FCS closed loop (streamwise bending, time domain) Ā {:.5e}, N0 {:.3}/s",
        f.a_bar,
        100.0 * (f.a_bar / a_time - 1.0),
        f.slabs,
        f.states,
        f.omega_min_rad_s,
        f.n0_per_s,
        t.loads[root][1].a_bar,
        t.loads[root][1].n0_per_s
    );
    assert!(
        (f.a_bar / a_time - 1.0).abs() < 0.10,
        "Ā time {a_time:e} vs frequency {:e}",
        f.a_bar
    );
}

#[test]
fn with_the_fcs_time_and_frequency_domain_a_bar_agree_within_10_percent_at_the_root() {
    use aircraft::fcs::{FlightControlSystem, PilotCommands, TimedCommands};
    use aircraft::runner::frame_step;
    use loads::envelope::spectral::vertical_a_bar_with_fcs;
    let s = setup();
    let pp = &s.table1;
    let (t_rec, sigma) = (300.0, 5.0);
    let (gust, sigma_gust) = turbulence_field(
        pp,
        TurbulenceAxes::Vertical,
        sigma,
        t_rec,
        100.0,
        case_seed(2014, "spectral_fcs"),
    )
    .unwrap();
    let mut fcs = FlightControlSystem::new(
        &s.fcs,
        &s.acts,
        &pp.model,
        &pp.trim.controls,
        &pp.trim.x,
        TimedCommands(|_| PilotCommands::default()),
        3,
    )
    .unwrap();
    let frame = fcs.clock().dt_s();
    let dt = frame_step(Some(frame), default_step(&pp.model, pp.trim.tas_m_s));
    let spf = (frame / dt).round() as usize;
    let mut sim = Simulation::new(pp.model.clone(), pp.trim.x.clone(), dt).unwrap();
    let mut hist = TimeHistory::new(
        &pp.model,
        50.0,
        TimeHistoryOptions {
            n_states: 0,
            loads: true,
        },
    )
    .unwrap();
    let steps = (t_rec / dt).round() as usize;
    let mut recs: [&mut dyn Recorder; 1] = [&mut hist];
    runner::run(
        &mut sim,
        &gust,
        &mut fcs,
        &pp.trim.controls,
        spf,
        steps,
        &mut recs,
    )
    .unwrap();
    let root = hist.recovery().unwrap().root(Component::WingRight).unwrap();
    let loads = hist.loads.as_ref().unwrap();
    let b = loads.column(&loads.header[1 + 5 * root + 1]).unwrap();
    let mean = b.iter().sum::<f64>() / b.len() as f64;
    let sd = (b.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / b.len() as f64).sqrt();
    let a_time = sd / sigma_gust;
    let spec = atmos::TurbulenceSpec::cs25(sigma).unwrap();
    let f = vertical_a_bar_with_fcs(&pp.model, &pp.trim, &s.fcs, &s.acts, &spec, t_rec).unwrap();
    eprintln!(
        "root bending (elastic axis), FCS closed loop: Ā time {a_time:.5e}, frequency {:.5e} \
         ({:+.1} %; {} slabs, {} states), N0 frequency {:.3}/s",
        f.a_bar,
        100.0 * (f.a_bar / a_time - 1.0),
        f.slabs,
        f.states,
        f.n0_per_s
    );
    assert!(
        (f.a_bar / a_time - 1.0).abs() < 0.10,
        "Ā time {a_time:e} vs frequency {:e}",
        f.a_bar
    );
}
