//! Inverse and forward kinematics, and the rate and acceleration maps between
//! joint and Cartesian space (docs/model.md sections 1 and 6).
//!
//! Everything works in the shrunk geometry: the platform is a point `x`, the
//! motor circle has radius `r = r_f - r_e`, and arm `i`'s elbow is
//! `j'_i = (r + l1 cos th_i) e_r,i - l1 sin th_i e_z`.
//!
//! Differentiating the constraint `|d_i|^2 = l2^2`, with `d_i = x - j'_i` and
//! `dj'_i/dth_i = l1 w_i`, once and twice in time gives the two maps used here:
//!
//! ```text
//! d_i . xd  - l1 (d_i . w_i) thd_i  = 0
//! d_i . xdd - l1 (d_i . w_i) thdd_i = -|dd_i|^2 + l1 thd_i^2 (d_i . w'_i),
//!     dd_i = xd - l1 thd_i w_i   (the velocity of d_i)
//! ```
//!
//! The 3x3 system with rows `d_i` is solved by Cramer's rule: the inverse of
//! `D = [d_1; d_2; d_3]` has the columns `(d_2 x d_3, d_3 x d_1, d_1 x d_2) / det D`.

use crate::error::Error;
use crate::geometry::{consistency_tol, singular_tol, ARM_COS, ARM_SIN};
use crate::params::Params;
use crate::real::{all_finite, Real};
use crate::state::{CartesianState, JointState, MixedState};
use crate::vec3::V3;

/// Unit radial vector `e_r,i` of arm `i` (0-based).
#[inline(always)]
pub fn radial<T: Real>(i: usize) -> V3<T> {
    V3::new(T::from_f64(ARM_COS[i]), T::from_f64(ARM_SIN[i]), T::zero())
}

/// The kinematic quantities of one arm at a pose.
#[derive(Clone, Copy, Debug)]
pub struct ArmPose<T> {
    /// `cos th_i`.
    pub c: T,
    /// `sin th_i`.
    pub s: T,
    /// Shrunk elbow `j'_i`.
    pub elbow: V3<T>,
    /// `d_i = x - j'_i`, elbow to end effector.
    pub d: V3<T>,
    /// `w_i = (dj'_i/dth_i) / l1`, a unit vector.
    pub w: V3<T>,
    /// `w'_i = dw_i/dth_i`.
    pub wp: V3<T>,
}

impl<T: Real> ArmPose<T> {
    /// Arm `i` (0-based) at joint angle `th`, with the platform at `x`.
    pub fn new(p: &Params, i: usize, x: V3<T>, th: T) -> Self {
        let (c, s) = (th.cos(), th.sin());
        let e = radial::<T>(i);
        let l1 = T::from_f64(p.l1);
        let rho = T::from_f64(p.r()) + l1 * c;
        let elbow = V3::new(rho * e.x, rho * e.y, -(l1 * s));
        let w = V3::new(-(s * e.x), -(s * e.y), -c);
        let wp = V3::new(-(c * e.x), -(c * e.y), s);
        ArmPose { c, s, elbow, d: x - elbow, w, wp }
    }

    /// `d_i . w_i`: `-1/(2 l1)` times the joint column `dF_i/dth_i` of the
    /// constraint Jacobian.
    pub fn d_dot_w(&self) -> T {
        self.d.dot(self.w)
    }
}

/// The three arms at a pose.
pub fn arm_poses<T: Real>(p: &Params, x: [T; 3], th: [T; 3]) -> [ArmPose<T>; 3] {
    let x = V3::from_array(x);
    [0, 1, 2].map(|i| ArmPose::new(p, i, x, th[i]))
}

/// The constraint residuals `F_i = |x - j'_i|^2 - l2^2`.
pub fn constraint_residuals<T: Real>(p: &Params, x: [T; 3], th: [T; 3]) -> [T; 3] {
    let l2sq = T::from_f64(p.l2 * p.l2);
    arm_poses(p, x, th).map(|a| a.d.norm2() - l2sq)
}

/// Checks that `x` and `th` satisfy the three constraints within
/// [`consistency_tol`] relative to `l2^2`.
pub fn check_consistent<T: Real>(p: &Params, x: [T; 3], th: [T; 3]) -> Result<(), Error> {
    let tol = consistency_tol::<T>() * T::from_f64(p.l2 * p.l2);
    for (i, f) in constraint_residuals(p, x, th).into_iter().enumerate() {
        if !(f.abs() <= tol) {
            return Err(Error::Inconsistent { arm: i as u8 + 1, residual: f.to_f64() });
        }
    }
    Ok(())
}

