//! The graph stage: the operator table ([`op`]), the expression DAG (this
//! module), the DSL the Lagrangians are written in ([`dsl`]),
//! differentiation ([`diff`]) and operation counts ([`ops`]).
//!
//! The expression DAG is an arena of hash-consed nodes addressed by [`Id`]s.
//!
//! Building the same expression twice gives the same id, and construction folds
//! locally (constants, `x + 0`, `x * 1`, `x * 0`, `-(-x)`, `x - x`, `x * x = x^2`)
//! and sorts the operands of commutative operations, so that `a * b` and `b * a`
//! share one node. Children always have smaller ids than their parents: the
//! arena order is a topological order.
//!
//! ```text
//! use delta_codegen::graph::Graph;
//! let mut g = Graph::new();
//! let (a, b) = (g.input("a"), g.input("b"));
//! let ab = g.mul(a, b);
//! assert_eq!(g.mul(b, a), ab);
//! let zero = g.constant(0.0);
//! assert_eq!(g.add(ab, zero), ab);
//! assert_eq!(g.eval(&[ab], &[2.0, 3.0], &[]), vec![6.0]);
//! ```

pub(crate) mod diff;
pub(crate) mod dsl;
pub mod op;
pub mod ops;

use op::Op;
use std::collections::HashMap;

/// A node's address in its [`Graph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

impl Id {
    /// The arena index.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One node. Constants are stored by their bit pattern so that nodes can be
/// hashed; `-0.0` is normalised to `0.0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A literal.
    Const(u64),
    /// A per-evaluation input (state), by index into [`Graph::inputs`].
    Input(u32),
    /// A robot parameter, by index into [`Graph::params`].
    Param(u32),
    /// A unary operator applied to a child.
    Unary(Op, Id),
    /// A binary operator applied to two children, in operand order.
    Binary(Op, Id, Id),
    /// `a^n` for an integer `n` (|n| >= 2): a chain of multiplications.
    Powi(Id, i32),
}

impl Node {
    /// The children, in operand order.
    pub fn children(&self) -> impl Iterator<Item = Id> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Input(_) | Node::Param(_) => (None, None),
            Node::Binary(_, a, b) => (Some(a), Some(b)),
            Node::Unary(_, a) | Node::Powi(a, _) => (Some(a), None),
        };
        a.into_iter().chain(b)
    }

    /// The node with each child replaced by `f(child)`.
    pub fn map_children(self, mut f: impl FnMut(Id) -> Id) -> Node {
        match self {
            Node::Const(_) | Node::Input(_) | Node::Param(_) => self,
            Node::Unary(op, a) => Node::Unary(op, f(a)),
            Node::Binary(op, a, b) => {
                let a = f(a);
                Node::Binary(op, a, f(b))
            }
            Node::Powi(a, n) => Node::Powi(f(a), n),
        }
    }

    /// The constant value, if this is a constant.
    pub fn as_const(&self) -> Option<f64> {
        match *self {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }
}

fn const_node(v: f64) -> Node {
    Node::Const(if v == 0.0 { 0.0f64.to_bits() } else { v.to_bits() })
}

