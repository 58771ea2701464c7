//! Polynomial normal forms: the algebraic simplifier in front of the e-graph.
//!
//! Every expression the models produce is, below its divisions and square
//! roots, a polynomial in the state "atoms" (inputs, `sin th_i`, `cos th_i`,
//! and opaque subexpressions such as a reciprocal) whose coefficients depend
//! on the robot parameters only. Expanding to that form exposes what the
//! derivation hides: the `thd w'.xd` terms of `d/dt dL/dthd` and `dL/dth`
//! cancel, `d_i . w_i` loses its `l1 sin cos` terms, `sin^2 + cos^2 = 1`.
//!
//! Coefficients are parameter-only subexpressions (computed once per robot by
//! the `prepare` step, so they cost nothing per evaluation). Whether a
//! coefficient is zero, one, or equal to another up to sign is decided on
//! fingerprints: its values at a few fixed random parameter points. That is
//! exact in real arithmetic with probability one, and every optimised graph is
//! checked against the original afterwards (translation validation), so a
//! wrong decision is caught rather than emitted.
//!
//! Rebuilding a polynomial as code factors it greedily (multivariate Horner on
//! the atom shared by most terms) and groups terms whose coefficients agree up
//! to sign, so that `k (a + b)` costs one multiplication instead of two.

mod coef;
mod poly;
mod rebuild;
#[cfg(test)]
mod tests;

use crate::graph::op::Op;
use crate::graph::{Graph, Id, Node};
use coef::{is_zero, Coef, NP};
use poly::{Mono, Poly};
use std::collections::HashMap;

/// Largest number of monomials a normal form may have before the node is kept
/// as an opaque atom (bounds the expansion).
pub const MAX_TERMS: usize = 40;

#[derive(Clone, Copy, Debug)]
struct Atom {
    id: Id,
    /// For `sin(a)`: the atom of `cos(a)` (so `sin^2` can be reduced).
    cos_partner: Option<u32>,
}

/// Rewrites a graph through polynomial normal forms.
pub struct Normalizer<'a> {
    src: &'a Graph,
    dst: Graph,
    param_only: Vec<bool>,
    fingerprint: Vec<[f64; NP]>,
    copied: Vec<Option<Id>>,
    atoms: Vec<Atom>,
    atom_of: HashMap<Id, u32>,
    memo: Vec<Option<Poly>>,
    built: HashMap<Vec<(Mono, Id)>, Id>,
    max_terms: usize,
}

impl<'a> Normalizer<'a> {
    /// A normaliser for `src`; nodes are rebuilt into a fresh graph with the
    /// same inputs and parameters.
    pub fn new(src: &'a Graph) -> Self {
        // The rebuilt nodes join a copy of the source, so that parameter-only
        // subgraphs (and anything rebuilt unchanged) keep their ids.
        let dst = src.clone();
        let fingerprint = coef::fingerprints(src);
        Normalizer {
            src,
            dst,
            param_only: src.param_only(),
            fingerprint,
            copied: vec![None; src.len()],
            atoms: Vec::new(),
            atom_of: HashMap::new(),
            memo: vec![None; src.len()],
            built: HashMap::new(),
            max_terms: MAX_TERMS,
        }
    }

    /// Sets the largest number of monomials a normal form may have.
    pub fn max_terms(mut self, n: usize) -> Self {
        self.max_terms = n;
        self
    }

    /// For every node reachable from `roots` that depends on the state, its
    /// rebuilt normal form: the graph holding both, and the `(original,
    /// normal form)` pairs that differ. The e-graph unions each pair.
    /// Only normal forms cheaper (weighted by `cost`) than the node's own
    /// subgraph are kept: the others would only mislead a greedy extraction.
    pub fn alternatives(mut self, roots: &[Id], cost: &super::cost::CostModel) -> (Graph, Vec<(Id, Id)>) {
        let live = self.src.reachable(roots);
        let mut pairs = Vec::new();
        let weigh = |g: &Graph, id: Id| cost.weigh(&super::split_counts(g, &[id]).0);
        for (k, &is_live) in live.iter().enumerate() {
            if is_live && !self.param_only[k] {
                let id = Id(k as u32);
                let p = self.poly(id);
                let nf = self.build(&p);
                if nf != id && weigh(&self.dst, nf) < weigh(&self.dst, id) {
                    pairs.push((id, nf));
                }
            }
        }
        (self.dst, pairs)
    }

    /// Rebuilds the graph below `roots` with the nodes of `at` replaced by
    /// their normal forms: all of them when that is cheaper (weighted by
    /// `cost`, shared work counted once) than all their own subgraphs,
    /// otherwise each one that is cheaper on its own. Returns the graph and
    /// the rebuilt roots.
    pub fn substitute(mut self, roots: &[Id], at: &[Id], cost: &super::cost::CostModel) -> (Graph, Vec<Id>) {
        let weigh = |g: &Graph, ids: &[Id]| cost.weigh(&super::split_counts(g, ids).0);
        let at: Vec<Id> = at.iter().copied().filter(|a| !self.param_only[a.index()]).collect();
        let nf: Vec<Id> = at
            .iter()
            .map(|&a| {
                let p = self.poly(a);
                self.build(&p)
            })
            .collect();
        let all = weigh(&self.dst, &nf) < weigh(&self.dst, &at);
        let chosen: HashMap<Id, Id> = at
            .iter()
            .zip(&nf)
            .filter(|(a, n)| all || weigh(&self.dst, &[**n]) < weigh(&self.dst, &[**a]))
            .map(|(a, n)| (*a, *n))
            .collect();
        let live = self.src.reachable(roots);
        let mut map: Vec<Option<Id>> = vec![None; self.src.len()];
        for k in 0..self.src.len() {
            if !live[k] {
                continue;
            }
            let id = Id(k as u32);
            map[k] = Some(match chosen.get(&id) {
                Some(&n) => n,
                None if self.param_only[k] => self.copy(id),
                None => {
                    let m = self.src.node(id).map_children(|c| map[c.index()].unwrap_or(c));
                    self.dst.rebuild(m)
                }
            });
        }
        let out = roots.iter().map(|r| map[r.index()].unwrap_or(*r)).collect();
        (self.dst, out)
    }

