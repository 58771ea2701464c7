//! M_f (docs/model.md section 4, first block), written as physics: the passive
//! link of each arm is described by its centre of mass `p_i` and direction
//! `u_i`, and their velocities are the time derivatives of those positions.
//! No simplification is written by hand: finding it is the optimiser's job.
//!
//! ```text
//! p_i = j'_i + (a2/l2) (x - j'_i)
//! u_i = (x - j'_i) / l2
//! T_f = 1/2 m0 |xdot|^2 + sum_i [ 1/2 (m1 a1^2 + I1 + I3 kr^2) thdot_i^2
//!                               + 1/2 m2 |pdot_i|^2 + 1/2 I2 |udot_i|^2 ]
//! V_f = g * [ m0 z + sum_i ( -m1 a1 sin th_i + m2 p_i,z ) ]
//! ```

use super::arms::elbow;
use super::Symbols;
use crate::graph::dsl::{Expr, Vec3};
use delta_runtime::params::Param as P;

/// The passive link of arm `i`: centre of mass `p_i` and direction `u_i`.
pub fn passive_link<'c>(s: &Symbols<'c>, i: usize) -> (Vec3<'c>, Vec3<'c>) {
    let (a2, l2) = (s.p(P::A2), s.p(P::L2));
    let j = elbow(s, i);
    let p = j + (s.x - j) * (a2 / l2);
    let u = (s.x - j) / l2;
    (p, u)
}

/// The kinetic energy of everything but the passive links, and the potential
/// energy, shared with M_fp.
pub fn platform_and_active_links<'c>(s: &Symbols<'c>) -> (Expr<'c>, Expr<'c>) {
    let (m1, a1, g) = (s.p(P::M1), s.p(P::A1), s.p(P::G));
    let m0 = s.p(P::M0) + s.p(P::Mp);
    let (i1, i3, kr) = (s.p(P::I1), s.p(P::I3), s.p(P::Kr));
    let mut t = 0.5 * m0 * s.xd.norm2();
    let mut v = m0 * s.x.z;
    for i in 0..3 {
        t = t + 0.5 * (m1 * a1 * a1 + i1 + i3 * kr * kr) * s.thd[i] * s.thd[i];
        let (p, _) = passive_link(s, i);
        v = v - m1 * a1 * s.th[i].sin() + s.p(P::M2) * p.z;
    }
    (t, g * v)
}

/// `(T_f, V_f)`.
pub fn energies<'c>(s: &Symbols<'c>) -> (Expr<'c>, Expr<'c>) {
    let (m2, i2) = (s.p(P::M2), s.p(P::I2));
    let (mut t, v) = platform_and_active_links(s);
    for i in 0..3 {
        let (p, u) = passive_link(s, i);
        let (pd, ud) = (s.velocity(p), s.velocity(u));
        t = t + 0.5 * m2 * pd.norm2() + 0.5 * i2 * ud.norm2();
    }
    (t, v)
}
