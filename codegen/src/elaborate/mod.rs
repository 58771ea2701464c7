//! Elaboration: an optimised graph becomes an ordered list of
//! single-assignment statements, the one form every backend writes.
//!
//! - Parameter-only values used per evaluation become *coefficients*,
//!   computed once by a `prepare` step (or, with folded parameters, literal
//!   constants).
//! - A value used more than once, or raised to a power, gets a temporary;
//!   every other value is written inline where it is used, so that each
//!   operation of the graph appears exactly once in the code.
//! - Statements come in the order of a depth-first walk from the outputs, so
//!   a temporary is defined just before its first use (short live ranges).
//! - Dead code never appears: only what the outputs reach is elaborated.
//!
//! The `prepare` step shared by a model's entry points is built here too
//! (`prepare.rs`). Beside the statements, this stage holds the plans every
//! backend spells:
//! the checked order of an entry point and its check tests ([`checks`]),
//! the parameter check ([`params`]) and the self-test's calls
//! ([`selftest`]).

pub mod checks;
pub mod params;
pub(crate) mod prepare;
pub mod program;
pub mod selftest;

use crate::graph::op::Op;
use crate::graph::ops::{dag_counts_where, OpCounts};
use crate::graph::{Graph, Id, Node};
use crate::signature::OutputId;
use std::collections::HashMap;

/// An expression of the elaborated program.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A per-evaluation input, by name (`x`, `thd2`, `hx`, ...).
    Input(String),
    /// A robot parameter, by name (only inside `prepare`).
    Param(String),
    /// Coefficient `k[i]`, computed by `prepare`.
    Coef(usize),
    /// A literal.
    Const(f64),
    /// Temporary `i` of the same step.
    Temp(usize),
    /// A unary operator.
    Unary(Op, Box<Expr>),
    /// A binary operator.
    Binary(Op, Box<Expr>, Box<Expr>),
}

impl Expr {
    /// Every sub-expression, this one first.
    pub fn walk(&self, f: &mut dyn FnMut(&Expr)) {
        f(self);
        match self {
            Expr::Unary(_, a) => a.walk(f),
            Expr::Binary(_, a, b) => {
                a.walk(f);
                b.walk(f);
            }
            _ => {}
        }
    }

    /// Whether any sub-expression satisfies `p`.
    pub fn any(&self, p: &dyn Fn(&Expr) -> bool) -> bool {
        let mut hit = false;
        self.walk(&mut |e| hit |= p(e));
        hit
    }
}

/// `let t<temp> = value;`
#[derive(Clone, Debug, PartialEq)]
pub struct Stmt {
    /// The temporary's number.
    pub temp: usize,
    /// Its value.
    pub value: Expr,
}

/// A straight-line step: statements, then named results.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Block {
    /// The statements, in order.
    pub stmts: Vec<Stmt>,
    /// The results.
    pub results: Vec<(OutputId, Expr)>,
}

impl Block {
    /// The value of the result `id`.
    pub fn result(&self, id: OutputId) -> Result<&Expr, String> {
        self.results.iter().find(|(n, _)| *n == id).map(|r| &r.1).ok_or(format!("output {id} missing"))
    }

    /// The parameter names the block reads, sorted and without repeats.
    pub fn params_used(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut collect = |e: &Expr| {
            if let Expr::Param(n) = e {
                out.push(n.clone());
            }
        };
        for s in &self.stmts {
            s.value.walk(&mut collect);
        }
        for (_, e) in &self.results {
            e.walk(&mut collect);
        }
        out.sort();
        out.dedup();
        out
    }

    /// Whether any statement or result satisfies `p`.
    pub fn any(&self, p: &dyn Fn(&Expr) -> bool) -> bool {
        self.stmts.iter().any(|s| s.value.any(p)) || self.results.iter().any(|(_, e)| e.any(p))
    }

    /// The statements as a backend writes them. With `pair_trig`, each sine
    /// and cosine of one argument together (elaboration writes a pair as
    /// adjacent statements, sine first), for a backend that computes both in
    /// one call; without, every statement on its own.
    pub fn lines(&self, pair_trig: bool) -> Vec<Line<'_>> {
        if !pair_trig {
            return self.stmts.iter().map(Line::Single).collect();
        }
        fn trig(s: &Stmt) -> Option<(Op, &Expr)> {
            match &s.value {
                Expr::Unary(op @ (Op::Sin | Op::Cos), a) => Some((*op, &**a)),
                _ => None,
            }
        }
        let mut out = Vec::new();
        let mut i = 0;
        while i < self.stmts.len() {
            let s = &self.stmts[i];
            i += 1;
            out.push(match trig(s) {
                None => Line::Single(s),
                Some((Op::Sin, arg)) => match self.stmts.get(i).and_then(|n| trig(n).map(|t| (n, t))) {
                    Some((n, (Op::Cos, other))) if other == arg => {
                        i += 1;
                        Line::SinCos { arg, sin: Some(s.temp), cos: Some(n.temp) }
                    }
                    _ => Line::SinCos { arg, sin: Some(s.temp), cos: None },
                },
                Some((_, arg)) => Line::SinCos { arg, sin: None, cos: Some(s.temp) },
            });
        }
        out
    }
}

