//! Inverse and forward kinematics in the DSL (docs/model.md section 1), written
//! so that the straight-line code needs no branch and no trigonometric call:
//! the torques need only `sin th_i` and `cos th_i`, which inverse kinematics
//! gives algebraically.
//!
//! In arm `i`'s frame (`X = x . e_r,i`, `Y = x . e_t,i`, `A = X - r`) the
//! constraint reads `A cos th - z sin th = K`, `K = (A^2 + Y^2 + z^2 + l1^2 -
//! l2^2) / (2 l1)`. With `R^2 = A^2 + z^2` and the discriminant
//! `D = R^2 - K^2` (negative: the arm cannot reach), the elbow-out solution
//! (the larger cosine) is
//!
//! ```text
//! cos th = (K A + sqrt(D) |z|) / R^2,   sin th = (sgn(z) sqrt(D) A - K z) / R^2
//! ```
//!
//! with `|z| = sqrt(z^2)` and `sgn(z) = z / |z|`, exact in floating point. This
//! is the rotation form, whose only denominator vanishes on the motor axis
//! line (`A = z = 0`); the tangent half-angle form `t = (B + sqrt(D)) / (A +
//! C)` is 0/0 on a surface through the middle of the workspace.
//!
//! Forward kinematics intersects the three spheres of radius `l2` around the
//! shrunk elbows, on the branch with the lower `z`: with `a = j'_2 - j'_1`,
//! `b = j'_3 - j'_1`, `n = a x b` and `G = |n|^2`, the rod vector of arm 1,
//! `d_1 = x - j'_1`, satisfies the differences of the constraints, `a . d_1 =
//! |a|^2 / 2` and `b . d_1 = |b|^2 / 2`. Their solutions are `d_1 = q + mu n`
//! with the horizontal `q` (`q_z = 0`, so that the two equations are a 2 x 2
//! system in `q_x`, `q_y` whose determinant is `n_z`):
//!
//! ```text
//! q = (|a|^2 b_y - |b|^2 a_y, |b|^2 a_x - |a|^2 b_x, 0) / (2 n_z)
//! ```
//!
//! and `|d_1|^2 = l2^2` is the quadratic `G mu^2 + 2 (q . n) mu + |q|^2 -
//! l2^2 = 0`, with the discriminant `Delta = (q . n)^2 - G (|q|^2 - l2^2)
//! = G l2^2 - |q x n|^2` (Lagrange's identity; negative: the rods cannot
//! meet). The lower branch is
//!
//! ```text
//! d_1 = q - nu n,   nu = (q . n + sgn(n_z) sqrt(Delta)) / G
//! ```
//!
//! The discriminant is computed scaled, with `p = 2 n_z q` (the numerators
//! of `q`):
//!
//! ```text
//! E = 4 n_z^2 Delta = n_z^2 (4 G l2^2 - |p|^2) - (p_x n_y - p_y n_x)^2
//! ```
//!
//! It has the sign of `Delta` and no division, so it is tested before
//! anything divides by `n_z` or `G`. Where the elbows are nearly collinear,
//! `G n_z^2` is tiny while the pose is far out of reach, and a float build
//! testing it first would call the pose singular; and the difference of
//! squares above has no cancellation of the large terms `(q . n)^2` and `G
//! |q|^2` that the quotients make there. `sgn(n_z) sqrt(Delta) = sqrt(E) /
//! (2 n_z)`. Where `n_z = 0` exactly (the elbows' plane vertical, which
//! needs an arm folded past the motor axis), `E = -(p_x n_y - p_y n_x)^2`:
//! the pose is refused as unreachable, or as singular where that vanishes
//! too.
//!
//! The rods are the rows of `Phi_x` (`d_2 = d_1 - a`, `d_3 = d_1 - b`), and
//! its determinant is `d_1 . n = q . n - nu G = -sgn(n_z) sqrt(Delta)`, with
//! the reciprocal `-2 n_z sqrt(E) / E`. So the reciprocals of `n_z` and `G`
//! run beside the dot products, the one of `E` beside the square root, and
//! the determinant takes no cofactor expansion after the square root: this
//! is the longest dependency chain of every joint-space entry point. The cofactors are those of rods that share `d_1`: `d_3 x d_1 = d_1
//! x b`, `d_1 x d_2 = a x d_1`, and `d_2 x d_3 = n - d_1 x b - a x d_1`. `n_z` is bounded away from zero wherever the elbows' horizontal
//! radii `r + l1 cos th_i` are positive (it is `sqrt(3) / 2` times the sum of
//! their pairwise products); where it vanishes, the two solutions are level
//! and the entry points report the pose as singular.

