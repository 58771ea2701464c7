//! Command-line arguments.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

// The value types that belong to a file format or a computation, defined
// beside it and named here for the arguments.
pub use crate::io::trajectory_csv::InputForm;
pub use crate::lab::base_params::FrictionArg;
pub use crate::lab::smoother::SmoothModel;
pub use crate::lab::trajectory::Preset;

/// Inverse dynamics of 3-DoF delta robots: generated, counted, evaluated.
#[derive(Parser, Debug)]
#[command(name = "delta", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Motor torques along a trajectory read from CSV.
    Torque(TorqueArgs),
    /// Operation counts of a model at each stage of the generator.
    Ops(OpsArgs),
    /// Generate optimised Rust, C or Structured Text for one or all models
    /// (the same as the `delta-generate` tool).
    Generate(delta_generate::GenerateArgs),
    /// Write a test trajectory (a preset or a TOML spec) as a consistent CSV.
    Trajectory(TrajectoryArgs),
    /// Joint rates and accelerations from a log of joint positions (RTS smoother).
    Smooth(SmoothArgs),
    /// Per-joint error statistics between an actual torque and estimates.
    Compare(CompareArgs),
    /// SVG figures: torques over time, mean errors, the platform path.
    Plot(PlotArgs),
    /// Integrate the generated forward dynamics: from recorded torques, or
    /// the tracking experiment (PD plus a model's feedforward on a plant).
    Simulate(SimulateArgs),
    /// Identify base parameters and friction from recorded torques, and
    /// write a parameter file that reproduces them.
    Identify(IdentifyArgs),
    /// The base parameters of a model: the combinations of masses,
    /// inertias and friction the torques can identify, as formulas.
    BaseParams(BaseParamsArgs),
}

#[derive(Args, Debug)]
pub struct OpsArgs {
    /// The model.
    #[arg(long, value_enum)]
    pub model: ModelArg,
    /// The entry point: which half of the state it is given.
    #[arg(long, value_enum, default_value = "mixed")]
    pub form: InputForm,
    /// What the entry point computes.
    #[arg(long, value_enum, default_value = "inverse")]
    pub entry: EntryArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Which dynamic model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// M_s, the simplified model.
    S,
    /// M_f, the full model.
    F,
    /// M_fp, the paper-form variant of the full model.
    Fp,
}

impl ModelArg {
    /// The short name (`s`, `f`, `fp`).
    pub fn name(self) -> &'static str {
        match self {
            ModelArg::S => "s",
            ModelArg::F => "f",
            ModelArg::Fp => "fp",
        }
    }

    /// The generator's model.
    pub fn model(self) -> delta_codegen::Model {
        use delta_codegen::Model;
        match self {
            ModelArg::S => Model::Simplified,
            ModelArg::F => Model::Full,
            ModelArg::Fp => Model::PaperForm,
        }
    }
}

/// Which implementation evaluates the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ImplArg {
    /// The hand-derived runtime (M_s and M_f).
    Runtime,
    /// The generated code.
    Generated,
}

/// The robot, shared by every command that computes with one (`delta
/// identify` instead requires its nominal robot).
#[derive(Args, Clone, Debug)]
pub struct RobotArgs {
    /// Robot parameters (TOML, the keys of docs/model.md section 2); the
    /// D3-1200 when absent.
    #[arg(long)]
    pub params: Option<PathBuf>,
}

impl RobotArgs {
    /// The parameters, validated: the file's, or the D3-1200's.
    pub fn load(&self) -> Result<delta_runtime::Params, String> {
        crate::params_file::load(self.params.as_deref())
    }
}

/// The override of the plausibility checks, shared by the commands that
/// read joint angles.
#[derive(Args, Clone, Copy, Debug)]
pub struct PlausibilityArgs {
    /// Warn instead of refusing joint angles beyond one turn (2 pi rad) or
    /// outside the range the robot's arms reach, the checks that catch
    /// angles in degrees.
    #[arg(long)]
    pub no_plausibility: bool,
}

impl PlausibilityArgs {
    /// The checks as this command runs them, for the robot `p`.
    pub fn checks(self, p: &delta_runtime::Params) -> crate::io::plausible::Plausibility {
        crate::io::plausible::Plausibility::new(self.no_plausibility, p)
    }
}

