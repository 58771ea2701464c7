//! The interface of the generated code, described once: the robot
//! parameters with their validity rules (the runtime's table, re-exported
//! here with the name-based lookups the emitters use), the status codes, and for each entry
//! point its signature (named input groups, tagged outputs, and the guards
//! that turn outputs into status codes).
//!
//! A model produces one [`Signature`] per entry point; it travels with the
//! graph through optimisation and elaboration, and every backend writes the
//! function it describes. A backend never names an entry point itself.
//!
//! ```
//! use delta_codegen::signature::{Form, Signature, PARAMS};
//! let s = Signature::mixed(true);
//! assert_eq!(s.name, "tau_mixed_ext");
//! assert_eq!(s.slot("thd2"), Ok(("thd", 1)));
//! assert!(s.slot("speed").is_err()); // an unknown name is an error, never slot 0
//! assert_eq!(s.form, Form::Mixed);
//! assert_eq!(PARAMS[9].name, "I1");
//! ```

use std::fmt;

pub use delta_runtime::params::{Param, ParamSpec, Relation, Rule, PARAMS, RELATIONS};

/// The spec of the parameter named `name`.
pub fn param_spec(name: &str) -> Result<&'static ParamSpec, String> {
    Param::from_name(name).map(Param::spec).ok_or_else(|| format!("unknown parameter {name}"))
}

/// The position of parameter `name` in [`PARAMS`].
pub fn param_index(name: &str) -> Result<usize, String> {
    param_spec(name).map(|s| s.id.index())
}

/// Checks named parameter values against [`PARAMS`] and [`RELATIONS`]
/// (through `delta_runtime::Params::validate`, the one place the rules are
/// applied): every parameter present once, known, finite, and within its
/// rule.
pub fn check_params(values: &[(String, f64)]) -> Result<(), String> {
    let mut given = [None; PARAMS.len()];
    for (k, v) in values {
        let slot = &mut given[param_index(k)?];
        if slot.replace(*v).is_some() {
            return Err(format!("parameter {k} is given twice"));
        }
    }
    let mut all = [0.0; PARAMS.len()];
    for (spec, (v, slot)) in PARAMS.iter().zip(given.iter().zip(&mut all)) {
        *slot = v.ok_or_else(|| format!("parameter {} is missing", spec.name))?;
    }
    delta_runtime::Params::from_values(all).validate().map_err(|e| e.to_string())
}

/// The outcome of an evaluation, as every backend reports it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Success: the outputs are written.
    Ok,
    /// Invalid parameters, or an input NaN, infinite or beyond the input bound.
    Invalid,
    /// A mixed-form state whose positions and angles violate a constraint.
    Inconsistent,
    /// A pose outside the workspace.
    Unreachable,
    /// A singular configuration.
    Singular,
}

impl Status {
    /// Every status, in the order of their codes.
    pub const ALL: [Status; 5] =
        [Status::Ok, Status::Invalid, Status::Singular, Status::Unreachable, Status::Inconsistent];

    /// The comment of the code's declaration in C and ST (empty for `DELTA_OK`).
    pub fn code_comment(self) -> &'static str {
        match self {
            Status::Ok => "",
            Status::Invalid => "invalid parameters, or an input NaN, infinite or beyond DELTA_INPUT_BOUND",
            Status::Singular => "singular configuration",
            Status::Unreachable => "pose outside the workspace",
            Status::Inconsistent => "mixed state whose positions and angles violate the constraints",
        }
    }

    /// The code's number (as C's `DELTA_*` macros have it).
    pub fn code(self) -> i32 {
        match self {
            Status::Ok => 0,
            Status::Invalid => 1,
            Status::Singular => 2,
            Status::Unreachable => 3,
            Status::Inconsistent => 4,
        }
    }

    /// The C code's name.
    pub fn c_name(self) -> &'static str {
        match self {
            Status::Ok => "DELTA_OK",
            Status::Invalid => "DELTA_EINVAL",
            Status::Singular => "DELTA_ESINGULAR",
            Status::Unreachable => "DELTA_EUNREACHABLE",
            Status::Inconsistent => "DELTA_EINCONSISTENT",
        }
    }

    /// What it reports, as a phrase ("a singular configuration").
    pub fn describe(self) -> &'static str {
        match self {
            Status::Ok => "success",
            Status::Invalid => "an input that is NaN, infinite or beyond DELTA_INPUT_BOUND",
            Status::Inconsistent => "a state whose positions and angles violate the constraints",
            Status::Unreachable => "a pose outside the workspace",
            Status::Singular => "a singular configuration",
        }
    }
}

/// Three inputs that belong together: `x[3]` is `x, y, z`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Group {
    /// The array's name in C and the state field's name in Rust (`x`, `thd`).
    pub name: &'static str,
    /// The scalar inputs it holds, as the graph names them.
    pub slots: [&'static str; 3],
    /// What it is, with its unit.
    pub doc: &'static str,
}

