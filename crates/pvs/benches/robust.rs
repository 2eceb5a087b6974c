//! Robust-analysis speed (issue 19): the singular-value bounds of both tasks and both outputs
//! with the command's default sampling (nominal + 192 corners + 320 interior points per task,
//! refinement at each of 241 frequencies, worst-margin refinement), both cores. The aircraft
//! linearisation and the plant's responses on the grids (built once per flight point) are
//! timed apart.

use criterion::{criterion_group, criterion_main, Criterion};
use pilot::PilotParams;
use pvs::robust::analysis::{build_loop, parse_population, DEFAULT_POPULATION_JSON};
use pvs::robust::{analyse, Plant, RobustConfig};
use std::hint::black_box;
use std::time::{Duration, Instant};

fn robust(c: &mut Criterion) {
    let cfg = RobustConfig::default();
    let t0 = Instant::now();
    let (m, t) = aircraft::trim::trimmed_table_1().unwrap();
    let plant = Plant::from_trim(&m, &t).unwrap();
    let t1 = Instant::now();
    let lp = build_loop(plant, &cfg).unwrap();
    eprintln!(
        "trim + linearise + close the FCS loop: {:.2} s; plant responses on the grids: {:.2} s",
        (t1 - t0).as_secs_f64(),
        t1.elapsed().as_secs_f64()
    );
    let pop = parse_population(DEFAULT_POPULATION_JSON).unwrap();
    let typical = PilotParams::typical();
    let mut g = c.benchmark_group("robust");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(30));
    g.bench_function("bounds_tasks_a_b_both_outputs", |b| {
        b.iter(|| analyse(black_box(&lp), &pop, &typical, &cfg).unwrap())
    });
    g.finish();
}

criterion_group!(benches, robust);
criterion_main!(benches);
