//! `delta generate`: what it writes, what it prints, and its errors.

use crate::common::cli::delta;
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_generate").join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn generates_rust_and_c_and_prints_the_counts() {
    let out = tmp("c");
    let o = delta(&["generate", "--lang", "c", "--model", "f", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("M_f (full):") && text.contains("operations per evaluation"), "{text}");
    for f in ["delta_common.h", "delta_f.h", "delta_f.c"] {
        assert!(out.join(f).exists(), "{f}");
    }
    assert!(!out.join("delta_s.c").exists());
    // A second run finds everything up to date.
    let o = delta(&["generate", "--lang", "c", "--model", "f", "--out", out.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("unchanged"));

    let out = tmp("rust");
    // One model: `--model all` is the Structured Text test's (each run optimises afresh).
    let o = delta(&["generate", "--lang", "rust", "--model", "f", "--fold-params", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let full = std::fs::read_to_string(out.join("full.rs")).unwrap();
    assert!(
        full.contains("Parameters folded into the code")
            && full.contains("pub fn folded() -> Self")
            && full.contains("pub fn new(params: &Params) -> Result<Self, Error>")
    );
    assert!(!out.join("simplified.rs").exists() && !out.join("paper_form.rs").exists());
}

#[test]
fn bad_arguments_name_the_problem() {
    let bad = tmp("params");
    std::fs::create_dir_all(&bad).unwrap();
    let params = bad.join("bad.toml");
    std::fs::write(
        &params,
        "r_f = 0.25\nr_e = 0.1\nl1 = 0.375\nl2 = 0.0\na1 = 0.1\na2 = 0.4\nm0 = 1\nm1 = 1\nm2 = 0.4\nI1 = 0.03\n",
    )
    .unwrap();
    let o = delta(&["generate", "--lang", "c", "--params", params.to_str().unwrap(), "--out", "x"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("parameter l2 must be greater than zero"));

    // An output "directory" that is a file.
    let file = bad.join("not-a-dir");
    std::fs::write(&file, "x").unwrap();
    let o = delta(&["generate", "--lang", "c", "--out", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("not-a-dir: not a directory: the files are written into one"), "{err}");

    let o = delta(&["generate", "--lang", "c", "--model", "q", "--out", "x"]);
    assert_eq!(o.status.code(), Some(2));
    let o = delta(&["generate", "--lang", "fortran", "--out", "x"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn options_that_do_nothing_for_the_language_are_refused_or_named() {
    let out = tmp("useless");
    let o = delta(&["generate", "--lang", "rust", "--model", "s", "--float", "f32", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--float applies to C"));
    assert!(!out.exists(), "nothing written");
    let o = delta(&["generate", "--lang", "rust", "--model", "s", "--c-inline", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--c-inline applies to C"));
    assert!(!out.exists(), "nothing written");
    // Header-only C: the headers, no .c files.
    let inline = tmp("inline");
    let o = delta(&["generate", "--lang", "c", "--model", "f", "--c-inline", "--out", inline.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(inline.join("delta_f.h").exists() && !inline.join("delta_f.c").exists());
    let header = std::fs::read_to_string(inline.join("delta_f.h")).unwrap();
    assert!(header.contains("static inline int delta_f_tau_joint("), "{header}");
    let params = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots/d3-1200.toml");
    let args = ["generate", "--lang", "c", "--model", "s", "--params", params.to_str().unwrap(), "--out"];
    let o = delta(&[&args[..], &[out.to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stderr).contains("the one the self-test checks"));
    let o = delta(&[&args[..], &[out.to_str().unwrap(), "--no-selftest"]].concat());
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stderr).contains("only validated"));
    let source = std::fs::read_to_string(out.join("delta_s.c")).unwrap();
    assert!(!source.contains("selftest"), "--no-selftest leaves the self-test out");
    let o = delta(&["generate", "--lang", "rust", "--model", "s", "--no-selftest", "--out", "unused"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--no-selftest applies to C and Structured Text"));
    // The Structured Text calls the PLC's SIN and COS whatever --trig says.
    for trig in ["poly", "libm"] {
        let o = delta(&["generate", "--lang", "st", "--model", "s", "--trig", trig, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "--trig {trig} for Structured Text");
        assert!(String::from_utf8_lossy(&o.stderr).contains("--trig applies to Rust and C"));
    }
}

#[test]
fn structured_text_is_written_for_every_model() {
    let out = tmp("st");
    let o = delta(&["generate", "--lang", "st", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["delta_common.st", "delta_s.st", "delta_f.st", "delta_fp.st"] {
        let text = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(text.starts_with("(* delta_"), "{f}");
    }
    let f = std::fs::read_to_string(out.join("delta_f.st")).unwrap();
    assert!(f.contains("FUNCTION delta_f_tau_cartesian_ext : INT"));
    let o = delta(&["generate", "--lang", "st", "--c-inline", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn builder_reads_the_parameter_files_the_cli_reads() {
    use delta_codegen::{BuildError, Builder, Model};
    let dir = tmp("params_file");
    std::fs::create_dir_all(&dir).unwrap();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    assert!(Builder::new(Model::Full).params_file(root.join("robots/d3-1200.toml")).is_ok());
    let missing = dir.join("absent.toml");
    match Builder::new(Model::Full).params_file(&missing) {
        Err(BuildError::Params(e)) => assert!(e.contains("absent.toml") && e.contains("cannot read"), "{e}"),
        other => panic!("expected a parameter error, got {other:?}"),
    }
    // The same message as `delta --params` for a bad value: file, line, key.
    let bad = dir.join("bad.toml");
    let text = std::fs::read_to_string(root.join("robots/d3-1200.toml")).unwrap().replace("l2 = 0.9", "l2 = -0.9");
    std::fs::write(&bad, text).unwrap();
    let e = Builder::new(Model::Full).params_file(&bad).unwrap_err().to_string();
    let o = delta(&["torque", "--model", "f", "--params", bad.to_str().unwrap(), "--input", "-", "--out", "-"]);
    let cli = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("bad.toml") && e.contains("l2"), "{e}");
    assert!(cli.contains(e.trim_start_matches("invalid parameters: ")), "builder: {e}\ncli: {cli}");
}
