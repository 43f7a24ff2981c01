//! Sweep throughput (runs/s): the paper's 25-case grid and a 100 × 100 grid, on 1 and 2
//! threads, each case a full nominal run plus every metric (streamed, `sweep/streaming.rs`);
//! and the paper's grid with 8 road realisations per point (`--replicates 8`, 200 runs).

use std::hint::black_box;
use std::time::Duration;

use busdyn_core::sweep::{RoadSource, Sweep, SweepSpec, paper_axes};
use busdyn_core::{BusParams, RunConfig};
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

fn sweeps(c: &mut Criterion) {
    for (steps, label) in [(5, "paper_5x5"), (100, "grid_100x100")] {
        let s = spec(steps);
        let mut g = c.benchmark_group(format!("sweep_{label}"));
        g.throughput(Throughput::Elements((steps * steps) as u64));
        if steps > 10 {
            g.sample_size(10)
                .measurement_time(Duration::from_secs(60))
                .warm_up_time(Duration::from_secs(1));
        }
        for threads in [1, 2] {
            g.bench_function(format!("threads_{threads}"), |b| {
                b.iter(|| black_box(Sweep::new(&s).threads(threads).run().unwrap()))
            });
        }
        g.finish();
    }
    let s = spec(5);
    let mut g = c.benchmark_group("replicates_paper_5x5_x8");
    g.throughput(Throughput::Elements(200));
    for threads in [1, 2] {
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| black_box(Sweep::new(&s).threads(threads).replicates(8).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, sweeps);
criterion_main!(benches);