#[derive(Args, Debug)]
pub struct TorqueArgs {
    /// The model.
    #[arg(long, value_enum)]
    pub model: ModelArg,
    /// The implementation.
    #[arg(long = "impl", value_enum, default_value = "runtime")]
    pub implementation: ImplArg,
    /// The columns the input file holds.
    #[arg(long = "form", alias = "input-form", value_enum, default_value = "mixed")]
    pub input_form: InputForm,
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Input trajectory (CSV with a header).
    #[arg(long)]
    pub input: PathBuf,
    /// Output torques (CSV: the input's `t` when it has one, then
    /// tau1,tau2,tau3,status).
    #[arg(long, alias = "output")]
    pub out: PathBuf,
    /// Carry every input column into the output, before the torques, so
    /// that the result feeds `delta compare` and `delta simulate` directly.
    #[arg(long)]
    pub keep: bool,
    /// The torque columns written are PREFIX1, PREFIX2, PREFIX3, and the
    /// status column `status` (`PREFIX_status` for a prefix other than
    /// `tau`): with --keep, a name the input already has is refused.
    #[arg(long, value_name = "PREFIX", default_value = "tau")]
    pub prefix: String,
    /// Mixed input: the largest constraint residual accepted, relative to
    /// l2^2 (default: the square root of machine epsilon, 1.5e-8). A row
    /// within it but beyond the models' own tolerance is evaluated from its
    /// joint half.
    #[arg(long, value_name = "REL")]
    pub consistency_tol: Option<f64>,
    /// Mixed input: the largest disagreement accepted between a row's joint
    /// rates and accelerations and its platform velocity and acceleration,
    /// through the rate maps, relative to the constraint's terms (default
    /// 1e-6).
    #[arg(long, value_name = "REL")]
    pub rate_tol: Option<f64>,
    /// Mixed input: recompute the other half of each row's state from the
    /// named half (forward or inverse kinematics and the rate maps), then
    /// evaluate.
    #[arg(long, value_enum)]
    pub project: Option<Projection>,
    /// The plausibility checks.
    #[command(flatten)]
    pub plausibility: PlausibilityArgs,
}

/// Which half of a mixed state to keep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Projection {
    /// Keep th..thdd; recompute x..xdd.
    Joint,
    /// Keep x..xdd; recompute th..thdd.
    Cartesian,
}

/// The feedforward of the tracking experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FeedforwardArg {
    /// M_s.
    S,
    /// M_f.
    F,
    /// M_fp.
    Fp,
    /// None: the PD controller alone.
    None,
}