const fn group(name: &'static str, slots: [&'static str; 3], doc: &'static str) -> Group {
    Group { name, slots, doc }
}

/// Platform position.
pub const X: Group = group("x", ["x", "y", "z"], "platform position (m)");
/// Platform velocity.
pub const XD: Group = group("xd", ["xd", "yd", "zd"], "platform velocity (m/s)");
/// Platform acceleration.
pub const XDD: Group = group("xdd", ["xdd", "ydd", "zdd"], "platform acceleration (m/s^2)");
/// Joint angles.
pub const TH: Group = group("th", ["th1", "th2", "th3"], "joint angles below the horizontal (rad)");
/// Joint rates.
pub const THD: Group = group("thd", ["thd1", "thd2", "thd3"], "joint rates (rad/s)");
/// Joint accelerations.
pub const THDD: Group = group("thdd", ["thdd1", "thdd2", "thdd3"], "joint accelerations (rad/s^2)");
/// External force on the platform.
pub const H_EXT: Group = group("h_ext", ["hx", "hy", "hz"], "external force on the platform (N)");
/// Motor torques given to forward dynamics.
pub const TAU: Group = group("tau", ["tau_in1", "tau_in2", "tau_in3"], "motor torques (N m, positive = downward)");

/// The input groups of the state forms, the external force and the torques
/// of forward dynamics, in state order.
pub const GROUPS: [Group; 8] = [X, XD, XDD, TH, THD, THDD, H_EXT, TAU];

/// The input group named `name`.
pub fn group_named(name: &str) -> Result<Group, String> {
    GROUPS.iter().copied().find(|g| g.name == name).ok_or_else(|| format!("unknown input group {name}"))
}

/// Which state an entry point takes: the `delta_runtime` state type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// `MixedState`: `x, xd, xdd, th, thd, thdd`.
    Mixed,
    /// `JointState`: `th, thd, thdd`.
    Joint,
    /// `CartesianState`: `x, xd, xdd`.
    Cartesian,
}

impl Form {
    /// Every form.
    pub const ALL: [Form; 3] = [Form::Mixed, Form::Joint, Form::Cartesian];

    /// The state's groups.
    pub fn groups(self) -> &'static [Group] {
        match self {
            Form::Mixed => &GROUPS[0..6],
            Form::Joint => &GROUPS[3..6],
            Form::Cartesian => &GROUPS[0..3],
        }
    }

    /// The groups of the other half of the mixed state: what the entry point
    /// can return on request (the joint state for a Cartesian input, ...).
    pub fn complement(self) -> &'static [Group] {
        match self {
            Form::Mixed => &[],
            Form::Joint => &GROUPS[0..3],
            Form::Cartesian => &GROUPS[3..6],
        }
    }

    /// The `delta_runtime` type of the state.
    pub fn rust_type(self) -> &'static str {
        match self {
            Form::Mixed => "MixedState",
            Form::Joint => "JointState",
            Form::Cartesian => "CartesianState",
        }
    }

    /// The name used in entry point names and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Form::Mixed => "mixed",
            Form::Joint => "joint",
            Form::Cartesian => "cartesian",
        }
    }
}

/// What an entry point computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Inverse dynamics: a state of its form in, motor torques out.
    Inverse,
    /// Forward dynamics: joint angles, rates and motor torques in, joint
    /// accelerations out (`thdd = A^-1 (tau - b)`).
    Forward,
    /// The joint-space mass matrix `A = d tau / d thdd` at given joint
    /// angles, row-major (symmetric).
    Mass,
    /// The kinetic and potential energy `[T, V]` of the model's Lagrangian
    /// at given joint angles and rates.
    Energy,
    /// The regressor `Y` of the torques in the standard parameters
    /// (`tau = Y phi`, [`delta_runtime::regressor::STANDARD`]), row-major
    /// 3 x 17, for a state of its form.
    Regressor,
}

/// The array an entry point returns its results in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Results {
    /// The array's name in C and in the Rust documentation (`tau`, `thdd`).
    pub name: &'static str,
    /// What it holds, with its unit.
    pub doc: &'static str,
}

/// What an output is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputKind {
    /// A result returned to the caller (a torque, a joint acceleration, an
    /// entry of the mass matrix, an energy), in the order of the results array.
    Primary,
    /// A value a guard checks (a constraint residual, a determinant, a
    /// discriminant).
    Check,
    /// A parameter-only scale a guard's tolerance is measured in (`l2^2`).
    Scale,
    /// A value of the other half of the state, returned on request.
    State,
}

