//! The three forms in which a controller hands a state to a model (docs/model.md section 6).

use crate::real::{all_bounded, all_finite, Real};

/// The input bound, defined beside the check that applies it.
pub use crate::real::INPUT_BOUND;

/// The paper's form: platform position, velocity, acceleration, and the joint
/// angles, rates and accelerations, all consistent with the constraints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MixedState<T> {
    /// End-effector position (m).
    pub x: [T; 3],
    /// End-effector velocity (m/s).
    pub xd: [T; 3],
    /// End-effector acceleration (m/s^2).
    pub xdd: [T; 3],
    /// Joint angles below the horizontal (rad).
    pub th: [T; 3],
    /// Joint rates (rad/s).
    pub thd: [T; 3],
    /// Joint accelerations (rad/s^2).
    pub thdd: [T; 3],
}

/// Joint space: angles, rates and accelerations of the three motors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState<T> {
    /// Joint angles below the horizontal (rad).
    pub th: [T; 3],
    /// Joint rates (rad/s).
    pub thd: [T; 3],
    /// Joint accelerations (rad/s^2).
    pub thdd: [T; 3],
}

/// Cartesian space: platform position, velocity and acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianState<T> {
    /// End-effector position (m).
    pub x: [T; 3],
    /// End-effector velocity (m/s).
    pub xd: [T; 3],
    /// End-effector acceleration (m/s^2).
    pub xdd: [T; 3],
}

impl<T: Real> MixedState<T> {
    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        [self.x, self.xd, self.xdd, self.th, self.thd, self.thdd].iter().all(|v| all_finite(v))
    }
    /// Whether every value is a number of magnitude at most [`INPUT_BOUND`].
    pub fn is_bounded(&self) -> bool {
        [self.x, self.xd, self.xdd, self.th, self.thd, self.thdd].iter().all(|v| all_bounded(v))
    }
    /// The joint part.
    pub fn joint(&self) -> JointState<T> {
        JointState { th: self.th, thd: self.thd, thdd: self.thdd }
    }
    /// The Cartesian part.
    pub fn cartesian(&self) -> CartesianState<T> {
        CartesianState { x: self.x, xd: self.xd, xdd: self.xdd }
    }
}

impl<T: Real> JointState<T> {
    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        [self.th, self.thd, self.thdd].iter().all(|v| all_finite(v))
    }
    /// Whether every value is a number of magnitude at most [`INPUT_BOUND`].
    pub fn is_bounded(&self) -> bool {
        [self.th, self.thd, self.thdd].iter().all(|v| all_bounded(v))
    }
}

impl<T: Real> CartesianState<T> {
    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        [self.x, self.xd, self.xdd].iter().all(|v| all_finite(v))
    }
    /// Whether every value is a number of magnitude at most [`INPUT_BOUND`].
    pub fn is_bounded(&self) -> bool {
        [self.x, self.xd, self.xdd].iter().all(|v| all_bounded(v))
    }
}