use super::arms::{elbow, radial, ARM_AXES};
use super::Symbols;
use crate::graph::dsl::{Expr, Vec3};
use delta_runtime::params::Param as P;

/// One arm's inverse kinematics: `(sin th, cos th, D)`, and the terms of
/// the constraint that the rate maps reuse.
pub struct ArmSolution<'c> {
    /// `sin th_i`.
    pub s: Expr<'c>,
    /// `cos th_i`.
    pub c: Expr<'c>,
    /// The discriminant `D = R^2 - K^2`: negative when the arm cannot reach.
    pub disc: Expr<'c>,
    /// `K`, the constraint's right-hand side `A cos th - z sin th`.
    pub k: Expr<'c>,
    /// `sgn(z) sqrt(D)`, which is `A sin th + z cos th` (see [`rates`]).
    pub signed_root: Expr<'c>,
}

/// Inverse kinematics of the three arms at the platform position `x`.
pub fn inverse<'c>(sym: &Symbols<'c>, x: Vec3<'c>) -> [ArmSolution<'c>; 3] {
    let (l1, l2) = (sym.p(P::L1), sym.p(P::L2));
    let r = sym.p(P::Rf) - sym.p(P::Re);
    let z = x.z;
    let abs_z = (z * z).sqrt();
    let sgn_z = z / abs_z;
    std::array::from_fn(|i| {
        let (ca, sa) = ARM_AXES[i];
        let a = x.x * ca + x.y * sa - r;
        let y = x.y * ca - x.x * sa;
        let k = (a * a + y * y + z * z + l1 * l1 - l2 * l2) / (2.0 * l1);
        let r2 = a * a + z * z;
        let disc = r2 - k * k;
        let root = disc.sqrt();
        let inv = 1.0 / r2;
        let signed_root = sgn_z * root;
        let c = (k * a + root * abs_z) * inv;
        let s = (signed_root * a - k * z) * inv;
        ArmSolution { s, c, disc, k, signed_root }
    })
}

/// One arm's rate maps: the pivot `Phi_th,ii` and the joint rate and
/// acceleration of a Cartesian motion.
pub struct ArmRates<'c> {
    /// `Phi_th,ii`: zero where the rod lies in line with the arm (`D = 0`,
    /// the workspace boundary).
    pub pivot: Expr<'c>,
    /// `thd_i`.
    pub thd: Expr<'c>,
    /// `thdd_i`.
    pub thdd: Expr<'c>,
}

