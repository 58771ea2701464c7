//! Robot parameters (docs/model.md section 2) and their validation.

use core::fmt;

/// Writes the parameter table out as everything that needs it: the
/// [`Params`] struct, the typed identifiers [`Param`], and [`PARAMS`] (name,
/// field, unit, rule and parameter-file default of each). Every other list of
/// parameters (validation, the parameter files, the generator's C and
/// Structured Text structs, the test robots' fields) is derived from these.
macro_rules! params {
    ($(
        $(#[doc = $doc:literal])+
        $id:ident $field:ident $name:literal, $unit:literal, $rule:ident, $default:expr;
    )+) => {
        /// The geometric and inertial parameters of a delta robot, in SI units.
        ///
        /// Field names follow docs/model.md section 2; the inertias `I1`, `I2`,
        /// `I3` are spelled `i1`, `i2`, `i3` here (Rust field style) and `I1`,
        /// `I2`, `I3` in parameter files and error messages. [`PARAMS`] is the
        /// table they come from.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params {
            $( $(#[doc = $doc])+ pub $field: f64, )+
        }

        /// A parameter by name, typed: a parameter that does not exist is a
        /// compile error, not a string that fails at run time.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Param {
            $( $(#[doc = $doc])+ $id, )+
        }

        /// The number of parameters.
        pub const PARAM_COUNT: usize = [$(stringify!($field)),+].len();

        /// The parameters in docs/model.md order: the order of `delta_params`
        /// in C and Structured Text, of parameter slices everywhere, and of
        /// [`Params::fields`].
        pub const PARAMS: [ParamSpec; PARAM_COUNT] = [$(
            ParamSpec {
                id: Param::$id,
                name: $name,
                field: stringify!($field),
                unit: $unit,
                rule: Rule::$rule,
                default: $default,
                doc: concat!($($doc),+),
            },
        )+];

        impl Param {
            /// Every parameter, in [`PARAMS`] order.
            pub const ALL: [Param; PARAM_COUNT] = [$(Param::$id),+];
        }

        impl Params {
            /// The value of parameter `p`.
            pub const fn get(&self, p: Param) -> f64 {
                match p { $( Param::$id => self.$field, )+ }
            }

            /// Sets parameter `p` to `v`.
            pub fn set(&mut self, p: Param, v: f64) {
                match p { $( Param::$id => self.$field = v, )+ }
            }

            /// The values in [`PARAMS`] order.
            pub const fn values(&self) -> [f64; PARAM_COUNT] {
                [$(self.$field),+]
            }

            /// The parameters with the values `v` in [`PARAMS`] order.
            pub const fn from_values(v: [f64; PARAM_COUNT]) -> Self {
                let [$($field),+] = v;
                Params { $($field),+ }
            }
        }
    };
}

params! {
    /// Radius of the motor circle (m).
    Rf r_f "r_f", "m", Positive, FileDefault::Required;
    /// Radius of the platform attachment circle (m).
    Re r_e "r_e", "m", NonNegative, FileDefault::Required;
    /// Active (proximal) link length (m).
    L1 l1 "l1", "m", Positive, FileDefault::Required;
    /// Passive (distal) link length (m).
    L2 l2 "l2", "m", Positive, FileDefault::Required;
    /// Motor axis to the centre of mass of the active link (m).
    A1 a1 "a1", "m", NonNegative, FileDefault::Required;
    /// Elbow to the centre of mass of the passive link (m).
    A2 a2 "a2", "m", NonNegative, FileDefault::Required;
    /// Platform mass, a point mass at the end effector (kg).
    M0 m0 "m0", "kg", Positive, FileDefault::Required;
    /// Active link mass (kg).
    M1 m1 "m1", "kg", Positive, FileDefault::Required;
    /// Passive link mass, both parallel rods together (kg).
    M2 m2 "m2", "kg", Positive, FileDefault::Required;
    /// Active link inertia about its centre of mass, axis parallel to the motor axis (kg m^2).
    I1 i1 "I1", "kg m^2", NonNegative, FileDefault::Required;
    /// Passive link inertia about its centre of mass, perpendicular to the link (kg m^2).
    I2 i2 "I2", "kg m^2", NonNegative, FileDefault::RodInertia;
    /// Motor rotor inertia (kg m^2).
    I3 i3 "I3", "kg m^2", NonNegative, FileDefault::Value(0.0);
    /// Gear reduction ratio (dimensionless).
    Kr kr "kr", "1", Positive, FileDefault::Value(1.0);
    /// Payload, added to the platform mass (kg).
    Mp m_p "m_p", "kg", NonNegative, FileDefault::Value(0.0);
    /// Gravity (m/s^2), acting along -Z.
    G g "g", "m/s^2", NonNegative, FileDefault::Value(9.81);
    /// Viscous friction of joint 1 (N m s/rad): `tau_1 += fv1 thd_1`.
    Fv1 fv1 "fv1", "N m s/rad", NonNegative, FileDefault::Joint("fv", 0);
    /// Viscous friction of joint 2 (N m s/rad).
    Fv2 fv2 "fv2", "N m s/rad", NonNegative, FileDefault::Joint("fv", 1);
    /// Viscous friction of joint 3 (N m s/rad).
    Fv3 fv3 "fv3", "N m s/rad", NonNegative, FileDefault::Joint("fv", 2);
    /// Coulomb friction of joint 1 (N m): `tau_1 += fc1 sign(thd_1)`, with
    /// `sign(0) = 0` (no friction torque at rest).
    Fc1 fc1 "fc1", "N m", NonNegative, FileDefault::Joint("fc", 0);
    /// Coulomb friction of joint 2 (N m).
    Fc2 fc2 "fc2", "N m", NonNegative, FileDefault::Joint("fc", 1);
    /// Coulomb friction of joint 3 (N m).
    Fc3 fc3 "fc3", "N m", NonNegative, FileDefault::Joint("fc", 2);
}

/// One row of the parameter table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// Its identifier.
    pub id: Param,
    /// The docs/model.md name, also the C and Structured Text field, the
    /// parameter file's key and the name error messages use (`r_f`, `I1`).
    pub name: &'static str,
    /// The field of [`Params`] (`r_f`, `i1`).
    pub field: &'static str,
    /// Its SI unit.
    pub unit: &'static str,
    /// What it must satisfy on its own.
    pub rule: Rule,
    /// Its value when a parameter file leaves it out.
    pub default: FileDefault,
    /// Its description (the field's documentation).
    pub doc: &'static str,
}

/// What a parameter must satisfy on its own (every parameter must also be
/// finite and at most [`PARAM_MAX`] in magnitude).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Strictly greater than zero (and at least [`PARAM_MIN_POSITIVE`]).
    Positive,
    /// Zero or greater.
    NonNegative,
}

/// A parameter's value when a parameter file does not give it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FileDefault {
    /// The file must give it.
    Required,
    /// This value.
    Value(f64),
    /// A thin homogeneous rod's, `m2 l2^2 / 12` ([`Params::rod_inertia`]).
    RodInertia,
    /// One joint's entry of the per-joint array the file writes under this
    /// key (`fv = [fv1, fv2, fv3]`); zero when the array is absent.
    Joint(&'static str, usize),
}

/// A condition between two parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    /// `first < second`.
    Below(Param, Param),
    /// `first <= second`.
    AtMost(Param, Param),
}

