//! The checked order of an entry point: check, then compute.
//!
//! Elaboration orders statements for short live ranges; a controller that
//! runs with floating-point traps on (TwinCAT stops on an invalid operation
//! or a division by zero) also needs every operation's argument to be in its
//! domain *before* the operation runs. [`plan`] reorders one entry point's
//! statements into runs separated by checks, the one plan every backend
//! spells:
//!
//! - each guard of the signature (in the signature's order) comes right
//!   after the statements its value needs, and before anything else, so a
//!   value that only a passed guard makes safe (the reciprocal of a
//!   determinant, the root of a discriminant) is computed after that guard;
//! - a divisor, a root's argument or an arc sine's argument that no earlier
//!   check proves to be in the operation's domain gets a check of its own
//!   ([`Step::Domain`]) just before its first use, failing as a singular
//!   configuration: the closed form itself breaks down there;
//! - the finiteness guards of the results come last.
//!
//! The inputs are tested before all of this (finite and at most
//! [`INPUT_BOUND`] in magnitude, with comparisons that are quiet for NaN),
//! so no value reaching a check is NaN and no product of inputs overflows:
//! no comparison signals, and each check's status decides the result.

use super::{Block, Expr, Program, Stmt};
use crate::graph::op::Op;
use crate::signature::{OutputId, OutputKind, Signature, Status, Test};
use std::collections::{HashMap, HashSet};

/// The largest magnitude an input may have (the runtime's, which the
/// hand-derived implementation applies too): beyond it every entry point
/// returns the invalid-input status before any arithmetic.
pub use delta_runtime::state::INPUT_BOUND;

/// A domain an operation's argument must lie in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// A divisor: `v != 0`.
    NonZero,
    /// A square root's argument: `v >= 0`.
    NonNegative,
    /// An arc sine's or arc cosine's argument: `|v| <= 1`.
    Unit,
}

/// One step of a checked evaluation, in the order a backend writes them.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// Straight-line statements (a backend writes them as it writes a block).
    Run(Block),
    /// Binds a named output (a guarded value or a result) to its value.
    Bind(OutputId, Expr),
    /// Guard `i` of the signature (never a finiteness guard): when it
    /// fails, its status, and nothing after it runs.
    Guard(usize),
    /// The finiteness guards of the results (these guards of the
    /// signature), as one test: the invalid-input status when a result is
    /// not finite.
    Finite(Vec<usize>),
    /// The value must lie in the domain, else the singular status, and
    /// nothing after it runs.
    Domain(Domain, Expr),
}

/// The checked order of `program`'s per-evaluation block for `sig`. The
/// on-request block (the other half of the state) runs after every check;
/// an operation there that no check covers is an error, as no status could
/// be returned for it once the results are written.
pub fn plan(program: &Program, sig: &Signature) -> Result<Vec<Step>, String> {
    let eval = &program.eval;
    let mut p = Planner::new(eval);
    // The sines and cosines of the inputs (the joint angles) first: they
    // cannot fail on a bounded input, and together a backend can compute
    // two of them in one call (the Rust's two-angle kernel).
    for s in &eval.stmts {
        if matches!(&s.value, Expr::Unary(Op::Sin | Op::Cos, a) if !a.any(&|e| matches!(e, Expr::Temp(_)))) {
            p.temp(s.temp);
        }
    }
    for (i, g) in sig.guards.iter().enumerate() {
        if g.test == Test::Finite {
            continue;
        }
        let value = eval.result(g.output)?.clone();
        p.expr(&value);
        p.flush();
        p.steps.push(Step::Bind(g.output, value.clone()));
        p.steps.push(Step::Guard(i));
        p.facts.learn(g.test, g.tolerance.is_some(), &value, &p.defs);
    }
    for s in &eval.stmts {
        p.temp(s.temp);
    }
    let bound: HashSet<OutputId> = sig.guards.iter().filter(|g| g.test != Test::Finite).map(|g| g.output).collect();
    for (name, value) in &eval.results {
        let checked =
            sig.outputs.iter().any(|o| o.id == *name && matches!(o.kind, OutputKind::Primary | OutputKind::Check));
        if checked && !bound.contains(name) {
            p.expr(value);
            p.flush();
            p.steps.push(Step::Bind(*name, value.clone()));
        }
    }
    p.flush();
    let finite: Vec<usize> = (0..sig.guards.len()).filter(|&i| sig.guards[i].test == Test::Finite).collect();
    if !finite.is_empty() {
        p.steps.push(Step::Finite(finite));
    }
    // The state block: every domain must already be proven.
    let mut later = Planner::new(&program.state);
    later.facts = p.facts.clone();
    later.defs.extend(p.defs.iter().map(|(k, v)| (*k, v.clone())));
    for s in &program.state.stmts {
        later.temp(s.temp);
    }
    for (_, v) in &program.state.results {
        later.expr(v);
    }
    if let Some(Step::Domain(d, v)) = later.steps.iter().find(|s| matches!(s, Step::Domain(..))) {
        return Err(format!("{}: the state part needs a check the results do not make ({d:?} of {v:?})", sig.name));
    }
    Ok(p.steps)
}

