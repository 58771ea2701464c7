//! The same input gives byte-identical code. The generator caches each
//! optimised model per process (`pipeline::optimized`), so asking the
//! `Builder` twice would only repeat the emission; here the second build
//! derives and optimises afresh, which is where nondeterminism could enter
//! (hash-map order in the e-graph, extraction ties).

use delta_codegen::emit::c::CBackend;
use delta_codegen::emit::rust::RustBackend;
use delta_codegen::emit::st::StBackend;
use delta_codegen::emit::{Backend, Float, Trig};
use delta_codegen::optimize::Options;
use delta_codegen::pipeline;
use delta_codegen::Model;

#[test]
fn generating_twice_gives_identical_files() {
    let opts = Options::default();
    let backends: [(&str, Box<dyn Backend>); 3] = [
        ("Rust", Box::new(RustBackend { trig: Trig::Poly })),
        ("C", Box::new(CBackend { float: Float::F64, inline: false, trig: Trig::Poly })),
        ("ST", Box::new(StBackend { float: Float::F64 })),
    ];
    for model in Model::ALL {
        let first = pipeline::optimized(model, &opts).unwrap().elaborate(None).unwrap();
        let again = pipeline::derive(model).unwrap().optimize(&opts).unwrap().elaborate(None).unwrap();
        for (language, backend) in &backends {
            let a = backend.files(std::slice::from_ref(&first)).unwrap();
            let b = backend.files(std::slice::from_ref(&again)).unwrap();
            assert!(!a.is_empty(), "{model}: {language}: no files");
            assert_eq!(a, b, "{model}: {language}: the second generation differs");
        }
    }
}