/// The conditions between parameters: the shrunk radius is positive, and the
/// centres of mass lie on their links.
pub const RELATIONS: [Relation; 3] = [
    Relation::Below(Param::Re, Param::Rf),
    Relation::AtMost(Param::A1, Param::L1),
    Relation::AtMost(Param::A2, Param::L2),
];

impl Param {
    /// The viscous friction of each joint.
    pub const FV: [Param; 3] = [Param::Fv1, Param::Fv2, Param::Fv3];

    /// The Coulomb friction of each joint.
    pub const FC: [Param; 3] = [Param::Fc1, Param::Fc2, Param::Fc3];

    /// Its row of [`PARAMS`].
    pub const fn spec(self) -> &'static ParamSpec {
        &PARAMS[self as usize]
    }

    /// Its docs/model.md name (`r_f`, `I1`).
    pub const fn name(self) -> &'static str {
        self.spec().name
    }

    /// Its position in [`PARAMS`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The parameter called `name` (docs/model.md spelling), if there is one.
    pub fn from_name(name: &str) -> Option<Param> {
        PARAMS.iter().find(|p| p.name == name).map(|p| p.id)
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One violated condition on a parameter set: which field, and what is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamError {
    /// The parameter (shown as its docs/model.md name, `r_f`, `I2`, ...).
    pub param: Param,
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
                if self.param == Param::A1 {
                    "must not exceed l1 (the centre of mass lies on the active link)"
                } else {
                    "must not exceed l2 (the centre of mass lies on the passive link)"
                }
            }
        };
        write!(f, "parameter {} {}", self.param, what)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ParamError {}