/// The name of an output of an entry point: a result, a checked value, a
/// tolerance's scale or a value of the state returned on request. Typed, so
/// that a guard, a tolerance or a derivation can only name an output that
/// exists; `Display` spells it as the reports, the validation messages and
/// the emitted code's locals do (`tau1`, `F2`, `det_phi_x`, `A13`, `Y2_17`,
/// `thd3`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum OutputId {
    /// `tau1..3`: a motor torque.
    Tau(u8),
    /// `acc1..3`: a joint acceleration of forward dynamics.
    Acc(u8),
    /// `A11..A33`: an entry of the joint-space mass matrix (row, column).
    Mass(u8, u8),
    /// `kinetic`: the kinetic energy.
    Kinetic,
    /// `potential`: the potential energy.
    Potential,
    /// `Y1_1..Y3_17`: a regressor entry (torque, standard parameter).
    Regressor(u8, u8),
    /// `F1..3`: a constraint residual of the mixed form.
    Residual(u8),
    /// `disc1..3`: an arm's inverse-kinematics discriminant.
    Disc(u8),
    /// `pivot1..3`: an arm's joint pivot `l1 (d_i . w_i)`.
    Pivot(u8),
    /// `fk_disc`: the forward-kinematics discriminant.
    FkDisc,
    /// `gram_z`: the forward-kinematics denominator `|n|^2 n_z^2`.
    GramZ,
    /// `det_phi_x`: the determinant of `Phi_x`.
    DetPhiX,
    /// `pd1..3`: a pivot of forward dynamics' factorisation.
    Pd(u8),
    /// `passive1..3`: M_fp's out-of-plane term `D_i` of a passive link.
    Passive(u8),
    /// A tolerance's parameter-only scale.
    Scale(Scale),
    /// A value of the other half of the state, by its slot (`x`, `thd2`).
    State(&'static str),
    /// `k0, k1, ...`: a coefficient the prepare step computes.
    Coef(u32),
}

impl OutputId {
    /// The name of the local that holds it in the emitted code (lower
    /// case: `f2`, `a13`, `y2_17`), before each language's prefix.
    pub fn local(self) -> String {
        self.to_string().to_lowercase()
    }
}

/// The parameter-only scales that tolerances multiply.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Scale {
    /// `l2_sq`: `l2^2`, the constraint residuals' scale.
    L2Sq,
    /// `l2_4`: `l2^4`, the inverse-kinematics discriminants'.
    L2Pow4,
    /// `l1_l2`: `l1 l2`, the joint pivots'.
    L1L2,
    /// `reach_8`: `(r + l1)^8`, the forward-kinematics denominator's.
    Reach8,
    /// `l2_3`: `l2^3`, the determinant of `Phi_x`'s.
    L2Cubed,
    /// `inertia`: the inertia scale of forward dynamics' pivots.
    Inertia,
}

impl fmt::Display for OutputId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            OutputId::Tau(i) => write!(f, "tau{i}"),
            OutputId::Acc(i) => write!(f, "acc{i}"),
            OutputId::Mass(i, j) => write!(f, "A{i}{j}"),
            OutputId::Kinetic => f.write_str("kinetic"),
            OutputId::Potential => f.write_str("potential"),
            OutputId::Regressor(i, k) => write!(f, "Y{i}_{k}"),
            OutputId::Residual(i) => write!(f, "F{i}"),
            OutputId::Disc(i) => write!(f, "disc{i}"),
            OutputId::Pivot(i) => write!(f, "pivot{i}"),
            OutputId::FkDisc => f.write_str("fk_disc"),
            OutputId::GramZ => f.write_str("gram_z"),
            OutputId::DetPhiX => f.write_str("det_phi_x"),
            OutputId::Pd(i) => write!(f, "pd{i}"),
            OutputId::Passive(i) => write!(f, "passive{i}"),
            OutputId::Scale(s) => f.write_str(match s {
                Scale::L2Sq => "l2_sq",
                Scale::L2Pow4 => "l2_4",
                Scale::L1L2 => "l1_l2",
                Scale::Reach8 => "reach_8",
                Scale::L2Cubed => "l2_3",
                Scale::Inertia => "inertia",
            }),
            OutputId::State(slot) => f.write_str(slot),
            OutputId::Coef(k) => write!(f, "k{k}"),
        }
    }
}

/// One output of an entry point.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Output {
    /// Which (`tau1`, `F2`, `det_phi_x`, `th1`).
    pub id: OutputId,
    /// What it is.
    pub kind: OutputKind,
}

/// The machine-epsilon factor of a tolerance, which depends on the scalar
/// type of the build.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Factor {
    /// `sqrt(eps)`: consistency of a constraint residual.
    Consistency,
    /// `1000 eps`: below it a pivot counts as singular.
    Singular,
}

impl Factor {
    /// Its value for a scalar with machine epsilon `eps`.
    pub fn value(self, eps: f64) -> f64 {
        match self {
            Factor::Consistency => eps.sqrt(),
            Factor::Singular => 1000.0 * eps,
        }
    }