impl FeedforwardArg {
    /// The model fed forward, if any.
    pub fn model(self) -> Option<ModelArg> {
        match self {
            FeedforwardArg::S => Some(ModelArg::S),
            FeedforwardArg::F => Some(ModelArg::F),
            FeedforwardArg::Fp => Some(ModelArg::Fp),
            FeedforwardArg::None => None,
        }
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            FeedforwardArg::S => "s",
            FeedforwardArg::F => "f",
            FeedforwardArg::Fp => "fp",
            FeedforwardArg::None => "none",
        }
    }
}

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// The simulated robot's model (the plant).
    #[arg(long, alias = "plant", value_enum, default_value = "f")]
    pub model: ModelArg,
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Torques to apply (CSV with columns t, tau1, tau2, tau3; others are
    /// read past), t strictly increasing.
    #[arg(long, required_unless_present = "track", requires = "out")]
    pub input: Option<PathBuf>,
    /// The initial state th1,th2,th3,thd1,thd2,thd3 (rad, rad/s).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub initial: Option<Vec<f64>>,
    /// RK4 steps between consecutive sample times (1 to 1000).
    #[arg(long, default_value_t = 1)]
    pub substeps: usize,
    /// How the input torques are applied between their samples.
    #[arg(long, value_enum, default_value = "linear")]
    pub interpolate: crate::lab::simulation::Interpolation,
    /// Output states (CSV: t and the mixed-form columns, which `delta torque`
    /// reads); required with --input, optional with --track.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Tracking experiment: the reference trajectory (CSV with t and the
    /// columns of --form).
    #[arg(long, conflicts_with = "input")]
    pub track: Option<PathBuf>,
    /// The columns of the reference trajectory.
    #[arg(long = "form", alias = "input-form", value_enum, default_value = "mixed")]
    pub input_form: InputForm,
    /// Tracking: the model whose torques along the reference are fed forward.
    #[arg(long, value_enum, requires = "track", conflicts_with = "input")]
    pub feedforward: Option<FeedforwardArg>,
    /// Tracking: the plant's parameters when they differ from --params
    /// (a robot that is not what the feedforward assumes; --params is then
    /// only what the feedforward assumes).
    #[arg(long, requires = "track", conflicts_with = "input")]
    pub plant_params: Option<PathBuf>,
    /// Tracking: joint stiffness (N m/rad), one value or three comma-separated.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, requires = "track", conflicts_with = "input")]
    pub kp: Option<Vec<f64>>,
    /// Tracking: joint damping (N m s/rad), one value or three comma-separated.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, requires = "track", conflicts_with = "input")]
    pub kd: Option<Vec<f64>>,
    /// Viscous friction of the simulated robot's joints (N m s/rad), one
    /// value or three comma-separated: `tau_i - fv_i thd_i` reaches joint i.
    /// Replaces the plant parameters' `fv` (the feedforward keeps its own).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub viscous: Option<Vec<f64>>,
    /// Coulomb friction of the simulated robot's joints (N m), one value or
    /// three comma-separated: `fc_i sign(thd_i)` is taken off (sign(0) = 0).
    /// Replaces the plant parameters' `fc`.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub coulomb: Option<Vec<f64>>,
    /// Tracking: print the error statistics as JSON.
    #[arg(long, requires = "track", conflicts_with = "input")]
    pub json: bool,
    /// The plausibility checks.
    #[command(flatten)]
    pub plausibility: PlausibilityArgs,
}

/// What an entry point of `delta ops` computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum EntryArg {
    /// Inverse dynamics (`tau_<form>`).
    Inverse,
    /// Forward dynamics in joint space (`forward_joint`).
    Forward,
    /// The joint-space mass matrix (`mass_joint`).
    Mass,
    /// The kinetic and potential energy (`energy_joint`).
    Energy,
    /// The regressor in the standard parameters (`regressor_<form>`, joint or mixed).
    Regressor,
}

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The file and the estimates.
    #[command(flatten)]
    pub estimates: EstimatesArgs,
    /// Print JSON: one object, or a list with an "estimate" field each.
    #[arg(long)]
    pub json: bool,
}

/// A file's actual torques and the estimates to hold them against, shared by
/// `delta compare` and `delta plot`.
#[derive(Args, Debug)]
pub struct EstimatesArgs {
    /// The file: torque columns and, for --model, the state columns of
    /// --form (other columns are read past).
    #[arg(long)]
    pub input: PathBuf,
    /// The actual torques: the columns PREFIX1, PREFIX2, PREFIX3.
    #[arg(long, value_name = "PREFIX", default_value = "tau")]
    pub actual: String,
    /// An estimate in the file's columns PREFIX1..PREFIX3 (repeatable).
    #[arg(long, value_name = "PREFIX")]
    pub estimate: Vec<String>,
    /// An estimate computed by the generated model from the file's state
    /// columns (repeatable; listed after the --estimate columns).
    #[arg(long, value_enum)]
    pub model: Vec<ModelArg>,
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The state columns --model reads.
    #[arg(long = "form", alias = "input-form", value_enum, default_value = "mixed")]
    pub input_form: InputForm,
}

