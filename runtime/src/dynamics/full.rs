//! M_f, the full model (docs/model.md section 4), hand-derived.
//!
//! Starting from the first block of section 4, with `s = a2/l2`, `k = I2/l2^2`
//! and the elbow velocity `j'd_i = l1 thd_i w_i`:
//!
//! ```text
//! pd_i = (1 - s) j'd_i + s xd
//! 1/2 m2 |pd_i|^2 = 1/2 m2 [ (1-s)^2 l1^2 thd_i^2 + 2 s (1-s) l1 thd_i (w_i . xd) + s^2 |xd|^2 ]
//! ud_i = (xd - j'd_i) / l2
//! 1/2 I2 |ud_i|^2 = 1/2 k [ |xd|^2 - 2 l1 thd_i (w_i . xd) + l1^2 thd_i^2 ]      (|w_i| = 1)
//! ```
//!
//! Summing over the arms and adding the platform, the active link
//! (`1/2 (m1 a1^2 + I1) thd^2`) and the rotor (`1/2 I3 kr^2 thd^2`):
//!
//! ```text
//! m_x = m0 + m_p + 3 (m2 s^2 + k)
//! J   = m1 a1^2 + I1 + I3 kr^2 + (m2 (1-s)^2 + k) l1^2
//! c   = (m2 s (1-s) - k) l1
//! ```
//!
//! The potential: `p_i,z = (1-s) j'_i,z + s z = -(1-s) l1 sin th_i + s z`, so
//! `V = g [ (m0 + m_p + 3 m2 s) z - (m1 a1 + m2 (1-s) l1) sum_i sin th_i ]`,
//! giving `m_z = m0 + m_p + 3 m2 s` and `K = m1 a1 + m2 (1-s) l1`. The equations
//! of motion follow from the shared form in [`crate::dynamics`].

use super::core::{Coeffs, HandDerived};
use crate::error::Error;
use crate::params::Params;
use crate::real::Real;

/// The full model M_f, hand-derived: `Full::new(&params)?` once, then the
/// [`InverseDynamics`](super::InverseDynamics) entry points at loop rate.
pub type Full<T> = HandDerived<T, true>;

impl<T: Real> HandDerived<T, true> {
    /// Validates `p` and prepares the parameter-only coefficients.
    pub fn new(p: &Params) -> Result<Self, Error> {
        p.validate()?;
        let f = T::from_f64;
        let (l1, l2, m1, m2, a1) = (f(p.l1), f(p.l2), f(p.m1), f(p.m2), f(p.a1));
        let (one, three) = (T::one(), f(3.0));
        let s = f(p.a2) / l2;
        let k = f(p.i2) / (l2 * l2);
        let m0 = f(p.m0) + f(p.m_p);
        let m2s = m2 * s;
        let mx = m0 + three * (m2s * s + k);
        let mz = m0 + three * m2s;
        let t = one - s;
        let m2t = m2 * t;
        let j = m1 * a1 * a1 + f(p.i1) + f(p.i3) * f(p.kr) * f(p.kr) + (m2t * t + k) * l1 * l1;
        let c = (m2s * t - k) * l1;
        let kk = m1 * a1 + m2t * l1;
        Ok(HandDerived { params: *p, k: Coeffs::new(p, mx, mz, j, c, kk) })
    }
}
