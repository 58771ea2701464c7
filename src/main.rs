//! `delta`: generate, count and evaluate delta-robot inverse dynamics.
//!
//! A thin layer over the crates: argument parsing, files, and calls into
//! `delta-runtime` and `delta-codegen`. Exit codes: 0 success, 2 unusable
//! arguments or files, 3 when some trajectory row could not be computed.

use clap::Parser;
use delta_dynamics::commands::{base_params, compare, identify, ops, plot, simulate, smooth, torque, trajectory};
use delta_dynamics::{cli, generate};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    let result = match args.command {
        cli::Command::Torque(t) => torque::run(&t),
        cli::Command::Ops(o) => ops::run(&o),
        cli::Command::Generate(g) => generate::run(&g),
        cli::Command::Simulate(s) => simulate::run(&s),
        cli::Command::Compare(c) => compare::run(&c),
        cli::Command::Plot(p) => plot::run(&p),
        cli::Command::Trajectory(t) => trajectory::run(&t),
        cli::Command::Smooth(s) => smooth::run(&s),
        cli::Command::BaseParams(b) => base_params::run(&b),
        cli::Command::Identify(i) => identify::run(&i),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("delta: {e}");
            ExitCode::from(2)
        }
    }
}
