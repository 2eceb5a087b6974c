//! Command-line tests of `flightloads robust`.

mod common;
use common::Scratch;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flightloads"))
}

const POPULATION: &str = include_str!("../data/pilot/population_panel.json");

/// A named edit of the population and the words its error must contain.
type Case = (
    &'static str,
    fn(&mut serde_json::Value),
    &'static [&'static str],
);

/// A bad population is bad input: exit 2, one line naming the parameter and its values, and
/// nothing written (the checks come before the aircraft is built).
#[test]
fn bad_population_exits_2_and_writes_nothing() {
    let cases: [Case; 3] = [
        (
            "missing",
            |v| {
                v["tasks"]["b"]["roll"]
                    .as_object_mut()
                    .unwrap()
                    .remove("omega_n_rad_s");
            },
            &["roll.omega_n_rad_s", "missing"],
        ),
        (
            "q1-above-q3",
            |v| v["tasks"]["a"]["pitch"]["k_e_per_deg"]["q1"] = serde_json::json!(0.5),
            &["pitch.k_e_per_deg", "q1 = 0.5 > q3"],
        ),
        (
            "unstable-pilot",
            |v| v["tasks"]["a"]["roll"]["tau_n_s"]["q1"] = serde_json::json!(-0.01),
            &["unstable pilot model", "roll.tau_n_s", "-0.01"],
        ),
    ];
    for (name, edit, words) in cases {
        let dir = Scratch::new("cli-robust", name);
        std::fs::create_dir_all(&*dir).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(POPULATION).unwrap();
        edit(&mut v);
        let file = dir.join("population.json");
        std::fs::write(&file, v.to_string()).unwrap();
        let out = dir.join("out");
        let o = bin()
            .args(["robust", "--population"])
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{name}: {err}");
        for w in words {
            assert!(err.contains(w), "{name}: '{w}' not in {err}");
        }
        assert!(!out.exists(), "{name}: output written");
    }
}

/// A light run on the embedded population writes sigma.csv (both tasks, both outputs, ≥ 200
/// frequencies from 0.01 to 100 rad/s), robust.json and the figures.
#[test]
fn robust_writes_bounds_report_and_figures() {
    let out = Scratch::new("cli-robust", "light");
    let o = bin()
        .args([
            "robust",
            "--corners",
            "8",
            "--interior",
            "8",
            "--refine-evals",
            "8",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("sigma.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "omega_rad_s,task,output,sigma_nominal_db,sigma_lower_db,sigma_upper_db"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 241 * 2 * 2);
    for r in &rows {
        let v: Vec<f64> = [0, 3, 4, 5]
            .iter()
            .map(|&i| r[i].parse().unwrap())
            .collect();
        assert!((0.01 - 1e-12..=100.0 + 1e-9).contains(&v[0]));
        assert!(v[2] <= v[1] + 1e-12 && v[1] <= v[3] + 1e-12, "{r:?}");
        assert!(["a", "b"].contains(&r[1]) && ["attitude", "acceleration"].contains(&r[2]));
    }
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("robust.json")).unwrap()).unwrap();
    let tasks = j["tasks"].as_array().unwrap();
    assert_eq!(tasks.len(), 2);
    for t in tasks {
        assert_eq!(t["samples"], 17);
        assert!(t["stable_everywhere"].is_boolean());
        assert!(t["worst_margin"]["margin"].as_f64().unwrap() >= 0.0);
        assert!(t["worst_margin"]["parameters"]["pitch.k_e_per_deg"].is_number());
        assert!(
            t["refinement"]["attitude"]["max_upper_move_db"]
                .as_f64()
                .unwrap()
                >= 0.0
        );
    }
    for f in [
        "robust_attitude.png",
        "robust_attitude.svg",
        "robust_acceleration.png",
        "robust_acceleration.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
}
