//! The `delta` command-line tool as a library, so that the tests can drive
//! it too: the arguments (`cli`), one module per command (`commands`), the
//! file formats (`io`) and the numerical work of the experiments (`lab`).

#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(a <= tol)` lets NaN fail the check.

pub mod cli;
pub mod commands;
pub mod io;
pub mod lab;

/// The parameter-file reader, shared with build scripts.
pub use delta_codegen::params_file;
/// `delta generate`: its own crate, so that it builds without the rest.
pub use delta_generate as generate;
