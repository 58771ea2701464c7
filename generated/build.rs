//! Generates the straight-line Rust of M_s, M_f and M_fp into `OUT_DIR`.
//! Files are rewritten only when their content changes, so an unchanged
//! generator does not trigger recompilation.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let out = match std::env::var("OUT_DIR") {
        Ok(dir) => dir,
        Err(e) => {
            eprintln!("delta-generated: OUT_DIR is not set: {e}");
            std::process::exit(1);
        }
    };
    if let Err(e) = delta_codegen::Builder::all().emit_rust(&out) {
        eprintln!("delta-generated: code generation failed: {e}");
        std::process::exit(1);
    }
    // The same models with the math library's sine and cosine, for the
    // benchmarks and tests that compare the two (feature `libm-trig`).
    if std::env::var_os("CARGO_FEATURE_LIBM_TRIG").is_some() {
        let dir = std::path::Path::new(&out).join("libm_trig");
        let libm = delta_codegen::Builder::all().trig(delta_codegen::emit::Trig::Libm);
        if let Err(e) = libm.emit_rust(&dir) {
            eprintln!("delta-generated: code generation (math-library trigonometry) failed: {e}");
            std::process::exit(1);
        }
    }
}
