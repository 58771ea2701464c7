fn main() {
    let out = std::env::var("OUT_DIR").unwrap();
    delta_codegen::Builder::new(delta_codegen::models::Model::Full).emit_rust(&out).unwrap();
    println!("cargo:rerun-if-changed=build.rs");
}
