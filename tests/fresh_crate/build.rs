use delta_codegen::{Builder, Model};

fn main() {
    let out = std::env::var("OUT_DIR").unwrap();
    // Parameters read at run time: one module serves every robot.
    Builder::new(Model::Full).emit_rust(&out).unwrap();
    // This robot's parameters folded in as constants (the CLI's TOML format).
    let folded = Builder::new(Model::Full).params_file("robot.toml").unwrap().fold_params(true);
    folded.emit_rust(format!("{out}/folded")).unwrap();
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=robot.toml");
}
