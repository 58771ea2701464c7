//! M_s (docs/model.md section 3): the active link a homogeneous rod (A1), the
//! passive link two point masses m2/2 at the elbow and at the platform (A2).
//!
//! ```text
//! T_s = 1/2 (m0 + 3/2 m2) |xdot|^2 + 1/2 (m1/3 + m2/2) l1^2 * sum_i thdot_i^2
//! V_s = g * [ (m0 + 3/2 m2) z  -  (m1/2 + m2/2) l1 * sum_i sin th_i ]
//! ```
//!
//! with the payload `m_p` added to `m0`.

use super::Symbols;
use crate::graph::dsl::Expr;
use delta_runtime::params::Param as P;

/// `(T_s, V_s)`.
pub fn energies<'c>(s: &Symbols<'c>) -> (Expr<'c>, Expr<'c>) {
    let (m1, m2, l1, g) = (s.p(P::M1), s.p(P::M2), s.p(P::L1), s.p(P::G));
    let m0 = s.p(P::M0) + s.p(P::Mp);
    let platform = m0 + 1.5 * m2;
    let arm_inertia = (m1 / 3.0 + m2 / 2.0) * l1 * l1;
    let sum_thd2 = s.thd[0] * s.thd[0] + s.thd[1] * s.thd[1] + s.thd[2] * s.thd[2];
    let t = 0.5 * platform * s.xd.norm2() + 0.5 * arm_inertia * sum_thd2;
    let sum_sin = s.th[0].sin() + s.th[1].sin() + s.th[2].sin();
    let v = g * (platform * s.x.z - (m1 / 2.0 + m2 / 2.0) * l1 * sum_sin);
    (t, v)
}
