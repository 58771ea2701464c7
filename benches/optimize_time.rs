//! How long the optimiser takes per model, from the derived graphs of every
//! entry point: the normal forms (applied once to the Lagrangian's
//! equations, from which the joint and Cartesian forms are built again),
//! saturation, extraction and validation.
//!
//! `cargo bench --bench optimize_time`

use criterion::{criterion_group, criterion_main, Criterion};
use delta_codegen::optimize::Options;
use delta_codegen::pipeline::derive;
use delta_codegen::Model;
use std::hint::black_box;

fn optimise(c: &mut Criterion) {
    let mut group = c.benchmark_group("optimize");
    group.sample_size(10);
    for model in Model::ALL {
        let d = derive(model).unwrap();
        group.bench_function(model.short_name(), |b| b.iter(|| black_box(d.optimize(&Options::default()))));
    }
    group.finish();
}

criterion_group!(benches, optimise);
criterion_main!(benches);