/// A statement as a backend writes it: see [`Block::lines`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Line<'b> {
    /// `let t<temp> = value;`
    Single(&'b Stmt),
    /// The sine and the cosine of `arg` into these temporaries (the
    /// program uses at least one of them).
    SinCos {
        /// The angle.
        arg: &'b Expr,
        /// The sine's temporary.
        sin: Option<usize>,
        /// The cosine's temporary.
        cos: Option<usize>,
    },
}

/// An elaborated program: `eval` (inputs and coefficients to outputs), and
/// the parameter-only nodes of its graph that are its coefficients `k[i]`
/// (the pipeline's shared `prepare` step computes them).
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// Computes the outputs every call returns.
    pub eval: Block,
    /// Computes, after `eval`, the outputs returned only on request.
    pub state: Block,
    /// Coefficient `k[i]` is node `coefficients[i]` of the program's graph
    /// before the coefficients are renumbered into a shared `prepare` step
    /// (empty when parameters are folded: they are literals then).
    pub(crate) coefficients: Vec<Id>,
    /// Operations per evaluation, every output of `eval` included.
    pub eval_counts: OpCounts,
    /// The parameter values, when folded.
    pub folded: Option<Vec<(String, f64)>>,
}

impl Program {
    /// Renumbers the coefficients: `k[i]` becomes `k[slots[i]]`, the slot of
    /// coefficient `i` in a `prepare` step shared with other programs.
    pub fn renumber_coefficients(&mut self, slots: &[usize]) {
        fn walk(e: &mut Expr, slots: &[usize]) {
            match e {
                Expr::Coef(i) => *i = slots.get(*i).copied().unwrap_or(*i),
                Expr::Unary(_, a) => walk(a, slots),
                Expr::Binary(_, a, b) => {
                    walk(a, slots);
                    walk(b, slots);
                }
                _ => {}
            }
        }
        for b in [&mut self.eval, &mut self.state] {
            for s in &mut b.stmts {
                walk(&mut s.value, slots);
            }
            for (_, e) in &mut b.results {
                walk(e, slots);
            }
        }
    }
}

/// A block computing `roots` (results `k0, k1, ...`) with every node of `g`
/// available: the parameter-only `prepare` step.
pub(crate) fn block(g: &Graph, roots: &[Id]) -> Block {
    let everything = |_: usize| true;
    let mut e = Elaborator::new(g, roots, roots, &everything);
    let results = roots
        .iter()
        .enumerate()
        .map(|(i, &id)| {
            let ex = e.expr(id, &mut |_| None);
            (OutputId::Coef(i as u32), ex)
        })
        .collect();
    e.block.results = results;
    e.block
}

struct Elaborator<'g> {
    g: &'g Graph,
    temps: Vec<Option<usize>>,
    needs_temp: Vec<bool>,
    /// For the argument of a sine and a cosine that are both elaborated in
    /// the same part (every call, or on request), the two nodes.
    sin_cos: HashMap<Id, (Id, Id)>,
    block: Block,
    next: usize,
}

impl<'g> Elaborator<'g> {
    /// `main` are the roots of the outputs every call computes (a subset of `roots`).
    fn new(g: &'g Graph, roots: &[Id], main: &[Id], within: &dyn Fn(usize) -> bool) -> Self {
        let live = g.reachable(roots);
        let main_live = g.reachable(main);
        let mut uses = vec![0usize; g.len()];
        let mut powered = vec![false; g.len()];
        // Divisors and the arguments of roots and arc sines: a temporary
        // each, so that a backend's domain check reads the value the
        // operation then uses instead of computing it twice (emit::checks).
        let mut domain_arg = vec![false; g.len()];
        let (mut sines, mut cosines) = (HashMap::new(), HashMap::new());
        for (k, node) in g.nodes().iter().enumerate() {
            if live[k] && within(k) {
                for c in node.children() {
                    uses[c.index()] += 1;
                }
                match node {
                    Node::Powi(a, _) => powered[a.index()] = true,
                    Node::Binary(Op::Div, _, b) => domain_arg[b.index()] = true,
                    Node::Unary(Op::Sqrt | Op::Asin | Op::Acos, a) => domain_arg[a.index()] = true,
                    Node::Unary(Op::Sin, a) => {
                        sines.insert(*a, Id(k as u32));
                    }
                    Node::Unary(Op::Cos, a) => {
                        cosines.insert(*a, Id(k as u32));
                    }
                    _ => {}
                }
            }
        }
        for r in roots {
            uses[r.index()] += 1;
        }
        let sin_cos = sines
            .into_iter()
            .filter_map(|(a, s)| {
                let c = *cosines.get(&a)?;
                (main_live[s.index()] == main_live[c.index()]).then_some((a, (s, c)))
            })
            .collect();
        let needs_temp = (0..g.len())
            .map(|k| match g.nodes()[k] {
                Node::Const(_) | Node::Input(_) | Node::Param(_) => false,
                // Every sine and cosine is a statement of its own, so that a
                // backend can compute a pair in one call.
                Node::Unary(Op::Sin | Op::Cos, _) => true,
                _ => uses[k] > 1 || powered[k] || domain_arg[k],
            })
            .collect();
        Elaborator { g, temps: vec![None; g.len()], needs_temp, sin_cos, block: Block::default(), next: 0 }
    }

