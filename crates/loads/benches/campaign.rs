//! One Monte Carlo sample of a task A campaign (the 45 s pilot-in-the-loop flight through the
//! FCS with the extremes of every load at every station), and the flight without the loads.
//! A 1000-sample campaign on two cores takes 500 times the first (README, Speed).

use aircraft::fcs::{ActuatorsFile, FcsConfig};
use aircraft::model::{Airframe, ModelOptions};
use criterion::{criterion_group, criterion_main, Criterion};
use loads::campaign::{Campaign, CampaignIdentity, PilotPopulation, Shard};
use pvs::{FlyOptions, FlySetup, Reference};

fn setup() -> (FlySetup, PilotPopulation) {
    let task = trajectory::Task::builtin("a").unwrap();
    let sol = trajectory::solve(&task, &Default::default()).unwrap();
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
    let s = FlySetup::new(
        &af,
        opts,
        FcsConfig::default_file(),
        ActuatorsFile::default_file(),
        Reference::of_solution(&sol).unwrap(),
        FlyOptions::default(),
    )
    .unwrap();
    let pop: pilot::population::Population =
        serde_json::from_str(include_str!("../../../data/pilot/population_panel.json")).unwrap();
    let p = PilotPopulation::new(&pop, "a", pilot::PilotParams::typical()).unwrap();
    (s, p)
}

fn bench(c: &mut Criterion) {
    let (s, p) = setup();
    let camp = Campaign {
        setup: &s,
        population: &p,
        identity: CampaignIdentity::new(&s, &p, 1000, 1, "bench"),
        shard: Shard::ALL,
    };
    let mut g = c.benchmark_group("campaign");
    g.sample_size(20);
    let mut i = 0;
    g.bench_function("task_a_sample", |b| {
        b.iter(|| {
            i += 1;
            camp.sample(i)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
