//! With the `c-bench` feature: compiles the emitted C of `generated/c` (the
//! D3-1200 export, checked in and verified current by a test) with `-O2`, so
//! that the benchmarks can call it through FFI and compare it with the
//! generated Rust. Without it, nothing to do.

fn main() {
    #[cfg(feature = "c-bench")]
    compile_emitted_c();
}

#[cfg(feature = "c-bench")]
fn compile_emitted_c() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=generated/c");
    let mut build = cc::Build::new();
    build.include("generated/c").opt_level(2).flag_if_supported("-std=c99").warnings(true);
    for m in ["s", "f", "fp"] {
        // The benchmarks pass a 4096-entry buffer for the coefficients.
        let header = std::fs::read_to_string(format!("generated/c/delta_{m}.h")).unwrap_or_default();
        let n: usize = header
            .split("delta_real c[")
            .nth(1)
            .and_then(|rest| rest.split(']').next())
            .and_then(|n| n.parse().ok())
            .unwrap_or(usize::MAX);
        if n > 4096 {
            println!("cargo:warning=generated/c/delta_{m}.h: {n} coefficients exceed the benchmarks' buffer");
            std::process::exit(1);
        }
        let file = format!("generated/c/delta_{m}.c");
        println!("cargo:rerun-if-changed={file}");
        build.file(file);
    }
    // The sine and cosine kernel's table, defined once for every model.
    println!("cargo:rerun-if-changed=generated/c/delta_trig.c");
    build.file("generated/c/delta_trig.c");
    // The C pass loop of benches/paired.rs, a translation unit of its own.
    println!("cargo:rerun-if-changed=benches/c/pass.c");
    build.file("benches/c/pass.c");
    build.compile("delta_c");
}