/// A check step as the comparisons it makes, in no language: each backend
/// spells the operands and operators ([`Comparison`]) and returns `status`
/// when the conjunction fails.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckTest<'a> {
    /// Every one must hold.
    pub all: Vec<Comparison<'a>>,
    /// What the entry point returns when one does not.
    pub status: Status,
    /// The guard's arm, when it names one (a mixed state's constraint).
    pub arm: Option<u8>,
}

/// One comparison of a [`CheckTest`].
#[derive(Clone, Debug, PartialEq)]
pub enum Comparison<'a> {
    /// `|lhs|` when `abs`, else `lhs`, against `rhs`.
    Compare {
        /// The value tested.
        lhs: Operand<'a>,
        /// Its magnitude is tested.
        abs: bool,
        /// How.
        op: CompareOp,
        /// The bound.
        rhs: Operand<'a>,
    },
    /// The value is finite.
    Finite(Operand<'a>),
}

/// An operand of a [`Comparison`].
#[derive(Clone, Debug, PartialEq)]
pub enum Operand<'a> {
    /// A value of the block (an operation's argument).
    Value(&'a Expr),
    /// The named output bound by [`Step::Bind`] (a guarded value or a result).
    Output(OutputId),
    /// Guard tolerance `k` of the entry point (the model's prepared
    /// tolerances, [`super::program::EntryProgram::guard_tolerances`]).
    Tolerance(usize),
    /// The constant zero.
    Zero,
    /// The constant one.
    One,
}

/// The comparison operators a check uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompareOp {
    /// `!=`
    NotEqual,
    /// `>=`
    AtLeast,
    /// `<=`
    AtMost,
    /// `>`
    Above,
}

/// The comparisons of a check step of `sig`'s plan (`guard_tolerances` the
/// entry point's); an error for a step that computes.
pub fn check_test<'a>(
    sig: &'a Signature,
    guard_tolerances: &[Option<usize>],
    step: &'a Step,
) -> Result<CheckTest<'a>, String> {
    use CompareOp::*;
    let compare = |lhs, abs, op, rhs| Comparison::Compare { lhs, abs, op, rhs };
    Ok(match step {
        Step::Domain(d, v) => {
            let v = Operand::Value(v);
            let c = match d {
                Domain::NonZero => compare(v, false, NotEqual, Operand::Zero),
                Domain::NonNegative => compare(v, false, AtLeast, Operand::Zero),
                Domain::Unit => compare(v, true, AtMost, Operand::One),
            };
            CheckTest { all: vec![c], status: Status::Singular, arm: None }
        }
        Step::Finite(js) => CheckTest {
            all: js.iter().map(|&j| Comparison::Finite(Operand::Output(sig.guards[j].output))).collect(),
            status: Status::Invalid,
            arm: None,
        },
        Step::Guard(j) => {
            let g = &sig.guards[*j];
            let v = Operand::Output(g.output);
            let tol = guard_tolerances.get(*j).copied().flatten().map_or(Operand::Zero, Operand::Tolerance);
            let c = match g.test {
                Test::AbsAtMost => compare(v, true, AtMost, tol),
                Test::AbsAbove => compare(v, true, Above, tol),
                Test::Above => compare(v, false, Above, tol),
                // The tolerance of these guards is stored negated.
                Test::AtLeast => compare(v, false, AtLeast, tol),
                Test::Finite => return Err("a finiteness guard outside the results' test".into()),
            };
            CheckTest { all: vec![c], status: g.status, arm: g.arm }
        }
        Step::Run(_) | Step::Bind(..) => return Err("a step that computes is not a check".into()),
    })
}

