//! The on-target self-test, `delta_<m>_selftest`, as an integrator runs it:
//! the emitted C compiled with gcc under the strict flags (double and float,
//! runtime and folded parameters, header-only, another robot under the
//! sanitizers) and the emitted Structured Text through the test interpreter
//! (LREAL and REAL, the latter in f32 arithmetic) return 0; with one
//! embedded expected value moved past its bound, they count it.

use crate::common::{GCC_SANITIZED, GCC_STRICT};

use crate::common::param_sets;
use crate::common::st::{Program, Value};
use delta_codegen::builder::write_all;
use delta_codegen::emit::c::CBackend;
use delta_codegen::emit::st::StBackend;
use delta_codegen::emit::{Backend, File, Float, ModelProgram, Trig};
use delta_codegen::Builder;
use delta_codegen::Model;
use delta_runtime::Params;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The robots the self-tests are generated for.
#[derive(Clone, Copy)]
enum Robot {
    /// The D3-1200, parameters at run time.
    D3,
    /// The D3-1200, folded.
    Folded,
    /// The robot with payload, rotor, gear and joint friction (`alt1`), at run time.
    Alt1,
}

/// Every model's program for `robot`, derived once per test binary (the
/// emitters then write each language and scalar from it).
fn programs(robot: Robot) -> &'static [ModelProgram] {
    static CACHE: [OnceLock<Vec<ModelProgram>>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    CACHE[robot as usize].get_or_init(|| {
        let builder = match robot {
            Robot::D3 => Builder::all(),
            Robot::Folded => Builder::all().params(Params::d3_1200().fields()).fold_params(true),
            Robot::Alt1 => Builder::all().params(alt1().fields()),
        };
        builder.programs().unwrap()
    })
}

fn alt1() -> Params {
    param_sets().into_iter().find(|s| s.0 == "alt1").unwrap().1
}

fn c_files(robot: Robot, float: Float, inline: bool) -> Vec<File> {
    CBackend { float, inline, trig: Trig::Libm }.files(programs(robot)).unwrap()
}

fn st_files(robot: Robot, float: Float) -> Vec<File> {
    StBackend { float }.files(programs(robot)).unwrap()
}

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
    cmd.args(GCC_STRICT).args(extra).arg("-I").arg(out).arg(out.join("main.c"));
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
/// How the language writes a literal of the build's type.
#[derive(Clone, Copy)]
enum Suffix {
    /// C `double`: `1.5`.
    C,
    /// C `float`: `1.5f`.
    CFloat,
    /// Structured Text: `LREAL#1.5` or `REAL#1.5`.
    St(&'static str),
}

fn perturbed(text: &str, target: &str, suffix: Suffix) -> String {
    let head = format!("delta_selftest_far({target}, ");
    let at = text.find(&head).unwrap_or_else(|| panic!("no comparison of {target}")) + head.len();
    // The expected literal may be parenthesised, `(-1.5)`, and typed,
    // `(-LREAL#1.5)`; the bound is positive.
    let comma = at + text[at..].find(", ").unwrap();
    let bound_text = &text[comma + 2..];
    let bound_text = &bound_text[..bound_text.find(')').unwrap()];
    let number = |s: &str| {
        let s = s.trim().trim_matches(['(', ')']);
        let (sign, s) = s.strip_prefix('-').map_or((1.0, s), |rest| (-1.0, rest));
        sign * s.rsplit('#').next().unwrap().trim_end_matches('f').parse::<f64>().unwrap()
    };
    let (want, bound) = (number(&text[at..comma]), number(bound_text));
    let moved = want + 3.0 * bound;
    let moved = match suffix {
        Suffix::C => format!("({moved:.17E})"),
        Suffix::CFloat => format!("({moved:.17E}f)"),
        Suffix::St(real) => format!("({real}#{moved:.17E})"),
    };
    format!("{}{moved}{}", &text[..at], &text[comma..])
}

#[test]
fn the_c_self_test_passes_in_every_build() {
    let variants = [
        ("double", Robot::D3, Float::F64, false),
        ("float", Robot::D3, Float::F32, false),
        ("folded", Robot::Folded, Float::F64, false),
        ("folded-float", Robot::Folded, Float::F32, false),
        ("header-only", Robot::D3, Float::F64, true),
    ];
    for (name, robot, float, inline) in variants {
        assert_eq!(run_c(&dir(name), &c_files(robot, float, inline), &[]), [0, 0, 0], "{name}");
    }
}

#[test]
fn the_c_self_test_of_another_robot_passes_under_the_sanitizers() {
    let p = alt1();
    let files = c_files(Robot::Alt1, Float::F64, false);
    let source = &files.iter().find(|f| f.path == "delta_f.c").unwrap().text;
    assert!(source.contains(&format!("{:?} /* fv1 */", p.fv()[0])), "the self-test embeds the given robot");
    assert_eq!(run_c(&dir("alt1"), &files, GCC_SANITIZED), [0, 0, 0]);
}

#[test]
fn the_c_self_test_counts_a_perturbed_expected_value() {
    for (name, float) in [("perturbed", Float::F64), ("perturbed-float", Float::F32)] {
        let mut files = c_files(Robot::D3, float, false);
        let f = files.iter_mut().find(|f| f.path == "delta_f.c").unwrap();
        let before = f.text.clone();
        f.text = perturbed(&f.text, "tau[1]", c_suffix(float));
        assert_ne!(f.text, before);
        assert_eq!(run_c(&dir(name), &files, &[]), [0, 1, 0], "{name}");
        // A state result too: the joint state a Cartesian call returns.
        let f = files.iter_mut().find(|f| f.path == "delta_s.c").unwrap();
        f.text = perturbed(&f.text, "joint.th[2]", c_suffix(float));
        assert_eq!(run_c(&dir(name), &files, &[]), [1, 1, 0], "{name}");
    }
}

/// C's literal suffix for `float`.
fn c_suffix(float: Float) -> Suffix {
    match float {
        Float::F64 => Suffix::C,
        Float::F32 => Suffix::CFloat,
    }
}

/// Structured Text's real type for `float`.
fn st_real(float: Float) -> &'static str {
    match float {
        Float::F64 => "LREAL",
        Float::F32 => "REAL",
    }
}

