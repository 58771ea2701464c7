//! The e-class analysis: exact constant folding, and which classes depend on
//! parameters only (those move to the `prepare` step and cost nothing per
//! evaluation).
//!
//! Folding is exact: a sum, product or quotient of two constants is folded
//! only when its `f64` result has no rounding error (checked with a fused
//! multiply-add or the two-sum error term), so the e-graph never merges a
//! class with a constant that differs from the exact value.

use super::language::{Leaf, Math};
use crate::graph::op::Op;
use egg::{Analysis, DidMerge, EGraph, Id, Language};

/// Facts about an e-class.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Facts {
    /// The exact value, when the class is a known constant.
    pub constant: Option<f64>,
    /// No input below: computed once per robot.
    pub param_only: bool,
}

/// Constant folding and parameter-only tracking.
#[derive(Clone, Copy, Debug, Default)]
pub struct ConstFold;

/// `a + b` when exact in `f64`.
pub fn exact_add(a: f64, b: f64) -> Option<f64> {
    let s = a + b;
    // Two-sum: the rounding error of s is zero iff the sum is exact.
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s.is_finite() && err == 0.0).then_some(s)
}

/// `a * b` when exact in `f64`.
pub fn exact_mul(a: f64, b: f64) -> Option<f64> {
    let p = a * b;
    (p.is_finite() && a.mul_add(b, -p) == 0.0).then_some(p)
}

/// `a / b` when exact in `f64`.
pub fn exact_div(a: f64, b: f64) -> Option<f64> {
    if b == 0.0 {
        return None;
    }
    let q = a / b;
    (q.is_finite() && q.mul_add(b, -a) == 0.0).then_some(q)
}

impl Analysis<Math> for ConstFold {
    type Data = Facts;

    fn make(egraph: &mut EGraph<Math, Self>, enode: &Math, _id: Id) -> Facts {
        let c = |i: &Id| egraph[*i].data.constant;
        let constant = match enode {
            Math::Num(k) => Some(k.value()),
            Math::Op2(op, [a, b]) => match (op, c(a), c(b)) {
                (Op::Add, Some(x), Some(y)) => exact_add(x, y),
                (Op::Sub, Some(x), Some(y)) => exact_add(x, -y),
                (Op::Mul, Some(x), Some(y)) => exact_mul(x, y),
                (Op::Div, Some(x), Some(y)) => exact_div(x, y),
                _ => None,
            },
            Math::Op1(Op::Neg, [a]) => c(a).map(|v| -v),
            _ => None,
        };
        let param_only = match enode {
            Math::Leaf(leaf) => !matches!(leaf, Leaf::Input(_)),
            Math::Num(_) => true,
            Math::Root(_) => false,
            other => other.children().iter().all(|ch| egraph[*ch].data.param_only),
        };
        Facts { constant, param_only }
    }

    fn merge(&mut self, to: &mut Facts, from: Facts) -> DidMerge {
        let before = *to;
        if to.constant.is_none() {
            to.constant = from.constant;
        }
        // A class is parameter-only if any of its forms is.
        to.param_only |= from.param_only;
        DidMerge(*to != before, *to != from)
    }

    fn modify(egraph: &mut EGraph<Math, Self>, id: Id) {
        if let Some(v) = egraph[id].data.constant {
            let k = egraph.add(Math::Num(super::language::Constant::new(v)));
            egraph.union(id, k);
        }
    }
}
