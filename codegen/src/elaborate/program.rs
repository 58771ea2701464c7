//! The program types: a model and its entry points as elaboration leaves
//! them and every backend reads them.

use super::{selftest, Block, Expr, Program};
use crate::graph::ops::OpCounts;
use crate::models::Model;
use crate::signature::{Factor, Signature};

/// One entry point, ready to be written.
#[derive(Clone, Debug)]
pub struct EntryProgram {
    /// Its interface.
    pub signature: Signature,
    /// Its statements; coefficient `k[i]` is slot `i` of the model's `prepare`.
    pub program: Program,
    /// Per-evaluation operations of the torques alone (the model's work).
    pub model_counts: OpCounts,
    /// Per-evaluation operations of the input checks beyond the model's work.
    pub check_counts: OpCounts,
    /// For each guard of the signature, its tolerance's index in
    /// [`ModelProgram::tolerances`] (`None`: compared with zero).
    pub guard_tolerances: Vec<Option<usize>>,
    /// The inputs (scalar names, `xd`, `thd2`) that neither the torques nor
    /// a checked value read (M_s has no velocity terms, for one): a
    /// non-finite value there would show nowhere, so they are tested before
    /// any arithmetic.
    pub unread_inputs: Vec<&'static str>,
}

/// One model, ready to be written: its entry points and the `prepare` step
/// they share.
#[derive(Clone, Debug)]
pub struct ModelProgram {
    /// Which model.
    pub model: Model,
    /// The entry points, in the model's order (the first is the plain mixed form).
    pub entries: Vec<EntryProgram>,
    /// Computes every coefficient slot once per robot; empty when parameters
    /// are folded.
    pub prepare: Block,
    /// Operations of `prepare`.
    pub prepare_counts: OpCounts,
    /// The number of coefficient slots.
    pub coefficients: usize,
    /// The guards' tolerances, each distinct one once: a factor of the
    /// build's machine epsilon times a parameter-only value (a coefficient,
    /// or a literal when folded), negated when the flag is set (for the
    /// guards `v >= -tol`). They follow the coefficients.
    pub tolerances: Vec<(Factor, Expr, bool)>,
    /// The parameter values, when folded into the code.
    pub folded: Option<Vec<(String, f64)>>,
    /// The cases of the on-target self-test (`delta_<m>_selftest` in C and
    /// Structured Text), when it is emitted.
    pub selftest: Option<selftest::SelfTest>,
}

impl ModelProgram {
    /// The first entry point, whose counts the reports quote.
    pub fn first(&self) -> Result<&EntryProgram, String> {
        self.entries.first().ok_or_else(|| format!("{}: no entry point", self.model))
    }
}
