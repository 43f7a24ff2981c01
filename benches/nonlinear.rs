//! Nonlinear model cost: the nominal run (default road, 80 km/h, 7 s, 1 kHz output) of the
//! shipped nonlinear example (data/ik301_nonlinear.toml) with dopri5 at default tolerances and
//! with RK4, integration alone and the whole `simulate` (outputs, energy meter, events); the
//! linear dopri5 integration and the linear exact `simulate` on the same machine for
//! comparison; and the event-heavy pothole case.

use std::hint::black_box;

use busdyn_core::IK301_NONLINEAR_TOML;
use busdyn_core::model::{Model, State};
use busdyn_core::nonlinear::NonlinearModel;
use busdyn_core::road::{Bump, Iso8608, RoadClass};
use busdyn_core::solver::{SolverConfig, SolverKind};
use busdyn_core::{BusParams, RunConfig, Vehicle, road, simulate};
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, criterion_group, criterion_main};

fn nominal(c: &mut Criterion) {
    let v = Vehicle::from_toml_str(IK301_NONLINEAR_TOML, "example").unwrap();
    let nl = NonlinearModel::new(&v.params, &v.nonlinear).unwrap();
    let road = road::default_road();
    let run = RunConfig::default();
    let input = run.sample_input(road, v.params.wheelbase()).unwrap();
    let mut g = c.benchmark_group("nonlinear_nominal_run");
    for kind in [SolverKind::Dopri5, SolverKind::Rk4] {
        let cfg = SolverConfig::of(kind);
        g.bench_function(format!("{kind}_integration_only"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                cfg.integrate_nonlinear(black_box(&nl), &input, &State::zeros(), &mut |_, x| {
                    acc += x[0]
                })
                .unwrap();
                black_box(acc)
            })
        });
        let run = RunConfig {
            solver: cfg,
            ..RunConfig::default()
        };
        g.bench_function(format!("simulate_{kind}"), |b| {
            b.iter(|| simulate(black_box(&v), road, &run).unwrap())
        });
    }
    let p = BusParams::ik301();
    let model = Model::new(&p).unwrap();
    let cfg = SolverConfig::of(SolverKind::Dopri5);
    g.bench_function("linear_dopri5_integration_only", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            cfg.integrate(black_box(&model), &input, &State::zeros(), &mut |_, x| {
                acc += x[0]
            })
            .unwrap();
            black_box(acc)
        })
    });
    let bus = Vehicle::linear(p);
    g.bench_function("linear_simulate_exact_with_energy_meter", |b| {
        b.iter(|| simulate(black_box(&bus), road, &RunConfig::default()).unwrap())
    });
    g.finish();

    // The pothole case: class D, 6 cm x 0.5 m pothole, 100 km/h; about 1100 located
    // switches in 7 s with 25 mm stop gaps, fewer with the example's 70 mm.
    let profile = Bump {
        height_m: -0.06,
        length_m: 0.5,
        center_m: 100.0,
    }
    .apply(
        &Iso8608::class(RoadClass::D, 240.0, 0.02, 7)
            .generate()
            .unwrap(),
    )
    .unwrap();
    let run = RunConfig {
        speed_kmh: 100.0,
        ..RunConfig::default()
    };
    let mut g = c.benchmark_group("nonlinear_pothole_run");
    g.bench_function("simulate_dopri5", |b| {
        b.iter(|| simulate(black_box(&v), &profile, &run).unwrap())
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .measurement_time(std::time::Duration::from_secs(3));
    targets = nominal
}
criterion_main!(benches);
