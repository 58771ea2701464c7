//! The `delta-generate` binary, the README's first command: it writes the
//! files and prints the operation counts as `delta generate` does, and
//! refuses what `delta generate` refuses, with exit code 2.

use std::path::PathBuf;
use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_delta-generate")).args(args).output().expect("delta-generate runs")
}

#[test]
fn writes_the_c_and_prints_the_counts() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("delta-generate-c");
    let _ = std::fs::remove_dir_all(&out);
    let o = run(&["--lang", "c", "--model", "s", "--out", out.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(text.contains("M_s (simplified):") && text.contains("operations per evaluation"), "{text}");
    for f in ["delta_common.h", "delta_trig.c", "delta_s.h", "delta_s.c"] {
        assert!(out.join(f).exists(), "{f}");
    }
}

#[test]
fn refuses_what_delta_generate_refuses() {
    let o = run(&["--lang", "rust", "--float", "f32", "--out", "unused"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.starts_with("delta-generate: --float applies to C"), "{err}");
    assert!(!std::path::Path::new("unused").exists());
    assert_eq!(run(&["--lang", "fortran", "--out", "x"]).status.code(), Some(2));
}
