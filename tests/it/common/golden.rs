//! Golden files, in the manner of cranelift's filetests: generated text is
//! compared with a checked-in expectation; `DELTA_BLESS=1 cargo test`
//! rewrites the expectations instead, and a failure prints a unified diff.

use std::path::{Path, PathBuf};

/// Whether this run rewrites the expectations.
pub fn blessing() -> bool {
    std::env::var_os("DELTA_BLESS").is_some_and(|v| v == "1")
}

/// The repository's root (where the root Cargo.toml is).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Compares `actual` with the file at `path` (relative to the root), or
/// writes it when blessing. Returns a description of the difference.
pub fn check(path: &Path, actual: &str) -> Result<(), String> {
    let full = root().join(path);
    if blessing() {
        if let Some(dir) = full.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        return std::fs::write(&full, actual).map_err(|e| format!("{}: {e}", full.display()));
    }
    let expected = std::fs::read_to_string(&full).unwrap_or_default();
    if expected == actual {
        return Ok(());
    }
    let diff = similar::TextDiff::from_lines(&expected, actual)
        .unified_diff()
        .context_radius(2)
        .header(&format!("{} (expected)", path.display()), "generated")
        .to_string();
    // Long diffs are cut: the first lines say what changed.
    let shown: String = diff.lines().take(80).map(|l| format!("{l}\n")).collect();
    Err(format!("{} differs from the generator's output:\n{shown}", path.display()))
}

/// Checks every `(path, text)` and fails with all the differences at once.
#[track_caller]
pub fn check_all(files: &[(PathBuf, String)]) {
    let failures: Vec<String> = files.iter().filter_map(|(p, t)| check(p, t).err()).collect();
    assert!(
        failures.is_empty(),
        "{}\n{} golden file(s) differ; if the change is intended, run `DELTA_BLESS=1 cargo test --test it golden` \
         and commit the files",
        failures.join("\n"),
        failures.len()
    );
}
