//! Cost of `busdyn assess` on the shipped example: two simulated cases (11 s of the default road
//! at 80 km/h each, exact solver, 1 kHz) and the whole chain; parsing the scenario included.

use std::hint::black_box;

use busdyn_core::assess::{EXAMPLE_TOML, Scenario, assess};
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, criterion_group, criterion_main};

fn example(c: &mut Criterion) {
    c.bench_function("assess_example", |b| {
        b.iter(|| {
            let s = Scenario::from_toml_str(black_box(EXAMPLE_TOML), "<example>").unwrap();
            black_box(assess(&s).unwrap())
        })
    });
}

criterion_group!(benches, example);
criterion_main!(benches);
