//! The `delta` command-line tool as a library: argument types, file formats
//! and the commands, so that the tests can drive them too.

#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(a <= tol)` lets NaN fail the check.

pub mod base_params;
pub mod cli;
pub mod columns;
pub mod compare;
pub mod error_stats;
pub mod excitation;
pub mod identify;
pub mod ops_report;
pub mod outputs;
pub mod plausible;
pub mod plot;
pub mod samples;
pub mod simulate;
pub mod simulation;
pub mod smooth;
pub mod torque;
pub mod tracking;
pub mod trajectory;
pub mod trajectory_csv;

/// The parameter-file reader, shared with build scripts.
pub use delta_codegen::params_file;
/// `delta generate`: its own crate, so that it builds without the rest.
pub use delta_generate as generate;
