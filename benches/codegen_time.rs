//! How long the generator takes to derive each model: the Lagrangian's
//! Euler-Lagrange terms and constraint Jacobian once, then every entry point
//! from them (each state form's kinematics, the constrained solve, forward
//! dynamics, the mass matrix, the energies, the regressors).
//!
//! `cargo bench --bench codegen_time`

use criterion::{criterion_group, criterion_main, Criterion};
use delta_codegen::pipeline;
use delta_codegen::Model;
use std::hint::black_box;

fn derive(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive");
    for model in Model::ALL {
        group.bench_function(model.short_name(), |b| b.iter(|| black_box(pipeline::derive(black_box(model)).unwrap())));
    }
    group.bench_function("all three", |b| b.iter(|| Model::ALL.map(|m| black_box(pipeline::derive(m).unwrap()))));
    group.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
