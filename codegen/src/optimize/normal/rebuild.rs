//! Rebuilding a polynomial as code: multivariate Horner on the atom shared
//! by most terms, then terms grouped by coefficient up to sign, so that
//! `k (a + b)` costs one multiplication instead of two.

use super::coef::{is_one, same_up_to_sign, Coef};
use super::poly::{Mono, Poly};
use super::Normalizer;
use crate::graph::Id;
use std::collections::BTreeMap;

impl Normalizer<'_> {
    /// Builds a polynomial as code: Horner on the most frequent atom, then
    /// terms grouped by coefficient up to sign.
    pub(super) fn build(&mut self, p: &Poly) -> Id {
        let key: Vec<(Mono, Id)> = p.terms.iter().map(|(m, c)| (m.clone(), c.id)).collect();
        if let Some(&id) = self.built.get(&key) {
            return id;
        }
        let id = self.build_uncached(p);
        self.built.insert(key, id);
        id
    }

    pub(super) fn build_uncached(&mut self, p: &Poly) -> Id {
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
    pub(super) fn build_grouped(&mut self, p: &Poly) -> Id {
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

    pub(super) fn mono(&mut self, m: &Mono) -> Id {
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
