//! Inverse and forward kinematics in the DSL (MODEL.md section 1), written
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
//! `b = j'_3 - j'_1`, `n = a x b` and `G = |n|^2`, the rod vector of arm 1 is
//! `d_1 = y_0 + t n`. Its part in the plane of the elbows is the circumcentre
//! offset `y_0 = N / G`, `N = (|b|^2 (|a|^2 - a.b) a + |a|^2 (|b|^2 - a.b) b) / 2`;
//! its height is `t = -sgn(n_z) sqrt(h / G)` with `h = l2^2 - |y_0|^2`
//! (negative: the rods cannot meet). In terms of the polynomial
//! `H = G^2 h = l2^2 G^2 - |N|^2` and `r = sqrt(H G)`,
//!
//! ```text
//! d_1 = (N + T n) / G,   T = t G = -sgn(n_z) r / G
//! ```
//!
//! The rods are the rows of `Phi_x` (`d_2 = d_1 - a`, `d_3 = d_1 - b`), and
//! its determinant is `d_1 . n = T` (`N` lies in the plane of `a` and `b`),
//! with the reciprocal `1 / T = -sgn(n_z) r / H`. So the reciprocal of `G`
//! runs beside the circumcentre, the one of `H` beside the square root, and
//! no cofactor expansion stands between the square root and the solves:
//! this is the longest dependency chain of every joint-space entry point.

use super::arms::{elbow, ARM_AXES};
use super::Symbols;
use crate::dsl::{Expr, Vec3};

/// One arm's inverse kinematics: `(sin th, cos th, D)`.
pub struct ArmSolution<'c> {
    /// `sin th_i`.
    pub s: Expr<'c>,
    /// `cos th_i`.
    pub c: Expr<'c>,
    /// The discriminant `D = R^2 - K^2`: negative when the arm cannot reach.
    pub disc: Expr<'c>,
}

/// Inverse kinematics of the three arms at the platform position `x`.
pub fn inverse<'c>(sym: &Symbols<'c>, x: Vec3<'c>) -> [ArmSolution<'c>; 3] {
    let (l1, l2) = (sym.p("l1"), sym.p("l2"));
    let r = sym.p("r_f") - sym.p("r_e");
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
        let c = (k * a + root * abs_z) * inv;
        let s = (sgn_z * root * a - k * z) * inv;
        ArmSolution { s, c, disc }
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
    /// The height term `H = |n|^4 h` (negative: the rods cannot meet).
    pub height: Expr<'c>,
    /// `det [d_1; d_2; d_3]`, the determinant of `Phi_x`, as `T`.
    pub det: Expr<'c>,
    /// Its reciprocal, as `-sgn(n_z) r / H`.
    pub inv_det: Expr<'c>,
}

/// Forward kinematics at the joint angles of `sym` (the lower-z branch).
pub fn forward<'c>(sym: &Symbols<'c>) -> ForwardSolution<'c> {
    let j = [0, 1, 2].map(|i| elbow(sym, i));
    let (a, b) = (j[1] - j[0], j[2] - j[0]);
    let n = a.cross(b);
    let gram = n.norm2();
    let (aa, bb, ab) = (a.norm2(), b.norm2(), a.dot(b));
    let centre = a * (0.5 * bb * (aa - ab)) + b * (0.5 * aa * (bb - ab));
    let l2 = sym.p("l2");
    let height = l2 * l2 * (gram * gram) - centre.norm2();
    let root = (height * gram).sqrt();
    // Written as products with reciprocals, not as quotients, so that each
    // division depends only on a value that is ready before the square
    // root; and with the signs where they are free (in subtractions).
    let inv_gram = 1.0 / gram;
    let minus_det = n.z.sign() * root * inv_gram;
    let det = -minus_det;
    let inv_det = n.z.sign() * root * (1.0 / (centre.norm2() - l2 * l2 * (gram * gram)));
    let d1 = (centre - n * minus_det) * inv_gram;
    ForwardSolution { x: j[0] + d1, d: [d1, d1 - a, d1 - b], denominator: gram * (n.z * n.z), height, det, inv_det }
}
