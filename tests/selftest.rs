//! The on-target self-test, `delta_<m>_selftest`, as an integrator runs it:
//! the emitted C compiled with gcc under the strict flags (double and float,
//! runtime and folded parameters, header-only, another robot under the
//! sanitizers) and the emitted Structured Text through the test interpreter
//! (LREAL and REAL, the latter in f32 arithmetic) return 0; with one
//! embedded expected value moved past its bound, they count it.

mod common;

use common::param_sets;
use common::st::{Program, Value};
use delta_codegen::builder::write_all;
use delta_codegen::emit::{File, Float};
use delta_codegen::models::Model;
use delta_codegen::Builder;
use delta_runtime::Params;
use std::path::{Path, PathBuf};
use std::process::Command;

const STRICT: &[&str] =
    &["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wdouble-promotion", "-Wconversion", "-Werror", "-O2"];
const SANITIZED: &[&str] = &["-fsanitize=address,undefined", "-fno-sanitize-recover=all"];

/// Calls every model's self-test and prints the three counts.
const MAIN: &str = r#"#include <stdio.h>
#include "delta_s.h"
#include "delta_f.h"
#include "delta_fp.h"
int main(void)
{
    printf("%d %d %d\n", delta_s_selftest(), delta_f_selftest(), delta_fp_selftest());
    return 0;
}
"#;

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("selftest").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The counts the C self-tests of `files` return, built in `out` with `extra` flags.
fn run_c(out: &Path, files: &[File], extra: &[&str]) -> [i32; 3] {
    write_all(out, files).unwrap();
    std::fs::write(out.join("main.c"), MAIN).unwrap();
    let exe = out.join("selftest");
    let mut cmd = Command::new("gcc");
    cmd.args(STRICT).args(extra).arg("-I").arg(out).arg(out.join("main.c"));
    for f in files.iter().filter(|f| f.path.ends_with(".c")) {
        cmd.arg(out.join(&f.path));
    }
    let o = cmd.arg("-o").arg(&exe).arg("-lm").output().expect("gcc runs");
    assert!(o.status.success(), "gcc failed:\n{}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(&exe).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let counts: Vec<i32> = text.split_whitespace().map(|w| w.parse().unwrap()).collect();
    counts.try_into().unwrap()
}

/// `text` with the expected value of its first comparison of `target`
/// moved by three times its bound (the literal spelled for C or ST).
fn perturbed(text: &str, target: &str, c_float: bool) -> String {
    let head = format!("delta_selftest_far({target}, ");
    let at = text.find(&head).unwrap_or_else(|| panic!("no comparison of {target}")) + head.len();
    // The expected literal may be parenthesised, `(-1.5)`; the bound is positive.
    let comma = at + text[at..].find(", ").unwrap();
    let bound_text = &text[comma + 2..];
    let bound_text = &bound_text[..bound_text.find(')').unwrap()];
    let number = |s: &str| s.trim().trim_matches(['(', ')']).trim_end_matches('f').parse::<f64>().unwrap();
    let (want, bound) = (number(&text[at..comma]), number(bound_text));
    let moved = format!("({:.17E}{})", want + 3.0 * bound, if c_float { "f" } else { "" });
    format!("{}{moved}{}", &text[..at], &text[comma..])
}

fn c_variants() -> Vec<(&'static str, Builder)> {
    let d3 = Params::d3_1200();
    vec![
        ("double", Builder::all()),
        ("float", Builder::all().float(Float::F32)),
        ("folded", Builder::all().params(d3.fields()).fold_params(true)),
        ("folded-float", Builder::all().params(d3.fields()).fold_params(true).float(Float::F32)),
        ("header-only", Builder::all().c_inline(true)),
    ]
}

#[test]
fn the_c_self_test_passes_in_every_build() {
    for (name, builder) in c_variants() {
        let (_, files) = builder.c_files().unwrap();
        assert_eq!(run_c(&dir(name), &files, &[]), [0, 0, 0], "{name}");
    }
}

#[test]
fn the_c_self_test_of_another_robot_passes_under_the_sanitizers() {
    // The robot with payload, rotor, gear and joint friction.
    let (_, p) = param_sets().into_iter().find(|s| s.0 == "alt1").unwrap();
    let (_, files) = Builder::all().params(p.fields()).c_files().unwrap();
    let source = &files.iter().find(|f| f.path == "delta_f.c").unwrap().text;
    assert!(source.contains(&format!("{:?} /* fv1 */", p.fv()[0])), "the self-test embeds the given robot");
    assert_eq!(run_c(&dir("alt1"), &files, SANITIZED), [0, 0, 0]);
}

#[test]
fn the_c_self_test_counts_a_perturbed_expected_value() {
    for (name, float) in [("perturbed", Float::F64), ("perturbed-float", Float::F32)] {
        let (_, mut files) = Builder::all().float(float).c_files().unwrap();
        let f = files.iter_mut().find(|f| f.path == "delta_f.c").unwrap();
        let before = f.text.clone();
        f.text = perturbed(&f.text, "tau[1]", float == Float::F32);
        assert_ne!(f.text, before);
        assert_eq!(run_c(&dir(name), &files, &[]), [0, 1, 0], "{name}");
        // A state result too: the joint state a Cartesian call returns.
        let f = files.iter_mut().find(|f| f.path == "delta_s.c").unwrap();
        f.text = perturbed(&f.text, "joint.th[2]", float == Float::F32);
        assert_eq!(run_c(&dir(name), &files, &[]), [1, 1, 0], "{name}");
    }
}

#[test]
fn without_the_self_test_the_c_has_none() {
    let (_, files) = Builder::all().selftest(false).c_files().unwrap();
    assert!(files.iter().all(|f| !f.text.contains("selftest")));
}

/// The count `delta_<m>_selftest` returns from the ST files `files`.
fn run_st(files: &[File], model: Model) -> i64 {
    let text = |name: &str| files.iter().find(|f| f.path == name).map(|f| f.text.as_str()).unwrap();
    let m = model.short_name();
    let prog = Program::parse(&[text("delta_common.st"), text(&format!("delta_{m}.st"))]).unwrap();
    match prog.call(&format!("delta_{m}_selftest"), vec![]).unwrap().0 {
        Value::Real(n) => n as i64,
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_structured_text_self_test_passes_in_lreal_and_in_real() {
    let d3 = Params::d3_1200();
    let (_, alt1) = param_sets().into_iter().find(|s| s.0 == "alt1").unwrap();
    let variants = [
        ("LREAL", Builder::all()),
        ("REAL, f32 arithmetic", Builder::all().float(Float::F32)),
        ("folded", Builder::all().params(d3.fields()).fold_params(true)),
        ("another robot", Builder::all().params(alt1.fields())),
    ];
    for (name, builder) in variants {
        let (_, files) = builder.st_files().unwrap();
        for model in Model::ALL {
            assert_eq!(run_st(&files, model), 0, "{name} {model}");
        }
    }
}

#[test]
fn the_structured_text_self_test_counts_a_perturbed_expected_value() {
    for float in [Float::F64, Float::F32] {
        let (_, mut files) = Builder::all().float(float).st_files().unwrap();
        let k = files.iter().position(|f| f.path == "delta_fp.st").unwrap();
        files[k].text = perturbed(&files[k].text, "tau[0]", false);
        assert_eq!(run_st(&files, Model::PaperForm), 1, "{float:?}");
        files[k].text = perturbed(&files[k].text, "x_out[0]", false);
        assert_eq!(run_st(&files, Model::PaperForm), 2, "{float:?}");
        assert_eq!(run_st(&files, Model::Full), 0, "{float:?}");
    }
}

#[test]
fn without_the_self_test_the_structured_text_has_none() {
    let (_, files) = Builder::all().selftest(false).st_files().unwrap();
    assert!(files.iter().all(|f| !f.text.contains("selftest")));
}
