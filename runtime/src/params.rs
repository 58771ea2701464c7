//! Robot parameters (docs/model.md section 2) and their validation.

use core::fmt;

/// The geometric and inertial parameters of a delta robot, in SI units.
///
/// Field names follow docs/model.md section 2; the inertias `I1`, `I2`, `I3` are
/// spelled `i1`, `i2`, `i3` here (Rust field style) and `I1`, `I2`, `I3` in
/// parameter files and error messages.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Radius of the motor circle (m).
    pub r_f: f64,
    /// Radius of the platform attachment circle (m).
    pub r_e: f64,
    /// Active (proximal) link length (m).
    pub l1: f64,
    /// Passive (distal) link length (m).
    pub l2: f64,
    /// Motor axis to the centre of mass of the active link (m).
    pub a1: f64,
    /// Elbow to the centre of mass of the passive link (m).
    pub a2: f64,
    /// Platform mass, a point mass at the end effector (kg).
    pub m0: f64,
    /// Active link mass (kg).
    pub m1: f64,
    /// Passive link mass, both parallel rods together (kg).
    pub m2: f64,
    /// Active link inertia about its centre of mass, axis parallel to the motor axis (kg m^2).
    pub i1: f64,
    /// Passive link inertia about its centre of mass, perpendicular to the link (kg m^2).
    pub i2: f64,
    /// Motor rotor inertia (kg m^2).
    pub i3: f64,
    /// Gear reduction ratio (dimensionless).
    pub kr: f64,
    /// Payload, added to the platform mass (kg).
    pub m_p: f64,
    /// Gravity (m/s^2), acting along -Z.
    pub g: f64,
    /// Viscous friction of joint 1 (N m s/rad): `tau_1 += fv1 thd_1`.
    pub fv1: f64,
    /// Viscous friction of joint 2 (N m s/rad).
    pub fv2: f64,
    /// Viscous friction of joint 3 (N m s/rad).
    pub fv3: f64,
    /// Coulomb friction of joint 1 (N m): `tau_1 += fc1 sign(thd_1)`, with
    /// `sign(0) = 0` (no friction torque at rest).
    pub fc1: f64,
    /// Coulomb friction of joint 2 (N m).
    pub fc2: f64,
    /// Coulomb friction of joint 3 (N m).
    pub fc3: f64,
}

/// One violated condition on a parameter set: which field, and what is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamError {
    /// The field, spelled as in docs/model.md (`r_f`, `I2`, ...).
    pub field: &'static str,
    /// The condition it violates.
    pub problem: ParamProblem,
}

/// The largest magnitude a parameter may have, in SI units. Beyond it the
/// products the models form from parameters (up to their fourth powers)
/// could overflow, and a controller would compute with infinities.
pub const PARAM_MAX: f64 = 1.0e6;

/// The smallest value a parameter that must be positive (a length, a mass,
/// the gear ratio) may have, in SI units: the models divide by some of
/// them.
pub const PARAM_MIN_POSITIVE: f64 = 1.0e-6;

/// The kinds of parameter violation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamProblem {
    /// NaN or infinite.
    NotFinite,
    /// Must be strictly positive.
    NotPositive,
    /// Beyond [`PARAM_MAX`] in magnitude, or a positive parameter below
    /// [`PARAM_MIN_POSITIVE`].
    OutOfRange,
    /// Must be zero or positive.
    Negative,
    /// `r_e` must be smaller than `r_f` (the shrunk radius `r_f - r_e` is positive).
    NotBelowRf,
    /// A centre of mass must lie on its link: `a1 <= l1`, `a2 <= l2`.
    BeyondLink,
    /// Generated code with folded parameters was given a parameter set that
    /// differs from the one folded into it.
    NotFolded,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.problem {
            ParamProblem::NotFinite => "must be a finite number",
            ParamProblem::NotPositive => "must be greater than zero",
            ParamProblem::OutOfRange => "must lie within 1e-6 (for a length, mass or gear ratio) and 1e6 (SI units)",
            ParamProblem::Negative => "must not be negative",
            ParamProblem::NotBelowRf => "must be smaller than r_f",
            ParamProblem::NotFolded => {
                "differs from the value folded into the generated code (generate it again for this robot)"
            }
            ParamProblem::BeyondLink => {
                if self.field == "a1" {
                    "must not exceed l1 (the centre of mass lies on the active link)"
                } else {
                    "must not exceed l2 (the centre of mass lies on the passive link)"
                }
            }
        };
        write!(f, "parameter {} {}", self.field, what)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ParamError {}

impl Params {
    /// The SIPRO D3-1200 of the paper's Table 1, with docs/model.md's defaults
    /// (`I2 = m2 l2^2 / 12`, `I3 = 0`, `kr = 1`, no payload, `g = 9.81`).
    pub fn d3_1200() -> Self {
        let (m2, l2) = (0.39, 0.9);
        Params {
            r_f: 0.25,
            r_e: 0.1,
            l1: 0.375,
            l2,
            a1: 0.122,
            a2: 0.45,
            m0: 0.94,
            m1: 1.40,
            m2,
            i1: 0.035,
            i2: Self::rod_inertia(m2, l2),
            i3: 0.0,
            kr: 1.0,
            m_p: 0.0,
            g: 9.81,
            fv1: 0.0,
            fv2: 0.0,
            fv3: 0.0,
            fc1: 0.0,
            fc2: 0.0,
            fc3: 0.0,
        }
    }

    /// Inertia of a homogeneous thin rod about its centre, `m l^2 / 12`: the
    /// default for `I2`.
    pub fn rod_inertia(m2: f64, l2: f64) -> f64 {
        m2 * l2 * l2 / 12.0
    }

