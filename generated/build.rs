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
}
