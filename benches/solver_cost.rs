//! Solver cost: one nominal run (IK-301, default road, 80 km/h, 7 s, 1 kHz) per solver, the
//! exact solver's one-off discretisation, and the recurrence alone.

use std::hint::black_box;

use busdyn_core::model::{Model, State};
use busdyn_core::solver::{FohDiscretisation, SolverConfig, SolverKind};
use busdyn_core::{BusParams, RunConfig, Vehicle, road, simulate};
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, criterion_group, criterion_main};

fn nominal_runs(c: &mut Criterion) {
    let p = BusParams::ik301();
    let bus = Vehicle::linear(p);
    let road = road::default_road();
    let mut g = c.benchmark_group("nominal_run");
    for kind in [SolverKind::Exact, SolverKind::Rk4, SolverKind::Dopri5] {
        let run = RunConfig {
            solver: SolverConfig::of(kind),
            ..RunConfig::default()
        };
        // The whole `simulate`: validation, input sampling, integration, every output column.
        g.bench_function(format!("simulate_{kind}"), |b| {
            b.iter(|| simulate(black_box(&bus), road, &run).unwrap())
        });
    }
    let model = Model::new(&p).unwrap();
    let run = RunConfig::default();
    let input = run.sample_input(road, p.wheelbase()).unwrap();
    g.bench_function("exact_discretisation_expm16", |b| {
        b.iter(|| FohDiscretisation::from_model(black_box(&model), 1e-3).unwrap())
    });
    let foh = FohDiscretisation::from_model(&model, 1e-3).unwrap();
    g.bench_function("exact_recurrence_7000_steps", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            foh.run(&input, &State::zeros(), &mut |_, x| acc += x[0])
                .unwrap();
            black_box(acc)
        })
    });
    for kind in [SolverKind::Rk4, SolverKind::Dopri5] {
        let cfg = SolverConfig::of(kind);
        g.bench_function(format!("{kind}_integration_only"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                cfg.integrate(&model, &input, &State::zeros(), &mut |_, x| acc += x[0])
                    .unwrap();
                black_box(acc)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, nominal_runs);
criterion_main!(benches);
