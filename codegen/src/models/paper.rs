//! M_fp (MODEL.md section 5): M_f with the passive kinetic term of the
//! paper's Eq. (9), written with the passive angles of each arm:
//!
//! ```text
//! psi_i  = asin(u_t)           out-of-plane angle
//! beta_i = atan2(-u_z, u_r)    in-plane angle
//! T_passive,i = 1/2 m2 |pdot_i|^2 + 1/2 I2p (betadot_i^2 + psidot_i^2),  I2p = m2 l2^2 / 3
//! ```
//!
//! The potential energy equals V_f.

use super::arms::{radial, tangential};
use super::full::{passive_link, platform_and_active_links};
use super::Symbols;
use crate::dsl::Expr;

/// `(T_fp, V_fp)`.
pub fn energies<'c>(s: &Symbols<'c>) -> (Expr<'c>, Expr<'c>) {
    let (m2, l2) = (s.p("m2"), s.p("l2"));
    let i2p = m2 * l2 * l2 / 3.0;
    let (mut t, v) = platform_and_active_links(s);
    for i in 0..3 {
        let (p, u) = passive_link(s, i);
        let (u_r, u_t, u_z) = (u.dot(radial(s, i)), u.dot(tangential(s, i)), u.z);
        let psi = u_t.asin();
        let beta = (-u_z).atan2(u_r);
        let (psid, betad) = (s.rate(psi), s.rate(beta));
        let pd = s.velocity(p);
        t = t + 0.5 * m2 * pd.norm2() + 0.5 * i2p * (betad * betad + psid * psid);
    }
    (t, v)
}