    /// The fields in docs/model.md order, with their docs/model.md names.
    pub fn fields(&self) -> [(&'static str, f64); 21] {
        [
            ("r_f", self.r_f),
            ("r_e", self.r_e),
            ("l1", self.l1),
            ("l2", self.l2),
            ("a1", self.a1),
            ("a2", self.a2),
            ("m0", self.m0),
            ("m1", self.m1),
            ("m2", self.m2),
            ("I1", self.i1),
            ("I2", self.i2),
            ("I3", self.i3),
            ("kr", self.kr),
            ("m_p", self.m_p),
            ("g", self.g),
            ("fv1", self.fv1),
            ("fv2", self.fv2),
            ("fv3", self.fv3),
            ("fc1", self.fc1),
            ("fc2", self.fc2),
            ("fc3", self.fc3),
        ]
    }

    /// The parameters with the values `v` in the order of [`Params::fields`].
    pub fn from_values(v: [f64; 21]) -> Self {
        let [r_f, r_e, l1, l2, a1, a2, m0, m1, m2, i1, i2, i3, kr, m_p, g, fv1, fv2, fv3, fc1, fc2, fc3] = v;
        Params { r_f, r_e, l1, l2, a1, a2, m0, m1, m2, i1, i2, i3, kr, m_p, g, fv1, fv2, fv3, fc1, fc2, fc3 }
    }

    /// Checks every condition of docs/model.md section 2 and returns the first
    /// violation, naming the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        let err = |field, problem| Err(ParamError { field, problem });
        for (field, v) in self.fields() {
            if !v.is_finite() {
                return err(field, ParamProblem::NotFinite);
            }
        }
        for (field, v) in self.fields() {
            if v.abs() > PARAM_MAX {
                return err(field, ParamProblem::OutOfRange);
            }
        }
        for (field, v) in [
            ("r_f", self.r_f),
            ("l1", self.l1),
            ("l2", self.l2),
            ("m0", self.m0),
            ("m1", self.m1),
            ("m2", self.m2),
            ("kr", self.kr),
        ] {
            if v <= 0.0 {
                return err(field, ParamProblem::NotPositive);
            }
            if v < PARAM_MIN_POSITIVE {
                return err(field, ParamProblem::OutOfRange);
            }
        }
        // The last six fields are the friction, none negative either.
        for (field, v) in [
            ("r_e", self.r_e),
            ("a1", self.a1),
            ("a2", self.a2),
            ("I1", self.i1),
            ("I2", self.i2),
            ("I3", self.i3),
            ("m_p", self.m_p),
            ("g", self.g),
        ]
        .into_iter()
        .chain(self.fields().into_iter().skip(15))
        {
            if v < 0.0 {
                return err(field, ParamProblem::Negative);
            }
        }
        if self.r_e >= self.r_f {
            return err("r_e", ParamProblem::NotBelowRf);
        }
        if self.a1 > self.l1 {
            return err("a1", ParamProblem::BeyondLink);
        }
        if self.a2 > self.l2 {
            return err("a2", ParamProblem::BeyondLink);
        }
        Ok(())
    }

    /// The shrunk radius `r = r_f - r_e` (docs/model.md section 1).
    pub fn r(&self) -> f64 {
        self.r_f - self.r_e
    }

    /// Viscous friction coefficients `[fv1, fv2, fv3]`.
    pub fn fv(&self) -> [f64; 3] {
        [self.fv1, self.fv2, self.fv3]
    }

    /// Coulomb friction torques `[fc1, fc2, fc3]`.
    pub fn fc(&self) -> [f64; 3] {
        [self.fc1, self.fc2, self.fc3]
    }

    /// The parameters with friction `fv` (viscous) and `fc` (Coulomb) per joint.
    pub fn with_friction(self, fv: [f64; 3], fc: [f64; 3]) -> Self {
        let ([fv1, fv2, fv3], [fc1, fc2, fc3]) = (fv, fc);
        Params { fv1, fv2, fv3, fc1, fc2, fc3, ..self }
    }

    /// Platform mass including the payload, `m0 + m_p`.
    pub fn platform_mass(&self) -> f64 {
        self.m0 + self.m_p
    }
}

impl Default for Params {
    fn default() -> Self {
        Self::d3_1200()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d3_1200_is_valid_and_has_rod_inertia() {
        let p = Params::d3_1200();
        assert_eq!(p.validate(), Ok(()));
        assert!((p.i2 - 0.026325).abs() < 1e-15);
    }

    #[test]
    fn each_violation_names_its_field() {
        let base = Params::d3_1200();
        type Case = (fn(&mut Params), &'static str, ParamProblem);
        let cases: [Case; 9] = [
            (|p| p.l1 = f64::NAN, "l1", ParamProblem::NotFinite),
            (|p| p.g = f64::INFINITY, "g", ParamProblem::NotFinite),
            (|p| p.l2 = 0.0, "l2", ParamProblem::NotPositive),
            (|p| p.m1 = -1.0, "m1", ParamProblem::NotPositive),
            (|p| p.i2 = -0.1, "I2", ParamProblem::Negative),
            (|p| p.m_p = -0.1, "m_p", ParamProblem::Negative),
            (|p| p.r_e = 0.3, "r_e", ParamProblem::NotBelowRf),
            (|p| p.a1 = 0.5, "a1", ParamProblem::BeyondLink),
            (|p| p.kr = 0.0, "kr", ParamProblem::NotPositive),
        ];
        for (mutate, field, problem) in cases {
            let mut p = base;
            mutate(&mut p);
            assert_eq!(p.validate(), Err(ParamError { field, problem }));
        }
        let msg = ParamError { field: "r_e", problem: ParamProblem::NotBelowRf }.to_string();
        assert_eq!(msg, "parameter r_e must be smaller than r_f");
    }
}
