//! How long the optimiser takes per model (normal forms, saturation,
//! extraction, validation), from the derived graph.
//!
//! `cargo bench --bench optimize_time`

use criterion::{criterion_group, criterion_main, Criterion};
use delta_codegen::models::{build, Model};
use delta_codegen::optimize::Options;
use std::hint::black_box;

fn optimise(c: &mut Criterion) {
    let mut group = c.benchmark_group("optimize");
    group.sample_size(10);
    for model in Model::ALL {
        let m = build(model, false);
        group.bench_function(model.short_name(), |b| b.iter(|| black_box(m.optimize(&Options::default()).unwrap())));
    }
    group.finish();
}

criterion_group!(benches, optimise);
criterion_main!(benches);