/// The rate maps of the three arms at the solution `arms` of inverse
/// kinematics, with the rods `d_i = x - j'_i` (the rows of `Phi_x`).
///
/// They are the halved constraints' time derivatives, written with what
/// inverse kinematics has at hand. With `u = l1 (cos th e_r - sin th e_z)`
/// the elbow offset, `j' = dj/dth = -l1 (sin th e_r + cos th e_z)` and
/// `j'' = -u`:
///
/// - the pivot `-d . j' = l1 (A sin th + z cos th)`, and inserting the
///   solution, `A sin th + z cos th = sgn(z) sqrt(D) (A^2 + z^2) / R^2 =
///   sgn(z) sqrt(D)`;
/// - `d . xd + pivot thd = 0`;
/// - `|w|^2 + d . xdd + (d . u) thd^2 + pivot thdd = 0` with the rod's
///   velocity `w = xd - j' thd`, where `|w|^2 = |xd|^2 + 2 l1 thd P + l1^2
///   thd^2`, `P = sin th (e_r . xd) + cos th zd`, and `d . u = l1 K - l1^2`
///   by the constraint, so that the acceleration's numerator is
///   `|xd|^2 + d . xdd + l1 thd (2 P + K thd)`.
///
/// The derived maps expand the same terms without the constraint, which
/// cancels nothing they can see; the model's build holds the two to each
/// other at reachable states.
pub fn rates<'c>(
    sym: &Symbols<'c>,
    arms: &[ArmSolution<'c>; 3],
    rods: &[Vec3<'c>; 3],
    xd: Vec3<'c>,
    xdd: Vec3<'c>,
) -> [ArmRates<'c>; 3] {
    let l1 = sym.p(P::L1);
    let speed2 = xd.norm2();
    std::array::from_fn(|i| {
        let (arm, d) = (&arms[i], rods[i]);
        let pivot = l1 * arm.signed_root;
        let thd = -d.dot(xd) / pivot;
        let radial = radial(sym, i).dot(xd);
        let p = arm.s * radial + arm.c * xd.z;
        let thdd = -(speed2 + d.dot(xdd) + l1 * thd * (2.0 * p + arm.k * thd)) / pivot;
        ArmRates { pivot, thd, thdd }
    })
}

/// Forward kinematics at the joint angles of `sym`.
pub struct ForwardSolution<'c> {
    /// The platform position.
    pub x: Vec3<'c>,
    /// `d_i = x - j'_i`, each arm's rod vector: `j'_1` is the origin of the
    /// construction, so `d_1` comes first and the others differ from it by
    /// the elbow differences, with no cancellation left to find.
    pub d: [Vec3<'c>; 3],
    /// `|n|^2 n_z^2`: zero when the elbows are collinear (`n = 0`) or their
    /// plane is vertical (`n_z = 0`, the two solutions level, so that no
    /// branch is the lower one).
    pub denominator: Expr<'c>,
    /// The scaled discriminant `E = 4 n_z^2 Delta`, with the sign of `Delta`
    /// (negative: the rods cannot meet) and no division.
    pub disc: Expr<'c>,
    /// `det [d_1; d_2; d_3]`, the determinant of `Phi_x`,
    /// `-sgn(n_z) sqrt(Delta)`.
    pub det: Expr<'c>,
    /// Minus its reciprocal, `2 n_z sqrt(E) / E`.
    pub minus_inv_det: Expr<'c>,
    /// The cofactors of `Phi_x`, `C[r] = d_(r+1) x d_(r+2)` (indices cyclic):
    /// `d_3 x d_1 = d_1 x b` and `d_1 x d_2 = a x d_1`, and with those
    /// `d_2 x d_3 = n - d_1 x b - a x d_1`.
    pub cofactors: [Vec3<'c>; 3],
}

/// Forward kinematics at the joint angles of `sym` (the lower-z branch).
pub fn forward<'c>(sym: &Symbols<'c>) -> ForwardSolution<'c> {
    let j = [0, 1, 2].map(|i| elbow(sym, i));
    let (a, b) = (j[1] - j[0], j[2] - j[0]);
    let n = a.cross(b);
    let gram = n.norm2();
    let (aa, bb) = (a.norm2(), b.norm2());
    // p = 2 n_z q, and the scaled discriminant E from it: no division.
    let (px, py) = (aa * b.y - bb * a.y, bb * a.x - aa * b.x);
    let l2 = sym.p(P::L2);
    let nz2 = n.z * n.z;
    let p_cross_n = px * n.y - py * n.x;
    let disc = nz2 * (gram * (4.0 * (l2 * l2)) - (px * px + py * py)) - p_cross_n * p_cross_n;
    let half_inv_nz = 0.5 / n.z;
    let (qx, qy) = (px * half_inv_nz, py * half_inv_nz);
    let qn = qx * n.x + qy * n.y;
    // Written as products with reciprocals, not as quotients, so that each
    // division depends only on a value that is ready before the square
    // root; and with the signs where they are free (in subtractions).
    let root = disc.sqrt();
    let minus_det = root * half_inv_nz;
    let minus_inv_det = root * (1.0 / disc) * (n.z + n.z);
    let nu = (qn + minus_det) * (1.0 / gram);
    let d1 = Vec3::new(qx - n.x * nu, qy - n.y * nu, -(n.z * nu));
    // The differences from d_1 cancel its squares: each cofactor of the two
    // rods that share d_1 is one cross product, and the third follows from
    // a x b. Its rounding error is that of the sum of the three, about
    // eps l2^2, as for the cross product of the computed d_2 and d_3.
    let (c1, c2) = (d1.cross(b), a.cross(d1));
    ForwardSolution {
        x: j[0] + d1,
        d: [d1, d1 - a, d1 - b],
        denominator: gram * nz2,
        disc,
        det: -minus_det,
        minus_inv_det,
        cofactors: [n - c1 - c2, c1, c2],
    }
}