/// The hash-consed arena, with the names of its inputs and parameters.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    inputs: Vec<String>,
    params: Vec<String>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// The node at `id`.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    /// Every node, in topological order.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// Input names, by index.
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }

    /// Parameter names, by index.
    pub fn params(&self) -> &[String] {
        &self.params
    }

    /// Adds `node` as it is (no folding), or returns the existing copy.
    pub fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("graph larger than 2^32 nodes"));
        self.nodes.push(node);
        self.index.insert(node, id);
        id
    }

    /// The input named `name` (created on first use).
    pub fn input(&mut self, name: &str) -> Id {
        let k = Self::slot(&mut self.inputs, name);
        self.intern(Node::Input(k))
    }

    /// The parameter named `name` (created on first use).
    pub fn param(&mut self, name: &str) -> Id {
        let k = Self::slot(&mut self.params, name);
        self.intern(Node::Param(k))
    }

    fn slot(names: &mut Vec<String>, name: &str) -> u32 {
        let k = names.iter().position(|n| n == name).unwrap_or_else(|| {
            names.push(name.to_owned());
            names.len() - 1
        });
        k as u32
    }

    /// A constant.
    pub fn constant(&mut self, v: f64) -> Id {
        self.intern(const_node(v))
    }

    /// The constant value of `id`, if it is one.
    pub fn const_value(&self, id: Id) -> Option<f64> {
        self.node(id).as_const()
    }

    /// `a + b`, folded.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.const_value(a), self.const_value(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), None) => return b,
            (None, Some(0.0)) => return a,
            _ => {}
        }
        // a + (-b) = a - b keeps negations out of sums.
        if let Node::Unary(Op::Neg, nb) = self.node(b) {
            return self.sub(a, nb);
        }
        if let Node::Unary(Op::Neg, na) = self.node(a) {
            return self.sub(b, na);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Binary(Op::Add, a, b))
    }

    /// `a - b`, folded.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return self.constant(0.0);
        }
        match (self.const_value(a), self.const_value(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (Some(0.0), None) => return self.neg(b),
            (None, Some(0.0)) => return a,
            _ => {}
        }
        if let Node::Unary(Op::Neg, nb) = self.node(b) {
            return self.add(a, nb);
        }
        self.intern(Node::Binary(Op::Sub, a, b))
    }

    /// `a * b`, folded.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        match (self.const_value(a), self.const_value(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(0.0), _) | (_, Some(0.0)) => return self.constant(0.0),
            (Some(1.0), None) => return b,
            (None, Some(1.0)) => return a,
            (Some(-1.0), None) => return self.neg(b),
            (None, Some(-1.0)) => return self.neg(a),
            _ => {}
        }
        if a == b {
            return self.powi(a, 2);
        }
        // Pull negations out of products: (-a) b = -(a b).
        match (self.node(a), self.node(b)) {
            (Node::Unary(Op::Neg, na), Node::Unary(Op::Neg, nb)) => return self.mul(na, nb),
            (Node::Unary(Op::Neg, na), _) => {
                let p = self.mul(na, b);
                return self.neg(p);
            }
            (_, Node::Unary(Op::Neg, nb)) => {
                let p = self.mul(a, nb);
                return self.neg(p);
            }
            _ => {}
        }
        // A negative constant factor becomes a negation of the positive one.
        for (c, other) in [(a, b), (b, a)] {
            if let Some(x) = self.const_value(c) {
                if x < 0.0 {
                    let k = self.constant(-x);
                    let p = self.mul(k, other);
                    return self.neg(p);
                }
            }
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Binary(Op::Mul, a, b))
    }

    /// `a / b`, folded.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return self.constant(1.0);
        }
        match (self.const_value(a), self.const_value(b)) {
            (Some(x), Some(y)) => return self.constant(x / y),
            (Some(0.0), None) => return self.constant(0.0),
            (None, Some(1.0)) => return a,
            (None, Some(-1.0)) => return self.neg(a),
            _ => {}
        }
        match (self.node(a), self.node(b)) {
            (Node::Unary(Op::Neg, na), Node::Unary(Op::Neg, nb)) => return self.div(na, nb),
            (Node::Unary(Op::Neg, na), _) => {
                let q = self.div(na, b);
                return self.neg(q);
            }
            (_, Node::Unary(Op::Neg, nb)) => {
                let q = self.div(a, nb);
                return self.neg(q);
            }
            _ => {}
        }
        self.intern(Node::Binary(Op::Div, a, b))
    }

    /// `-a`, folded.
    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(bits) => self.constant(-f64::from_bits(bits)),
            Node::Unary(Op::Neg, x) => x,
            Node::Binary(Op::Sub, x, y) => self.sub(y, x),
            _ => self.intern(Node::Unary(Op::Neg, a)),
        }
    }

    /// `a^n`, folded.
    pub fn powi(&mut self, a: Id, n: i32) -> Id {
        if let Some(x) = self.const_value(a) {
            return self.constant(eval_powi(x, n));
        }
        match n {
            0 => self.constant(1.0),
            1 => a,
            -1 => {
                let one = self.constant(1.0);
                self.div(one, a)
            }
            _ => match self.node(a) {
                Node::Powi(b, m) => self.powi(b, m * n),
                Node::Unary(Op::Neg, b) if n % 2 == 0 => self.powi(b, n),
                _ => self.intern(Node::Powi(a, n)),
            },
        }
    }

    /// `sqrt(a)`, folded.
    pub fn sqrt(&mut self, a: Id) -> Id {
        self.unary(Op::Sqrt, a)
    }
    /// `sin(a)`, folded (`sin(-x) = -sin(x)`).
    pub fn sin(&mut self, a: Id) -> Id {
        if let Node::Unary(Op::Neg, x) = self.node(a) {
            let s = self.sin(x);
            return self.neg(s);
        }
        self.unary(Op::Sin, a)
    }
    /// `cos(a)`, folded (`cos(-x) = cos(x)`).
    pub fn cos(&mut self, a: Id) -> Id {
        if let Node::Unary(Op::Neg, x) = self.node(a) {
            return self.cos(x);
        }
        self.unary(Op::Cos, a)
    }
    /// `asin(a)`, folded.
    pub fn asin(&mut self, a: Id) -> Id {
        self.unary(Op::Asin, a)
    }
    /// `acos(a)`, folded.
    pub fn acos(&mut self, a: Id) -> Id {
        self.unary(Op::Acos, a)
    }
    /// `sign(a)`, folded (`sign(-x) = -sign(x)`).
    pub fn sign(&mut self, a: Id) -> Id {
        if let Node::Unary(Op::Neg, x) = self.node(a) {
            let s = self.sign(x);
            return self.neg(s);
        }
        self.unary(Op::Sign, a)
    }
    /// `atan2(y, x)`, folded.
    pub fn atan2(&mut self, y: Id, x: Id) -> Id {
        self.binary(Op::Atan2, y, x)
    }

    /// A unary operator without special folding: constants are evaluated.
    fn unary(&mut self, op: Op, a: Id) -> Id {
        match self.const_value(a) {
            Some(x) => self.constant(op.eval(x, 0.0)),
            None => self.intern(Node::Unary(op, a)),
        }
    }

    /// A binary operator without special folding: constants are evaluated.
    fn binary(&mut self, op: Op, a: Id, b: Id) -> Id {
        match (self.const_value(a), self.const_value(b)) {
            (Some(x), Some(y)) => self.constant(op.eval(x, y)),
            _ => self.intern(Node::Binary(op, a, b)),
        }
    }

    /// `op` applied to `a` (and `b` when it is binary), through the folding
    /// constructor of each operator that has one; any other operator of the
    /// table only has its constants evaluated.
    pub fn apply(&mut self, op: Op, a: Id, b: Id) -> Id {
        match op {
            Op::Add => self.add(a, b),
            Op::Sub => self.sub(a, b),
            Op::Mul => self.mul(a, b),
            Op::Div => self.div(a, b),
            Op::Neg => self.neg(a),
            Op::Sin => self.sin(a),
            Op::Cos => self.cos(a),
            _ if op.arity() == 1 => self.unary(op, a),
            _ => self.binary(op, a, b),
        }
    }

    /// Rebuilds `node` (whose children are already in this graph) through the
    /// folding constructors.
    pub fn rebuild(&mut self, node: Node) -> Id {
        match node {
            Node::Const(_) | Node::Input(_) | Node::Param(_) => self.intern(node),
            Node::Unary(op, a) => self.apply(op, a, a),
            Node::Binary(op, a, b) => self.apply(op, a, b),
            Node::Powi(a, n) => self.powi(a, n),
        }
    }

    /// Evaluates `outputs` for the given input and parameter values (indexed
    /// as [`Graph::inputs`] and [`Graph::params`]).
    pub fn eval(&self, outputs: &[Id], inputs: &[f64], params: &[f64]) -> Vec<f64> {
        let last = outputs.iter().map(|o| o.index()).max().map_or(0, |m| m + 1);
        let mut v = vec![0.0; last];
        for k in 0..last {
            v[k] = eval_node(&self.nodes[k], &v, inputs, params);
        }
        outputs.iter().map(|o| v[o.index()]).collect()
    }

    /// The value of every node (leaves first), for the given inputs and parameters.
    pub fn eval_all(&self, inputs: &[f64], params: &[f64]) -> Vec<f64> {
        let mut v = vec![0.0; self.nodes.len()];
        for k in 0..self.nodes.len() {
            v[k] = eval_node(&self.nodes[k], &v, inputs, params);
        }
        v
    }

    /// Whether each node depends on parameters only (no input): the
    /// subexpressions a `prepare` step computes once per robot.
    pub fn param_only(&self) -> Vec<bool> {
        let inputs: Vec<Id> =
            (0..self.nodes.len()).filter(|&k| matches!(self.nodes[k], Node::Input(_))).map(|k| Id(k as u32)).collect();
        self.depends_on(&inputs).into_iter().map(|d| !d).collect()
    }

    /// A copy holding only the nodes reachable from `roots` (same inputs and
    /// parameters, in the same slots), and the roots' ids in it.
    pub fn compact(&self, roots: &[Id]) -> (Graph, Vec<Id>) {
        let live = self.reachable(roots);
        let mut g = Graph { inputs: self.inputs.clone(), params: self.params.clone(), ..Graph::default() };
        let mut map: Vec<Option<Id>> = vec![None; self.nodes.len()];
        for k in 0..self.nodes.len() {
            if live[k] {
                let node = self.nodes[k].map_children(|c| map[c.index()].unwrap_or(c));
                map[k] = Some(g.intern(node));
            }
        }
        let out = roots.iter().map(|r| map[r.index()].unwrap_or(*r)).collect();
        (g, out)
    }

    /// `roots` with every node of `map` replaced by its image, rebuilt through
    /// the folding constructors (so that, say, `x * 0` folds once `x` is
    /// replaced). The images are used as they are, not substituted again.
    pub fn substitute(&mut self, roots: &[Id], map: &HashMap<Id, Id>) -> Vec<Id> {
        let live = self.reachable(roots);
        let mut new: Vec<Option<Id>> = vec![None; live.len()];
        for k in 0..live.len() {
            if !live[k] {
                continue;
            }
            let id = Id(k as u32);
            new[k] = Some(match map.get(&id) {
                Some(&image) => image,
                None => {
                    let node = self.nodes[k];
                    if node.children().all(|c| new[c.index()] == Some(c)) {
                        id
                    } else {
                        let m = node.map_children(|c| new[c.index()].unwrap_or(c));
                        self.rebuild(m)
                    }
                }
            });
        }
        roots.iter().map(|r| new[r.index()].unwrap_or(*r)).collect()
    }

    /// For each input slot, whether `roots` read it.
    pub fn inputs_read(&self, roots: &[Id]) -> Vec<bool> {
        let live = self.reachable(roots);
        let mut read = vec![false; self.inputs.len()];
        for (k, node) in self.nodes.iter().enumerate() {
            if let (true, Node::Input(slot)) = (live[k], node) {
                read[*slot as usize] = true;
            }
        }
        read
    }

    /// The nodes reachable from `roots`, as a mask over the arena.
    pub fn reachable(&self, roots: &[Id]) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for r in roots {
            live[r.index()] = true;
        }
        for k in (0..self.nodes.len()).rev() {
            if live[k] {
                for c in self.nodes[k].children() {
                    live[c.index()] = true;
                }
            }
        }
        live
    }

    /// For every node, whether it depends on any of `leaves`.
    pub fn depends_on(&self, leaves: &[Id]) -> Vec<bool> {
        let mut dep = vec![false; self.nodes.len()];
        for l in leaves {
            dep[l.index()] = true;
        }
        for k in 0..self.nodes.len() {
            if !dep[k] {
                dep[k] = self.nodes[k].children().any(|c| dep[c.index()]);
            }
        }
        dep
    }
}

