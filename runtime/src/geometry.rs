//! Fixed geometry of the three arms (docs/model.md section 1) and the numerical
//! tolerances that decide when a pose is singular or a state inconsistent.

use crate::real::Real;

/// `sqrt(3) / 2`, the sine of 120 degrees.
pub const SQRT3_2: f64 = 0.866_025_403_784_438_6;

/// `cos alpha_i` for the arms at 0, 120 and 240 degrees.
pub const ARM_COS: [f64; 3] = [1.0, -0.5, -0.5];

/// `sin alpha_i` for the arms at 0, 120 and 240 degrees.
pub const ARM_SIN: [f64; 3] = [0.0, SQRT3_2, -SQRT3_2];

/// Relative tolerance on the constraint residual `|x - j'_i|^2 - l2^2`, as a
/// fraction of `l2^2`, beyond which a mixed-form state is inconsistent:
/// the square root of machine epsilon (1.5e-8 in f64, 3.5e-4 in f32), far
/// above the rounding of forward or inverse kinematics and far below any
/// modelling or unit mistake.
#[inline(always)]
pub fn consistency_tol<T: Real>() -> T {
    T::epsilon().sqrt()
}

/// Relative tolerance below which the constraint Jacobian counts as singular:
/// `det[d_1; d_2; d_3]` against `l2^3`, and `d_i . w_i` against `l2`. It is
/// 1000 machine epsilons (2.2e-13 in f64, 1.2e-4 in f32): closer to a
/// singularity the torques are dominated by rounding error.
#[inline(always)]
pub fn singular_tol<T: Real>() -> T {
    T::epsilon() * T::from_f64(1000.0)
}
