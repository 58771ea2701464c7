//! # delta-generated
//!
//! The inverse and forward dynamics of M_s, M_f and M_fp as `delta-codegen`
//! writes them (`generated/rust/`, checked in and held to the generator's
//! output by the golden test, so that building this crate runs no
//! generator): flat, straight-line, allocation-free code, generic over
//! `delta_runtime::Real`.
//!
//! ```
//! use delta_generated::Full;
//! use delta_runtime::{CartesianState, InverseDynamics, Params};
//! let model = Full::<f64>::new(&Params::d3_1200())?;
//! let rest = CartesianState { x: [0.0, 0.0, -0.9], xd: [0.0; 3], xdd: [0.0; 3] };
//! let tau = model.tau_cartesian(&rest)?;
//! assert!((tau[0] + 4.40220).abs() < 1e-5);
//! # Ok::<(), delta_runtime::Error>(())
//! ```
//!
//! Each model's type has one method per entry point of its signature
//! (`tau_mixed`, `tau_mixed_ext`, `tau_joint`, `tau_cartesian`,
//! `tau_cartesian_and_joint`, ...); a controller calls them directly, and
//! errors are values:
//!
//! ```
//! use delta_generated::Simplified;
//! use delta_runtime::{Error, MixedState, Params};
//! let model = Simplified::<f64>::new(&Params::d3_1200())?;
//! // At rest at x = [0, 0, -0.9] (docs/model.md section 6: th_i = 0.405845 rad).
//! let th = delta_runtime::kinematics::inverse_kinematics(model.params(), [0.0, 0.0, -0.9])?;
//! let rest = MixedState { x: [0.0, 0.0, -0.9], xd: [0.0; 3], xdd: [0.0; 3], th, thd: [0.0; 3], thdd: [0.0; 3] };
//! let tau = model.tau_mixed(&rest)?;
//! assert!((tau[1] + 5.22870).abs() < 1e-5);
//! // An upward force of 10 N on the platform takes load off the motors.
//! let lighter = model.tau_mixed_ext(&rest, Some([0.0, 0.0, 10.0]))?;
//! assert!(lighter[0] > tau[0]);
//! // A state whose angles do not match its position is refused, arm named.
//! let wrong = MixedState { th: [0.0; 3], ..rest };
//! assert!(matches!(model.tau_mixed(&wrong), Err(Error::Inconsistent { arm: 1, .. })));
//! # Ok::<(), delta_runtime::Error>(())
//! ```
//!
//! Forward dynamics, the mass matrix and the energies (also through
//! `delta_runtime::ForwardDynamics`), for simulation:
//!
//! ```
//! use delta_generated::Full;
//! use delta_runtime::{JointState, Params};
//! let model = Full::<f64>::new(&Params::d3_1200())?;
//! let th = delta_runtime::kinematics::inverse_kinematics(model.params(), [0.05, 0.0, -0.9])?;
//! let s = JointState { th, thd: [0.5, -0.2, 0.1], thdd: [3.0, -1.0, 2.0] };
//! let tau = model.tau_joint(&s)?;
//! // Forward after inverse gives the accelerations back.
//! let thdd = model.forward_joint(&s.th, &s.thd, &tau)?;
//! assert!((0..3).all(|i| (thdd[i] - s.thdd[i]).abs() < 1e-10));
//! // The mass matrix is symmetric, row-major.
//! let a = model.mass_joint(&s.th)?;
//! assert_eq!(a[1], a[3]);
//! let [kinetic, _potential] = model.energy_joint(&s.th, &s.thd)?;
//! assert!(kinetic > 0.0);
//! # Ok::<(), delta_runtime::Error>(())
//! ```

#![no_std]
#![warn(missing_docs)]

/// The three model modules, from the checked-in generated files under `rust/` + `$dir`.
macro_rules! models {
    ($dir:literal) => {
        /// M_s, the simplified model.
        pub mod simplified {
            include!(concat!(env!("CARGO_MANIFEST_DIR"), "/rust", $dir, "/simplified.rs"));
        }

        /// M_f, the full model.
        pub mod full {
            include!(concat!(env!("CARGO_MANIFEST_DIR"), "/rust", $dir, "/full.rs"));
        }

        /// M_fp, the paper-form variant.
        pub mod paper_form {
            include!(concat!(env!("CARGO_MANIFEST_DIR"), "/rust", $dir, "/paper_form.rs"));
        }
    };
}

models!("");

/// The three models generated with `--trig libm`: the math library's sine
/// and cosine instead of the table kernel of `delta_runtime::trig` (feature
/// `libm-trig`).
#[cfg(feature = "libm-trig")]
pub mod libm_trig {
    models!("/libm_trig");
}

pub use full::Full;
pub use paper_form::PaperForm;
pub use simplified::Simplified;