    /// The `delta_runtime::geometry` function that gives it for a generic
    /// scalar (the runtime's checks use the same).
    pub fn runtime_fn(self) -> &'static str {
        match self {
            Factor::Consistency => "consistency_tol",
            Factor::Singular => "singular_tol",
        }
    }
}

/// A tolerance: a factor times a parameter-only scale output.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Tolerance {
    /// The factor.
    pub factor: Factor,
    /// The [`OutputKind::Scale`] output it multiplies.
    pub scale: OutputId,
}

/// When a guard passes; a NaN fails every test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Test {
    /// `|output| <= tolerance`.
    AbsAtMost,
    /// `|output| > tolerance`.
    AbsAbove,
    /// `output >= -tolerance`.
    AtLeast,
    /// `output > tolerance` (a pivot that must be positive).
    Above,
    /// The output is a finite number. NaN and infinity propagate, so a
    /// non-finite input shows in the torques it reaches: these guards come
    /// last, after the guards that a NaN from a domain failure (a negative
    /// discriminant under a root) must meet first, and replace a test of
    /// every input on the path that succeeds.
    Finite,
}

/// A check on one output; the first failing guard's status is returned,
/// except that a failing guard reports [`Status::Invalid`] when an input is
/// not finite (the inputs are tested only then, off the path that succeeds):
/// a NaN input fails a residual's test without the state being inconsistent.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Guard {
    /// The output checked.
    pub output: OutputId,
    /// The test it must pass.
    pub test: Test,
    /// The tolerance (zero when `None`).
    pub tolerance: Option<Tolerance>,
    /// The status when it fails.
    pub status: Status,
    /// The arm (1 to 3) the status names, if any.
    pub arm: Option<u8>,
}

/// The interface of one entry point.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Signature {
    /// The function's name (`tau_mixed`, `tau_joint_ext`, `forward_joint`).
    pub name: String,
    /// What it computes.
    pub kind: Kind,
    /// The form of the state its kinematics start from (always
    /// [`Form::Joint`] for the kinds other than [`Kind::Inverse`]).
    pub form: Form,
    /// The input groups before the extra ones: the state of `form` for
    /// inverse dynamics, which the Rust takes as one state value; for the
    /// other kinds the groups they read, each its own argument.
    pub given: Vec<Group>,
    /// Inputs beyond those (the external force), in argument order.
    pub extra: Vec<Group>,
    /// The array of the [`OutputKind::Primary`] outputs.
    pub results: Results,
    /// The outputs, in the order of the graph's roots.
    pub outputs: Vec<Output>,
    /// The checks, in the order they are applied.
    pub guards: Vec<Guard>,
    /// One line saying what it computes.
    pub doc: String,
}

fn out(id: OutputId, kind: OutputKind) -> Output {
    Output { id, kind }
}

fn guard(output: OutputId, test: Test, tol: Option<(Factor, Scale)>, status: Status, arm: Option<u8>) -> Guard {
    let tolerance = tol.map(|(factor, scale)| Tolerance { factor, scale: OutputId::Scale(scale) });
    Guard { output, test, tolerance, status, arm }
}

/// The outputs and guards that check the kinematics of `form`, the
/// determinant of `Phi_x` last (see [`Signature::of`]).
fn form_checks(form: Form) -> (Vec<Output>, Vec<Guard>) {
    use OutputId::{DetPhiX, Disc, FkDisc, GramZ, Pivot, Residual};
    use OutputKind::{Check, Scale as S};
    let (mut outputs, mut guards) = (Vec::new(), Vec::new());
    let arms = 1..=3u8;
    match form {
        Form::Mixed => {
            outputs.extend(arms.clone().map(|i| out(Residual(i), Check)));
            outputs.push(out(OutputId::Scale(Scale::L2Sq), S));
            guards.extend(arms.map(|i| {
                let tol = Some((Factor::Consistency, Scale::L2Sq));
                guard(Residual(i), Test::AbsAtMost, tol, Status::Inconsistent, Some(i))
            }));
        }
        Form::Cartesian => {
            outputs.extend(arms.clone().map(|i| out(Disc(i), Check)));
            outputs.extend(arms.clone().map(|i| out(Pivot(i), Check)));
            outputs.push(out(OutputId::Scale(Scale::L2Pow4), S));
            outputs.push(out(OutputId::Scale(Scale::L1L2), S));
            for i in arms.clone() {
                let tol = Some((Factor::Singular, Scale::L2Pow4));
                guards.push(guard(Disc(i), Test::AtLeast, tol, Status::Unreachable, Some(i)));
            }
            for i in arms {
                let tol = Some((Factor::Singular, Scale::L1L2));
                guards.push(guard(Pivot(i), Test::AbsAbove, tol, Status::Singular, None));
            }
        }
        Form::Joint => {
            // The discriminant first: it needs no division, and a pose out of
            // reach whose elbows are nearly collinear has a tiny gram_z (a
            // float build would call it singular).
            outputs.push(out(FkDisc, Check));
            outputs.push(out(GramZ, Check));
            outputs.push(out(OutputId::Scale(Scale::Reach8), S));
            let tol = Some((Factor::Singular, Scale::Reach8));
            guards.push(guard(FkDisc, Test::AtLeast, None, Status::Unreachable, None));
            guards.push(guard(GramZ, Test::AbsAbove, tol, Status::Singular, None));
        }
    }
    outputs.push(out(DetPhiX, Check));
    outputs.push(out(OutputId::Scale(Scale::L2Cubed), S));
    guards.push(guard(DetPhiX, Test::AbsAbove, Some((Factor::Singular, Scale::L2Cubed)), Status::Singular, None));
    (outputs, guards)
}

