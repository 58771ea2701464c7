//! # delta-runtime
//!
//! What a delta-robot controller links: robot [`Params`], the [`Real`] scalar
//! trait, kinematics, the error type, the traits the models implement
//! ([`InverseDynamics`], [`ForwardDynamics`], [`Regressor`]), and the
//! hand-derived inverse dynamics of the simplified model M_s and the full
//! model M_f (see `docs/model.md`).
//!
//! A controller calls the generated models (the crate `delta-generated`, or
//! the code a `build.rs` writes with `delta-codegen`), which are several
//! times faster. The hand-derived ones here are the reference
//! implementation: written to be read against `docs/model.md`, and the oracle
//! the generated code is tested against. Both have the same method names.
//!
//! ```
//! use delta_runtime::{CartesianState, Full, InverseDynamics, Params};
//! // The reference implementation of M_f.
//! let model = Full::<f64>::new(&Params::d3_1200())?;
//! let at_rest = CartesianState { x: [0.0, 0.0, -0.9], xd: [0.0; 3], xdd: [0.0; 3] };
//! let tau = model.tau_cartesian(&at_rest)?;
//! assert!((tau[0] + 4.40220).abs() < 1e-5); // docs/model.md section 6 check value
//! # Ok::<(), delta_runtime::Error>(())
//! ```
//!
//! `no_std` without the default `std` feature; `serde` adds `ParamsFile` (the TOML parameter files).

#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]
// `!(a <= tol)` is deliberate throughout: a NaN fails the check instead of
// slipping through it, which `a > tol` would let happen.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "std")]
pub mod count;
pub mod dynamics;
pub mod error;
mod float;
pub mod geometry;
pub mod kinematics;
pub mod params;
#[cfg(feature = "serde")]
pub mod params_file;
pub mod per_arm;
pub mod real;
pub mod regressor;
#[cfg(feature = "std")]
pub mod sample;
pub mod state;
pub mod trig;
pub mod vec3;

pub use dynamics::{ForwardDynamics, Full, HandDerived, InverseDynamics, Simplified};
pub use error::Error;
pub use params::{Param, ParamError, ParamProblem, Params};
#[cfg(feature = "serde")]
pub use params_file::ParamsFile;
pub use real::Real;
pub use regressor::Regressor;
pub use state::{CartesianState, JointState, MixedState};