/// How a C-like backend (C, Structured Text) writes a [`CheckTest`]: its
/// operands, `abs`, `isfinite`, the operators and the conjunction.
pub trait CheckSpelling {
    /// An operand.
    fn operand(&self, o: &Operand<'_>) -> Result<String, String>;
    /// `|v|`.
    fn abs(&self, v: &str) -> String;
    /// `v` is finite.
    fn finite(&self, v: &str) -> String;
    /// `!=` (the other operators are the same in C and Structured Text).
    fn not_equal(&self) -> &'static str;
    /// The conjunction, with its spaces.
    fn and(&self) -> &'static str;

    /// The test of `t`, which holds when the check passes.
    fn spell_test(&self, t: &CheckTest<'_>) -> Result<String, String> {
        let one = |c: &Comparison<'_>| -> Result<String, String> {
            Ok(match c {
                Comparison::Finite(v) => self.finite(&self.operand(v)?),
                Comparison::Compare { lhs, abs, op, rhs } => {
                    let l = self.operand(lhs)?;
                    let l = if *abs { self.abs(&l) } else { l };
                    let op = match op {
                        CompareOp::NotEqual => self.not_equal(),
                        CompareOp::AtLeast => ">=",
                        CompareOp::AtMost => "<=",
                        CompareOp::Above => ">",
                    };
                    format!("{l} {op} {}", self.operand(rhs)?)
                }
            })
        };
        Ok(t.all.iter().map(one).collect::<Result<Vec<_>, _>>()?.join(self.and()))
    }
}

/// The comparisons one call makes on the way to its results, beside the
/// arithmetic that the operation counts measure: each is a test and a
/// branch, no floating-point operation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CheckCounts {
    /// One magnitude test per input.
    pub inputs: usize,
    /// The signature's guards (a finiteness guard per result included).
    pub guards: usize,
    /// The domain checks of the plan.
    pub domains: usize,
}

/// The checks of `program`'s plan for `sig`.
pub fn counts(program: &Program, sig: &Signature) -> Result<CheckCounts, String> {
    let domains = plan(program, sig)?.iter().filter(|s| matches!(s, Step::Domain(..))).count();
    Ok(CheckCounts { inputs: sig.inputs().count(), guards: sig.guards.len(), domains })
}

struct Planner<'b> {
    block: &'b Block,
    /// Each temporary's statement in the block.
    index: HashMap<usize, usize>,
    /// Each temporary's value, for the proofs.
    defs: HashMap<usize, Expr>,
    emitted: Vec<bool>,
    facts: Facts,
    /// The statements since the last check.
    run: Vec<Stmt>,
    steps: Vec<Step>,
}

impl<'b> Planner<'b> {
    fn new(block: &'b Block) -> Self {
        let index = block.stmts.iter().enumerate().map(|(i, s)| (s.temp, i)).collect();
        let defs = block.stmts.iter().map(|s| (s.temp, s.value.clone())).collect();
        Planner {
            block,
            index,
            defs,
            emitted: vec![false; block.stmts.len()],
            facts: Facts::default(),
            run: Vec::new(),
            steps: Vec::new(),
        }
    }

    /// Ends the current run of statements.
    fn flush(&mut self) {
        if !self.run.is_empty() {
            let stmts = std::mem::take(&mut self.run);
            self.steps.push(Step::Run(Block { stmts, results: Vec::new() }));
        }
    }

    /// Makes every temporary `e` reads available, then checks `e`'s own
    /// operations.
    fn expr(&mut self, e: &Expr) {
        let mut temps = Vec::new();
        e.walk(&mut |x| {
            if let Expr::Temp(t) = x {
                temps.push(*t);
            }
        });
        for t in temps {
            self.temp(t);
        }
        self.domains(e);
    }