/// How an entry point's documentation names a state of `form`.
fn state_words(form: Form) -> &'static str {
    match form {
        Form::Mixed => "a mixed-form state",
        Form::Joint => "a joint-space state",
        Form::Cartesian => "a Cartesian state",
    }
}

/// The name suffix and the phrase of an entry point with or without the
/// external force.
fn force_words(with_force: bool) -> (&'static str, &'static str) {
    if with_force {
        ("_ext", " with an external force `h_ext` on the platform")
    } else {
        ("", " (no external force)")
    }
}

/// The torque results of inverse dynamics.
const TORQUES: Results = Results { name: "tau", doc: "motor torques (N m, positive = downward)" };

impl Signature {
    /// The inverse-dynamics entry point of `form`, with or without the
    /// external force.
    ///
    /// Every form returns the torques and checks `det Phi_x` (not singular,
    /// relative to `l2^3`). The mixed form checks its input's constraint
    /// residuals (consistent, relative to `l2^2`); the Cartesian form checks
    /// each arm's inverse-kinematics discriminant (reachable) and joint
    /// pivot `l1 (d_i . w_i)` (not singular, relative to `l1 l2`); the joint
    /// form checks the forward-kinematics denominator `|n|^2 n_z^2` (not
    /// singular, relative to `(r + l1)^8`) and discriminant (reachable). The joint and
    /// Cartesian forms return the other half of the state on request.
    pub fn of(form: Form, with_force: bool) -> Signature {
        let state = state_words(form);
        let (suffix, force) = force_words(with_force);
        Signature::assemble(
            Kind::Inverse,
            form,
            format!("tau_{}{suffix}", form.name()),
            form.groups().to_vec(),
            with_force,
            (TORQUES, (1..=3).map(OutputId::Tau).collect()),
            (Vec::new(), Vec::new()),
            format!("Torques for {state}{force}."),
        )
    }

    /// Forward dynamics in joint space, with or without the external force:
    /// `thdd = A^-1 (tau - b)` with `A = d tau / d thdd` and `b` the torques
    /// at `thdd = 0`, solved by an `L D L^T` factorisation whose pivots
    /// `pd1..pd3` must be positive (relative to the parameter-only inertia
    /// scale `inertia`), else the pose is reported singular. The joint
    /// checks of [`Signature::of`] come first. The Cartesian state is
    /// returned on request.
    pub fn forward(with_force: bool) -> Signature {
        let (suffix, force) = force_words(with_force);
        let pivots = (1..=3).map(|i| out(OutputId::Pd(i), OutputKind::Check));
        let mut outputs: Vec<Output> = pivots.collect();
        outputs.push(out(OutputId::Scale(Scale::Inertia), OutputKind::Scale));
        let guards = (1..=3)
            .map(|i| {
                guard(OutputId::Pd(i), Test::Above, Some((Factor::Singular, Scale::Inertia)), Status::Singular, None)
            })
            .collect();
        Signature::assemble(
            Kind::Forward,
            Form::Joint,
            format!("forward_joint{suffix}"),
            vec![TH, THD, TAU],
            with_force,
            (Results { name: "thdd", doc: "joint accelerations (rad/s^2)" }, (1..=3).map(OutputId::Acc).collect()),
            (outputs, guards),
            format!("Joint accelerations for joint angles, rates and motor torques{force}."),
        )
    }

    /// The joint-space mass matrix `A = d tau / d thdd` at joint angles
    /// `th`, row-major (`A[3 i + j]`, symmetric), with the joint checks of
    /// [`Signature::of`].
    pub fn mass() -> Signature {
        let entries = (1..=3).flat_map(|i| (1..=3).map(move |j| OutputId::Mass(i, j))).collect();
        Signature::assemble(
            Kind::Mass,
            Form::Joint,
            "mass_joint".into(),
            vec![TH],
            false,
            (Results { name: "mass", doc: "joint-space mass matrix, row-major (kg m^2)" }, entries),
            (Vec::new(), Vec::new()),
            "The joint-space mass matrix `A = d tau / d thdd` at joint angles `th`.".into(),
        )
    }

