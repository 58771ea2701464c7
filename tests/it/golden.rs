//! The emitted code and the operation-count report, held to checked-in
//! expectations: the Rust of all three models that `delta-generated`
//! compiles (`generated/rust`, with the math library's trigonometry too), the
//! C and the Structured Text for the D3-1200 (`generated/c`, `generated/st`,
//! the exports users copy), the float builds of the C, the REAL and folded
//! builds of M_s's Structured Text, and the text of `delta ops`. `DELTA_BLESS=1 cargo test --test
//! it golden` rewrites them after an intended change.

use crate::common::golden::check_all;
use delta_codegen::emit::{File, Float, Trig};
use delta_codegen::signature::Form;
use delta_codegen::Builder;
use delta_codegen::Model;
use delta_runtime::Params;
use std::path::{Path, PathBuf};

fn under(dir: &str, files: Vec<File>) -> Vec<(PathBuf, String)> {
    files.into_iter().map(|f| (Path::new(dir).join(f.path), f.text)).collect()
}

/// The Rust that `delta-generated` compiles: it includes these files rather
/// than running the generator in a build script.
#[test]
fn checked_in_rust_is_what_the_generator_writes() {
    let (_, files) = Builder::all().rust_files().unwrap();
    check_all(&under("generated/rust", files));
    let (_, files) = Builder::all().trig(Trig::Libm).rust_files().unwrap();
    check_all(&under("generated/rust/libm_trig", files));
}

#[test]
fn checked_in_c_is_what_the_generator_writes() {
    let (_, files) = Builder::all().c_files().unwrap();
    check_all(&under("generated/c", files));
}

#[test]
fn checked_in_structured_text_is_what_the_generator_writes() {
    let (_, files) = Builder::all().st_files().unwrap();
    check_all(&under("generated/st", files));
}

/// The float build, which `.ci/cross` compiles for the targets without a
/// double-precision FPU.
#[test]
fn float_c_matches_its_golden_files() {
    let (_, files) = Builder::all().float(Float::F32).c_files().unwrap();
    check_all(&under("tests/golden/c-f32", files));
}

#[test]
fn folded_float_c_matches_its_golden_files() {
    let (_, files) =
        Builder::all().params(Params::d3_1200().fields()).fold_params(true).float(Float::F32).c_files().unwrap();
    check_all(&under("tests/golden/c-f32-folded", files));
}

/// The REAL build of the Structured Text (its common file and M_s) and the
/// folded LREAL build of M_s, which `.ci/parse_st` runs blark on: checked in,
/// so that CI parses them from its start, beside the builds.
#[test]
fn structured_text_variants_match_their_golden_files() {
    let only = |files: Vec<File>, names: &[&str]| -> Vec<File> {
        files.into_iter().filter(|f| names.contains(&f.path.as_str())).collect()
    };
    let (_, f32) = Builder::all().float(Float::F32).st_files().unwrap();
    check_all(&under("tests/golden/st-f32", only(f32, &["delta_common.st", "delta_s.st"])));
    let (_, folded) = Builder::all().params(Params::d3_1200().fields()).fold_params(true).st_files().unwrap();
    check_all(&under("tests/golden/st-folded", only(folded, &["delta_s.st"])));
}

#[test]
fn ops_report_matches_its_golden_files() {
    let files: Vec<(PathBuf, String)> = Model::ALL
        .iter()
        .map(|&m| {
            let text: String = Form::ALL
                .iter()
                .map(|&f| {
                    delta_dynamics::commands::ops::report(m, delta_dynamics::commands::ops::Entry::Inverse(f), false)
                        .unwrap()
                        + "\n"
                })
                .collect();
            (Path::new("tests/golden/ops").join(format!("{}.txt", m.short_name())), text)
        })
        .collect();
    check_all(&files);
}