/// Inverse kinematics: the joint angles that put the platform at `x`, on the
/// elbow-out branch (the larger `cos th_i` of each arm).
///
/// In arm `i`'s frame (`X = x . e_r,i`, `Y = x . e_t,i`, `A = X - r`) the
/// constraint reads `A cos th - z sin th = K` with
/// `K = (A^2 + Y^2 + z^2 + l1^2 - l2^2) / (2 l1)`. With `R^2 = A^2 + z^2` and
/// `D = sqrt(R^2 - K^2)` the solutions are
/// `(cos th, sin th) = (K A + sigma D z, -K z + sigma D A) / R^2`, `sigma = +-1`;
/// `sigma = sign(z)` gives the larger cosine. `R^2 < K^2` means arm `i` cannot
/// reach `x`.
pub fn inverse_kinematics<T: Real>(p: &Params, x: [T; 3]) -> Result<[T; 3], Error> {
    if !all_finite(&x) {
        return Err(Error::InvalidInput);
    }
    let (r, l1, l2) = (T::from_f64(p.r()), T::from_f64(p.l1), T::from_f64(p.l2));
    let mut th = [T::zero(); 3];
    for (i, th_i) in th.iter_mut().enumerate() {
        let axis = (T::from_f64(ARM_COS[i]), T::from_f64(ARM_SIN[i]));
        *th_i = arm_angle(axis, r, l1, l2, x).ok_or(Error::Unreachable { arm: Some(i as u8 + 1) })?;
    }
    Ok(th)
}

/// One arm's inverse kinematics, as [`inverse_kinematics`] derives it: the
/// angle of the arm at azimuth `axis = (cos alpha, sin alpha)`, with shrunk
/// radius `r` and links `l1` and `l2`, that reaches `x`, on the elbow-out
/// branch; `None` where it cannot.
pub(crate) fn arm_angle<T: Real>(axis: (T, T), r: T, l1: T, l2: T, x: [T; 3]) -> Option<T> {
    let (ca, sa) = axis;
    let two = T::from_f64(2.0);
    let z = x[2];
    let a = x[0] * ca + x[1] * sa - r;
    let y = x[1] * ca - x[0] * sa;
    let k = (a * a + y * y + z * z + l1 * l1 - l2 * l2) / (two * l1);
    let r2 = a * a + z * z;
    let disc = r2 - k * k;
    // A pose on the workspace boundary is reachable (and singular); allow
    // the rounding of `disc` there instead of calling it unreachable.
    if !(disc >= -(singular_tol::<T>() * r2)) || !(r2 > T::zero()) {
        return None;
    }
    let dd = if disc > T::zero() { disc.sqrt() } else { T::zero() };
    let dd = if z >= T::zero() { dd } else { -dd };
    let c = (k * a + dd * z) / r2;
    let s = (dd * a - k * z) / r2;
    Some(s.atan2(c))
}

/// Forward kinematics: the platform position for joint angles `th`, on the
/// branch with the lower `z` (platform below the elbows).
///
/// With `a = j'_2 - j'_1`, `b = j'_3 - j'_1` and `n = a x b`, the point
/// `y = x - j'_1` satisfies `2 a.y = |a|^2` and `2 b.y = |b|^2`, so
/// `y = alpha a + beta b + t n` where `(alpha, beta)` solve the 2x2 Gram system
/// (determinant `|n|^2`) and `t^2 |n|^2 = l2^2 - |alpha a + beta b|^2`.
/// Singular where `|n|^2 n_z^2` vanishes (relative to `(l1 + r)^8`).
pub fn forward_kinematics<T: Real>(p: &Params, th: [T; 3]) -> Result<[T; 3], Error> {
    if !all_finite(&th) {
        return Err(Error::InvalidInput);
    }
    let zero = V3::new(T::zero(), T::zero(), T::zero());
    let j = [0, 1, 2].map(|i| ArmPose::new(p, i, zero, th[i]).elbow);
    let (a, b) = (j[1] - j[0], j[2] - j[0]);
    let n = a.cross(b);
    let gram = n.norm2();
    // Singular when the elbows are collinear (n = 0), and when their plane
    // is vertical (n_z = 0): the two solutions are then level, and neither is
    // the lower one docs/model.md asks for.
    let reach2 = (p.l1 + p.r()) * (p.l1 + p.r());
    let scale4 = T::from_f64(reach2 * reach2);
    if !(gram * n.z * n.z > singular_tol::<T>() * scale4 * scale4) {
        return Err(Error::Singular);
    }
    let (aa, bb, ab) = (a.norm2(), b.norm2(), a.dot(b));
    let half = T::from_f64(0.5);
    let alpha = half * bb * (aa - ab) / gram;
    let beta = half * aa * (bb - ab) / gram;
    let y0 = a.scale(alpha) + b.scale(beta);
    let h2 = T::from_f64(p.l2 * p.l2) - y0.norm2();
    if !(h2 >= T::zero()) {
        return Err(Error::Unreachable { arm: None });
    }
    let t = (h2 / gram).sqrt();
    let t = if n.z > T::zero() { -t } else { t };
    Ok((j[0] + y0 + n.scale(t)).to_array())
}

/// `det [d_1; d_2; d_3]` and the cross products `(d_2 x d_3, d_3 x d_1, d_1 x d_2)`
/// that form its adjugate, or `Singular` when the determinant is below
/// [`singular_tol`] relative to `l2^3`.
pub fn cramer<T: Real>(p: &Params, d: [V3<T>; 3]) -> Result<(T, [V3<T>; 3]), Error> {
    let cr = [d[1].cross(d[2]), d[2].cross(d[0]), d[0].cross(d[1])];
    let det = d[0].dot(cr[0]);
    let l2 = T::from_f64(p.l2);
    if !(det.abs() > singular_tol::<T>() * l2 * l2 * l2) {
        return Err(Error::Singular);
    }
    Ok((det, cr))
}