    fn bind(&mut self, id: Id, e: Expr) -> Expr {
        let t = self.next;
        self.next += 1;
        self.block.stmts.push(Stmt { temp: t, value: e });
        self.temps[id.index()] = Some(t);
        Expr::Temp(t)
    }

    /// The expression of node `id`, binding temporaries on the way.
    fn expr(&mut self, id: Id, leaf: &mut dyn FnMut(Id) -> Option<Expr>) -> Expr {
        if let Some(t) = self.temps[id.index()] {
            return Expr::Temp(t);
        }
        if let Some(e) = leaf(id) {
            return e;
        }
        let node = self.g.node(id);
        if let Node::Unary(Op::Sin | Op::Cos, a) = node {
            if let Some(&(sin, cos)) = self.sin_cos.get(&a) {
                // Both, sine first, in adjacent statements.
                let arg = self.expr(a, leaf);
                self.bind(sin, Expr::Unary(Op::Sin, Box::new(arg.clone())));
                self.bind(cos, Expr::Unary(Op::Cos, Box::new(arg)));
                return self.expr(id, leaf);
            }
        }
        let e = match node {
            Node::Const(bits) => Expr::Const(f64::from_bits(bits)),
            Node::Input(k) => Expr::Input(self.g.inputs()[k as usize].clone()),
            Node::Param(k) => Expr::Param(self.g.params()[k as usize].clone()),
            Node::Unary(op, a) => Expr::Unary(op, Box::new(self.expr(a, leaf))),
            Node::Binary(op, a, b) => {
                let x = self.expr(a, leaf);
                Expr::Binary(op, Box::new(x), Box::new(self.expr(b, leaf)))
            }
            Node::Powi(a, n) => {
                let base = self.expr(a, leaf);
                let mut acc = base.clone();
                for _ in 1..n.unsigned_abs() {
                    acc = Expr::Binary(Op::Mul, Box::new(acc), Box::new(base.clone()));
                }
                if n < 0 {
                    Expr::Binary(Op::Div, Box::new(Expr::Const(1.0)), Box::new(acc))
                } else {
                    acc
                }
            }
        };
        if self.needs_temp[id.index()] {
            self.bind(id, e)
        } else {
            e
        }
    }
}