/// The pivots over `l1`, `Phi_th,ii / l1 = -d_i . j'_i / l1 = sin th_i (d_i .
/// e_r) + cos th_i d_z`, at the joint angles of `sym`, with the rods `d_i`:
/// written with `d_i . e_r`, which [`joint_accelerations`] shares. The joint
/// form multiplies them by `l1` only where it scales them anyway.
pub fn joint_pivots_per_l1<'c>(sym: &Symbols<'c>, rods: &[Vec3<'c>; 3]) -> [Expr<'c>; 3] {
    std::array::from_fn(|i| sym.th[i].sin() * rods[i].dot(radial(sym, i)) + sym.th[i].cos() * rods[i].z)
}

/// The platform acceleration's right-hand sides in the joint form: the
/// halved constraints' second time derivatives at `xdd = 0`, `|w_i|^2 +
/// (d_i . u_i) thd_i^2 + pivot_i thdd_i`, so that `Phi_x xdd = -rhs`, with
/// the pivots over `l1` of [`joint_pivots_per_l1`] as `unit`.
///
/// With the rod's velocity `w = xd + l1 thd (sin th e_r + cos th e_z)` and
/// the elbow offset `u = l1 (cos th e_r - sin th e_z)` (see [`rates`]),
/// `|w|^2 = |xd|^2 + l1 thd (2 (sin th (e_r . xd) + cos th zd) + l1 thd)`
/// and `d . u = l1 (cos th (d . e_r) - sin th d_z)`, which gather into
/// `|xd|^2 + l1 (thd (2 (sin th (e_r . xd) + cos th zd) + thd (l1 + cos th
/// (d . e_r) - sin th d_z)) + unit thdd)`: the squares of the three rods'
/// velocities share `|xd|^2`. The derived ones expand `|w|^2` into the
/// products of its parts; the model's build holds the two to each other.
pub fn joint_accelerations<'c>(
    sym: &Symbols<'c>,
    rods: &[Vec3<'c>; 3],
    unit: &[Expr<'c>; 3],
    xd: Vec3<'c>,
    thdd: [Expr<'c>; 3],
) -> [Expr<'c>; 3] {
    let l1 = sym.p(P::L1);
    let speed2 = xd.norm2();
    std::array::from_fn(|i| {
        let (s, c, er) = (sym.th[i].sin(), sym.th[i].cos(), radial(sym, i));
        let (d, thd) = (rods[i], sym.thd[i]);
        let lever = s * er.dot(xd) + c * xd.z;
        let reach = l1 + c * d.dot(er) - s * d.z;
        speed2 + l1 * (thd * (2.0 * lever + thd * reach) + unit[i] * thdd[i])
    })
}
