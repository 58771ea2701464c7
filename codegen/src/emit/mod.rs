//! Emitters: the programs of the elaboration stage ([`crate::elaborate`]:
//! straight-line statements, the check and self-test plans), written by a
//! [`Backend`] for each target language ([`rust`], [`c`], [`st`]). A
//! backend only spells the plans: a new target is one file of spelling, not
//! a fork.

pub mod c;
mod c_trig;
mod plcopen;
pub mod rust;
pub mod st;

use crate::derive::Model;
/// The check plan and the self-test plan the backends spell (defined by
/// the elaboration stage; named here too, where the backends' users look).
pub use crate::elaborate::program::{EntryProgram, Float, ModelProgram};
use crate::elaborate::Expr;
pub use crate::elaborate::{checks, selftest};
use crate::graph::op::{Notation, Op};
use crate::signature::Signature;

/// How a backend with infix operators and fully parenthesised expressions
/// (C, Structured Text) spells the leaves and functions of an expression;
/// [`Spelling::spell`] writes the whole expression.
pub(crate) trait Spelling {
    /// A parameter (in the prepare step).
    fn param(&self, name: &str) -> Result<String, String>;
    /// Coefficient `i` of the prepared coefficients.
    fn coef(&self, i: usize) -> String;
    /// A literal of the build's type.
    fn lit(&self, v: f64) -> Result<String, String>;
    /// The function that computes `op`.
    fn call(&self, op: Op) -> Result<String, String>;

    /// `e`, with temporaries named `<temp><n>`; `sig` names the inputs
    /// (`group[i]`), `None` inside the prepare step (which reads none).
    fn spell(&self, e: &Expr, temp: char, sig: Option<&Signature>) -> Result<String, String> {
        Ok(match e {
            Expr::Input(n) => {
                let sig = sig.ok_or(format!("prepare reads the input {n}"))?;
                let (group, i) = sig.slot(n)?;
                format!("{group}[{i}]")
            }
            Expr::Param(n) => self.param(n)?,
            Expr::Coef(i) => self.coef(*i),
            Expr::Const(v) => self.lit(*v)?,
            Expr::Temp(i) => format!("{temp}{i}"),
            Expr::Unary(op, a) => {
                let a = self.spell(a, temp, sig)?;
                match op.notation() {
                    Notation::Prefix(sym) => format!("({sym}{a})"),
                    Notation::Call(_) => format!("{}({a})", self.call(*op)?),
                    Notation::Infix(..) => return Err(format!("{op} is written between two operands")),
                }
            }
            Expr::Binary(op, a, b) => {
                let (a, b) = (self.spell(a, temp, sig)?, self.spell(b, temp, sig)?);
                match op.notation() {
                    Notation::Infix(sym, _) => format!("({a} {sym} {b})"),
                    Notation::Call(_) => format!("{}({a}, {b})", self.call(*op)?),
                    Notation::Prefix(_) => return Err(format!("{op} takes one operand")),
                }
            }
        })
    }
}

/// How the emitted code computes the sine and cosine of an angle.
///
/// The table kernel is the default: it is as accurate as glibc's `sin` and
/// `cos` (within 1.25 ulp, measured at most 0.97) and, inlined into the
/// evaluation, faster on the machine this project is measured on
/// (BENCHMARKS.md); the math library stays available for angles far outside
/// the workspace or a caller who wants its own libm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Trig {
    /// Both from one call of the bounded-range table kernel of
    /// `delta_runtime::trig` (within 1.25 ulp; libm outside
    /// `|x| <= 5 pi / 4`): `Real::sin_cos_poly` in Rust, `delta_sincos`
    /// (in `delta_common.h`) in C.
    #[default]
    Poly,
    /// The math library's `sin` and `cos`, one call each.
    Libm,
}

/// A file a backend writes: a path relative to the output directory, and its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct File {
    /// Relative path.
    pub path: String,
    /// Contents.
    pub text: String,
}

/// The Structured Text files `files` (as [`st::StBackend`] writes them) as
/// one PLCopen XML project, `<name>.xml`.
pub fn plcopen_project(files: &[File], name: &str) -> Result<File, String> {
    plcopen::project(files, name)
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

/// `text` broken into lines of at most `width` characters, at spaces: the
/// comments of every backend.
pub(crate) fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.len() + 1 + word.len() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}
