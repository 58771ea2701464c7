//! How long the generator takes to derive each model (Lagrangian, gradient,
//! time derivatives, constraint Jacobian, the 3x3 solve).
//!
//! `cargo bench --bench codegen_time`

use criterion::{criterion_group, criterion_main, Criterion};
use delta_codegen::models::{build, Model};
use std::hint::black_box;

fn derive(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive");
    for model in Model::ALL {
        group.bench_function(model.short_name(), |b| b.iter(|| black_box(build(black_box(model), false))));
    }
    group.bench_function("all three", |b| b.iter(|| Model::ALL.map(|m| black_box(build(m, false)).graph.len())));
    group.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
