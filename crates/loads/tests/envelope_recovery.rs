//! Loads recovery cross-check at the wing root with the 12 retained modes: the mode-acceleration
//! (static-correction) recovery against force summation, in the 2.5 g pull-up and in vertical
//! turbulence, both under the FCS at the Table 1 point; the mode-displacement sum for the
//! record.

mod envelope_common;

use aircraft::dynamics::gust::{GustField, NoGust};
use aircraft::fcs::{FlightControlSystem, PilotCommands, Switchable, TimedCommands};
use aircraft::loads::{LoadsRecovery, SectionLoads};
use aircraft::runner::{self, frame_step, Recorder, Snapshot};
use aircraft::simulation::{default_step, Simulation};
use aircraft::structure::Component;
use aircraft::AircraftError;
use envelope_common::setup;
use loads::envelope::flight::{case_seed, turbulence_field};
use loads::envelope::TurbulenceAxes;

/// Root bending (streamwise) by the three methods at every evaluation.
struct Three {
    rec: LoadsRecovery,
    s: Vec<SectionLoads>,
    root: usize,
    fs: Vec<f64>,
    ma: Vec<f64>,
    md: Vec<f64>,
}

impl Recorder for Three {
    fn record(&mut self, s: &Snapshot<'_>) -> Result<(), AircraftError> {
        self.rec.force_summation(s.model, s.x, s.dx, &mut self.s);
        self.fs.push(self.s[self.root].bending_stream_nm);
        self.rec.mode_acceleration(s.model, s.x, s.dx, &mut self.s);
        self.ma.push(self.s[self.root].bending_stream_nm);
        self.rec.mode_displacement(s.model, s.x, &mut self.s);
        self.md.push(self.s[self.root].bending_stream_nm);
        Ok(())
    }
}

fn fly<G: GustField>(
    pilot: impl FnMut(f64) -> PilotCommands,
    laws: &[Switchable],
    gust: &G,
    seconds: f64,
) -> Three {
    let s = setup();
    let pp = &s.table1;
    let mut fcs = FlightControlSystem::new(
        &s.fcs,
        &s.acts,
        &pp.model,
        &pp.trim.controls,
        &pp.trim.x,
        TimedCommands(pilot),
        3,
    )
    .unwrap();
    for &l in laws {
        fcs.engage(l, true).unwrap();
    }
    let frame = fcs.clock().dt_s();
    let dt = frame_step(Some(frame), default_step(&pp.model, pp.trim.tas_m_s));
    let spf = (frame / dt).round() as usize;
    let mut sim = Simulation::new(pp.model.clone(), pp.trim.x.clone(), dt).unwrap();
    let rec = LoadsRecovery::new(&pp.model).unwrap();
    let root = rec.root(Component::WingRight).unwrap();
    let mut t = Three {
        s: vec![SectionLoads::default(); rec.n_stations()],
        rec,
        root,
        fs: vec![],
        ma: vec![],
        md: vec![],
    };
    let steps = (seconds / dt).round() as usize;
    let mut recs: [&mut dyn Recorder; 1] = [&mut t];
    runner::run(
        &mut sim,
        gust,
        &mut fcs,
        &pp.trim.controls,
        spf,
        steps,
        &mut recs,
    )
    .unwrap();
    t
}

fn sigma(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn mode_acceleration_matches_force_summation_at_the_root_within_5_percent() {
    // 2.5 g pull-up: full aft stick from 0.5 s to 5 s.
    let pull = |t: f64| PilotCommands {
        pitch_stick: if (0.5..5.0).contains(&t) { 1.0 } else { 0.0 },
        ..Default::default()
    };
    let p = fly(pull, &[], &NoGust, 6.0);
    let k = (0..p.fs.len())
        .max_by(|&a, &b| p.fs[a].total_cmp(&p.fs[b]))
        .unwrap();
    let (fs, ma, md) = (p.fs[k], p.ma[k], p.md[k]);
    let e1 = (p.ma[0] / p.fs[0] - 1.0, p.md[0] / p.fs[0] - 1.0);
    eprintln!(
        "1 g: FS {:.4e}, MA {:.4e} ({:+.2} %), MD {:.4e} ({:+.1} %)\npull-up peak: FS {fs:.4e}, MA {ma:.4e} ({:+.2} %), MD {md:.4e} ({:+.1} %)",
        p.fs[0], p.ma[0], 100.0 * e1.0, p.md[0], 100.0 * e1.1,
        100.0 * (ma / fs - 1.0), 100.0 * (md / fs - 1.0)
    );
    assert!(
        (ma / fs - 1.0).abs() < 0.05,
        "pull-up MA {ma:e} vs FS {fs:e}"
    );
    // At rest (1 g) the two are the same sum by construction (no modal acceleration or rate
    // beyond the trim's residual).
    assert!(e1.0.abs() < 1e-4, "{}", e1.0);
    // Vertical turbulence, 60 s, autothrottle and height hold.
    let (gust, _) = turbulence_field(
        &setup().table1,
        TurbulenceAxes::Vertical,
        5.0,
        60.0,
        100.0,
        case_seed(1, "recovery"),
    )
    .unwrap();
    let t = fly(
        |_| PilotCommands::default(),
        &[Switchable::Autothrottle, Switchable::HeightHold],
        &gust,
        60.0,
    );
    let (sf, sa, sd) = (sigma(&t.fs), sigma(&t.ma), sigma(&t.md));
    let peak = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max);
    eprintln!(
        "turbulence σ: FS {sf:.4e}, MA {sa:.4e} ({:+.2} %), MD {sd:.4e} ({:+.1} %); peak FS {:.4e}, MA {:.4e}",
        100.0 * (sa / sf - 1.0), 100.0 * (sd / sf - 1.0), peak(&t.fs), peak(&t.ma)
    );
    assert!(
        (sa / sf - 1.0).abs() < 0.05,
        "turbulence σ MA {sa:e} vs FS {sf:e}"
    );
    assert!((peak(&t.ma) / peak(&t.fs) - 1.0).abs() < 0.05);
}