#[derive(Args, Debug)]
pub struct TrajectoryArgs {
    /// A built-in trajectory.
    #[arg(long, value_enum, conflicts_with = "spec")]
    pub preset: Option<Preset>,
    /// A trajectory spec (TOML: limits, waypoints with dwell times).
    #[arg(long)]
    pub spec: Option<PathBuf>,
    /// Sample rate (Hz); the spec's `rate`, else 2000.
    #[arg(long)]
    pub rate: Option<f64>,
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Output (CSV: t and the mixed-form columns).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct SmoothArgs {
    /// The log: t, th1, th2, th3 (other columns, measured torques say, are
    /// passed through).
    #[arg(long)]
    pub input: PathBuf,
    /// Output: t, the mixed-form columns, then the passed-through columns.
    #[arg(long)]
    pub out: PathBuf,
    /// The motion model.
    #[arg(long, value_enum, default_value = "jerk")]
    pub model: SmoothModel,
    /// Spectral density of the driving noise (rad^2/s^7 for jerk, rad^2/s^5
    /// for acceleration): larger follows faster changes, smooths less.
    #[arg(long, default_value_t = 1e7)]
    pub q: f64,
    /// Standard deviation of the angle measurements (rad).
    #[arg(long, default_value_t = 1e-5)]
    pub r: f64,
    /// A measurement more than this many standard deviations from the
    /// prediction is an outlier, left out of the update (more than 1 per
    /// cent of them is an error).
    #[arg(long, default_value_t = 8.0)]
    pub outlier: f64,
    /// A step longer than this many times the median step is a gap in the
    /// log: an error.
    #[arg(long, default_value_t = 10.0)]
    pub max_gap: f64,
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The plausibility checks.
    #[command(flatten)]
    pub plausibility: PlausibilityArgs,
}

/// Which figure `delta plot` draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PlotKind {
    /// Per joint, the actual torque and each estimate over time.
    Torques,
    /// Per joint, each estimate's mean error with one standard deviation.
    Errors,
    /// The platform path (columns x, y, z) in top and side views.
    Path,
}

#[derive(Args, Debug)]
pub struct PlotArgs {
    /// The figure.
    #[arg(value_enum)]
    pub kind: PlotKind,
    /// The file and the estimates, as for `delta compare` (`path` reads only
    /// --input).
    #[command(flatten)]
    pub estimates: EstimatesArgs,
    /// Output (SVG).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct IdentifyArgs {
    /// The model whose parameters are identified.
    #[arg(long, value_enum, default_value = "f")]
    pub model: ModelArg,
    /// The log: the state columns of --form and the measured torques
    /// (PREFIX1..3); optional force columns hx, hy, hz.
    #[arg(long)]
    pub input: PathBuf,
    /// The state columns of the log.
    #[arg(long = "form", alias = "input-form", value_enum, default_value = "mixed")]
    pub input_form: InputForm,
    /// The measured torque columns are PREFIX1, PREFIX2, PREFIX3.
    #[arg(long, default_value = "tau")]
    pub actual: String,
    /// The nominal parameters (TOML): the geometry is kept, the masses and
    /// inertias changed as little as the data require.
    #[arg(long)]
    pub params: PathBuf,
    /// The friction terms fitted.
    #[arg(long, value_enum, default_value = "viscous+coulomb")]
    pub friction: FrictionArg,
    /// Ranges for the masses, inertias, centres of mass and friction the
    /// physical refit may change (TOML, `name = [min, max]`, e.g.
    /// `m2 = [0.3, 0.5]`; `inf` for no upper bound), each inside the
    /// physical range; a parameter held at one is reported.
    #[arg(long, value_name = "FILE")]
    pub bounds: Option<std::path::PathBuf>,
    /// The identified parameters (TOML, a complete parameter file).
    #[arg(long)]
    pub out: PathBuf,
    /// Write the parameter file even when the fit is not physical (a base
    /// parameter that must be positive came out zero or negative, or a mass
    /// or an inertia held at its floor), with a warning.
    #[arg(long)]
    pub allow_nonphysical: bool,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// The plausibility checks.
    #[command(flatten)]
    pub plausibility: PlausibilityArgs,
}

#[derive(Args, Debug)]
pub struct BaseParamsArgs {
    /// The model.
    #[arg(long, value_enum, default_value = "f")]
    pub model: ModelArg,
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The friction terms taken into account.
    #[arg(long, value_enum, default_value = "viscous+coulomb")]
    pub friction: FrictionArg,
    /// Ranges for the masses, inertias, centres of mass and friction the
    /// physical refit may change (TOML, `name = [min, max]`, e.g.
    /// `m2 = [0.3, 0.5]`; `inf` for no upper bound), each inside the
    /// physical range; a parameter held at one is reported.
    #[arg(long, value_name = "FILE")]
    pub bounds: Option<std::path::PathBuf>,
    /// Print as JSON.
    #[arg(long)]
    pub json: bool,
}
