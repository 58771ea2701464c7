//! `delta-generate`: the optimised code of one or all models and its
//! operation counts, the `delta generate` command built without the rest of
//! `delta` (the README's first command). Exit codes: 0 success, 2 unusable
//! arguments or files.

use clap::Parser;
use std::process::ExitCode;

/// Generate optimised Rust, C or Structured Text for delta robots, and
/// print the operation counts of what was written.
#[derive(Parser, Debug)]
#[command(name = "delta-generate", version)]
struct Cli {
    #[command(flatten)]
    args: delta_generate::GenerateArgs,
}

fn main() -> ExitCode {
    match delta_generate::run(&Cli::parse().args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("delta-generate: {e}");
            ExitCode::from(2)
        }
    }
}
