//! The build-script example of `docs/rust.md` is the crate `.ci/run` builds
//! outside the workspace (`tests/fresh_crate`): the two must not drift
//! apart, or CI would build something the documents do not say.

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
    for line in ["[build-dependencies]", "[profile.dev.build-override]", "opt-level = 3"] {
        assert!(readme.contains(line) && manifest.contains(line), "{line} must be in both manifests");
    }
}
