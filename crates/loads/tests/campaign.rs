//! Pilot-in-the-loop campaigns (issue 17's must-shows): the median pilot stays in the tunnel
//! with the reference's load factor, task B loads the wing more than task A, and a campaign's
//! worst case is the same bits however it is run.

use aircraft::fcs::{ActuatorsFile, FcsConfig};
use aircraft::model::{Airframe, ModelOptions};
use loads::campaign::{self, Campaign, CampaignIdentity, PilotPopulation, Shard};
use pilot::population::Population;
use pvs::{FlyOptions, FlySetup, Reference};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const POPULATION: &str = include_str!("../../../data/pilot/population_panel.json");

fn population() -> Population {
    serde_json::from_str(POPULATION).unwrap()
}

/// The shared setup of task `name` (solved with seed 1), built once per test binary.
fn setup(name: &str) -> &'static FlySetup {
    static A: OnceLock<FlySetup> = OnceLock::new();
    static B: OnceLock<FlySetup> = OnceLock::new();
    let cell = if name == "a" { &A } else { &B };
    cell.get_or_init(|| {
        let task = trajectory::Task::builtin(name).unwrap();
        let sol = trajectory::solve(
            &task,
            &trajectory::SolveOptions {
                seed: 1,
                ..Default::default()
            },
        )
        .unwrap();
        let opts = ModelOptions {
            mass_kg: Some(task.aircraft.mass_kg),
            ..Default::default()
        };
        let af = Airframe::new(
            &aircraft::AircraftConfig::default_aircraft(),
            opts.n_modes,
            None,
        )
        .unwrap();
        FlySetup::new(
            &af,
            opts,
            FcsConfig::default_file(),
            ActuatorsFile::default_file(),
            Reference::of_solution(&sol).unwrap(),
            FlyOptions::default(),
        )
        .unwrap()
    })
}

fn pop(task: &str) -> PilotPopulation {
    PilotPopulation::new(&population(), task, pilot::PilotParams::typical()).unwrap()
}