/// Joint space to the mixed form: forward kinematics, then the platform
/// velocity and acceleration from the two constraint maps.
pub fn joint_to_mixed<T: Real>(p: &Params, js: &JointState<T>) -> Result<MixedState<T>, Error> {
    if !js.is_finite() {
        return Err(Error::InvalidInput);
    }
    let x = forward_kinematics(p, js.th)?;
    let arms = arm_poses(p, x, js.th);
    let (det, cr) = cramer(p, arms.map(|a| a.d))?;
    let l1 = T::from_f64(p.l1);
    let solve = |rhs: [T; 3]| (cr[0].scale(rhs[0]) + cr[1].scale(rhs[1]) + cr[2].scale(rhs[2])).scale(T::one() / det);
    let dw = arms.map(|a| a.d_dot_w());
    let xd = solve([0, 1, 2].map(|i| l1 * dw[i] * js.thd[i]));
    let rhs = [0, 1, 2].map(|i| {
        let a = &arms[i];
        let dd = xd - a.w.scale(l1 * js.thd[i]);
        l1 * dw[i] * js.thdd[i] - dd.norm2() + l1 * js.thd[i] * js.thd[i] * a.d.dot(a.wp)
    });
    let xdd = solve(rhs);
    Ok(MixedState { x, xd: xd.to_array(), xdd: xdd.to_array(), th: js.th, thd: js.thd, thdd: js.thdd })
}

/// Cartesian space to the mixed form: inverse kinematics, then the joint rates
/// and accelerations from the two constraint maps (the joint Jacobian is
/// diagonal, so each arm is solved on its own).
pub fn cartesian_to_mixed<T: Real>(p: &Params, cs: &CartesianState<T>) -> Result<MixedState<T>, Error> {
    if !cs.is_finite() {
        return Err(Error::InvalidInput);
    }
    let th = inverse_kinematics(p, cs.x)?;
    let arms = arm_poses(p, cs.x, th);
    let l1 = T::from_f64(p.l1);
    let tol = singular_tol::<T>() * T::from_f64(p.l2);
    let (xd, xdd) = (V3::from_array(cs.xd), V3::from_array(cs.xdd));
    let mut thd = [T::zero(); 3];
    let mut thdd = [T::zero(); 3];
    for (i, a) in arms.iter().enumerate() {
        let k = l1 * a.d_dot_w();
        if !(k.abs() > tol * l1) {
            return Err(Error::Singular);
        }
        thd[i] = a.d.dot(xd) / k;
        let dd = xd - a.w.scale(l1 * thd[i]);
        thdd[i] = (a.d.dot(xdd) + dd.norm2() - l1 * thd[i] * thd[i] * a.d.dot(a.wp)) / k;
    }
    Ok(MixedState { x: cs.x, xd: cs.xd, xdd: cs.xdd, th, thd, thdd })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_kinematics_matches_model_check_value() {
        let th = inverse_kinematics(&Params::d3_1200(), [0.0, 0.0, -0.9]).unwrap();
        for t in th {
            assert!((t - 0.405845).abs() < 5e-7, "{t}");
        }
    }

    #[test]
    fn workspace_on_the_axis_ends_where_model_says() {
        let p = Params::d3_1200();
        assert!(inverse_kinematics(&p, [0.0, 0.0, -1.2661]).is_ok());
        assert!(inverse_kinematics(&p, [0.0, 0.0, -1.2662]).is_err());
        assert!(inverse_kinematics(&p, [0.0, 0.0, -0.5032]).is_ok());
        assert_eq!(inverse_kinematics(&p, [0.0, 0.0, -0.5030]), Err(Error::Unreachable { arm: Some(1) }));
    }

    #[test]
    fn forward_kinematics_inverts_inverse_kinematics() {
        let p = Params::d3_1200();
        let x = [0.1, -0.2, -0.95];
        let th = inverse_kinematics(&p, x).unwrap();
        let back = forward_kinematics(&p, th).unwrap();
        for k in 0..3 {
            assert!((back[k] - x[k]).abs() < 1e-12);
        }
    }

    #[test]
    fn unreachable_and_invalid_inputs_are_errors() {
        let p = Params::d3_1200();
        assert_eq!(forward_kinematics(&p, [2.3, 1.38, -0.07]), Err(Error::Unreachable { arm: None }));
        assert_eq!(forward_kinematics(&p, [f64::NAN, 0.0, 0.0]), Err(Error::InvalidInput));
        assert_eq!(inverse_kinematics(&p, [0.0, f64::INFINITY, -0.9]), Err(Error::InvalidInput));
        assert_eq!(inverse_kinematics(&p, [3.0, 0.0, -0.9]), Err(Error::Unreachable { arm: Some(1) }));
    }
}
