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

use crate::graph::{Graph, Id, Node};
use crate::op::Op;
use std::collections::{BTreeMap, HashMap};

/// Fingerprint points.
const NP: usize = 3;
/// Largest number of monomials a normal form may have before the node is kept
/// as an opaque atom (bounds the expansion).
pub const MAX_TERMS: usize = 40;
/// Relative tolerance of the fingerprint tests.
const TOL: f64 = 1e-10;

/// A parameter-only coefficient: its fingerprint and its expression.
#[derive(Clone, Copy, Debug)]
struct Coef {
    fp: [f64; NP],
    /// Sum of the magnitudes that went into `fp`, the scale for zero tests.
    mag: [f64; NP],
    id: Id,
}

/// A monomial: sorted `(atom, exponent)` pairs.
type Mono = Vec<(u32, u32)>;

/// A polynomial over atoms with parameter-only coefficients.
#[derive(Clone, Debug, Default)]
struct Poly {
    terms: BTreeMap<Mono, Coef>,
}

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
        // Fixed pseudo-random parameter points in [0.5, 1.5): no parameter
        // expression of the models vanishes or blows up there.
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            0.5 + (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let points: Vec<Vec<f64>> = (0..NP).map(|_| src.params().iter().map(|_| next()).collect()).collect();
        let zeros = vec![0.0; src.inputs().len()];
        let values: Vec<Vec<f64>> = points.iter().map(|p| src.eval_all(&zeros, p)).collect();
        let fingerprint = (0..src.len()).map(|k| std::array::from_fn(|j| values[j][k])).collect();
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

    fn constant(&mut self, v: f64) -> Coef {
        Coef { fp: [v; NP], mag: [v.abs(); NP], id: self.dst.constant(v) }
    }

    fn coef_of_src(&mut self, id: Id) -> Coef {
        let fp = self.fingerprint[id.index()];
        Coef { fp, mag: fp.map(f64::abs), id: self.copy(id) }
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

    fn coef_add(&mut self, a: &Coef, b: &Coef, subtract: bool) -> Coef {
        let id = if subtract { self.dst.sub(a.id, b.id) } else { self.dst.add(a.id, b.id) };
        let s = if subtract { -1.0 } else { 1.0 };
        Coef {
            fp: std::array::from_fn(|k| a.fp[k] + s * b.fp[k]),
            mag: std::array::from_fn(|k| a.mag[k] + b.mag[k]),
            id,
        }
    }

    fn coef_mul(&mut self, a: &Coef, b: &Coef) -> Coef {
        let id = if is_one(a) {
            b.id
        } else if is_one(b) {
            a.id
        } else {
            self.dst.mul(a.id, b.id)
        };
        Coef { fp: std::array::from_fn(|k| a.fp[k] * b.fp[k]), mag: std::array::from_fn(|k| a.mag[k] * b.mag[k]), id }
    }

    fn coef_neg(&mut self, a: &Coef) -> Coef {
        Coef { fp: a.fp.map(|v| -v), mag: a.mag, id: self.dst.neg(a.id) }
    }

    fn accumulate(&mut self, p: &mut Poly, m: Mono, c: Coef) {
        match p.terms.remove(&m) {
            Some(prev) => {
                let sum = self.coef_add(&prev, &c, false);
                if !is_zero(&sum) {
                    p.terms.insert(m, sum);
                }
            }
            None => {
                if !is_zero(&c) {
                    p.terms.insert(m, c);
                }
            }
        }
    }

    fn add(&mut self, a: &Poly, b: &Poly, subtract: bool) -> Poly {
        let mut out = a.clone();
        for (m, c) in &b.terms {
            let c = if subtract { self.coef_neg(c) } else { *c };
            self.accumulate(&mut out, m.clone(), c);
        }
        out
    }

    fn negate(&mut self, a: &Poly) -> Poly {
        let mut out = Poly::default();
        for (m, c) in &a.terms {
            let n = self.coef_neg(c);
            out.terms.insert(m.clone(), n);
        }
        out
    }

    fn scale(&mut self, a: &Poly, k: Coef) -> Poly {
        let mut out = Poly::default();
        for (m, c) in &a.terms {
            let n = self.coef_mul(c, &k);
            if !is_zero(&n) {
                out.terms.insert(m.clone(), n);
            }
        }
        out
    }

    fn mul(&mut self, a: &Poly, b: &Poly) -> Poly {
        if a.terms.len() * b.terms.len() > self.max_terms * self.max_terms / 4 {
            let (oa, ob) = (self.opaque_poly(a), self.opaque_poly(b));
            return self.mul(&oa, &ob);
        }
        let mut out = Poly::default();
        for (ma, ca) in &a.terms {
            for (mb, cb) in &b.terms {
                let c = self.coef_mul(ca, cb);
                for (m, sign) in self.reduce(mono_mul(ma, mb)) {
                    let c = if sign < 0.0 { self.coef_neg(&c) } else { c };
                    self.accumulate(&mut out, m, c);
                }
            }
        }
        out
    }

    /// Applies `sin^2 = 1 - cos^2` until no sine has an exponent above one;
    /// returns the monomials with their signs.
    fn reduce(&self, m: Mono) -> Vec<(Mono, f64)> {
        let hit = m.iter().position(|&(a, e)| e >= 2 && self.atoms[a as usize].cos_partner.is_some());
        let Some(k) = hit else { return vec![(m, 1.0)] };
        let (s, e) = m[k];
        let c = self.atoms[s as usize].cos_partner.unwrap_or(s);
        let mut rest = m.clone();
        if e == 2 {
            rest.remove(k);
        } else {
            rest[k].1 = e - 2;
        }
        let with_cos2 = mono_mul(&rest, &vec![(c, 2)]);
        let mut out = self.reduce(rest);
        out.extend(self.reduce(with_cos2).into_iter().map(|(m, s)| (m, -s)));
        out
    }

    /// Builds a polynomial as code: Horner on the most frequent atom, then
    /// terms grouped by coefficient up to sign.
    fn build(&mut self, p: &Poly) -> Id {
        let key: Vec<(Mono, Id)> = p.terms.iter().map(|(m, c)| (m.clone(), c.id)).collect();
        if let Some(&id) = self.built.get(&key) {
            return id;
        }
        let id = self.build_uncached(p);
        self.built.insert(key, id);
        id
    }

    fn build_uncached(&mut self, p: &Poly) -> Id {
        if p.terms.is_empty() {
            return self.dst.constant(0.0);
        }
        // The atom in most terms (ties: the lowest atom, for determinism).
        let mut count: BTreeMap<u32, usize> = BTreeMap::new();
        for m in p.terms.keys() {
            for &(a, _) in m {
                *count.entry(a).or_default() += 1;
            }
        }
        let best = count.iter().filter(|(_, &n)| n >= 2).max_by(|x, y| x.1.cmp(y.1).then(y.0.cmp(x.0)));
        if let Some((&a, _)) = best {
            let (mut with, mut without) = (Poly::default(), Poly::default());
            for (m, c) in &p.terms {
                match m.iter().position(|&(b, _)| b == a) {
                    Some(k) => {
                        let mut q = m.clone();
                        if q[k].1 == 1 {
                            q.remove(k);
                        } else {
                            q[k].1 -= 1;
                        }
                        with.terms.insert(q, *c);
                    }
                    None => {
                        without.terms.insert(m.clone(), *c);
                    }
                }
            }
            let inner = self.build(&with);
            let factor = self.atoms[a as usize].id;
            let prod = self.dst.mul(factor, inner);
            if without.terms.is_empty() {
                return prod;
            }
            let rest = self.build(&without);
            return self.dst.add(prod, rest);
        }
        self.build_grouped(p)
    }

    /// No atom is shared: group the terms by coefficient up to sign,
    /// `k (m1 - m2 + ...)`, and add the groups.
    fn build_grouped(&mut self, p: &Poly) -> Id {
        let mut groups: Vec<(Coef, Vec<(Mono, f64)>)> = Vec::new();
        for (m, c) in &p.terms {
            match groups.iter_mut().find(|(g, _)| same_up_to_sign(g, c).is_some()) {
                Some((g, members)) => {
                    let s = same_up_to_sign(g, c).unwrap_or(1.0);
                    members.push((m.clone(), s));
                }
                None => groups.push((*c, vec![(m.clone(), 1.0)])),
            }
        }
        let mut total: Option<Id> = None;
        for (c, members) in groups {
            // Sign-normalise the group so that the inner sum starts positive
            // and can be shared with groups elsewhere.
            let flip = members[0].1 < 0.0;
            let mut sum: Option<Id> = None;
            for (m, s) in &members {
                let t = self.mono(m);
                let s = if flip { -s } else { *s };
                sum = Some(match sum {
                    None if s > 0.0 => t,
                    None => self.dst.neg(t),
                    Some(acc) if s > 0.0 => self.dst.add(acc, t),
                    Some(acc) => self.dst.sub(acc, t),
                });
            }
            let sum = sum.unwrap_or_else(|| self.dst.constant(0.0));
            let c = if flip { self.coef_neg(&c) } else { c };
            // A negative coefficient becomes a subtraction of the positive one.
            let negative = c.fp.iter().all(|&v| v < 0.0);
            let c = if negative { self.coef_neg(&c) } else { c };
            let term = if is_one(&c) { sum } else { self.dst.mul(c.id, sum) };
            total = Some(match (total, negative) {
                (None, false) => term,
                (None, true) => self.dst.neg(term),
                (Some(acc), false) => self.dst.add(acc, term),
                (Some(acc), true) => self.dst.sub(acc, term),
            });
        }
        total.unwrap_or_else(|| self.dst.constant(0.0))
    }

    fn mono(&mut self, m: &Mono) -> Id {
        let mut acc: Option<Id> = None;
        for &(a, e) in m {
            let atom = self.atoms[a as usize].id;
            let f = self.dst.powi(atom, e as i32);
            acc = Some(match acc {
                None => f,
                Some(x) => self.dst.mul(x, f),
            });
        }
        acc.unwrap_or_else(|| self.dst.constant(1.0))
    }
}

fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut out: Mono = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        match (a.get(i), b.get(j)) {
            (Some(&(x, e)), Some(&(y, f))) if x == y => {
                out.push((x, e + f));
                i += 1;
                j += 1;
            }
            (Some(&(x, e)), Some(&(y, _))) if x < y => {
                out.push((x, e));
                i += 1;
            }
            (Some(_), Some(&(y, f))) => {
                out.push((y, f));
                j += 1;
            }
            (Some(&t), None) => {
                out.push(t);
                i += 1;
            }
            (None, Some(&t)) => {
                out.push(t);
                j += 1;
            }
            (None, None) => break,
        }
    }
    out
}

fn is_zero(c: &Coef) -> bool {
    (0..NP).all(|k| c.fp[k].abs() <= TOL * c.mag[k].max(f64::MIN_POSITIVE))
}

fn is_one(c: &Coef) -> bool {
    c.fp.iter().all(|v| (v - 1.0).abs() <= TOL)
}

/// `Some(s)` when `b = s a` for `s = +-1` at every fingerprint point.
fn same_up_to_sign(a: &Coef, b: &Coef) -> Option<f64> {
    [1.0, -1.0]
        .into_iter()
        .find(|&s| (0..NP).all(|k| (b.fp[k] - s * a.fp[k]).abs() <= TOL * (a.fp[k].abs() + b.fp[k].abs())))
}