#[test]
fn the_median_pilot_without_remnant_stays_in_the_tunnel_with_the_references_load_factor() {
    for task in ["a", "b"] {
        let s = setup(task);
        let mut p = pop(task).median();
        p.remnant.pitch_variance = 0.0;
        p.remnant.roll_variance = 0.0;
        let f = pvs::fly(s, &p, 1, 1, None).unwrap().summary;
        eprintln!("task {task}: {f:?}");
        assert!(
            f.inside_tunnel,
            "task {task}: {:.0} m off the path",
            f.max_path_deviation_m
        );
        assert!(
            f.max_path_deviation_m < 0.5 * f.tunnel_radius_m,
            "task {task}"
        );
        assert!(
            (f.nz_max - f.nz_ref_max).abs() < 0.2,
            "task {task}: peak nz {:.3} g against the reference's {:.3} g",
            f.nz_max,
            f.nz_ref_max
        );
        // the flight really manoeuvres: the peak is well above 1 g
        assert!(f.nz_max > 1.3, "task {task}");
    }
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fl_campaign_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn campaign<'a>(s: &'a FlySetup, p: &'a PilotPopulation, n: u64, shard: Shard) -> Campaign<'a> {
    Campaign {
        setup: s,
        population: p,
        identity: CampaignIdentity::new(s, p, n, 42, "test build"),
        shard,
    }
}

/// Run `c` into `dir` on `threads` threads and write its outputs; returns `worst.csv`.
fn run_into(c: &Campaign<'_>, dir: &Path, threads: usize) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let counts = pool.install(|| campaign::run(c, dir, &|_, _| {})).unwrap();
    campaign::write_outputs(dir, &c.folder_identity().unwrap(), Some(counts), None).unwrap();
    std::fs::read_to_string(dir.join("worst.csv")).unwrap()
}

#[test]
fn worst_case_is_bit_identical_across_threads_shards_and_a_resumed_run() {
    let s = setup("b");
    let p = pop("b");
    let n = 8;
    let one = run_into(&campaign(s, &p, n, Shard::ALL), &tmp("one"), 2);
    let single = run_into(&campaign(s, &p, n, Shard::ALL), &tmp("single"), 1);
    assert_eq!(one, single, "thread count changed worst.csv");
    // four shards, merged
    let dirs: Vec<PathBuf> = (0..4).map(|i| tmp(&format!("shard{i}"))).collect();
    for (i, d) in dirs.iter().enumerate() {
        let sh = Shard::parse(&format!("{i}/4")).unwrap();
        run_into(&campaign(s, &p, n, sh), d, 2);
    }
    let merged = tmp("merged");
    let m = campaign::merge(&dirs, &merged).unwrap();
    assert_eq!(m.samples_done, n);
    assert_eq!(
        std::fs::read_to_string(merged.join("worst.csv")).unwrap(),
        one
    );
    // a killed run: three finished rows and a torn fourth, then the same command again
    let killed = tmp("killed");
    let c = campaign(s, &p, n, Shard::ALL);
    run_into(&c, &killed, 2);
    let text = std::fs::read_to_string(killed.join("samples.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let torn = &lines[4][..lines[4].len() / 2];
    std::fs::write(
        killed.join("samples.csv"),
        format!("{}\n{torn}", lines[..4].join("\n")),
    )
    .unwrap();
    for f in ["worst.csv", "campaign.json", "percentiles.csv"] {
        std::fs::remove_file(killed.join(f)).unwrap();
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let counts = pool
        .install(|| campaign::run(&c, &killed, &|_, _| {}))
        .unwrap();
    assert_eq!((counts.resumed, counts.flown), (3, n - 3));
    campaign::write_outputs(&killed, &c.folder_identity().unwrap(), Some(counts), None).unwrap();
    assert_eq!(
        std::fs::read_to_string(killed.join("worst.csv")).unwrap(),
        one
    );
    // another campaign into the same folder is refused
    let other = campaign(s, &p, n + 1, Shard::ALL);
    let e = campaign::run(&other, &killed, &|_, _| {})
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("another campaign") && e.contains("samples 8 vs 9"),
        "{e}"
    );
    for d in dirs
        .iter()
        .chain([&merged, &killed, &tmp("one"), &tmp("single")])
    {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// Worst right-wing bending maxima `(station, value)` of a campaign's `worst.csv`.
fn wing_bending_max(worst: &str) -> Vec<(String, f64)> {
    let mut r = csv::Reader::from_reader(worst.as_bytes());
    let h = r.headers().unwrap().clone();
    let j = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (js, jc, jb) = (j("station"), j("component"), j("bending_max_nm"));
    r.records()
        .map(|x| x.unwrap())
        .filter(|x| &x[jc] == "wing_right")
        .map(|x| (x[js].to_string(), x[jb].parse().unwrap()))
        .collect()
}

#[test]
fn task_b_loads_the_wing_more_than_task_a() {
    let n = 6;
    let (pa, pb) = (pop("a"), pop("b"));
    let wa = run_into(&campaign(setup("a"), &pa, n, Shard::ALL), &tmp("task_a"), 2);
    let wb = run_into(&campaign(setup("b"), &pb, n, Shard::ALL), &tmp("task_b"), 2);
    let (a, b) = (wing_bending_max(&wa), wing_bending_max(&wb));
    // Inboard of mid-span (where the bending is carried) task B's worst exceeds task A's by
    // more than 10 %, the root by more than 15 % (the paper's finding; 20-sample campaigns
    // give +33 % at the root, README).
    for ((s, va), (_, vb)) in a.iter().zip(&b).take(5) {
        eprintln!(
            "{s}: A {:.2} MN m, B {:.2} MN m ({:+.0} %)",
            va / 1e6,
            vb / 1e6,
            100.0 * (vb / va - 1.0)
        );
        assert!(vb > &(1.1 * va), "{s}");
    }
    assert!(b[0].1 > 1.15 * a[0].1);
    let _ = std::fs::remove_dir_all(tmp("task_a"));
    let _ = std::fs::remove_dir_all(tmp("task_b"));
}

#[test]
fn bad_populations_are_named_and_a_diverging_sample_is_recorded_as_failed() {
    let base = pilot::PilotParams::typical();
    let mut p = population();
    p.tasks
        .get_mut("a")
        .unwrap()
        .get_mut("pitch")
        .unwrap()
        .remove("tau_s");
    let e = PilotPopulation::new(&p, "a", base.clone())
        .unwrap_err()
        .to_string();
    assert!(e.contains("tasks.a.pitch") && e.contains("tau_s"), "{e}");
    let mut p = population();
    let s = p.tasks.get_mut("a").unwrap().get_mut("roll").unwrap();
    let k = s.get_mut("k_e_per_deg").unwrap();
    (k.q1, k.q3) = (0.3, 0.2);
    let e = PilotPopulation::new(&p, "a", base.clone())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("tasks.a.roll.k_e_per_deg") && e.contains("q1 = 0.3 > q3 = 0.2"),
        "{e}"
    );
    let e = PilotPopulation::new(&population(), "c", base.clone())
        .unwrap_err()
        .to_string();
    assert!(e.contains("no task `c`") && e.contains("a, b"), "{e}");

    // A flight that counts a bank beyond 44 deg as diverged (task B asks for 47, the FCS
    // protects 45), and roll gains from a tenth of the median: the keen pilots "diverge", the
    // sluggish ones lag the demand and stay below it. (The FCS's stick and envelope limits
    // turn a wild pilot's loop into a bounded limit cycle, not a divergence, so the attitude
    // limit is what a campaign meets.)
    let mut p = population();
    let k = p.tasks.get_mut("b").unwrap().get_mut("roll").unwrap();
    let ke = k.get_mut("k_e_per_deg").unwrap();
    (ke.min, ke.q1, ke.median, ke.q3, ke.max) = (0.012, 0.02, 0.05, 0.15, 0.2);
    let pop = PilotPopulation::new(&p, "b", base).unwrap();
    let dir = tmp("diverging");
    let n = 8;
    let mut strict = setup("b").clone();
    strict.options.max_attitude_deg = 44.0;
    let c = campaign(&strict, &pop, n, Shard::ALL);
    let counts = campaign::run(&c, &dir, &|_, _| {}).unwrap();
    let (s, _) =
        campaign::write_outputs(&dir, &c.folder_identity().unwrap(), Some(counts), None).unwrap();
    eprintln!("{:?}", s.failures);
    assert!(s.complete && s.samples_done == n);
    assert!(s.failed > 0 && s.failed < n, "{} of {n} failed", s.failed);
    assert_eq!(counts.failed, s.failed);
    for f in &s.failures {
        assert!(f.reason.contains("diverged"), "{}", f.reason);
    }
    // the failed rows keep their seeds and parameters
    let text = std::fs::read_to_string(dir.join("samples.csv")).unwrap();
    let failed: Vec<&str> = text.lines().filter(|l| l.contains(",failed,")).collect();
    assert_eq!(failed.len() as u64, s.failed);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shards_of_different_campaigns_do_not_merge_and_nothing_is_written() {
    let s = setup("b");
    let p = pop("b");
    let (d0, d1, out) = (tmp("m0"), tmp("m1"), tmp("mout"));
    run_into(&campaign(s, &p, 2, Shard::parse("0/2").unwrap()), &d0, 2);
    let mut other = campaign(s, &p, 2, Shard::parse("1/2").unwrap());
    other.identity.seed = 43;
    run_into(&other, &d1, 2);
    let e = campaign::merge(&[d0.clone(), d1.clone()], &out)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("different campaigns") && e.contains("seed 42 vs 43"),
        "{e}"
    );
    assert!(!out.exists());
    // a shard missing
    let e = campaign::merge(std::slice::from_ref(&d0), &out)
        .unwrap_err()
        .to_string();
    assert!(e.contains("0/2 .. 1/2"), "{e}");
    assert!(!out.exists());
    for d in [d0, d1] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn exceedances_of_an_envelope_are_counted_per_station() {
    let s = setup("b");
    let p = pop("b");
    let dir = tmp("exceed");
    let c = campaign(s, &p, 6, Shard::ALL);
    let worst = run_into(&c, &dir, 2);
    let id = c.folder_identity().unwrap();
    // An envelope 1 % beyond the campaign's own worst case at every station: nothing exceeds.
    // Then the right-wing root bending maximum lowered to the campaign's median peak: half the
    // samples (3 of 6 at the type-7 median of an even count: 3) exceed it.
    let mut r = csv::Reader::from_reader(worst.as_bytes());
    let h = r.headers().unwrap().clone();
    let j = |n: &str| h.iter().position(|x| x == n).unwrap();
    let mut text = String::from("station_y_m,station,component");
    for q in ["shear_n", "bending_nm", "torsion_nm"] {
        text += &format!(",{q}_max,{q}_max_case,{q}_min,{q}_min_case");
    }
    text.push('\n');
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    let widen = |v: f64, up: bool| if (v >= 0.0) == up { v * 1.01 } else { v * 0.99 };
    for x in &rows {
        text += &format!(
            "{},{},{}",
            &x[j("station_y_m")],
            &x[j("station")],
            &x[j("component")]
        );
        for q in ["shear", "bending", "torsion"] {
            let u = if q == "shear" { "n" } else { "nm" };
            let hi: f64 = x[j(&format!("{q}_max_{u}"))].parse().unwrap();
            let lo: f64 = x[j(&format!("{q}_min_{u}"))].parse().unwrap();
            text += &format!(",{},c,{},c", widen(hi, true), widen(lo, false));
        }
        text.push('\n');
    }
    let env = dir.join("envelope.csv");
    std::fs::write(&env, &text).unwrap();
    let e = campaign::exceedance::write_exceedance(&dir, &id, &env).unwrap();
    assert!(e.inside && e.exceeded == 0 && e.flown == 6, "{e:?}");
    assert_eq!(e.stations_compared, id.stations.len());
    assert!((e.p_upper_95_if_none - 0.5).abs() < 1e-12);
    // root bending maximum at the median of the samples' peaks
    let root = id
        .stations
        .iter()
        .position(|s| s.side_of_body && s.component == "wing_right")
        .unwrap();
    let col = 5 + id.params.len() + loads::campaign::samples::METRICS.len() + (root * 3 + 1) * 4;
    let samples = std::fs::read_to_string(dir.join("samples.csv")).unwrap();
    let mut peaks: Vec<f64> = samples
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    peaks.sort_by(f64::total_cmp);
    let level = 0.5 * (peaks[2] + peaks[3]);
    let name = &id.stations[root].name;
    let text: String = text
        .lines()
        .map(|l| {
            if l.split(',').nth(1) == Some(name.as_str()) {
                let mut f: Vec<String> = l.split(',').map(String::from).collect();
                f[7] = level.to_string();
                f.join(",")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&env, text).unwrap();
    let e = campaign::exceedance::write_exceedance(&dir, &id, &env).unwrap();
    assert_eq!(e.exceeded, 1, "{e:?}");
    let x = e.stations.iter().find(|x| x.samples_above > 0).unwrap();
    assert_eq!(
        (x.station.as_str(), x.quantity, x.samples_above),
        (name.as_str(), "bending_stream_nm", 3)
    );
    assert!((x.p_above - 0.5).abs() < 1e-12);
    assert!(dir.join("exceedance.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn turbulence_is_seeded_and_widens_the_loads() {
    let calm = setup("b");
    let mut rough = calm.clone();
    rough.options.turbulence = Some(pvs::TurbulenceOptions {
        sigma_mps: 3.0,
        scale_m: 762.0,
    });
    let p = pop("b").median();
    let c = pvs::fly(calm, &p, 1, 1, None).unwrap().summary;
    let t1 = pvs::fly(&rough, &p, 1, 7, None).unwrap().summary;
    let t1_again = pvs::fly(&rough, &p, 1, 7, None).unwrap().summary;
    let t2 = pvs::fly(&rough, &p, 1, 8, None).unwrap().summary;
    assert_eq!(t1, t1_again, "same seeds, same flight");
    assert_ne!(t1.root_bending_max_nm, t2.root_bending_max_nm);
    let range = |s: &pvs::FlightSummary| s.root_bending_max_nm - s.root_bending_min_nm;
    eprintln!(
        "root bending range calm {:.2e}, turbulence {:.2e} / {:.2e}",
        range(&c),
        range(&t1),
        range(&t2)
    );
    assert!(range(&t1) > range(&c) && range(&t2) > range(&c));
    assert!(t1.inside_tunnel && t2.inside_tunnel);
}
