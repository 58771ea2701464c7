//! The documents' code, held to what is built: the build-script example of
//! `docs/rust.md` is the crate `.ci/run` builds outside the workspace
//! (`tests/fresh_crate`), so the two cannot drift apart; the C page's
//! initialiser compiles with the strict flags in both scalar builds.

use std::path::Path;

/// The body of the fenced code block of `readme` whose first line is `first`.
fn block<'a>(readme: &'a str, first: &str) -> Option<&'a str> {
    let start = readme.find(&format!("```rust\n{first}\n"))? + "```rust\n".len() + first.len() + 1;
    let len = readme[start..].find("```\n")?;
    Some(&readme[start..start + len])
}

#[test]
fn the_rust_page_example_is_the_fresh_crate_ci_builds() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("docs/rust.md")).unwrap();
    for (marker, file) in [("// build.rs", "build.rs"), ("// src/main.rs", "src/main.rs")] {
        let shown = block(&readme, marker).unwrap_or_else(|| panic!("docs/rust.md has no block starting {marker}"));
        let built = std::fs::read_to_string(root.join("tests/fresh_crate").join(file)).unwrap();
        assert_eq!(shown, built, "docs/rust.md's {marker} differs from tests/fresh_crate/{file}");
    }
    let manifest = std::fs::read_to_string(root.join("tests/fresh_crate/Cargo.toml.in")).unwrap();
    // The profile: the generator and its e-graph optimised, the other
    // build dependencies not.
    let profile = "[profile.dev.package.delta-codegen]\nopt-level = 3\n\n[profile.dev.package.egg]\nopt-level = 3\n";
    for line in ["[build-dependencies]", profile] {
        assert!(readme.contains(line) && manifest.contains(line), "{line} must be in both manifests");
    }
    assert!(!manifest.contains("build-override"), "the fresh crate optimises every build dependency");
}

/// The C page's initialiser of `delta_params` and its `prepare` call
/// compile with the strict flags (`-Wconversion` among them) against both
/// the double build (`generated/c`) and the float build
/// (`tests/golden/c-f32`): `DELTA_R` gives each literal the build's type.
#[test]
fn the_c_page_initialiser_compiles_in_the_double_and_the_float_build() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let page = std::fs::read_to_string(root.join("docs/c-and-plc.md")).unwrap();
    let start = page.find("delta_params p = {").expect("docs/c-and-plc.md initialises delta_params p");
    let end = start + page[start..].find("delta_f_coeffs k;").expect("then declares the coefficients");
    let init = &page[start..end];
    assert!(init.contains("DELTA_R(0.25)"), "the initialiser spells its literals with DELTA_R: {init}");
    let program = format!(
        "#include \"delta_f.h\"\nint check(void);\nint check(void)\n{{\n    {init}    delta_f_coeffs k;\n    \
         return delta_f_prepare(&p, &k);\n}}\n"
    );
    let dir = crate::common::cli::scratch("docs_examples", "c_initialiser");
    std::fs::create_dir_all(&dir).unwrap();
    let source = dir.join("initialiser.c");
    std::fs::write(&source, program).unwrap();
    for build in ["generated/c", "tests/golden/c-f32"] {
        let o = std::process::Command::new("gcc")
            .args(crate::common::GCC_STRICT)
            .arg("-I")
            .arg(root.join(build))
            .args(["-c", "-o"])
            .arg(dir.join("initialiser.o"))
            .arg(&source)
            .output()
            .unwrap();
        assert!(o.status.success(), "{build}: {}", String::from_utf8_lossy(&o.stderr));
    }
}