    /// Emits the statement of temporary `t` (and what it needs), once. A
    /// sine and a cosine of one angle stay adjacent, so that a backend can
    /// still compute them in one call.
    fn temp(&mut self, t: usize) {
        let Some(&i) = self.index.get(&t) else { return };
        let block = self.block;
        // The sine of a pair (elaboration writes it just before its cosine).
        let paired = |i: usize| match (&block.stmts[i].value, block.stmts.get(i + 1).map(|n| &n.value)) {
            (Expr::Unary(Op::Sin, a), Some(Expr::Unary(Op::Cos, b))) => a == b,
            _ => false,
        };
        let i = if i > 0 && paired(i - 1) { i - 1 } else { i };
        if self.emitted[i] {
            return;
        }
        let pair = paired(i);
        self.emitted[i] = true;
        if pair {
            self.emitted[i + 1] = true;
        }
        let s = &block.stmts[i];
        self.expr(&s.value);
        self.run.push(s.clone());
        if pair {
            self.run.push(block.stmts[i + 1].clone());
        }
    }

    /// A check for each operation of `e` whose argument no earlier check
    /// proves in its domain, innermost first.
    fn domains(&mut self, e: &Expr) {
        match e {
            Expr::Unary(op, a) => {
                self.domains(a);
                match op {
                    Op::Sqrt => self.require(Domain::NonNegative, a),
                    Op::Asin | Op::Acos => self.require(Domain::Unit, a),
                    _ => {}
                }
            }
            Expr::Binary(op, a, b) => {
                self.domains(a);
                self.domains(b);
                if *op == Op::Div {
                    self.require(Domain::NonZero, b);
                }
            }
            _ => {}
        }
    }

    fn require(&mut self, d: Domain, v: &Expr) {
        let proven = match d {
            Domain::NonZero => self.facts.nonzero(v, &self.defs),
            Domain::NonNegative => self.facts.nonneg(v, &self.defs),
            Domain::Unit => self.facts.unit.contains(&key(v)),
        };
        if !proven {
            self.flush();
            self.steps.push(Step::Domain(d, v.clone()));
            match d {
                Domain::NonZero => self.facts.learn_nonzero(v, &self.defs),
                Domain::NonNegative => self.facts.learn_nonneg(v, &self.defs),
                Domain::Unit => {
                    self.facts.unit.insert(key(v));
                }
            }
        }
    }
}

/// What the checks so far prove of values, by their expressions.
#[derive(Clone, Debug, Default)]
struct Facts {
    nonzero: HashSet<String>,
    positive: HashSet<String>,
    nonneg: HashSet<String>,
    unit: HashSet<String>,
}

fn key(e: &Expr) -> String {
    format!("{e:?}")
}

impl Facts {
    /// What a passed guard proves of its value.
    fn learn(&mut self, test: Test, has_tolerance: bool, v: &Expr, defs: &HashMap<usize, Expr>) {
        match test {
            // Tolerances are non-negative multiples of parameter magnitudes.
            Test::AbsAbove => self.learn_nonzero(v, defs),
            Test::Above => self.learn_positive(v, defs),
            // With a tolerance, `v >= -tol`: a small negative value passes.
            Test::AtLeast if !has_tolerance => self.learn_nonneg(v, defs),
            _ => {}
        }
    }

    /// `v != 0`, and what follows: the factors of a non-zero product are
    /// non-zero (exactly so in floating point), a non-zero root has a
    /// positive argument.
    fn learn_nonzero(&mut self, v: &Expr, defs: &HashMap<usize, Expr>) {
        self.nonzero.insert(key(v));
        match v {
            Expr::Temp(t) => {
                if let Some(d) = defs.get(t) {
                    self.learn_nonzero(d, defs);
                }
            }
            Expr::Unary(Op::Neg, a) => self.learn_nonzero(a, defs),
            Expr::Unary(Op::Sqrt, a) => self.learn_positive(a, defs),
            Expr::Binary(Op::Mul, a, b) => {
                self.learn_nonzero(a, defs);
                self.learn_nonzero(b, defs);
            }
            Expr::Binary(Op::Div, a, _) => self.learn_nonzero(a, defs),
            _ => {}
        }
    }

    fn learn_positive(&mut self, v: &Expr, defs: &HashMap<usize, Expr>) {
        self.positive.insert(key(v));
        self.learn_nonzero(v, defs);
        self.learn_nonneg(v, defs);
    }

    fn learn_nonneg(&mut self, v: &Expr, defs: &HashMap<usize, Expr>) {
        self.nonneg.insert(key(v));
        if let Expr::Temp(t) = v {
            if let Some(d) = defs.get(t) {
                self.learn_nonneg(d, defs);
            }
        }
    }