impl Params {
    /// The SIPRO D3-1200 of the paper's Table 1, with docs/model.md's defaults
    /// (`I2 = m2 l2^2 / 12`, `I3 = 0`, `kr = 1`, no payload, `g = 9.81`).
    pub const fn d3_1200() -> Self {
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
    pub const fn rod_inertia(m2: f64, l2: f64) -> f64 {
        m2 * l2 * l2 / 12.0
    }

    /// The fields in docs/model.md order, with their docs/model.md names.
    pub fn fields(&self) -> [(&'static str, f64); PARAM_COUNT] {
        let v = self.values();
        core::array::from_fn(|k| (PARAMS[k].name, v[k]))
    }

    /// The value a parameter file that leaves `p` out gives it, from the
    /// values given for the others (`I2` from `m2` and `l2`); `None` for a
    /// parameter the file must give.
    pub fn file_default(&self, p: Param) -> Option<f64> {
        match p.spec().default {
            FileDefault::Required => None,
            FileDefault::Value(v) => Some(v),
            FileDefault::RodInertia => Some(Self::rod_inertia(self.m2, self.l2)),
            FileDefault::Joint(..) => Some(0.0),
        }
    }

    /// Checks every condition of docs/model.md section 2 ([`PARAMS`]' rules
    /// and [`RELATIONS`]) and returns the first violation, naming the
    /// parameter: first any not finite, then any too large, then each rule in
    /// table order, then the relations.
    pub fn validate(&self) -> Result<(), ParamError> {
        let err = |param, problem| Err(ParamError { param, problem });
        let v = self.values();
        if let Some(p) = Param::ALL.into_iter().find(|p| !v[p.index()].is_finite()) {
            return err(p, ParamProblem::NotFinite);
        }
        if let Some(p) = Param::ALL.into_iter().find(|p| v[p.index()].abs() > PARAM_MAX) {
            return err(p, ParamProblem::OutOfRange);
        }
        for spec in PARAMS.iter().filter(|s| s.rule == Rule::Positive) {
            let x = v[spec.id.index()];
            if x <= 0.0 {
                return err(spec.id, ParamProblem::NotPositive);
            }
            if x < PARAM_MIN_POSITIVE {
                return err(spec.id, ParamProblem::OutOfRange);
            }
        }
        for spec in PARAMS.iter().filter(|s| s.rule == Rule::NonNegative) {
            if v[spec.id.index()] < 0.0 {
                return err(spec.id, ParamProblem::Negative);
            }
        }
        for r in RELATIONS {
            match r {
                Relation::Below(a, b) if self.get(a) >= self.get(b) => return err(a, ParamProblem::NotBelowRf),
                Relation::AtMost(a, b) if self.get(a) > self.get(b) => return err(a, ParamProblem::BeyondLink),
                _ => {}
            }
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
        type Case = (fn(&mut Params), Param, ParamProblem);
        let cases: [Case; 9] = [
            (|p| p.l1 = f64::NAN, Param::L1, ParamProblem::NotFinite),
            (|p| p.g = f64::INFINITY, Param::G, ParamProblem::NotFinite),
            (|p| p.l2 = 0.0, Param::L2, ParamProblem::NotPositive),
            (|p| p.m1 = -1.0, Param::M1, ParamProblem::NotPositive),
            (|p| p.i2 = -0.1, Param::I2, ParamProblem::Negative),
            (|p| p.m_p = -0.1, Param::Mp, ParamProblem::Negative),
            (|p| p.r_e = 0.3, Param::Re, ParamProblem::NotBelowRf),
            (|p| p.a1 = 0.5, Param::A1, ParamProblem::BeyondLink),
            (|p| p.kr = 0.0, Param::Kr, ParamProblem::NotPositive),
        ];
        for (mutate, param, problem) in cases {
            let mut p = base;
            mutate(&mut p);
            assert_eq!(p.validate(), Err(ParamError { param, problem }));
        }
        let msg = ParamError { param: Param::Re, problem: ParamProblem::NotBelowRf }.to_string();
        assert_eq!(msg, "parameter r_e must be smaller than r_f");
    }
}
