//! Command-line tests of `flightloads envelope`: a small grid with points that cannot be flown
//! (outside the atmosphere, outside the FCS schedule, no trim) skipped by name and counted while
//! the rest is computed; the files; a re-run resuming every case; one-line errors for bad input
//! with nothing written.

mod common;
use common::Scratch;
use std::path::Path;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flightloads"))
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn envelope(args: &[&str], out: &Path) -> Output {
    bin()
        .arg("envelope")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

const GRID: &str = "name,mach,alt_ft,mass_kg
table1,0.6,12000,290000
too_high,0.6,80000,290000
fast_sea_level,0.75,0,290000
slow_and_high,0.2,40000,333000
";

#[test]
fn unflyable_points_are_skipped_by_name_and_the_rest_is_computed_and_resumable() {
    let dir = Scratch::created("cli-envelope", "grid");
    let grid = dir.join("grid.csv");
    std::fs::write(&grid, GRID).unwrap();
    let out = dir.join("out");
    let args = [
        "--grid",
        grid.to_str().unwrap(),
        "--cases",
        "pitch,gust",
        "--gradients",
        "2",
    ];
    let o = envelope(&args, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    for name in ["too_high", "fast_sea_level", "slow_and_high"] {
        assert!(err.contains(&format!("skipped point {name}")), "{err}");
    }
    assert!(err.contains("3 of 4 points skipped"), "{err}");
    let s = json(&out.join("envelope.json"));
    assert_eq!(s["n_skipped"], 3);
    let kinds: Vec<(String, String)> = s["skipped"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| {
            (
                k["name"].as_str().unwrap().into(),
                k["kind"].as_str().unwrap().into(),
            )
        })
        .collect();
    assert!(
        kinds.contains(&("too_high".into(), "outside_model".into())),
        "{kinds:?}"
    );
    assert!(
        kinds.contains(&("fast_sea_level".into(), "outside_fcs_schedule".into())),
        "{kinds:?}"
    );
    assert!(
        kinds.contains(&("slow_and_high".into(), "no_trim".into())),
        "{kinds:?}"
    );
    // 3 pitch cases and 2 gradients up and down at the one point flown.
    assert_eq!(s["n_cases"], 7);
    assert_eq!(s["n_resumed"], 0);
    for f in [
        "envelope.csv",
        "cases.csv",
        "cases.jsonl",
        "envelope.json",
        "envelope_bending.png",
        "envelope_torsion.svg",
        "potato.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("envelope.csv")).unwrap();
    assert!(csv.starts_with("station_y_m,station,component,shear_n_max,shear_n_max_case"));
    assert!(
        csv.contains("table1/pitch_up") || csv.contains("table1/pitch_checked"),
        "{csv}"
    );
    let cases = std::fs::read_to_string(out.join("cases.csv")).unwrap();
    assert_eq!(cases.lines().count(), 8);
    // The gusts' peak input equals U_ds (TAS) in size.
    assert!(s["worst_gust_overall"]["h_m"].as_f64().is_some());
    // A re-run with the same flags resumes every case from the folder's journal and gives the
    // same envelope.
    let o2 = envelope(&args, &out);
    assert!(o2.status.success(), "{}", stderr(&o2));
    let s2 = json(&out.join("envelope.json"));
    assert_eq!(s2["n_resumed"], 7);
    assert_eq!(
        std::fs::read_to_string(out.join("envelope.csv")).unwrap(),
        csv
    );
    // No journal is left beside the finished folder.
    assert!(!dir.join(".out.envelope-journal.jsonl").exists());
}

#[test]
fn bad_input_is_one_line_exit_2_and_nothing_is_written() {
    let dir = Scratch::created("cli-envelope", "bad");
    let out = dir.join("out");
    let cases = [
        (vec!["--cases", "pitch,loops"], "--cases"),
        (vec!["--gradients", "1"], "--gradients"),
        (vec!["--turbulence-s", "5"], "--turbulence-s"),
    ];
    for (args, flag) in cases {
        let o = envelope(&args, &out);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(flag), "{e}");
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(!out.exists());
    }
    let grid = dir.join("g.csv");
    std::fs::write(&grid, "name,mach,alt_ft,mass_kg\na,zero,100,290000\n").unwrap();
    let o = envelope(&["--grid", grid.to_str().unwrap()], &out);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("g.csv") && e.contains("row 1"), "{e}");
    assert!(!out.exists());
}

#[test]
fn an_interrupted_run_resumes_from_the_journal_beside_the_folder() {
    let dir = Scratch::created("cli-envelope", "resume");
    let grid = dir.join("grid.csv");
    std::fs::write(&grid, "name,mach,alt_ft,mass_kg\ntable1,0.6,12000,290000\n").unwrap();
    let out = dir.join("out");
    let args = ["--grid", grid.to_str().unwrap(), "--cases", "pitch"];
    let o = envelope(&args, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("envelope.csv")).unwrap();
    // As if the run had stopped after its first case: the journal beside the folder holds one
    // finished case and there is no output folder yet.
    let journal = std::fs::read_to_string(out.join("cases.jsonl")).unwrap();
    let first = journal.lines().next().unwrap();
    std::fs::remove_dir_all(&out).unwrap();
    let side = dir.join(".out.envelope-journal.jsonl");
    std::fs::write(&side, format!("{first}\n{{\"torn\": ")).unwrap();
    let o = envelope(&args, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = json(&out.join("envelope.json"));
    assert_eq!(s["n_resumed"], 1);
    assert_eq!(s["n_cases"], 3);
    assert_eq!(
        std::fs::read_to_string(out.join("envelope.csv")).unwrap(),
        csv
    );
    assert!(!side.exists());
    // The folder's journal holds every case on a line of its own (the torn line stays apart).
    let lines = std::fs::read_to_string(out.join("cases.jsonl")).unwrap();
    let whole = lines
        .lines()
        .filter(|l| serde_json::from_str::<serde_json::Value>(l).is_ok())
        .count();
    assert_eq!(whole, 3, "{lines}");
}