    fn nonzero(&self, v: &Expr, defs: &HashMap<usize, Expr>) -> bool {
        if self.nonzero.contains(&key(v)) || self.positive(v, defs) {
            return true;
        }
        match v {
            Expr::Const(c) => *c != 0.0,
            Expr::Temp(t) => defs.get(t).is_some_and(|d| self.nonzero(d, defs)),
            Expr::Unary(Op::Neg, a) => self.nonzero(a, defs),
            Expr::Unary(Op::Sqrt, a) => self.positive(a, defs),
            Expr::Binary(Op::Mul, a, b) => self.nonzero(a, defs) && self.nonzero(b, defs),
            Expr::Binary(Op::Div, a, _) => self.nonzero(a, defs),
            _ => false,
        }
    }

    fn positive(&self, v: &Expr, defs: &HashMap<usize, Expr>) -> bool {
        if self.positive.contains(&key(v)) {
            return true;
        }
        match v {
            Expr::Const(c) => *c > 0.0,
            Expr::Temp(t) => defs.get(t).is_some_and(|d| self.positive(d, defs)),
            Expr::Unary(Op::Sqrt, a) => self.positive(a, defs),
            Expr::Binary(Op::Mul, a, b) if a == b => self.nonzero(a, defs),
            Expr::Binary(Op::Mul | Op::Div, a, b) => self.positive(a, defs) && self.positive(b, defs),
            Expr::Binary(Op::Add, a, b) => {
                (self.positive(a, defs) && self.nonneg(b, defs)) || (self.nonneg(a, defs) && self.positive(b, defs))
            }
            _ => false,
        }
    }

    fn nonneg(&self, v: &Expr, defs: &HashMap<usize, Expr>) -> bool {
        if self.nonneg.contains(&key(v)) || self.positive.contains(&key(v)) {
            return true;
        }
        match v {
            Expr::Const(c) => *c >= 0.0,
            Expr::Temp(t) => defs.get(t).is_some_and(|d| self.nonneg(d, defs)),
            Expr::Unary(Op::Sqrt, _) => true,
            Expr::Binary(Op::Mul, a, b) if a == b => true,
            Expr::Binary(Op::Mul | Op::Add, a, b) => self.nonneg(a, defs) && self.nonneg(b, defs),
            Expr::Binary(Op::Div, a, b) => self.nonneg(a, defs) && self.positive(b, defs),
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elaborate::elaborate;
    use crate::graph::Graph;

    /// A signature without guards (its outputs are not the test graphs').
    fn bare() -> Signature {
        let mut sig = Signature::energy();
        sig.guards.clear();
        sig
    }

    fn temps(steps: &[Step]) -> Vec<usize> {
        steps
            .iter()
            .flat_map(|s| match s {
                Step::Run(b) => b.stmts.iter().map(|s| s.temp).collect(),
                _ => Vec::new(),
            })
            .collect()
    }

    #[test]
    fn a_root_under_no_guard_gets_its_own_check_and_a_square_needs_none() {
        let mut g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let xx = g.mul(x, x);
        let r = g.sqrt(xx); // a square: proven non-negative
        let s = g.sqrt(y); // unproven
        let q = g.div(r, s); // y >= 0 leaves y = 0: the root may still be zero
        let p = elaborate(&g, &[(crate::signature::OutputId::Kinetic, q)], &[], None).unwrap();
        let steps = plan(&p, &bare()).unwrap();
        let domains: Vec<Domain> =
            steps.iter().filter_map(|s| if let Step::Domain(d, _) = s { Some(*d) } else { None }).collect();
        assert_eq!(domains, vec![Domain::NonNegative, Domain::NonZero], "{steps:?}");
    }

    #[test]
    fn every_statement_is_planned_once() {
        let mut g = Graph::new();
        let x = g.input("x");
        let s = g.sin(x);
        let c = g.cos(x);
        let a = g.mul(s, c);
        let b = g.add(a, s);
        let p = elaborate(&g, &[(crate::signature::OutputId::Tau(1), b)], &[], None).unwrap();
        let steps = plan(&p, &bare()).unwrap();
        let mut planned = temps(&steps);
        planned.sort();
        let mut all: Vec<usize> = p.eval.stmts.iter().map(|s| s.temp).collect();
        all.sort();
        assert_eq!(planned, all);
    }
}
