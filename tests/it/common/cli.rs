//! Running the `delta` binary in the command-line tests.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `delta` with `args`.
pub fn delta(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_delta")).args(args).output().expect("delta runs")
}

/// Runs `delta torque --impl implementation --model model --form
/// form` from `input` to `output`.
pub fn torque(implementation: &str, model: &str, form: &str, input: &Path, output: &Path) -> Output {
    delta(&[
        "torque",
        "--model",
        model,
        "--impl",
        implementation,
        "--form",
        form,
        "--input",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
    ])
}

/// A fresh path `name` in the test's scratch directory `dir` (any file of
/// that name is removed first).
pub fn scratch(dir: &str, name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_file(&path);
    path
}

/// Asserts that `o` is a refusal (exit 2) whose message contains `message`,
/// and that nothing was written to `out`.
#[track_caller]
pub fn assert_refused(o: &Output, out: &Path, message: &str, what: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{what}: {err}");
    assert!(err.contains(message), "{what}: {err}");
    assert!(!out.exists(), "{what}: nothing is written");
}