/// The count `delta_<m>_selftest` returns from the ST files `files`, read
/// as strict IEC 61131-3.
fn run_st(files: &[File], model: Model) -> i64 {
    run_st_as(files, model, Program::parse)
}

/// The same, with the files read by `parse` (a mutation may lengthen a
/// line past strict mode's limit).
fn run_st_as(files: &[File], model: Model, parse: fn(&[&str]) -> Result<Program, String>) -> i64 {
    let text = |name: &str| files.iter().find(|f| f.path == name).map(|f| f.text.as_str()).unwrap();
    let m = model.short_name();
    let prog = parse(&[text("delta_common.st"), text(&format!("delta_{m}.st"))]).unwrap();
    match prog.call(&format!("delta_{m}_selftest"), vec![]).unwrap().0 {
        Value::Real(n) => n as i64,
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_structured_text_self_test_passes_in_lreal_and_in_real() {
    let variants = [
        ("LREAL", Robot::D3, Float::F64),
        ("REAL, f32 arithmetic", Robot::D3, Float::F32),
        ("folded", Robot::Folded, Float::F64),
        ("another robot", Robot::Alt1, Float::F64),
    ];
    for (name, robot, float) in variants {
        let files = st_files(robot, float);
        for model in Model::ALL {
            assert_eq!(run_st(&files, model), 0, "{name} {model}");
        }
    }
}

#[test]
fn the_structured_text_self_test_counts_a_perturbed_expected_value() {
    for float in [Float::F64, Float::F32] {
        let mut files = st_files(Robot::D3, float);
        let k = files.iter().position(|f| f.path == "delta_fp.st").unwrap();
        let real = st_real(float);
        files[k].text = perturbed(&files[k].text, "tau[0]", Suffix::St(real));
        assert_eq!(run_st(&files, Model::PaperForm), 1, "{float:?}");
        files[k].text = perturbed(&files[k].text, "x_out[0]", Suffix::St(real));
        assert_eq!(run_st(&files, Model::PaperForm), 2, "{float:?}");
        assert_eq!(run_st(&files, Model::Full), 0, "{float:?}");
        // Results a failing call must leave alone: without the zeroing
        // before the unreachable pose, its array still holds the previous
        // call's torques, and the three count, for each of the two robots.
        let zeroed = format!(
            "    tau[0] := {real}#0.0;\n    tau[1] := {real}#0.0;\n    tau[2] := {real}#0.0;\n    status := delta_f_tau_cartesian("
        );
        let k = files.iter().position(|f| f.path == "delta_f.st").unwrap();
        assert!(files[k].text.contains(&zeroed), "{float:?}");
        files[k].text = files[k].text.replace(&zeroed, "    status := delta_f_tau_cartesian(");
        assert_eq!(run_st(&files, Model::Full), 6, "{float:?}");
    }
}

#[test]
fn without_the_self_test_neither_the_c_nor_the_structured_text_has_one() {
    let programs = Builder::all().selftest(false).programs().unwrap();
    let c = CBackend { float: Float::F64, inline: false, trig: Trig::Libm }.files(&programs).unwrap();
    let st = StBackend { float: Float::F64 }.files(&programs).unwrap();
    assert!(c.iter().chain(&st).all(|f| !f.text.contains("selftest")));
}

/// The mutations the self-test must see, each a change of the model's code
/// before its self-test (`split` starts the self-test): a flipped Coulomb
/// sign, a doubled viscous term, a dropped rotor term, and the friction of
/// arms 1 and 2 swapped. `read` spells a parameter's read (`p->fv1`,
/// `p.fv1`).
fn mutations(
    text: &str,
    split: &str,
    read: &dyn Fn(&str) -> String,
    lit: &dyn Fn(f64) -> String,
) -> Vec<(&'static str, String)> {
    let at = text.find(split).expect("the self-test");
    let (code, test) = text.split_at(at);
    let swap = |c: &str, a: &str, b: &str| c.replace(a, "\u{1}").replace(b, a).replace('\u{1}', b);
    let mut out = vec![
        ("a flipped Coulomb sign", code.replace("delta_sign(", &format!("({}) * delta_sign(", lit(-1.0)))),
        (
            "a doubled viscous term",
            ["fv1", "fv2", "fv3"]
                .iter()
                .fold(code.to_string(), |c, f| c.replace(&read(f), &format!("({} * {})", lit(2.0), read(f)))),
        ),
        ("a dropped rotor term", code.replace(&read("I3"), &format!("({} * {})", lit(0.0), read("I3")))),
        ("arms 1 and 2 swapped", swap(&swap(code, &read("fc1"), &read("fc2")), &read("fv1"), &read("fv2"))),
    ];
    for (what, c) in &mut out {
        assert_ne!(c.as_str(), code, "{what}: nothing to mutate");
        c.push_str(test);
    }
    out
}

/// Each mutation of M_f's code makes its self-test fail, in C and in
/// Structured Text: the synthetic robot, with every parameter non-zero and
/// distinct, sees the terms the D3-1200 has at zero.
#[test]
fn the_self_test_catches_wrong_friction_rotor_and_arm_terms() {
    let files = c_files(Robot::D3, Float::F64, false);
    let f = files.iter().position(|f| f.path == "delta_f.c").unwrap();
    for (k, (what, text)) in
        mutations(&files[f].text, "int delta_f_selftest(void)", &|p| format!("p->{p}"), &|v| format!("{v:?}"))
            .into_iter()
            .enumerate()
    {
        let mut mutated = files.clone();
        mutated[f].text = text;
        let counts = run_c(&dir(&format!("mutated-{k}")), &mutated, &[]);
        assert!(counts[1] > 0 && counts[0] == 0 && counts[2] == 0, "C, {what}: {counts:?}");
    }
    let files = st_files(Robot::D3, Float::F64);
    let f = files.iter().position(|f| f.path == "delta_f.st").unwrap();
    for (what, text) in mutations(&files[f].text, "FUNCTION delta_f_selftest", &|p| format!("p.{p}"), &|v| {
        if v < 0.0 {
            format!("-LREAL#{:?}", -v)
        } else {
            format!("LREAL#{v:?}")
        }
    }) {
        let mut mutated = files.clone();
        mutated[f].text = text;
        assert!(run_st_as(&mutated, Model::Full, Program::parse_lenient) > 0, "Structured Text, {what}");
    }
}
