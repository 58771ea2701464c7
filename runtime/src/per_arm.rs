//! Per-arm geometry (docs/model.md section 1, "Per-arm geometry"): the azimuth, radii and
//! lengths of each arm and its encoder's zero offset, as a calibration gives
//! them, and the kinematics with them.
//!
//! The platform still only translates, so the shrink of section 1 stays
//! exact, one arm at a time: with `r_i = r_f,i - r_e,i` and
//! `e_r,i = (cos alpha_i, sin alpha_i, 0)`, arm `i`'s shrunk elbow is
//! `j'_i = (r_i + l1,i cos th_i) e_r,i - l1,i sin th_i e_z` and its
//! constraint `|x - j'_i| = l2,i`. Encoders read `th_i - th0_i`: the model
//! angle is the reading plus the offset.
//!
//! [`Geometry::symmetric`] is the drawing of section 1 (azimuths 0, 120 and
//! 240 degrees, no offsets), for which these functions give what
//! [`crate::kinematics`] gives, on the same working branches.

use crate::error::Error;
use crate::geometry::{singular_tol, ARM_COS, ARM_SIN};
use crate::kinematics::arm_angle;
use crate::params::{Params, PARAM_MAX, PARAM_MIN_POSITIVE};
use crate::real::{all_finite, Real};
use crate::state::{CartesianState, JointState, MixedState};
use crate::vec3::V3;
use core::f64::consts::{PI, TAU};
use core::fmt;

/// One arm as calibrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arm {
    /// Azimuth `alpha_i` of the arm's motor, from the base's x axis (rad).
    pub alpha: f64,
    /// Base radius `r_f,i`: base centre to the motor axis (m).
    pub r_f: f64,
    /// Platform radius `r_e,i`: platform centre to the rod joints (m).
    pub r_e: f64,
    /// Active link length `l1,i` (m).
    pub l1: f64,
    /// Passive link length `l2,i` (m).
    pub l2: f64,
    /// Encoder zero offset `th0_i` (rad): `th_i = reading_i + th0_i`.
    pub th0: f64,
}

/// Which quantity of an arm a [`GeometryError`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmQuantity {
    /// The azimuth `alpha`.
    Alpha,
    /// The base radius `r_f`.
    Rf,
    /// The platform radius `r_e`.
    Re,
    /// The active link length `l1`.
    L1,
    /// The passive link length `l2`.
    L2,
    /// The encoder offset `th0`.
    Th0,
}

impl ArmQuantity {
    /// The name docs/model.md gives it.
    pub fn name(self) -> &'static str {
        match self {
            ArmQuantity::Alpha => "alpha",
            ArmQuantity::Rf => "r_f",
            ArmQuantity::Re => "r_e",
            ArmQuantity::L1 => "l1",
            ArmQuantity::L2 => "l2",
            ArmQuantity::Th0 => "th0",
        }
    }
}

/// What is wrong with a quantity of an arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GeometryProblem {
    /// NaN or infinite.
    NotFinite,
    /// A length outside [`PARAM_MIN_POSITIVE`] to [`PARAM_MAX`] (m).
    OutOfRange,
    /// `r_e` not smaller than `r_f`: the shrunk radius must be positive.
    NotBelowRf,
    /// An azimuth beyond a turn, or an offset beyond half a turn: an angle
    /// in degrees where radians are meant.
    AngleTooLarge,
    /// Two arms less than one degree apart in azimuth (the arm named, and
    /// the one before it that it nearly coincides with).
    AzimuthsTooClose(u8),
}

