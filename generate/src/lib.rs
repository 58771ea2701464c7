//! Generation of the optimised code, as a command of its own: the arguments
//! of `delta generate` and what it does, shared by the `delta` tool and the
//! `delta-generate` binary. The binary needs only the generator, so that the
//! first result does not wait for the plotting, simulation and
//! identification stack that `delta` links.

use clap::{Args, ValueEnum};
use delta_codegen::builder::{check_out_dir, write_all};
use delta_codegen::emit::{Float, Trig};
use delta_codegen::Builder;
use delta_codegen::Model;
use std::path::PathBuf;
use std::process::ExitCode;

/// Runs the command; `Err` is an unusable argument, file or directory (exit 2).
pub fn run(args: &GenerateArgs) -> Result<ExitCode, String> {
    // Flags that depend on the value of --lang: clap declares conflicts and
    // requirements between flags, not with one value of another, so these
    // are checked here (each message names the language the flag is for).
    if args.lang == Lang::Rust && args.float.is_some() {
        return Err("--float applies to C; the Rust is generic over delta_runtime::Real (f64, f32)".into());
    }
    if args.lang != Lang::C && args.c_inline {
        return Err("--c-inline applies to C (the Rust methods are #[inline(always)] already)".into());
    }
    if args.lang != Lang::St && args.plcopen {
        return Err("--plcopen applies to Structured Text (--lang st)".into());
    }
    if args.lang == Lang::St && args.trig.is_some() {
        return Err("--trig applies to Rust and C; the Structured Text calls the PLC's SIN and COS".into());
    }
    if args.lang == Lang::Rust && args.no_selftest {
        return Err("--no-selftest applies to C and Structured Text; the Rust has no self-test".into());
    }
    let params = delta_codegen::params_file::load(args.params.as_deref())?;
    check_out_dir(&args.out).map_err(|e| e.to_string())?;
    if args.params.is_some() && !args.fold_params {
        let used = match args.lang {
            Lang::Rust => "the file was only validated",
            Lang::C | Lang::St if args.no_selftest => "the file was only validated",
            Lang::C | Lang::St => "the file's robot is the one the self-test checks",
        };
        eprintln!("delta: note: without --fold-params the code reads its parameters at run time; {used}");
    }
    let models: Vec<Model> = match args.model {
        ModelsArg::S => vec![Model::Simplified],
        ModelsArg::F => vec![Model::Full],
        ModelsArg::Fp => vec![Model::PaperForm],
        ModelsArg::All => Model::ALL.to_vec(),
    };
    let float = match args.float.unwrap_or(FloatArg::F64) {
        FloatArg::F64 => Float::F64,
        FloatArg::F32 => Float::F32,
    };
    let builder = Builder::new(models[0])
        .models(&models)
        .params(params.fields())
        .fold_params(args.fold_params)
        .float(float)
        .c_inline(args.c_inline)
        .selftest(!args.no_selftest)
        .plcopen(args.plcopen)
        .trig(match args.trig.unwrap_or(TrigArg::Poly) {
            TrigArg::Poly => Trig::Poly,
            TrigArg::Libm => Trig::Libm,
        });
    let (programs, files) = match args.lang {
        Lang::Rust => builder.rust_files(),
        Lang::C => builder.c_files(),
        Lang::St => builder.st_files(),
    }
    .map_err(|e| e.to_string())?;
    let written = write_all(&args.out, &files).map_err(|e| e.to_string())?;
    for p in &programs {
        let first = p.first()?;
        let m = &first.model_counts;
        let columns: String = m.iter().filter(|(op, _)| op.in_table6()).map(|(op, n)| format!("{n} {op}, ")).collect();
        println!(
            "{}: {columns}{} other = {} operations per evaluation (input checks {} more; prepare {})",
            p.model,
            m.other(),
            m.total(),
            first.check_counts.total(),
            p.prepare_counts.total(),
        );
    }
    for w in &written {
        println!("{} {}", if w.changed { "wrote" } else { "unchanged" }, w.path.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Lang {
    /// Rust, generic over `delta_runtime::Real`.
    Rust,
    /// C99.
    C,
    /// IEC 61131-3 Structured Text (TwinCAT 3, CODESYS).
    St,
}

/// Which models to generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelsArg {
    /// M_s.
    S,
    /// M_f.
    F,
    /// M_fp.
    Fp,
    /// All three.
    All,
}

/// C scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FloatArg {
    /// `double`.
    F64,
    /// `float`.
    F32,
}

/// How the generated code computes sines and cosines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TrigArg {
    /// One evaluation of the table kernel gives both (within 1.25 ulp in
    /// f64 and f32 for |angle| <= 5 pi / 4, libm outside).
    Poly,
    /// The math library's sin and cos.
    Libm,
}

#[derive(Args, Debug)]
pub struct GenerateArgs {
    /// Target language.
    #[arg(long, value_enum)]
    pub lang: Lang,
    /// Which models.
    #[arg(long, value_enum, default_value = "all")]
    pub model: ModelsArg,
    /// Robot parameters (TOML); the D3-1200 when absent. Folded into the code
    /// with --fold-params; the robot of the C and Structured Text self-test.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// C scalar type (C only: the Rust is generic over the scalar); f64 when absent.
    #[arg(long, value_enum)]
    pub float: Option<FloatArg>,
    /// Fold the parameters into the code as constants.
    #[arg(long)]
    pub fold_params: bool,
    /// Header-only C: every function `static inline` in `delta_<m>.h`, no .c
    /// files (C only), so that the caller's compiler can inline them.
    #[arg(long)]
    pub c_inline: bool,
    /// How the joint angles' sines and cosines are computed (Rust and C;
    /// poly when absent). The Structured Text calls the PLC's SIN and COS.
    #[arg(long, value_enum)]
    pub trig: Option<TrigArg>,
    /// Leave out `delta_<m>_selftest` (C and Structured Text), the function
    /// that checks a port against the generator's own results.
    #[arg(long)]
    pub no_selftest: bool,
    /// Also write the Structured Text as one PLCopen XML project,
    /// `delta_dynamics.xml`, for CODESYS and TwinCAT to import (ST only).
    #[arg(long)]
    pub plcopen: bool,
    /// Output directory (created if needed).
    #[arg(long)]
    pub out: PathBuf,
}