    /// The kinetic and potential energy `[T, V]` of the model's Lagrangian
    /// at joint angles and rates, with the joint checks of [`Signature::of`]
    /// (the platform velocity comes from the rate map).
    pub fn energy() -> Signature {
        Signature::assemble(
            Kind::Energy,
            Form::Joint,
            "energy_joint".into(),
            vec![TH, THD],
            false,
            (
                Results { name: "energy", doc: "kinetic and potential energy [T, V] (J)" },
                vec![OutputId::Kinetic, OutputId::Potential],
            ),
            (Vec::new(), Vec::new()),
            "The kinetic and potential energy of the model at joint angles and rates.".into(),
        )
    }

    /// The regressor of the torques in the standard parameters for a state
    /// of `form` (joint or mixed), with the form's checks of
    /// [`Signature::of`]: `Y[17 i + k]` multiplies standard parameter `k`
    /// ([`delta_runtime::regressor::STANDARD`]) in `tau_i`.
    pub fn regressor(form: Form) -> Signature {
        let columns = delta_runtime::regressor::COLUMNS as u8;
        let entries = (1..=3).flat_map(|i| (1..=columns).map(move |k| OutputId::Regressor(i, k))).collect();
        let state = state_words(form);
        Signature::assemble(
            Kind::Regressor,
            form,
            format!("regressor_{}", form.name()),
            form.groups().to_vec(),
            false,
            (
                Results { name: "Y", doc: "regressor, row-major 3 x 17, in the standard parameters' column order" },
                entries,
            ),
            (Vec::new(), Vec::new()),
            format!(
                "The regressor `Y` of the torques in the standard parameters for {state}: \
                 `tau_i = sum_k Y[17 i + k] phi_k`, columns in the order of \
                 `delta_runtime::regressor::STANDARD` (m0, m_p, m1, m1 a1, m1 a1^2, I1, I3 kr^2, \
                 m2, m2 a2, m2 a2^2, I2, fv1..3, fc1..3)."
            ),
        )
    }

    /// A signature from its parts: the results first, the form's checks,
    /// then the kind's own checks (`own`), the results finite last, and the
    /// other half of the state for the kinds that return it.
    #[allow(clippy::too_many_arguments)]
    fn assemble(
        kind: Kind,
        form: Form,
        name: String,
        given: Vec<Group>,
        with_force: bool,
        (results, primary): (Results, Vec<OutputId>),
        own: (Vec<Output>, Vec<Guard>),
        doc: String,
    ) -> Signature {
        let mut outputs: Vec<Output> = primary.iter().map(|&n| out(n, OutputKind::Primary)).collect();
        let (checks, mut guards) = form_checks(form);
        outputs.extend(checks);
        outputs.extend(own.0);
        guards.extend(own.1);
        // Last: the results are finite (a non-finite input that no other
        // guard reads shows here).
        guards.extend(primary.iter().map(|&n| guard(n, Test::Finite, None, Status::Invalid, None)));
        let mut s = Signature {
            name,
            kind,
            form,
            given,
            extra: if with_force { vec![H_EXT] } else { Vec::new() },
            results,
            outputs,
            guards,
            doc,
        };
        let state: Vec<Output> =
            s.state_groups().iter().flat_map(|g| g.slots).map(|n| out(OutputId::State(n), OutputKind::State)).collect();
        s.outputs.extend(state);
        s
    }

    /// This signature with a model's own singular configurations checked:
    /// each output of `ids` (a [`OutputKind::Check`] the model computes)
    /// must exceed the singular tolerance times the scale output `scale`,
    /// else the pose is reported [`Status::Singular`]. They come after the
    /// form's and the kind's checks and before the results' finiteness, which
    /// a division by one of them would otherwise fail as an invalid input.
    /// Outputs already present are not added twice.
    pub fn with_singular_checks(&self, ids: &[OutputId], scale: Scale) -> Signature {
        let mut s = self.clone();
        let has = |s: &Signature, id: OutputId| s.outputs.iter().any(|o| o.id == id);
        let at = |s: &Signature| s.outputs.iter().position(|o| o.kind == OutputKind::State).unwrap_or(s.outputs.len());
        if !has(&s, OutputId::Scale(scale)) {
            let k = at(&s);
            s.outputs.insert(k, out(OutputId::Scale(scale), OutputKind::Scale));
        }
        for &id in ids {
            if has(&s, id) {
                continue;
            }
            let k = at(&s);
            s.outputs.insert(k, out(id, OutputKind::Check));
            let k = s.guards.iter().position(|g| g.test == Test::Finite).unwrap_or(s.guards.len());
            s.guards.insert(k, guard(id, Test::Above, Some((Factor::Singular, scale)), Status::Singular, None));
        }
        s
    }

