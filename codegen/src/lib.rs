//! # delta-codegen
//!
//! The generator: a Lagrangian written as physics in a small DSL over a
//! hash-consed expression DAG, differentiated symbolically, turned into
//! constrained inverse dynamics for the models of docs/model.md ([`mod@derive`]),
//! optimised with an e-graph ([`optimize`]) and written as straight-line
//! Rust or C ([`emit`]).
//!
//! The public face is small: [`Builder`] for build scripts and the
//! command-line tool, [`pipeline`] for the stages and their operation counts,
//! and the types they return ([`signature`] describes the generated
//! interface, [`op`] the operators, [`ops`] their counts, [`params_file`]
//! reads robot parameter files). The graph, the DSL,
//! differentiation and mechanics are internal.
//!
//! From a build script, in the manner of prost-build:
//!
//! ```no_run
//! use delta_codegen::{Builder, Model};
//! let out = std::env::var("OUT_DIR").unwrap();
//! Builder::new(Model::Full).emit_rust(&out)?;
//! # Ok::<(), delta_codegen::BuildError>(())
//! ```

#![warn(missing_docs)]
// `!(a <= tol)` is deliberate: a NaN fails the check instead of passing it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod builder;
pub mod derive;
pub mod elaborate;
pub mod emit;
pub(crate) mod graph;
pub mod optimize;
pub mod params_file;
pub mod pipeline;
pub mod signature;

pub use builder::{BuildError, Builder, Written};
/// The derivation stage's former name, kept for build scripts written
/// against it.
#[doc(hidden)]
pub use derive as models;
pub use derive::Model;
/// The operator table and the operation counts, public parts of the graph stage.
pub use graph::{op, ops};
pub use pipeline::PipelineError;

#[cfg(test)]
mod tests;