    /// Copies a parameter-only node (and its subgraph) into the new graph.
    fn copy(&mut self, id: Id) -> Id {
        if let Some(c) = self.copied[id.index()] {
            return c;
        }
        let node = self.src.node(id);
        let mapped = match node {
            Node::Const(_) => self.dst.intern(node),
            Node::Input(k) => self.dst.input(&self.src.inputs()[k as usize].clone()),
            Node::Param(k) => self.dst.param(&self.src.params()[k as usize].clone()),
            _ => {
                let m = node.map_children(|c| self.copy(c));
                self.dst.rebuild(m)
            }
        };
        self.copied[id.index()] = Some(mapped);
        mapped
    }

    fn atom(&mut self, id: Id) -> u32 {
        if let Some(&a) = self.atom_of.get(&id) {
            return a;
        }
        let a = self.atoms.len() as u32;
        self.atoms.push(Atom { id, cos_partner: None });
        self.atom_of.insert(id, a);
        a
    }

    fn atom_poly(&mut self, a: u32) -> Poly {
        let one = self.constant(1.0);
        let mut p = Poly::default();
        p.terms.insert(vec![(a, 1)], one);
        p
    }

    fn const_poly(&mut self, c: Coef) -> Poly {
        let mut p = Poly::default();
        if !is_zero(&c) {
            p.terms.insert(Vec::new(), c);
        }
        p
    }

    /// The normal form of source node `id`.
    fn poly(&mut self, id: Id) -> Poly {
        if let Some(p) = &self.memo[id.index()] {
            return p.clone();
        }
        let p = self.compute(id);
        let p = if p.terms.len() > self.max_terms { self.opaque_poly(&p) } else { p };
        self.memo[id.index()] = Some(p.clone());
        p
    }

    fn opaque_poly(&mut self, p: &Poly) -> Poly {
        let id = self.build(p);
        let a = self.atom(id);
        self.atom_poly(a)
    }

    fn compute(&mut self, id: Id) -> Poly {
        if self.param_only[id.index()] {
            let c = self.coef_of_src(id);
            return self.const_poly(c);
        }
        let node = self.src.node(id);
        match node {
            Node::Const(_) | Node::Param(_) => unreachable!("parameter-only"),
            Node::Input(_) => {
                let d = self.copy_input(id);
                let a = self.atom(d);
                self.atom_poly(a)
            }
            Node::Binary(Op::Add, a, b) => {
                let (pa, pb) = (self.poly(a), self.poly(b));
                self.add(&pa, &pb, false)
            }
            Node::Binary(Op::Sub, a, b) => {
                let (pa, pb) = (self.poly(a), self.poly(b));
                self.add(&pa, &pb, true)
            }
            Node::Unary(Op::Neg, a) => {
                let pa = self.poly(a);
                self.negate(&pa)
            }
            Node::Binary(Op::Mul, a, b) => {
                let (pa, pb) = (self.poly(a), self.poly(b));
                self.mul(&pa, &pb)
            }
            Node::Powi(a, n) if n > 0 => {
                let pa = self.poly(a);
                let mut acc = pa.clone();
                for _ in 1..n {
                    acc = self.mul(&acc, &pa);
                }
                acc
            }
            Node::Binary(Op::Div, a, b) => {
                let pa = self.poly(a);
                if self.param_only[b.index()] {
                    let cb = self.coef_of_src(b);
                    let one = self.dst.constant(1.0);
                    let inv = Coef {
                        fp: cb.fp.map(|v| 1.0 / v),
                        mag: cb.fp.map(|v| 1.0 / v.abs()),
                        id: self.dst.div(one, cb.id),
                    };
                    self.scale(&pa, inv)
                } else {
                    let pb = self.poly(b);
                    let den = self.build(&pb);
                    let one = self.dst.constant(1.0);
                    let r = self.dst.div(one, den);
                    let a = self.atom(r);
                    let pr = self.atom_poly(a);
                    self.mul(&pa, &pr)
                }
            }
            Node::Unary(op @ (Op::Sin | Op::Cos), a) => {
                let pa = self.poly(a);
                let arg = self.build(&pa);
                let (s, c) = (self.dst.sin(arg), self.dst.cos(arg));
                let (sa, ca) = (self.atom(s), self.atom(c));
                self.atoms[sa as usize].cos_partner = Some(ca);
                let which = if op == Op::Sin { sa } else { ca };
                self.atom_poly(which)
            }
            _ => {
                // Powi with n < 0, sqrt, asin, acos, atan2: opaque.
                let m = node.map_children(|c| {
                    let p = self.poly(c);
                    self.build(&p)
                });
                let r = self.dst.rebuild(m);
                let a = self.atom(r);
                self.atom_poly(a)
            }
        }
    }

    fn copy_input(&mut self, id: Id) -> Id {
        match self.src.node(id) {
            Node::Input(k) => self.dst.input(&self.src.inputs()[k as usize].clone()),
            _ => unreachable!(),
        }
    }
}