/// `x^n` as the emitted code computes it: repeated multiplication (and one
/// division for negative `n`), so that interpreter and emitted code agree.
pub fn eval_powi(x: f64, n: i32) -> f64 {
    let mut acc = x;
    for _ in 1..n.unsigned_abs() {
        acc *= x;
    }
    match n {
        0 => 1.0,
        n if n < 0 => 1.0 / acc,
        _ => acc,
    }
}

fn eval_node(node: &Node, v: &[f64], inputs: &[f64], params: &[f64]) -> f64 {
    match *node {
        Node::Const(bits) => f64::from_bits(bits),
        Node::Input(k) => inputs[k as usize],
        Node::Param(k) => params[k as usize],
        Node::Unary(op, a) => op.eval(v[a.index()], 0.0),
        Node::Binary(op, a, b) => op.eval(v[a.index()], v[b.index()]),
        Node::Powi(a, n) => eval_powi(v[a.index()], n),
    }
}

/// A deterministic xorshift sequence of values in `[low, low + 1)`: the
/// pseudo-random points at which graphs are compared or fingerprinted.
pub(crate) fn sample_sequence(seed: u64, low: f64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        low + (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_expressions_built_in_different_orders_share_ids() {
        let mut g = Graph::new();
        let (a, b, c) = (g.input("a"), g.input("b"), g.input("c"));
        let ab = g.mul(a, b);
        let ab_c = g.add(ab, c);
        let ba = g.mul(b, a);
        let c_ba = g.add(c, ba);
        assert_eq!(ab_c, c_ba);
        let nb = g.neg(b);
        assert_eq!(g.add(a, nb), g.sub(a, b));
        let na = g.neg(a);
        assert_eq!(g.mul(na, b), g.neg(ab));
        assert_eq!(g.mul(a, a), g.powi(a, 2));
        assert_eq!(g.input("a"), a);
    }

    #[test]
    fn local_folding_removes_identities() {
        let mut g = Graph::new();
        let x = g.input("x");
        let (zero, one, two, three) = (g.constant(0.0), g.constant(1.0), g.constant(2.0), g.constant(3.0));
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.mul(one, x), x);
        assert_eq!(g.mul(x, zero), zero);
        let nx = g.neg(x);
        assert_eq!(g.neg(nx), x);
        assert_eq!(g.sub(x, x), zero);
        assert_eq!(g.div(x, x), one);
        assert_eq!(g.add(two, three), g.constant(5.0));
        assert_eq!(g.constant(-0.0), zero);
        let before = g.len();
        let _ = g.add(x, zero);
        assert_eq!(g.len(), before);
    }

    #[test]
    fn substitution_rebuilds_and_folds() {
        let mut g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let s = g.sin(x);
        let f = g.mul(s, y); // sin(x) y
        let zero = g.constant(0.0);
        let two = g.constant(2.0);
        let map: HashMap<Id, Id> = [(s, two), (y, y)].into_iter().collect();
        let [f2] = g.substitute(&[f], &map)[..] else { panic!() };
        assert_eq!(g.eval(&[f2], &[0.3, 5.0], &[]), vec![10.0]);
        let map: HashMap<Id, Id> = [(y, zero)].into_iter().collect();
        assert_eq!(g.substitute(&[f], &map), vec![zero], "sin(x) * 0 folds");
    }

    #[test]
    fn inputs_read_names_only_what_the_roots_reach() {
        let mut g = Graph::new();
        let (x, _unused, z) = (g.input("x"), g.input("y"), g.input("z"));
        let s = g.sin(x);
        let f = g.mul(s, z);
        assert_eq!(g.inputs_read(&[f]), vec![true, false, true]);
        assert_eq!(g.inputs_read(&[s]), vec![true, false, false]);
    }

    #[test]
    fn interpreter_evaluates_every_kind() {
        let mut g = Graph::new();
        let (x, y) = (g.input("x"), g.param("y"));
        let ops = [
            g.add(x, y),
            g.sub(x, y),
            g.mul(x, y),
            g.div(x, y),
            g.neg(x),
            g.powi(x, 3),
            g.powi(x, -2),
            g.sqrt(y),
            g.sin(x),
            g.cos(x),
            g.asin(x),
            g.acos(x),
            g.atan2(x, y),
        ];
        let (xv, yv) = (0.3_f64, 2.0_f64);
        let want = [
            xv + yv,
            xv - yv,
            xv * yv,
            xv / yv,
            -xv,
            xv * xv * xv,
            1.0 / (xv * xv),
            yv.sqrt(),
            xv.sin(),
            xv.cos(),
            xv.asin(),
            xv.acos(),
            xv.atan2(yv),
        ];
        assert_eq!(g.eval(&ops, &[xv], &[yv]), want);
    }
}
