//! Command-line arguments.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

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
    /// Generate optimised Rust or C for one or all models.
    Generate(GenerateArgs),
}

/// Target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Lang {
    /// Rust, generic over `delta_runtime::Real`.
    Rust,
    /// C99.
    C,
}

/// Which models to generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelsArg {
    /// M_s.
    S,
    /// M_f.
    F,
    /// M_fp.
    Fp,
    /// All three.
    All,
}

/// C scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FloatArg {
    /// `double`.
    F64,
    /// `float`.
    F32,
}

/// How the generated code computes sines and cosines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TrigArg {
    /// One polynomial evaluation gives both (within 1.5 ulp in f64 for
    /// |angle| <= 5 pi / 4, libm outside); slower than glibc on the
    /// measured machine, for targets whose math library is slow.
    Poly,
    /// The math library's sin and cos.
    Libm,
}

#[derive(Args, Debug)]
pub struct GenerateArgs {
    /// Target language.
    #[arg(long, value_enum)]
    pub lang: Lang,
    /// Which models.
    #[arg(long, value_enum, default_value = "all")]
    pub model: ModelsArg,
    /// Robot parameters (TOML); the D3-1200 when absent. Used with --fold-params.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// C scalar type (C only: the Rust is generic over the scalar); f64 when absent.
    #[arg(long, value_enum)]
    pub float: Option<FloatArg>,
    /// Fold the parameters into the code as constants.
    #[arg(long)]
    pub fold_params: bool,
    /// Header-only C: every function `static inline` in `delta_<m>.h`, no .c
    /// files (C only), so that the caller's compiler can inline them.
    #[arg(long)]
    pub c_inline: bool,
    /// How the joint angles' sines and cosines are computed.
    #[arg(long, value_enum, default_value = "libm")]
    pub trig: TrigArg,
    /// Output directory (created if needed).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct OpsArgs {
    /// The model.
    #[arg(long, value_enum)]
    pub model: ModelArg,
    /// The entry point: which half of the state it is given.
    #[arg(long, value_enum, default_value = "mixed")]
    pub form: InputForm,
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

impl InputForm {
    /// The generator's form.
    pub fn form(self) -> delta_codegen::signature::Form {
        use delta_codegen::signature::Form;
        match self {
            InputForm::Mixed => Form::Mixed,
            InputForm::Joint => Form::Joint,
            InputForm::Cartesian => Form::Cartesian,
        }
    }
}

impl ModelArg {
    /// The generator's model.
    pub fn model(self) -> delta_codegen::models::Model {
        use delta_codegen::models::Model;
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

/// The columns of the input file, or the entry point's form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum InputForm {
    /// x..zdd and th1..thdd3 (the paper's form).
    Mixed,
    /// th1..thdd3 only.
    Joint,
    /// x..zdd only.
    Cartesian,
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
    #[arg(long, value_enum, default_value = "mixed")]
    pub input_form: InputForm,
    /// Robot parameters (TOML, keys of MODEL.md section 2); the D3-1200 when absent.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Input trajectory (CSV with a header).
    #[arg(long)]
    pub input: PathBuf,
    /// Output torques (CSV: tau1,tau2,tau3,status).
    #[arg(long)]
    pub output: PathBuf,
    /// Mixed input: the largest constraint residual accepted, relative to
    /// l2^2 (default: the square root of machine epsilon, 1.5e-8). A row
    /// within it but beyond the models' own tolerance is evaluated from its
    /// joint half.
    #[arg(long, value_name = "REL")]
    pub consistency_tol: Option<f64>,
    /// Mixed input: recompute the other half of each row's state from the
    /// named half (forward or inverse kinematics and the rate maps), then
    /// evaluate.
    #[arg(long, value_enum)]
    pub project: Option<Projection>,
}

/// Which half of a mixed state to keep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Projection {
    /// Keep th..thdd; recompute x..xdd.
    Joint,
    /// Keep x..xdd; recompute th..thdd.
    Cartesian,
}