    /// Every entry point of a model: inverse dynamics in each form, and
    /// forward dynamics, without and with the external force; the mass
    /// matrix; the energies; the regressor in the joint and mixed forms.
    pub fn all() -> Vec<Signature> {
        let mut v: Vec<Signature> =
            Form::ALL.iter().flat_map(|&f| [Signature::of(f, false), Signature::of(f, true)]).collect();
        v.extend([Signature::forward(false), Signature::forward(true), Signature::mass(), Signature::energy()]);
        v.extend([Signature::regressor(Form::Joint), Signature::regressor(Form::Mixed)]);
        v
    }

    /// The groups of the state this entry point can return on request (the
    /// other half of the mixed state): none for the mass matrix and energies.
    pub fn state_groups(&self) -> &'static [Group] {
        match self.kind {
            Kind::Inverse | Kind::Forward => self.form.complement(),
            Kind::Mass | Kind::Energy | Kind::Regressor => &[],
        }
    }

    /// The mixed entry point (see [`Signature::of`]).
    pub fn mixed(with_force: bool) -> Signature {
        Signature::of(Form::Mixed, with_force)
    }

    /// Every input group, the given ones first.
    pub fn groups(&self) -> impl Iterator<Item = &Group> {
        self.given.iter().chain(&self.extra)
    }

    /// Every scalar input, in group order.
    pub fn inputs(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.groups().flat_map(|g| g.slots)
    }

    /// The group and index of the scalar input `name`.
    pub fn slot(&self, name: &str) -> Result<(&'static str, usize), String> {
        self.groups()
            .find_map(|g| g.slots.iter().position(|s| *s == name).map(|i| (g.name, i)))
            .ok_or_else(|| format!("{}: no input named {name}", self.name))
    }

    /// The group and index of the state output `name`.
    pub fn state_slot(&self, name: &str) -> Result<(&'static str, usize), String> {
        self.state_groups()
            .iter()
            .find_map(|g| g.slots.iter().position(|s| *s == name).map(|i| (g.name, i)))
            .ok_or_else(|| format!("{}: no state output named {name}", self.name))
    }

    /// Whether `group` is read from the state value the Rust takes (inverse
    /// dynamics and the regressor) rather than an argument of its own.
    pub fn in_state(&self, group: &str) -> bool {
        self.takes_state() && self.given.iter().any(|g| g.name == group)
    }

    /// Whether the Rust entry point takes its form's state as one value
    /// (inverse dynamics and the regressor) rather than each group.
    pub fn takes_state(&self) -> bool {
        matches!(self.kind, Kind::Inverse | Kind::Regressor)
    }

    /// The outputs of one kind, in order.
    pub fn outputs_of(&self, kind: OutputKind) -> impl Iterator<Item = &Output> {
        self.outputs.iter().filter(move |o| o.kind == kind)
    }

    /// The distinct tolerances of the guards, in order of first use.
    pub fn tolerances(&self) -> Vec<Tolerance> {
        let mut out: Vec<Tolerance> = Vec::new();
        for t in self.guards.iter().filter_map(|g| g.tolerance.clone()) {
            if !out.contains(&t) {
                out.push(t);
            }
        }
        out
    }
}

