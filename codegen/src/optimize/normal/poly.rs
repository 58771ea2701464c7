//! Polynomials over atoms (inputs, sines and cosines, opaque subexpressions)
//! with parameter-only coefficients, and their arithmetic, with
//! `sin^2 = 1 - cos^2` applied as products are formed.

use super::coef::{is_zero, Coef};
use super::Normalizer;
use std::collections::BTreeMap;

/// A monomial: sorted `(atom, exponent)` pairs.
pub(super) type Mono = Vec<(u32, u32)>;

/// A polynomial over atoms with parameter-only coefficients.
#[derive(Clone, Debug, Default)]
pub(super) struct Poly {
    pub(super) terms: BTreeMap<Mono, Coef>,
}

impl Normalizer<'_> {
    pub(super) fn accumulate(&mut self, p: &mut Poly, m: Mono, c: Coef) {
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

    pub(super) fn add(&mut self, a: &Poly, b: &Poly, subtract: bool) -> Poly {
        let mut out = a.clone();
        for (m, c) in &b.terms {
            let c = if subtract { self.coef_neg(c) } else { *c };
            self.accumulate(&mut out, m.clone(), c);
        }
        out
    }

    pub(super) fn negate(&mut self, a: &Poly) -> Poly {
        let mut out = Poly::default();
        for (m, c) in &a.terms {
            let n = self.coef_neg(c);
            out.terms.insert(m.clone(), n);
        }
        out
    }

    pub(super) fn scale(&mut self, a: &Poly, k: Coef) -> Poly {
        let mut out = Poly::default();
        for (m, c) in &a.terms {
            let n = self.coef_mul(c, &k);
            if !is_zero(&n) {
                out.terms.insert(m.clone(), n);
            }
        }
        out
    }

    pub(super) fn mul(&mut self, a: &Poly, b: &Poly) -> Poly {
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
    pub(super) fn reduce(&self, m: Mono) -> Vec<(Mono, f64)> {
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
}

pub(super) fn mono_mul(a: &Mono, b: &Mono) -> Mono {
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
