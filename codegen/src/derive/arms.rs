//! The geometry shared by every model (docs/model.md section 1), in the DSL.

use super::Symbols;
use crate::graph::dsl::{Expr, Vec3};
use delta_runtime::params::Param as P;

/// `sqrt(3) / 2`.
const SQRT3_2: f64 = 0.866_025_403_784_438_6;

/// `(cos alpha_i, sin alpha_i)` for the arms at 0, 120 and 240 degrees, exact
/// where exact (1, 0, -1/2).
pub const ARM_AXES: [(f64, f64); 3] = [(1.0, 0.0), (-0.5, SQRT3_2), (-0.5, -SQRT3_2)];

/// Radial unit vector `e_r,i`.
pub fn radial<'c>(s: &Symbols<'c>, i: usize) -> Vec3<'c> {
    let (ca, sa) = ARM_AXES[i];
    Vec3::new(s.ctx.constant(ca), s.ctx.constant(sa), s.ctx.constant(0.0))
}

/// Tangential unit vector `e_t,i` (the motor axis direction).
pub fn tangential<'c>(s: &Symbols<'c>, i: usize) -> Vec3<'c> {
    let (ca, sa) = ARM_AXES[i];
    Vec3::new(s.ctx.constant(-sa), s.ctx.constant(ca), s.ctx.constant(0.0))
}

/// The shrunk elbow `j'_i = (r + l1 cos th_i) e_r,i - l1 sin th_i e_z`, with `r = r_f - r_e`.
pub fn elbow<'c>(s: &Symbols<'c>, i: usize) -> Vec3<'c> {
    let r = s.p(P::Rf) - s.p(P::Re);
    let l1 = s.p(P::L1);
    let er = radial(s, i);
    let rho = r + l1 * s.th[i].cos();
    Vec3::new(rho * er.x, rho * er.y, -(l1 * s.th[i].sin()))
}

/// The constraints of docs/model.md section 1, written as
/// `F_i / 2 = (|x - j'_i|^2 - l2^2) / 2`. A constant factor on a constraint
/// only rescales its multiplier (the torques do not depend on it, docs/model.md
/// section 6); the half makes `dF_i/dx = x - j'_i` exactly, so the Jacobian
/// carries no factor 2 into the solve.
pub fn constraints<'c>(s: &Symbols<'c>) -> [Expr<'c>; 3] {
    let l2 = s.p(P::L2);
    std::array::from_fn(|i| 0.5 * ((s.x - elbow(s, i)).norm2() - l2 * l2))
}
