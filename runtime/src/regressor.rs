//! The standard parameters: the products of inertial parameters in which the
//! torques of every model are linear once the geometry (`r_f`, `r_e`, `l1`,
//! `l2`) and `g` are fixed, and the joint friction.
//!
//! ```text
//! tau = Y(q, qd, qdd) phi,    phi = STANDARD[k].value(params), k = 0..17
//! ```
//!
//! `Y` is 3 x 17, row-major (`Y[17 i + k]` multiplies `phi_k` in `tau_i`).
//! The generated entry points `regressor_joint` and `regressor_mixed`
//! compute it. The layout is the same for every model: a column a model
//! does not depend on is zero (M_s has no `I1`, M_fp no `I2`), and some
//! columns repeat others (`m0` and `m_p` always). Which combinations the
//! torques can identify, the base parameters, is found numerically from `Y`
//! (`delta identify`, `delta base-params`).
//!
//! ```
//! use delta_runtime::regressor::{standard_values, STANDARD};
//! use delta_runtime::Params;
//! let phi = standard_values(&Params::d3_1200());
//! assert_eq!(STANDARD[3].name, "m1 a1");
//! assert!((phi[3] - 1.40 * 0.122).abs() < 1e-15);
//! ```

use crate::error::Error;
use crate::params::{Param, Params};
use crate::real::Real;
use crate::state::{JointState, MixedState};

/// The regressor of the torques in the standard parameters, implemented by
/// the generated models (`delta-generated`): `tau = Y phi` with `Y`
/// row-major 3 x 17 ([`STANDARD`] gives the columns), with the checks and
/// errors of the inverse-dynamics entry point of the same form.
pub trait Regressor<T: Real> {
    /// `Y` for a joint-space state (through forward kinematics).
    fn regressor_joint(&self, s: &JointState<T>) -> Result<[T; 3 * COLUMNS], Error>;
    /// `Y` for a mixed-form state.
    fn regressor_mixed(&self, s: &MixedState<T>) -> Result<[T; 3 * COLUMNS], Error>;
}

/// Number of standard parameters (columns of the regressor).
pub const COLUMNS: usize = 17;

/// One standard parameter: a product `factor * lever^power` of physical
/// parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StandardParam {
    /// How it is written: `m1 a1^2`, `I3 kr^2`, `fv2`.
    pub name: &'static str,
    /// The parameter the product is linear in (a mass, an inertia, a friction coefficient).
    pub factor: Param,
    /// The lever or gear ratio it is multiplied by, and its power (`None`: the factor alone).
    pub lever: Option<(Param, u32)>,
}

const fn sp(name: &'static str, factor: Param, lever: Option<(Param, u32)>) -> StandardParam {
    StandardParam { name, factor, lever }
}

/// The standard parameters, in the regressor's column order.
pub const STANDARD: [StandardParam; COLUMNS] = [
    sp("m0", Param::M0, None),
    sp("m_p", Param::Mp, None),
    sp("m1", Param::M1, None),
    sp("m1 a1", Param::M1, Some((Param::A1, 1))),
    sp("m1 a1^2", Param::M1, Some((Param::A1, 2))),
    sp("I1", Param::I1, None),
    sp("I3 kr^2", Param::I3, Some((Param::Kr, 2))),
    sp("m2", Param::M2, None),
    sp("m2 a2", Param::M2, Some((Param::A2, 1))),
    sp("m2 a2^2", Param::M2, Some((Param::A2, 2))),
    sp("I2", Param::I2, None),
    sp("fv1", Param::Fv1, None),
    sp("fv2", Param::Fv2, None),
    sp("fv3", Param::Fv3, None),
    sp("fc1", Param::Fc1, None),
    sp("fc2", Param::Fc2, None),
    sp("fc3", Param::Fc3, None),
];

/// The parameters a lever stands for: set to zero when a column is read off
/// the torques (they only multiply the factors).
pub const LEVERS: [Param; 3] = [Param::A1, Param::A2, Param::Kr];

impl StandardParam {
    /// Its value for the parameters `p`.
    pub fn value(&self, p: &Params) -> f64 {
        let factor = p.get(self.factor);
        match self.lever {
            None => factor,
            Some((lever, power)) => {
                let l = p.get(lever);
                (0..power).fold(factor, |acc, _| acc * l)
            }
        }
    }
}

/// The standard parameters' values for `p`, in column order.
pub fn standard_values(p: &Params) -> [f64; COLUMNS] {
    STANDARD.map(|s| s.value(p))
}

/// `Y phi`: the torques a regressor row-block `y` (row-major, 3 x 17)
/// predicts for standard parameter values `phi`.
pub fn predict(y: &[f64; 3 * COLUMNS], phi: &[f64; COLUMNS]) -> [f64; 3] {
    core::array::from_fn(|i| (0..COLUMNS).map(|k| y[COLUMNS * i + k] * phi[k]).sum())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_lever_is_a_lever_and_values_multiply_out() {
        let p = Params { kr: 3.0, i3: 0.01, ..Params::d3_1200() }.with_friction([0.1, 0.2, 0.3], [1.0, 2.0, 3.0]);
        for s in STANDARD {
            assert!(!LEVERS.contains(&s.factor), "{}", s.name);
            if let Some((lever, _)) = s.lever {
                assert!(LEVERS.contains(&lever), "{}", s.name);
            }
        }
        let phi = standard_values(&p);
        assert!((phi[6] - 0.09).abs() < 1e-15);
        assert!((phi[9] - 0.39 * 0.45 * 0.45).abs() < 1e-15);
        assert_eq!(phi[16], 3.0);
    }
}
