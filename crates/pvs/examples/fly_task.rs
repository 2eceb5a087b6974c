//! Fly a built-in trajectory task with the typical pilot: `cargo run --release -p pvs --example
//! fly_task -- a|b [sigma_mps]` (development aid: prints the flight's summary).
use aircraft::fcs::{ActuatorsFile, FcsConfig};
use aircraft::model::{Airframe, ModelOptions};
use pvs::{fly, FlyOptions, FlySetup, Reference, TurbulenceOptions};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("a", |s| s.as_str());
    let sigma: Option<f64> = args.get(2).and_then(|s| s.parse().ok());
    let task = trajectory::Task::builtin(name).expect("task a or b");
    let t0 = Instant::now();
    let sol = trajectory::solve(&task, &Default::default()).expect("solve");
    eprintln!(
        "solved in {:.2} s, tf = {:.2} s",
        t0.elapsed().as_secs_f64(),
        sol.samples.last().unwrap().t_s
    );
    let reference = Reference::of_solution(&sol).unwrap();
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
    let fly_opts = FlyOptions {
        turbulence: sigma.map(|s| TurbulenceOptions {
            sigma_mps: s,
            scale_m: 762.0,
        }),
        ..Default::default()
    };
    let t0 = Instant::now();
    let setup = FlySetup::new(
        &af,
        opts,
        FcsConfig::default_file(),
        ActuatorsFile::default_file(),
        reference,
        fly_opts,
    )
    .unwrap();
    eprintln!(
        "setup {:.2} s, lift {:?}",
        t0.elapsed().as_secs_f64(),
        setup.lift
    );
    let params = pilot::PilotParams::typical();
    let t0 = Instant::now();
    let _ = fly(&setup, &params, 1, 2, None).unwrap();
    eprintln!(
        "flown without recording in {:.3} s",
        t0.elapsed().as_secs_f64()
    );
    let t0 = Instant::now();
    let f = fly(&setup, &params, 1, 2, Some(10.0)).unwrap();
    eprintln!("flown in {:.3} s", t0.elapsed().as_secs_f64());
    println!("{}", serde_json::to_string_pretty(&f.summary).unwrap());
    for r in f.frames.iter().step_by(200) {
        println!("t {:6.2} dem {:7.2} {:7.2} err {:6.2} {:6.2} stick {:5.2} {:5.2} eul {:6.1} {:6.1} {:6.1} dev {:6.1} {:6.1} nz {:5.2} ref {:5.2} V {:5.1} corr {:5.2} {:5.2}",
            r.t_s, r.demand_rad[0].to_degrees(), r.demand_rad[1].to_degrees(), r.error_rad[0].to_degrees(), r.error_rad[1].to_degrees(),
            r.stick[0], r.stick[1], r.euler_rad[0].to_degrees(), r.euler_rad[1].to_degrees(), r.euler_rad[2].to_degrees(),
            r.path_deviation_m, r.same_time_deviation_m, r.nz[0], r.nz_ref, r.tas_m_s, r.correction_rad[0].to_degrees(), r.correction_rad[1].to_degrees());
    }
}
