//! # delta-codegen
//!
//! The generator: a Lagrangian written as physics in a small DSL
//! ([`dsl`]) over a hash-consed expression DAG ([`graph`]), differentiated
//! symbolically ([`diff`]), turned into constrained inverse dynamics
//! ([`mechanics`]) for the models of MODEL.md ([`models`]), with operation
//! counts ([`ops`]).
//!
//! From a build script, in the manner of prost-build:
//!
//! ```no_run
//! use delta_codegen::{Builder, models::Model};
//! let out = std::env::var("OUT_DIR").unwrap();
//! Builder::new(Model::Full).emit_rust(&out)?;
//! # Ok::<(), delta_codegen::BuildError>(())
//! ```

#![warn(missing_docs)]
// `!(a <= tol)` is deliberate: a NaN fails the check instead of passing it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod builder;
pub mod diff;
pub mod dsl;
pub mod emit;
pub mod graph;
pub mod mechanics;
pub mod models;
pub mod op;
pub mod ops;
pub mod optimize;

pub use builder::{BuildError, Builder, Written};
