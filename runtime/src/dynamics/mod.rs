//! Hand-derived inverse dynamics of M_s and M_f (docs/model.md sections 3, 4 and 6).
//!
//! # The shared structure
//!
//! Both models' Lagrangians have the form (docs/model.md section 4, the identity)
//!
//! ```text
//! T = 1/2 m_x |xd|^2 + sum_i [ 1/2 J thd_i^2 + c thd_i (w_i . xd) ]
//! V = m_z g z - K g sum_i sin th_i
//! ```
//!
//! with `c = 0` for M_s. Only `w_i` depends on the coordinates (on `th_i`),
//! with `dw_i/dth_i = w'_i`, so with `E = d/dt dL/dqd - dL/dq`:
//!
//! ```text
//! dL/dxd    = m_x xd + c sum_i thd_i w_i
//! E_x       = m_x xdd + m_z g e_z + c sum_i (thdd_i w_i + thd_i^2 w'_i)
//! dL/dthd_i = J thd_i + c (w_i . xd)
//! dL/dth_i  = c thd_i (w'_i . xd) + K g cos th_i
//! E_th_i    = J thdd_i + c (w_i . xdd) - K g cos th_i
//! ```
//!
//! (the `c thd_i (w'_i . xd)` terms of `d/dt dL/dthd_i` and `dL/dth_i` cancel).
//! In arm `i`'s frame `w_i = -s_i e_r,i - c_i e_z`, `w'_i = -c_i e_r,i + s_i e_z`
//! (`s_i, c_i` the sine and cosine of `th_i`), hence
//!
//! ```text
//! thdd_i w_i + thd_i^2 w'_i = -a_i e_r,i + b_i e_z,
//!     a_i = thdd_i s_i + thd_i^2 c_i,   b_i = thd_i^2 s_i - thdd_i c_i
//! w_i . xdd = -(s_i X''_i + c_i z''),   X''_i = xdd . e_r,i
//! ```
//!
//! # Constrained equations
//!
//! With `F_i = |d_i|^2 - l2^2` and `d_i = x - j'_i`, the Jacobian has the
//! Cartesian rows `2 d_i^T` and the diagonal joint entries
//! `-2 l1 (d_i . w_i) = 2 l1 q_i`, where expanding `d_i . w_i` makes the
//! `l1 sin th cos th` terms cancel:
//!
//! ```text
//! q_i = -(d_i . w_i) = s_i (X_i - r) + c_i z,   X_i = x . e_r,i
//! ```
//!
//! `E = [h_ext; tau] + Phi^T lambda` splits into
//! `D^T mu = E_x - h_ext` (`D` has the rows `d_i`, `mu = 2 lambda`), solved by
//! Cramer's rule with the adjugate rows `d_2 x d_3, d_3 x d_1, d_1 x d_2`, and
//! `tau_i = E_th_i - l1 q_i mu_i`.
//!
//! # Joint friction
//!
//! Friction acts at each motor, outside the Lagrangian:
//! `tau_i += fv_i thd_i + fc_i sign(thd_i)`, with `sign(0) = 0` (no friction
//! torque at rest; stiction is not modelled).

mod core;
mod full;
mod simplified;

pub use self::core::HandDerived;
pub use full::Full;
pub use simplified::Simplified;

use crate::error::Error;
use crate::real::Real;
use crate::state::{CartesianState, JointState, MixedState};

/// The three entry points of docs/model.md section 6, with an optional external
/// force `h_ext` on the platform (N, base frame). Implemented by the
/// hand-derived models here and by the generated ones.
pub trait InverseDynamics<T: Real> {
    /// Mixed form (the paper's): `(x, xd, xdd, th, thd, thdd) -> tau`.
    fn tau_mixed_ext(&self, s: &MixedState<T>, h_ext: Option<[T; 3]>) -> Result<[T; 3], Error>;
    /// Joint space: `(th, thd, thdd) -> tau`, through forward kinematics.
    fn tau_joint_ext(&self, s: &JointState<T>, h_ext: Option<[T; 3]>) -> Result<[T; 3], Error>;
    /// Cartesian space: `(x, xd, xdd) -> tau`, through inverse kinematics.
    fn tau_cartesian_ext(&self, s: &CartesianState<T>, h_ext: Option<[T; 3]>) -> Result<[T; 3], Error>;

    /// Mixed form without external force.
    fn tau_mixed(&self, s: &MixedState<T>) -> Result<[T; 3], Error> {
        self.tau_mixed_ext(s, None)
    }
    /// Joint space without external force.
    fn tau_joint(&self, s: &JointState<T>) -> Result<[T; 3], Error> {
        self.tau_joint_ext(s, None)
    }
    /// Cartesian space without external force.
    fn tau_cartesian(&self, s: &CartesianState<T>) -> Result<[T; 3], Error> {
        self.tau_cartesian_ext(s, None)
    }
}

/// Forward dynamics in joint space, the joint-space mass matrix and the
/// energies, implemented by the generated models (`delta-generated`).
///
/// The torques of inverse dynamics are affine in the joint accelerations,
/// `tau = A(th) thdd + b(th, thd)`; forward dynamics solves
/// `A thdd = tau - b`.
pub trait ForwardDynamics<T: Real> {
    /// Joint accelerations `thdd` for joint angles `th`, rates `thd` and
    /// motor torques `tau`, with an optional external force on the platform.
    /// `Error::Singular` where `A` is not positive definite or the
    /// kinematics are singular, `Error::Unreachable` where `th` has no
    /// forward-kinematics solution.
    fn forward_joint_ext(
        &self,
        th: &[T; 3],
        thd: &[T; 3],
        tau: &[T; 3],
        h_ext: Option<[T; 3]>,
    ) -> Result<[T; 3], Error>;
    /// The joint-space mass matrix `A = d tau / d thdd` at `th`, row-major
    /// (`A[3 i + j]`, symmetric), in kg m^2.
    fn mass_joint(&self, th: &[T; 3]) -> Result<[T; 9], Error>;
    /// The kinetic and potential energy `[T, V]` (J) of the model's
    /// Lagrangian at `th`, `thd`.
    fn energy_joint(&self, th: &[T; 3], thd: &[T; 3]) -> Result<[T; 2], Error>;

    /// Forward dynamics without external force.
    fn forward_joint(&self, th: &[T; 3], thd: &[T; 3], tau: &[T; 3]) -> Result<[T; 3], Error> {
        self.forward_joint_ext(th, thd, tau, None)
    }
}
