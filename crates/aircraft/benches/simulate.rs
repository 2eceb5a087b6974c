//! 60 s of simulated flight of the full flexible aircraft (12 modes, all aerodynamic states,
//! four engines) from trim at M 0.6 / 12 000 ft / 290 t, with an elevator doublet and a 1 − cos
//! gust, at the model's default step: the default exponential Adams–Bashforth 4 (one model
//! evaluation per step) and, for comparison, the Lawson RK4 (four). Target: < 0.1 s wall on one
//! core (600× real time).

use aircraft::dynamics::gust::{OneMinusCosine, PathLine};
use aircraft::dynamics::simulation::{default_step, Method, Simulation};
use aircraft::model::Controls;
use aircraft::trim::trimmed_table_1;
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::time::Instant;

fn setup() -> (Simulation, Controls, OneMinusCosine) {
    let (m, t) = trimmed_table_1().unwrap();
    let dt = default_step(&m, t.tas_m_s);
    let gust = OneMinusCosine {
        w_up_mps: 5.0,
        h_m: 100.0,
        path: PathLine::new([2000.0, 0.0, 0.0], 0.0),
    };
    (
        Simulation::new(m, t.x.clone(), dt).unwrap(),
        t.controls,
        gust,
    )
}

fn run_60s(sim: &mut Simulation, u0: &Controls, gust: &OneMinusCosine) {
    let de = Controls::channel("elevator").unwrap();
    let n = (60.0 / sim.dt()).round() as usize;
    for k in 0..n {
        let t = k as f64 * sim.dt();
        let mut u = *u0;
        if (1.0..2.0).contains(&t) {
            u.surfaces_rad[de] -= 0.02;
        } else if (2.0..3.0).contains(&t) {
            u.surfaces_rad[de] += 0.02;
        }
        sim.step(&u, gust).unwrap();
    }
}

fn bench(c: &mut Criterion) {
    let (sim0, u0, gust) = setup();
    // One timed run for the real-time factor, printed for the README.
    let mut sim = sim0.clone();
    let t0 = Instant::now();
    run_60s(&mut sim, &u0, &gust);
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "simulate 60 s: {:.4} s wall, {:.0}x real time (dt {} ms, {} states, {} aero elements)",
        wall,
        60.0 / wall,
        sim.dt() * 1e3,
        sim.model.layout.len,
        sim.model.strip_points.len()
    );
    let mut g = c.benchmark_group("aircraft");
    g.sample_size(10);
    // The clone of the model (its structural matrices) is set-up, not flight: not timed.
    for (name, s0) in [
        ("simulate_60s_full_model", sim0.clone()),
        (
            "simulate_60s_full_model_rk4",
            sim0.clone().with_method(Method::Rk4),
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter_batched(
                || s0.clone(),
                |mut s| {
                    run_60s(&mut s, &u0, &gust);
                    s.x()[0]
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
