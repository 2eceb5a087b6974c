//! Command-line tests of `flightloads fly`, `campaign` and `merge`: the files of a flight, a
//! campaign killed with SIGKILL and resumed to the same worst case, and one-line errors that
//! write nothing.

mod common;
use common::Scratch;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flightloads"))
}

fn tmp(name: &str) -> Scratch {
    Scratch::new("cli-campaign", name)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn campaign(out: &Path, extra: &[&str]) -> Command {
    let mut c = bin();
    c.args(["campaign", "--task", "b", "--samples", "10", "--seed", "5"])
        .args(extra)
        .arg("--out")
        .arg(out);
    c
}

#[test]
fn fly_writes_the_flight_its_loads_and_figures() {
    let out = tmp("fly");
    let o = bin()
        .args(["fly", "--task", "b", "--seed", "3", "--out"])
        .arg(&*out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "fly.json",
        "fly.csv",
        "loads.csv",
        "path.png",
        "stick.svg",
        "attitudes.png",
        "wing_loads.png",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let j = json(&out.join("fly.json"));
    assert_eq!(j["task"], "b");
    assert_eq!(j["summary"]["inside_tunnel"], true);
    let s = &j["summary"];
    assert!(
        s["root_bending_max_nm"].as_f64().unwrap() > s["root_bending_min_nm"].as_f64().unwrap()
    );
    // 100 Hz frames over the reference's 18.93 s
    let rows = std::fs::read_to_string(out.join("fly.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 1893);
}

#[test]
fn a_killed_campaign_resumes_to_the_same_worst_case() {
    let (whole, killed) = (tmp("whole"), tmp("killed"));
    let o = campaign(&whole, &["--threads", "2"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let j = json(&whole.join("campaign.json"));
    assert_eq!(j["samples_done"], 10);
    assert_eq!(j["complete"], true);
    // SIGKILL once a few samples are on disk
    let mut child = campaign(&killed, &["--threads", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let rows = || {
        std::fs::read_to_string(killed.join("samples.csv"))
            .map(|t| t.lines().count())
            .unwrap_or(0)
    };
    while rows() < 4 && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = rows() - 1;
    assert!((3..10).contains(&before), "{before} rows before the kill");
    assert!(!killed.join("worst.csv").exists());
    let o = campaign(&killed, &["--threads", "2"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let j = json(&killed.join("campaign.json"));
    assert_eq!(j["run"]["resumed"].as_u64().unwrap() as usize, before);
    assert_eq!(
        std::fs::read(killed.join("worst.csv")).unwrap(),
        std::fs::read(whole.join("worst.csv")).unwrap()
    );
    // merging a campaign with another seed's shard is refused, writing nothing
    let other = tmp("other");
    let o = bin()
        .args([
            "campaign",
            "--task",
            "b",
            "--samples",
            "10",
            "--seed",
            "6",
            "--shard",
            "1/2",
            "--out",
        ])
        .arg(&*other)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let merged = tmp("merged");
    let o = bin()
        .arg("merge")
        .arg(&*whole)
        .arg(&*other)
        .arg("--out")
        .arg(&*merged)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("different campaigns"), "{}", stderr(&o));
    assert!(!merged.exists());
}

#[test]
fn bad_flags_and_populations_are_one_line_errors_that_write_nothing() {
    let out = tmp("bad");
    let o = campaign(&out, &["--shard", "5/4"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("--shard") && e.contains("5/4") && e.lines().count() == 1,
        "{e}"
    );
    assert!(!out.exists());
    // a population without `tau_s` for task b's pitch axis
    let pop: serde_json::Value =
        serde_json::from_str(include_str!("../data/pilot/population_panel.json")).unwrap();
    let mut p = pop.clone();
    p["tasks"]["b"]["pitch"]
        .as_object_mut()
        .unwrap()
        .remove("tau_s");
    let file = tmp("pop");
    std::fs::create_dir_all(&*file).unwrap();
    let f = file.join("population.json");
    std::fs::write(&f, serde_json::to_string(&p).unwrap()).unwrap();
    let o = campaign(&out, &["--population", f.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("population.json") && e.contains("tasks.b.pitch") && e.contains("tau_s"),
        "{e}"
    );
    assert!(!out.exists());
    // quartiles out of order
    let mut p = pop;
    p["tasks"]["b"]["roll"]["zeta_n"]["q1"] = serde_json::json!(0.5);
    std::fs::write(&f, serde_json::to_string(&p).unwrap()).unwrap();
    let o = campaign(&out, &["--population", f.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("tasks.b.roll.zeta_n: q1 = 0.5 > q3"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    let o = campaign(&out, &["--samples", "0"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--samples"), "{}", stderr(&o));
}