impl fmt::Display for Signature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let groups: Vec<&str> = self.groups().map(|g| g.name).collect();
        let results: Vec<String> = self.outputs_of(OutputKind::Primary).map(|o| o.id.to_string()).collect();
        write!(f, "{}({}) -> ({})", self.name, groups.join(", "), results.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d3_1200() -> Vec<(String, f64)> {
        let v = [
            0.25, 0.1, 0.375, 0.9, 0.122, 0.45, 0.94, 1.40, 0.39, 0.035, 0.026325, 0.0, 1.0, 0.0, 9.81, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0,
        ];
        PARAMS.iter().zip(v).map(|(p, v)| (p.name.to_string(), v)).collect()
    }

    #[test]
    fn each_rule_rejects_what_it_says() {
        assert_eq!(check_params(&d3_1200()), Ok(()));
        let with = |name: &str, v: f64| {
            let mut p = d3_1200();
            p.iter_mut().filter(|(k, _)| k == name).for_each(|e| e.1 = v);
            check_params(&p).unwrap_err()
        };
        assert_eq!(with("l2", 0.0), "parameter l2 must be greater than zero");
        assert_eq!(with("I2", -1.0), "parameter I2 must not be negative");
        assert_eq!(with("g", f64::NAN), "parameter g must be a finite number");
        assert_eq!(with("r_e", 0.3), "parameter r_e must be smaller than r_f");
        assert!(with("a2", 1.0).starts_with("parameter a2 must not exceed l2"));
        assert_eq!(with("fc2", -0.5), "parameter fc2 must not be negative");
        let mut missing = d3_1200();
        missing.retain(|(k, _)| k != "m0");
        assert_eq!(check_params(&missing).unwrap_err(), "parameter m0 is missing");
        let mut unknown = d3_1200();
        unknown.push(("mass".into(), 1.0));
        assert_eq!(check_params(&unknown).unwrap_err(), "unknown parameter mass");
    }

    #[test]
    fn mixed_signature_has_torques_checks_and_guards() {
        let s = Signature::mixed(false);
        assert_eq!(s.inputs().count(), 18);
        assert_eq!(s.outputs_of(OutputKind::Primary).count(), 3);
        assert_eq!(s.guards.len(), 4 + 3, "three residuals and the determinant, then the torques finite");
        assert!(s.guards[4..].iter().all(|g| g.test == Test::Finite && g.status == Status::Invalid));
        let c = Signature::of(Form::Cartesian, false);
        assert_eq!(c.outputs_of(OutputKind::State).count(), 9);
        assert_eq!(c.state_slot("thd2"), Ok(("thd", 1)));
        assert_eq!(c.tolerances().len(), 3);
        assert_eq!(s.to_string(), "tau_mixed(x, xd, xdd, th, thd, thdd) -> (tau1, tau2, tau3)");
        let e = Signature::mixed(true);
        assert_eq!(e.slot("hz"), Ok(("h_ext", 2)));
        assert!(!e.in_state("h_ext"));
        assert_eq!(s.slot("hz").unwrap_err(), "tau_mixed: no input named hz");
    }

    #[test]
    fn a_models_singular_checks_come_before_the_results_finiteness_and_once() {
        let base = Signature::of(Form::Joint, false);
        let names: Vec<OutputId> = (1..=3).map(OutputId::Passive).collect();
        let s = base.with_singular_checks(&names, Scale::L2Sq);
        assert_eq!(s.with_singular_checks(&names, Scale::L2Sq), s, "applied twice, the checks are not added again");
        let guards: Vec<String> = s.guards.iter().map(|g| g.output.to_string()).collect();
        assert_eq!(
            guards,
            ["fk_disc", "gram_z", "det_phi_x", "passive1", "passive2", "passive3", "tau1", "tau2", "tau3"]
        );
        let g = &s.guards[3];
        assert_eq!((g.test, g.status), (Test::Above, Status::Singular));
        assert_eq!(g.tolerance, Some(Tolerance { factor: Factor::Singular, scale: OutputId::Scale(Scale::L2Sq) }));
        // The checks and their scale are outputs ahead of the state returned.
        let kinds = |n: OutputId| s.outputs.iter().find(|o| o.id == n).map(|o| o.kind);
        assert_eq!(
            (kinds(OutputId::Passive(2)), kinds(OutputId::Scale(Scale::L2Sq))),
            (Some(OutputKind::Check), Some(OutputKind::Scale))
        );
        let first_state = s.outputs.iter().position(|o| o.kind == OutputKind::State).unwrap();
        assert!(s.outputs[first_state..].iter().all(|o| o.kind == OutputKind::State));
        assert_eq!(s.outputs.len(), base.outputs.len() + 4);
        // A scale the form has already is not added again.
        let m = Signature::mixed(false).with_singular_checks(&names, Scale::L2Sq);
        assert_eq!(m.outputs.len(), Signature::mixed(false).outputs.len() + 3);
    }

    #[test]
    fn forward_mass_and_energy_signatures() {
        let f = Signature::forward(true);
        assert_eq!(f.to_string(), "forward_joint_ext(th, thd, tau, h_ext) -> (acc1, acc2, acc3)");
        assert!(!f.in_state("th"), "forward dynamics takes each group as its own argument");
        assert_eq!(f.state_slot("zdd"), Ok(("xdd", 2)));
        let pd: Vec<&Guard> = f.guards.iter().filter(|g| g.test == Test::Above).collect();
        assert_eq!(pd.len(), 3);
        assert!(pd.iter().all(|g| g.status == Status::Singular));
        // The joint checks come before the pivots, the finite results last.
        let names: Vec<String> = f.guards.iter().map(|g| g.output.to_string()).collect();
        assert_eq!(names, ["fk_disc", "gram_z", "det_phi_x", "pd1", "pd2", "pd3", "acc1", "acc2", "acc3"]);
        let m = Signature::mass();
        assert_eq!(m.outputs_of(OutputKind::Primary).count(), 9);
        assert_eq!(m.state_groups().len(), 0);
        assert_eq!(Signature::energy().to_string(), "energy_joint(th, thd) -> (kinetic, potential)");
        let names: Vec<String> = Signature::all().into_iter().map(|s| s.name).collect();
        assert_eq!(names.len(), 12);
        assert_eq!(names.iter().filter(|n| n.starts_with("tau_")).count(), 6);
        let y = Signature::regressor(Form::Joint);
        assert_eq!(y.outputs_of(OutputKind::Primary).count(), 51);
        assert_eq!(y.outputs_of(OutputKind::Primary).nth(17).map(|o| o.id), Some(OutputId::Regressor(2, 1)));
        assert_eq!(OutputId::Regressor(2, 1).to_string(), "Y2_1");
        assert_eq!(y.inputs().count(), 9);
    }
}
