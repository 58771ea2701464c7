//! The errors a model evaluation can return.

use crate::params::ParamError;
use core::fmt;

/// Why a torque, a pose or a rate could not be computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Error {
    /// The parameter set violates a condition of docs/model.md section 2.
    Params(ParamError),
    /// An input value is NaN, infinite or beyond
    /// [`crate::real::INPUT_BOUND`] (1e9 in SI units, in the generated code
    /// and the hand-derived runtime alike), or the result overflowed.
    InvalidInput,
    /// A mixed-form state whose position and joint angles do not satisfy the
    /// constraint of this arm (`|x - j'_i| != l2` beyond rounding).
    Inconsistent {
        /// The arm, 1 to 3.
        arm: u8,
        /// The arm's constraint residual `F_i = |x - j'_i|^2 - l2^2`, in m^2
        /// (docs/model.md's scale; relative to `l2^2` it is what the consistency
        /// tolerance bounds).
        residual: f64,
    },
    /// The pose cannot be reached. `arm` names the arm whose link cannot reach
    /// the platform (inverse kinematics); `None` means the three passive links
    /// cannot meet (forward kinematics).
    Unreachable {
        /// The arm, 1 to 3, when one arm is to blame.
        arm: Option<u8>,
    },
    /// A singular configuration: the constraint Jacobian cannot be inverted
    /// (the passive links are coplanar, or an arm is fully stretched or
    /// folded), or, in M_fp, a passive link is perpendicular to its arm's
    /// plane, where that model's passive angles are undefined.
    Singular,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Params(e) => write!(f, "invalid parameters: {e}"),
            Error::InvalidInput => {
                write!(f, "invalid input: a value is NaN, infinite or beyond 1e9, or the result overflows")
            }
            Error::Inconsistent { arm, residual } => write!(
                f,
                "inconsistent state: the position and the angle of arm {arm} violate the constraint \
                 |x - j'|^2 = l2^2 by {residual:e} m^2"
            ),
            Error::Unreachable { arm: Some(arm) } => {
                write!(f, "unreachable pose: arm {arm} cannot reach the platform")
            }
            Error::Unreachable { arm: None } => {
                write!(f, "unreachable pose: the three passive links cannot meet at one platform position")
            }
            Error::Singular => write!(
                f,
                "singular configuration: the constraint Jacobian cannot be inverted, or (M_fp) a passive link \
                 is perpendicular to its arm's plane"
            ),
        }
    }
}

impl From<ParamError> for Error {
    fn from(e: ParamError) -> Self {
        Error::Params(e)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}
