//! `delta generate`: optimised Rust, C or Structured Text for one or all models, with the
//! operation counts of what was written.

use crate::cli::{FloatArg, GenerateArgs, Lang, ModelsArg, TrigArg};
use delta_codegen::builder::{check_out_dir, write_all};
use delta_codegen::emit::{Float, Trig};
use delta_codegen::models::Model;
use delta_codegen::Builder;
use std::process::ExitCode;

/// Runs the command; `Err` is an unusable argument, file or directory (exit 2).
pub fn run(args: &GenerateArgs) -> Result<ExitCode, String> {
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
    let params = crate::params_file::load(args.params.as_deref())?;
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
