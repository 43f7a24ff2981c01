//! The frequency-domain route against the time domain: one spectral case (IK-301, default road
//! spectrum, 80 km/h: eigen-decomposition, FRFs on the refined grid, every r.m.s. figure), its
//! eigen-decomposition alone, one time-domain sweep case (a 5 × 5 paper grid on one thread,
//! per case), and the 100 × 100 stiffness × damping grid by both routes on two threads (the
//! spectral one also through `sweep::run_spectral_sweep`).

use std::hint::black_box;
use std::time::Duration;

use busdyn_core::freq::eigen::decompose;
use busdyn_core::freq::{SpectralRoad, evaluate};
use busdyn_core::model::Model;
use busdyn_core::sweep::{
    Axis, RoadSource, Sweep, SweepControl, SweepSpec, paper_axes, run_spectral_sweep,
};
use busdyn_core::{BusParams, RunConfig};
use rayon::prelude::*;
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn spec(steps: usize) -> SweepSpec {
    SweepSpec {
        vehicle: BusParams::ik301().into(),
        road: RoadSource::default_road(),
        run: RunConfig::default(),
        axes: paper_axes(steps).unwrap(),
    }
}

/// The parameters of every case of the paper's grid, in grid order (the sweep's own axes).
fn grid_params(axes: &[Axis], base: &BusParams) -> Vec<BusParams> {
    let (a, b) = (&axes[0], &axes[1]);
    let mut out = Vec::with_capacity(a.len() * b.len());
    for i in 0..a.len() {
        for j in 0..b.len() {
            let mut p = *base;
            a.apply_params(i, base, &mut p).unwrap();
            b.apply_params(j, base, &mut p).unwrap();
            out.push(p);
        }
    }
    out
}

fn spectral_grid(params: &[BusParams], road: &SpectralRoad, threads: usize) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        params
            .par_iter()
            .map(|p| evaluate(p, road, 80.0).unwrap().aw_m_s2)
            .sum()
    })
}

fn one_case(c: &mut Criterion) {
    let p = BusParams::ik301();
    let road = SpectralRoad::default_road();
    let mut g = c.benchmark_group("one_case");
    g.bench_function("spectral_evaluate", |b| {
        b.iter(|| evaluate(black_box(&p), &road, 80.0).unwrap())
    });
    let model = Model::new(&p).unwrap();
    g.bench_function("spectral_eigen_decomposition_only", |b| {
        b.iter(|| decompose(black_box(&model.a)).unwrap())
    });
    g.finish();
    // Time domain: the paper's 5 × 5 grid on one thread, reported per case.
    let s = spec(5);
    let params = grid_params(&s.axes, &s.vehicle.params);
    let mut g = c.benchmark_group("grid_5x5_threads_1");
    g.throughput(Throughput::Elements(25));
    g.bench_function("time_domain_sweep", |b| {
        b.iter(|| black_box(Sweep::new(&s).threads(1).run().unwrap()))
    });
    g.bench_function("spectral", |b| {
        b.iter(|| black_box(spectral_grid(&params, &road, 1)))
    });
    g.finish();
}

fn big_grid(c: &mut Criterion) {
    let s = spec(100);
    let params = grid_params(&s.axes, &s.vehicle.params);
    let road = SpectralRoad::default_road();
    let mut g = c.benchmark_group("grid_100x100_threads_2");
    g.throughput(Throughput::Elements(10_000));
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    g.bench_function("spectral", |b| {
        b.iter(|| black_box(spectral_grid(&params, &road, 2)))
    });
    // The same grid through the sweep machinery (`busdyn sweep --method spectral`).
    g.bench_function("spectral_sweep", |b| {
        b.iter(|| black_box(run_spectral_sweep(&s, 2, SweepControl::default()).unwrap()))
    });
    g.measurement_time(Duration::from_secs(60));
    g.bench_function("time_domain_sweep", |b| {
        b.iter(|| black_box(Sweep::new(&s).threads(2).run().unwrap()))
    });
    g.finish();
}

criterion_group!(benches, one_case, big_grid);
criterion_main!(benches);
