//! # delta-codegen
//!
//! The generator: a Lagrangian written as physics in a small DSL
//! ([`dsl`]) over a hash-consed expression DAG ([`graph`]), differentiated
//! symbolically ([`diff`]), turned into constrained inverse dynamics
//! ([`mechanics`]) for the models of MODEL.md ([`models`]), with operation
//! counts ([`ops`]).
//!
//! ```
//! use delta_codegen::models::{build, Model};
//! let m = build(Model::Full, false);
//! assert_eq!(m.outputs()[0].0, "tau1");
//! ```

#![warn(missing_docs)]
// `!(a <= tol)` is deliberate: a NaN fails the check instead of passing it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod diff;
pub mod dsl;
pub mod graph;
pub mod mechanics;
pub mod models;
pub mod ops;
pub mod optimize;