/// One violated rule of a per-arm geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GeometryError {
    /// The arm, 1 to 3.
    pub arm: u8,
    /// The quantity.
    pub quantity: ArmQuantity,
    /// The rule it breaks.
    pub problem: GeometryProblem,
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (arm, name) = (self.arm, self.quantity.name());
        match self.problem {
            GeometryProblem::NotFinite => write!(f, "arm {arm}: {name} must be a finite number"),
            GeometryProblem::OutOfRange => write!(f, "arm {arm}: {name} must lie within 1e-6 and 1e6 m"),
            GeometryProblem::NotBelowRf => write!(f, "arm {arm}: r_e must be smaller than r_f"),
            GeometryProblem::AngleTooLarge if self.quantity == ArmQuantity::Alpha => {
                write!(f, "arm {arm}: alpha must lie within one turn, -2 pi to 2 pi rad (degrees?)")
            }
            GeometryProblem::AngleTooLarge => {
                write!(f, "arm {arm}: th0 must lie within half a turn, -pi to pi rad (degrees?)")
            }
            GeometryProblem::AzimuthsTooClose(other) => {
                write!(f, "arm {arm}: alpha lies within one degree of arm {other}'s")
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for GeometryError {}

/// Three arms that satisfy the rules of docs/model.md's per-arm geometry; the
/// only way to make one is [`Geometry::new`] (or [`Geometry::symmetric`]),
/// so the kinematics never see an invalid arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    arms: [Arm; 3],
    /// `(cos alpha_i, sin alpha_i)`.
    axes: [(f64, f64); 3],
}

/// The smallest azimuth difference between two arms (one degree).
const MIN_AZIMUTH_GAP: f64 = PI / 180.0;

impl Geometry {
    /// Checks `arms` and makes a geometry of them.
    pub fn new(arms: [Arm; 3]) -> Result<Geometry, GeometryError> {
        for (k, a) in arms.iter().enumerate() {
            check_arm(k as u8 + 1, a)?;
        }
        for j in 1..3 {
            for i in 0..j {
                // The azimuth difference, modulo a turn (no rem_euclid in core).
                let gap = (arms[j].alpha - arms[i].alpha) % TAU;
                let gap = if gap < 0.0 { gap + TAU } else { gap };
                if gap.min(TAU - gap) < MIN_AZIMUTH_GAP {
                    let problem = GeometryProblem::AzimuthsTooClose(i as u8 + 1);
                    return Err(GeometryError { arm: j as u8 + 1, quantity: ArmQuantity::Alpha, problem });
                }
            }
        }
        Ok(Geometry { arms, axes: arms.map(|a| (Real::cos(a.alpha), Real::sin(a.alpha))) })
    }

    /// The symmetric drawing of `p` (docs/model.md section 1): azimuths 0,
    /// 120 and 240 degrees with section 1's exact cosines and sines, every
    /// arm with `p`'s radii and lengths, no offsets. Its arms are held to
    /// the same rules as [`Geometry::new`]'s.
    pub fn symmetric(p: &Params) -> Result<Geometry, GeometryError> {
        let arm = |i: usize| Arm { alpha: TAU * i as f64 / 3.0, r_f: p.r_f, r_e: p.r_e, l1: p.l1, l2: p.l2, th0: 0.0 };
        let arms = [0, 1, 2].map(arm);
        for (k, a) in arms.iter().enumerate() {
            check_arm(k as u8 + 1, a)?;
        }
        Ok(Geometry { arms, axes: [0, 1, 2].map(|i| (ARM_COS[i], ARM_SIN[i])) })
    }

    /// The arms.
    pub fn arms(&self) -> &[Arm; 3] {
        &self.arms
    }

    /// The model angles of encoder `readings`: `th_i = reading_i + th0_i`.
    pub fn angles<T: Real>(&self, readings: [T; 3]) -> [T; 3] {
        core::array::from_fn(|i| readings[i] + T::from_f64(self.arms[i].th0))
    }

    /// The encoder readings of model angles `th`: `th_i - th0_i`.
    pub fn readings<T: Real>(&self, th: [T; 3]) -> [T; 3] {
        core::array::from_fn(|i| th[i] - T::from_f64(self.arms[i].th0))
    }

    /// Arm `i`'s (0-based) shrunk elbow `j'_i` at model angle `th`.
    pub fn elbow<T: Real>(&self, i: usize, th: T) -> V3<T> {
        self.elbow_at(i, th.cos(), th.sin())
    }

    /// [`Geometry::elbow`] from the angle's cosine `c` and sine `s`.
    fn elbow_at<T: Real>(&self, i: usize, c: T, s: T) -> V3<T> {
        let (a, (ca, sa)) = (&self.arms[i], self.axes[i]);
        let l1 = T::from_f64(a.l1);
        let rho = T::from_f64(a.r_f - a.r_e) + l1 * c;
        V3::new(rho * T::from_f64(ca), rho * T::from_f64(sa), -(l1 * s))
    }

    /// The constraint residuals `F_i = |x - j'_i|^2 - l2,i^2` at model angles `th`.
    pub fn constraint_residuals<T: Real>(&self, x: [T; 3], th: [T; 3]) -> [T; 3] {
        let x = V3::from_array(x);
        core::array::from_fn(|i| {
            let l2 = T::from_f64(self.arms[i].l2);
            (x - self.elbow(i, th[i])).norm2() - l2 * l2
        })
    }

    /// Arm `i`'s (0-based) rod `d_i = x - j'_i`, `w_i` (the elbow's
    /// velocity per unit joint rate, over `l1,i`) and `w'_i = dw_i/dth_i`.
    fn rod<T: Real>(&self, i: usize, x: V3<T>, th: T) -> (V3<T>, V3<T>, V3<T>) {
        let (ca, sa) = (T::from_f64(self.axes[i].0), T::from_f64(self.axes[i].1));
        let (c, s) = (th.cos(), th.sin());
        let w = V3::new(-(s * ca), -(s * sa), -c);
        let wp = V3::new(-(c * ca), -(c * sa), s);
        (x - self.elbow_at(i, c, s), w, wp)
    }

    /// Joint space to the mixed form: forward kinematics, then the platform
    /// velocity and acceleration from the constraints' rate maps
    /// (docs/model.md section 1's, with arm `i`'s `l1,i`):
    /// `d_i . xd = l1,i (d_i . w_i) thd_i` and
    /// `d_i . xdd = l1,i (d_i . w_i) thdd_i - |dd_i|^2 + l1,i thd_i^2 (d_i . w'_i)`
    /// with `dd_i = xd - l1,i thd_i w_i`, solved by Cramer's rule.
    pub fn joint_to_mixed<T: Real>(&self, js: &JointState<T>) -> Result<MixedState<T>, Error> {
        if !js.is_finite() {
            return Err(Error::InvalidInput);
        }
        let x = self.forward_kinematics(js.th)?;
        let xv = V3::from_array(x);
        let rods: [(V3<T>, V3<T>, V3<T>); 3] = core::array::from_fn(|i| self.rod(i, xv, js.th[i]));
        let d = rods.map(|r| r.0);
        let cr = [d[1].cross(d[2]), d[2].cross(d[0]), d[0].cross(d[1])];
        let det = d[0].dot(cr[0]);
        let l2 = T::from_f64(self.arms.iter().map(|a| a.l2).fold(0.0, f64::max));
        if !(det.abs() > singular_tol::<T>() * l2 * l2 * l2) {
            return Err(Error::Singular);
        }
        let solve =
            |rhs: [T; 3]| (cr[0].scale(rhs[0]) + cr[1].scale(rhs[1]) + cr[2].scale(rhs[2])).scale(T::one() / det);
        let l1 = self.arms.map(|a| T::from_f64(a.l1));
        let dw: [T; 3] = core::array::from_fn(|i| l1[i] * d[i].dot(rods[i].1));
        let xd = solve(core::array::from_fn(|i| dw[i] * js.thd[i]));
        let rhs = core::array::from_fn(|i| {
            let (d, w, wp) = rods[i];
            let dd = xd - w.scale(l1[i] * js.thd[i]);
            dw[i] * js.thdd[i] - dd.norm2() + l1[i] * js.thd[i] * js.thd[i] * d.dot(wp)
        });
        let xdd = solve(rhs);
        Ok(MixedState { x, xd: xd.to_array(), xdd: xdd.to_array(), th: js.th, thd: js.thd, thdd: js.thdd })
    }

    /// Cartesian space to the mixed form: inverse kinematics, then the
    /// joint rates and accelerations from the same rate maps, arm by arm
    /// (each arm's joint column is its own). Singular where an arm's
    /// `d_i . w_i` vanishes (its rod in line with the active link's motion).
    pub fn cartesian_to_mixed<T: Real>(&self, cs: &CartesianState<T>) -> Result<MixedState<T>, Error> {
        if !cs.is_finite() {
            return Err(Error::InvalidInput);
        }
        let th = self.inverse_kinematics(cs.x)?;
        let (x, xd, xdd) = (V3::from_array(cs.x), V3::from_array(cs.xd), V3::from_array(cs.xdd));
        let mut thd = [T::zero(); 3];
        let mut thdd = [T::zero(); 3];
        for i in 0..3 {
            let (d, w, wp) = self.rod(i, x, th[i]);
            let (l1, l2) = (T::from_f64(self.arms[i].l1), T::from_f64(self.arms[i].l2));
            let k = l1 * d.dot(w);
            if !(k.abs() > singular_tol::<T>() * l2 * l1) {
                return Err(Error::Singular);
            }
            thd[i] = d.dot(xd) / k;
            let dd = xd - w.scale(l1 * thd[i]);
            thdd[i] = (d.dot(xdd) + dd.norm2() - l1 * thd[i] * thd[i] * d.dot(wp)) / k;
        }
        Ok(MixedState { x: cs.x, xd: cs.xd, xdd: cs.xdd, th, thd, thdd })
    }

    /// Inverse kinematics: the model angles that put the platform at `x`,
    /// on the elbow-out branch (the larger `cos th_i` of each arm), as
    /// [`crate::kinematics::inverse_kinematics`] with arm `i`'s own
    /// azimuth, `r_i`, `l1,i` and `l2,i`.
    pub fn inverse_kinematics<T: Real>(&self, x: [T; 3]) -> Result<[T; 3], Error> {
        if !all_finite(&x) {
            return Err(Error::InvalidInput);
        }
        let mut th = [T::zero(); 3];
        for (i, th_i) in th.iter_mut().enumerate() {
            let (arm, (ca, sa)) = (&self.arms[i], self.axes[i]);
            let (r, l1, l2) = (T::from_f64(arm.r_f - arm.r_e), T::from_f64(arm.l1), T::from_f64(arm.l2));
            let axis = (T::from_f64(ca), T::from_f64(sa));
            *th_i = arm_angle(axis, r, l1, l2, x).ok_or(Error::Unreachable { arm: Some(i as u8 + 1) })?;
        }
        Ok(th)
    }

    /// Forward kinematics: the platform position for model angles `th`, on
    /// the branch with the lower `z` (platform below the elbows).
    ///
    /// The point `x` lies on three spheres, centres `j'_i` and radii
    /// `l2,i`. With `a = j'_2 - j'_1`, `b = j'_3 - j'_1`, `n = a x b` and
    /// `y = x - j'_1`, subtracting the first sphere from the others gives
    /// `2 a.y = |a|^2 + l2,1^2 - l2,2^2` and `2 b.y = |b|^2 + l2,1^2 -
    /// l2,3^2`, so `y = alpha a + beta b + t n` with `(alpha, beta)` from
    /// the 2x2 Gram system (determinant `|n|^2`) and `t^2 |n|^2 = l2,1^2 -
    /// |alpha a + beta b|^2`. Singular where `|n|^2 n_z^2` vanishes
    /// (relative to the eighth power of the largest `l1,i + r_i`).
    pub fn forward_kinematics<T: Real>(&self, th: [T; 3]) -> Result<[T; 3], Error> {
        if !all_finite(&th) {
            return Err(Error::InvalidInput);
        }
        let j: [V3<T>; 3] = core::array::from_fn(|i| self.elbow(i, th[i]));
        let (a, b) = (j[1] - j[0], j[2] - j[0]);
        let n = a.cross(b);
        let gram = n.norm2();
        // Singular when the elbows are collinear (n = 0), and when their
        // plane is vertical (n_z = 0): the two solutions are then level,
        // and neither is the lower one.
        let reach = self.arms.iter().map(|a| a.l1 + a.r_f - a.r_e).fold(0.0, f64::max);
        let scale4 = T::from_f64(reach * reach * reach * reach);
        if !(gram * n.z * n.z > singular_tol::<T>() * scale4 * scale4) {
            return Err(Error::Singular);
        }
        let l2sq = self.arms.map(|a| T::from_f64(a.l2 * a.l2));
        let (aa, bb, ab) = (a.norm2(), b.norm2(), a.dot(b));
        let half = T::from_f64(0.5);
        let ua = half * (aa + l2sq[0] - l2sq[1]);
        let ub = half * (bb + l2sq[0] - l2sq[2]);
        let alpha = (ua * bb - ub * ab) / gram;
        let beta = (ub * aa - ua * ab) / gram;
        let y0 = a.scale(alpha) + b.scale(beta);
        let h2 = l2sq[0] - y0.norm2();
        if !(h2 >= T::zero()) {
            return Err(Error::Unreachable { arm: None });
        }
        let t = (h2 / gram).sqrt();
        let t = if n.z > T::zero() { -t } else { t };
        Ok((j[0] + y0 + n.scale(t)).to_array())
    }
}

/// The rules of one arm (`k` is its number, 1 to 3).
fn check_arm(k: u8, a: &Arm) -> Result<(), GeometryError> {
    let err = |quantity, problem| Err(GeometryError { arm: k, quantity, problem });
    let all = [
        (ArmQuantity::Alpha, a.alpha),
        (ArmQuantity::Rf, a.r_f),
        (ArmQuantity::Re, a.r_e),
        (ArmQuantity::L1, a.l1),
        (ArmQuantity::L2, a.l2),
        (ArmQuantity::Th0, a.th0),
    ];
    if let Some((q, _)) = all.iter().find(|(_, v)| !v.is_finite()) {
        return err(*q, GeometryProblem::NotFinite);
    }
    let lengths = &all[1..5];
    if let Some((q, _)) = lengths.iter().find(|(_, v)| !(PARAM_MIN_POSITIVE..=PARAM_MAX).contains(v)) {
        return err(*q, GeometryProblem::OutOfRange);
    }
    if a.r_e >= a.r_f {
        return err(ArmQuantity::Re, GeometryProblem::NotBelowRf);
    }
    if Real::abs(a.alpha) > TAU {
        return err(ArmQuantity::Alpha, GeometryProblem::AngleTooLarge);
    }
    if Real::abs(a.th0) > PI {
        return err(ArmQuantity::Th0, GeometryProblem::AngleTooLarge);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{forward_kinematics, inverse_kinematics};

    /// A D3-1200 as a calibration might find it: every arm a few
    /// millimetres and tenths of a degree off, and encoder offsets.
    fn calibrated() -> Geometry {
        let d = Params::d3_1200();
        let deg = PI / 180.0;
        let arm = |i: usize, da: f64, dr: f64, dl1: f64, dl2: f64, th0: f64| Arm {
            alpha: 120.0 * deg * i as f64 + da * deg,
            r_f: d.r_f + dr,
            r_e: d.r_e - 0.5 * dr,
            l1: d.l1 + dl1,
            l2: d.l2 + dl2,
            th0,
        };
        Geometry::new([
            arm(0, 0.3, 0.002, -0.001, 0.003, 0.012),
            arm(1, -0.4, -0.001, 0.002, -0.002, -0.007),
            arm(2, 0.2, 0.003, 0.0015, 0.001, 0.02),
        ])
        .unwrap()
    }

    /// Platform positions over the D3-1200's working volume.
    fn poses() -> impl Iterator<Item = [f64; 3]> {
        (0..125).map(|k| {
            let (a, b, c) = ((k % 5) as f64, ((k / 5) % 5) as f64, (k / 25) as f64);
            [-0.3 + 0.15 * a, -0.3 + 0.15 * b, -1.1 + 0.1 * c]
        })
    }

    #[test]
    fn the_symmetric_geometry_gives_the_kinematics_of_section_1() {
        let p = Params::d3_1200();
        let g = Geometry::symmetric(&p).unwrap();
        for x in poses() {
            let (th, same) = (g.inverse_kinematics(x), inverse_kinematics(&p, x));
            assert_eq!(th, same, "{x:?}");
            let Ok(th) = th else { continue };
            let (back, same) = (g.forward_kinematics(th).unwrap(), forward_kinematics(&p, th).unwrap());
            for k in 0..3 {
                assert!((back[k] - same[k]).abs() <= 1e-12, "{x:?}: {back:?} against {same:?}");
            }
        }
    }

    #[test]
    fn calibrated_arms_round_trip_within_1e_12() {
        let g = calibrated();
        let mut reached = 0;
        for x in poses() {
            let Ok(th) = g.inverse_kinematics(x) else { continue };
            reached += 1;
            let f = g.constraint_residuals(x, th);
            assert!(f.iter().all(|f| f.abs() < 1e-12), "{x:?}: residuals {f:?}");
            let back = g.forward_kinematics(th).unwrap();
            assert!((0..3).all(|k| (back[k] - x[k]).abs() <= 1e-12), "{x:?}: back at {back:?}");
            // Through the encoders: readings, then angles again.
            let again = g.angles(g.readings(th));
            assert!((0..3).all(|k| (again[k] - th[k]).abs() <= 1e-15));
        }
        assert!(reached >= 100, "only {reached} of 125 poses reached");
    }

    #[test]
    fn the_rate_maps_agree_with_the_symmetric_ones_and_invert_each_other() {
        let p = Params::d3_1200();
        let sym = Geometry::symmetric(&p).unwrap();
        let g = calibrated();
        let mut compared = 0;
        for (k, x) in poses().enumerate().filter(|(k, _)| k % 7 == 0) {
            let f = k as f64;
            let cs = CartesianState { x, xd: [0.3 - 0.01 * f, 0.2, -0.4], xdd: [1.0, -2.0 + 0.02 * f, 0.5] };
            let (a, b) = (sym.cartesian_to_mixed(&cs), crate::kinematics::cartesian_to_mixed(&p, &cs));
            let (Ok(a), Ok(b)) = (a, b) else { continue };
            compared += 1;
            for v in 0..3 {
                assert!((a.thd[v] - b.thd[v]).abs() <= 1e-12 * (1.0 + b.thd[v].abs()), "{x:?}");
                assert!((a.thdd[v] - b.thdd[v]).abs() <= 1e-12 * (1.0 + b.thdd[v].abs()), "{x:?}");
            }
            // Calibrated: Cartesian to joint and back gives the Cartesian state.
            let m = g.cartesian_to_mixed(&cs).unwrap();
            let back = g.joint_to_mixed(&JointState { th: m.th, thd: m.thd, thdd: m.thdd }).unwrap();
            for v in 0..3 {
                assert!((back.x[v] - x[v]).abs() <= 1e-12, "{x:?}");
                assert!((back.xd[v] - cs.xd[v]).abs() <= 1e-10, "{x:?}: {:?}", back.xd);
                assert!((back.xdd[v] - cs.xdd[v]).abs() <= 1e-9, "{x:?}: {:?}", back.xdd);
            }
        }
        assert!(compared >= 12, "only {compared} of 18 states compared");
    }

    #[test]
    fn calibration_moves_the_angles_as_much_as_it_should() {
        // The offsets alone shift the readings by exactly th0; the geometry
        // moves the angles by a few milliradians, not by nothing.
        let (g, p) = (calibrated(), Params::d3_1200());
        let x = [0.05, -0.1, -0.9];
        let (th, th_sym) = (g.inverse_kinematics(x).unwrap(), inverse_kinematics(&p, x).unwrap());
        for i in 0..3 {
            let d = (th[i] - th_sym[i]).abs();
            assert!(d > 1e-4 && d < 0.05, "arm {}: {d}", i + 1);
            assert_eq!(g.readings(th)[i], th[i] - g.arms()[i].th0);
        }
    }

    #[test]
    fn out_of_reach_and_non_finite_inputs_are_errors() {
        let g = calibrated();
        assert_eq!(g.inverse_kinematics([0.0, 0.0, -2.0]), Err(Error::Unreachable { arm: Some(1) }));
        assert_eq!(g.inverse_kinematics([f64::NAN, 0.0, -0.9]), Err(Error::InvalidInput));
        assert_eq!(g.forward_kinematics([f64::INFINITY, 0.0, 0.0]), Err(Error::InvalidInput));
        // Rods shorter than the elbows' circumradius (0.525 m with the arms
        // level) cannot meet.
        let short = Geometry::new(g.arms().map(|a| Arm { l2: 0.3, ..a })).unwrap();
        assert_eq!(short.forward_kinematics([0.0; 3]), Err(Error::Unreachable { arm: None }));
    }

    #[test]
    fn invalid_arms_are_refused_with_a_message_that_names_them() {
        let good = *calibrated().arms();
        let with = |k: usize, f: &dyn Fn(&mut Arm)| {
            let mut arms = good;
            f(&mut arms[k]);
            Geometry::new(arms).unwrap_err().to_string()
        };
        assert_eq!(with(1, &|a| a.l2 = f64::NAN), "arm 2: l2 must be a finite number");
        let bad = Params { r_e: 0.3, ..Params::d3_1200() };
        assert_eq!(Geometry::symmetric(&bad).unwrap_err().to_string(), "arm 1: r_e must be smaller than r_f");
        assert_eq!(with(0, &|a| a.l1 = 0.0), "arm 1: l1 must lie within 1e-6 and 1e6 m");
        assert_eq!(with(2, &|a| a.r_e = a.r_f), "arm 3: r_e must be smaller than r_f");
        assert_eq!(
            with(2, &|a| a.alpha = 240.0),
            "arm 3: alpha must lie within one turn, -2 pi to 2 pi rad (degrees?)"
        );
        assert_eq!(with(0, &|a| a.th0 = 5.0), "arm 1: th0 must lie within half a turn, -pi to pi rad (degrees?)");
        assert_eq!(with(2, &|a| a.alpha = good[0].alpha - 0.01), "arm 3: alpha lies within one degree of arm 1's");
        // Nearly a turn apart is nearly the same azimuth too.
        assert_eq!(
            with(2, &|a| a.alpha = good[0].alpha + TAU - 0.01),
            "arm 3: alpha lies within one degree of arm 1's"
        );
    }
}