/// Elaborates the named `outputs` of `g`. With `folded` parameter values
/// (name, value), coefficients become literals and `prepare` is empty.
pub(crate) fn elaborate(
    g: &Graph,
    outputs: &[(OutputId, Id)],
    deferred: &[bool],
    folded: Option<&[(String, f64)]>,
) -> Result<Program, String> {
    let param_only = g.param_only();
    let is_deferred = |k: usize| deferred.get(k).copied().unwrap_or(false);
    let roots: Vec<Id> = outputs.iter().map(|o| o.1).collect();
    let live = g.reachable(&roots);

    // Coefficients: parameter-only, non-constant nodes with a per-evaluation
    // parent (or that are outputs), in graph order.
    let mut frontier: Vec<Id> = Vec::new();
    let mut is_frontier = vec![false; g.len()];
    let mut mark = |k: usize, frontier: &mut Vec<Id>| {
        if param_only[k] && !matches!(g.nodes()[k], Node::Const(_)) && !is_frontier[k] {
            is_frontier[k] = true;
            frontier.push(Id(k as u32));
        }
    };
    for (k, node) in g.nodes().iter().enumerate() {
        if live[k] && !param_only[k] {
            for c in node.children() {
                mark(c.index(), &mut frontier);
            }
        }
    }
    for r in &roots {
        mark(r.index(), &mut frontier);
    }
    frontier.sort();
    let coef_index: HashMap<Id, usize> = frontier.iter().enumerate().map(|(i, &id)| (id, i)).collect();

    let folded_values: Option<Vec<f64>> = match folded {
        Some(values) => {
            let params: Vec<f64> = g
                .params()
                .iter()
                .map(|n| values.iter().find(|(k, _)| k == n).map(|v| v.1).ok_or(format!("no value for parameter {n}")))
                .collect::<Result<_, _>>()?;
            let zeros = vec![0.0; g.inputs().len()];
            let v = g.eval(&frontier, &zeros, &params);
            if let Some(bad) = v.iter().position(|x| !x.is_finite()) {
                return Err(format!("coefficient {bad} is not finite for the folded parameters"));
            }
            Some(v)
        }
        None => None,
    };

    // eval: coefficients are leaves.
    let main: Vec<Id> = roots.iter().enumerate().filter(|(k, _)| !is_deferred(*k)).map(|(_, r)| *r).collect();
    let mut e = Elaborator::new(g, &roots, &main, &|k| !param_only[k]);
    let mut leaf = |id: Id| -> Option<Expr> {
        let i = *coef_index.get(&id)?;
        Some(match &folded_values {
            Some(v) => Expr::Const(v[i]),
            None => Expr::Coef(i),
        })
    };
    // The outputs every call needs first; what is computed only on request
    // (the other half of the state) after them, so that its statements come
    // last and can be skipped.
    let mut results = Vec::new();
    for (k, (name, id)) in outputs.iter().enumerate() {
        if !is_deferred(k) {
            results.push((*name, e.expr(*id, &mut leaf)));
        }
    }
    let mark = e.block.stmts.len();
    let mut later = Vec::new();
    for (k, (name, id)) in outputs.iter().enumerate() {
        if is_deferred(k) {
            later.push((*name, e.expr(*id, &mut leaf)));
        }
    }
    let state = Block { stmts: e.block.stmts.split_off(mark), results: later };
    e.block.results = results;

    let eval_counts = dag_counts_where(g, &main, |k| !param_only[k]);
    let coefficients = if folded.is_some() { Vec::new() } else { frontier };
    Ok(Program { eval: e.block, state, coefficients, eval_counts, folded: folded.map(|v| v.to_vec()) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_values_get_temporaries_and_the_rest_is_inline() {
        let mut g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let m = g.param("m");
        let two = g.constant(2.0);
        let m2 = g.mul(m, two); // parameter-only: a coefficient
        let s = g.sin(x); // used twice: a temporary
        let a = g.mul(s, y);
        let b = g.add(a, s);
        let c = g.mul(m2, b);
        let p = elaborate(&g, &[(crate::signature::OutputId::Tau(1), c)], &[], None).unwrap();
        assert_eq!(p.eval.stmts.len(), 1);
        assert_eq!(p.eval.stmts[0].value, Expr::Unary(Op::Sin, Box::new(Expr::Input("x".into()))));
        assert_eq!(p.coefficients, vec![m2]);
        assert_eq!(p.eval_counts.total(), 4);
        let prepare = block(&g, &p.coefficients);
        assert_eq!(prepare.results.len(), 1);
        assert_eq!(prepare.params_used(), vec!["m".to_string()]);
        let folded =
            elaborate(&g, &[(crate::signature::OutputId::Tau(1), c)], &[], Some(&[("m".into(), 3.0)])).unwrap();
        assert!(folded.coefficients.is_empty());
        let Expr::Binary(Op::Mul, k, _) = &folded.eval.results[0].1 else { panic!("product expected") };
        assert_eq!(**k, Expr::Const(6.0));
    }

    #[test]
    fn a_sine_and_cosine_of_one_angle_are_adjacent_statements_and_one_line() {
        let mut g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let c = g.cos(x); // used once: still a statement of its own
        let s = g.sin(x);
        let lone = g.sin(y);
        let a = g.mul(c, y);
        let b = g.add(a, s);
        let out = g.add(b, lone);
        let p = elaborate(&g, &[(crate::signature::OutputId::Tau(1), out)], &[], None).unwrap();
        assert!(p.eval.lines(false).iter().all(|l| matches!(l, Line::Single(_))));
        let lines = p.eval.lines(true);
        let x_expr = Expr::Input("x".into());
        let y_expr = Expr::Input("y".into());
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert!(lines.iter().any(|l| matches!(l, Line::SinCos { arg, sin: Some(_), cos: Some(_) } if **arg == x_expr)));
        assert!(lines.iter().any(|l| matches!(l, Line::SinCos { arg, sin: Some(_), cos: None } if **arg == y_expr)));
        assert_eq!(p.eval_counts.total(), 6, "pairing adds no operation");
    }
}
