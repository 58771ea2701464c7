//! Emitters: an optimised graph, elaborated once into straight-line
//! statements ([`elaborate`]), written by a [`Backend`] for each target
//! language ([`rust`], [`c`]). A third target is a new backend, not a fork.

pub mod c;
pub mod elaborate;
pub mod rust;

use crate::models::Model;
use crate::ops::OpCounts;
use elaborate::Program;

/// Scalar type of the emitted code (C only: the Rust is generic).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Float {
    /// `double`.
    #[default]
    F64,
    /// `float`, with `f` literals and `sinf`, `cosf`, ...
    F32,
}

/// One model, ready to be written: the elaborated programs of the mixed
/// entry point without and with an external force.
#[derive(Clone, Debug)]
pub struct ModelProgram {
    /// Which model.
    pub model: Model,
    /// `tau_mixed`.
    pub plain: Program,
    /// `tau_mixed_ext` (with `h_ext`); its coefficients follow those of `plain`.
    pub with_force: Program,
    /// Computes the coefficients of both programs (`plain`'s first), shared
    /// work once; empty when parameters are folded.
    pub prepare: elaborate::Block,
    /// Operations of `prepare`.
    pub prepare_counts: OpCounts,
    /// Per-evaluation operations of the torques alone (the model's work).
    pub model_counts: OpCounts,
    /// Per-evaluation operations of the input checks (constraint residuals)
    /// beyond the model's work.
    pub check_counts: OpCounts,
}

/// A file a backend writes: a path relative to the output directory, and its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct File {
    /// Relative path.
    pub path: String,
    /// Contents.
    pub text: String,
}

/// A target language.
pub trait Backend {
    /// The files for `models` (every model's files plus shared ones).
    fn files(&self, models: &[ModelProgram]) -> Result<Vec<File>, String>;
}

/// The name of a model's generated type: `Simplified`, `Full`, `PaperForm`.
pub fn type_name(m: Model) -> &'static str {
    match m {
        Model::Simplified => "Simplified",
        Model::Full => "Full",
        Model::PaperForm => "PaperForm",
    }
}

/// The module / file stem of a model: `simplified`, `full`, `paper_form`.
pub fn module_name(m: Model) -> &'static str {
    match m {
        Model::Simplified => "simplified",
        Model::Full => "full",
        Model::PaperForm => "paper_form",
    }
}
