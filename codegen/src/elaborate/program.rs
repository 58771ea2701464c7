//! The program types: a model and its entry points as elaboration leaves
//! them and every backend reads them, with the cases of the self-test
//! (their calls' layout is [`super::selftest`]).

use super::{Block, Expr, Program};
use crate::derive::Model;
use crate::graph::ops::OpCounts;
use crate::signature::{Factor, Signature, Status};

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
    pub selftest: Option<SelfTest>,
}

impl ModelProgram {
    /// The first entry point, whose counts the reports quote.
    pub fn first(&self) -> Result<&EntryProgram, String> {
        self.entries.first().ok_or_else(|| format!("{}: no entry point", self.model))
    }
}

/// One call of the self-test.
#[derive(Clone, Debug, PartialEq)]
pub struct SelfCase {
    /// The entry point it calls.
    pub entry: String,
    /// What the state is, for the comment beside it.
    pub what: &'static str,
    /// The inputs, in the signature's input order.
    pub inputs: Vec<f64>,
    /// The status the call must return.
    pub status: Status,
    /// On [`Status::Ok`], the primary outputs, then (for an entry point that
    /// returns the other half of the state) the state outputs, each in the
    /// signature's order; on a failure, zeros for the primary outputs (the
    /// call must leave them as they were) and no state.
    pub primary: Vec<f64>,
    /// See `primary`.
    pub state: Vec<f64>,
}

/// The cases of one robot of a model's self-test, and its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotTest {
    /// Which robot, for the comment beside its block.
    pub what: &'static str,
    /// One value per entry of [`PARAMS`](crate::signature::PARAMS), in its order.
    pub params: Vec<f64>,
    /// The calls, in order.
    pub cases: Vec<SelfCase>,
}

impl RobotTest {
    /// The number of results the robot's cases compare, a status counted
    /// as one: what they count when nothing agrees (prepare refused).
    pub fn results(&self) -> usize {
        self.cases.iter().map(|c| 1 + c.primary.len() + c.state.len()).sum()
    }
}

/// Every case of one model's self-test: the robot the code is generated for
/// and, unless its parameters are folded, a synthetic robot with every
/// parameter non-zero and distinct (joint friction, rotor inertia, gear,
/// payload, unequal masses), so that no term of the torques can be wrong
/// unseen because the robot of `--params` has it at zero.
#[derive(Clone, Debug, PartialEq)]
pub struct SelfTest {
    /// The robots, the generated one first.
    pub robots: Vec<RobotTest>,
}

impl SelfTest {
    /// The number of calls.
    pub fn cases(&self) -> usize {
        self.robots.iter().map(|r| r.cases.len()).sum()
    }
}

/// Scalar type of the emitted code (C and Structured Text: the Rust is generic).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Float {
    /// `double` (`LREAL`).
    #[default]
    F64,
    /// `float` (`REAL`), with `f` literals and `sinf`, `cosf`, ... in C.
    F32,
}

impl Float {
    /// A literal of the build's type, exactly as the Rust `T::from_f64`
    /// rounds it: `spell` writes the shortest round-trip digits of its
    /// magnitude in the language's form, and a negative value is
    /// parenthesised, `(-1.5)`.
    pub(crate) fn literal(self, v: f64, spell: impl Fn(String) -> String) -> Result<String, String> {
        if !v.is_finite() {
            return Err(format!("cannot emit the non-finite constant {v}"));
        }
        let digits = match self {
            Float::F64 => format!("{:?}", v.abs()),
            Float::F32 => format!("{:?}", (v as f32).abs()),
        };
        let text = spell(digits);
        Ok(if v.is_sign_negative() && v != 0.0 { format!("(-{text})") } else { text })
    }
}
