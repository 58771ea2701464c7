//! M_s, the simplified model (docs/model.md section 3), hand-derived.
//!
//! Assumption A1 makes the active link a homogeneous rod about the motor axis
//! (`1/2 m1 l1^2/3 thd^2`, centre of mass at `l1/2`); A2 splits the passive
//! link into `m2/2` at the elbow and `m2/2` at the platform. Then
//!
//! ```text
//! T_s = 1/2 (m0 + m_p + 3/2 m2) |xd|^2 + 1/2 (m1/3 + m2/2) l1^2 sum_i thd_i^2
//! V_s = g [ (m0 + m_p + 3/2 m2) z - (m1/2 + m2/2) l1 sum_i sin th_i ]
//! ```
//!
//! which is the shared form of [`crate::dynamics`] with
//! `m_x = m_z = m0 + m_p + 3/2 m2`, `J = (m1/3 + m2/2) l1^2`,
//! `K = (m1 + m2) l1 / 2` and no coupling (`c = 0`): the arms and the platform
//! only interact through the constraint forces.

use super::core::{Coeffs, HandDerived};
use crate::error::Error;
use crate::params::Params;
use crate::real::Real;

/// The simplified model M_s, hand-derived: `Simplified::new(&params)?` once,
/// then the [`InverseDynamics`](super::InverseDynamics) entry points.
pub type Simplified<T> = HandDerived<T, false>;

impl<T: Real> HandDerived<T, false> {
    /// Validates `p` and prepares the parameter-only coefficients.
    pub fn new(p: &Params) -> Result<Self, Error> {
        p.validate()?;
        let f = T::from_f64;
        let (l1, m1, m2) = (f(p.l1), f(p.m1), f(p.m2));
        let m = f(p.m0) + f(p.m_p) + f(1.5) * m2;
        let j = (m1 * f(1.0 / 3.0) + m2 * f(0.5)) * l1 * l1;
        let kk = (m1 + m2) * l1 * f(0.5);
        Ok(HandDerived { params: *p, k: Coeffs::new(p, m, m, j, T::zero(), kk) })
    }
}
