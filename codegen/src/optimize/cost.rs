//! The cost model: a weight per operator. On a PLC a division or a sine
//! costs far more than a multiply; the weights say how much more. The
//! defaults are the operator table's ([`Op::default_weight`]).

use super::language::Math;
use crate::graph::op::Op;
use crate::graph::ops::OpCounts;

/// Weights per operator.
///
/// ```
/// use delta_codegen::{op::Op, optimize::cost::CostModel};
/// let cheap_division = CostModel::default().with_weight(Op::Div, 1.0);
/// assert_eq!(cheap_division.weight(Op::Div), 1.0);
/// assert_eq!(CostModel::default().weight(Op::Sin), 8.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostModel {
    weights: [f64; Op::COUNT],
}

impl Default for CostModel {
    /// The operator table's weights: `+ - *` and negation 1, `/` 4, sqrt 4,
    /// sin and cos 8, asin, acos and atan2 16.
    fn default() -> Self {
        CostModel { weights: Op::ALL.map(Op::default_weight) }
    }
}

impl CostModel {
    /// The weight of `op`.
    pub fn weight(&self, op: Op) -> f64 {
        self.weights[op.index()]
    }

    /// The same model with `op` weighing `w`.
    pub fn with_weight(mut self, op: Op, w: f64) -> Self {
        self.weights[op.index()] = w;
        self
    }

    /// The weight of one e-node; `exponent` is the constant exponent of a
    /// `pow`, which costs its chain of multiplications (and a division when
    /// negative).
    pub fn node(&self, n: &Math, exponent: Option<f64>) -> f64 {
        match n {
            Math::Op1(op, _) | Math::Op2(op, _) => self.weight(*op),
            Math::Pow(_) => match exponent {
                Some(e) if e >= 2.0 => self.weight(Op::Mul) * (e - 1.0),
                Some(e) if e <= -1.0 => self.weight(Op::Mul) * (-e - 1.0) + self.weight(Op::Div),
                _ => f64::INFINITY,
            },
            Math::Root(_) | Math::Num(_) | Math::Leaf(_) => 0.0,
        }
    }

    /// The weighted cost of a set of operation counts.
    pub fn weigh(&self, c: &OpCounts) -> f64 {
        c.iter().map(|(op, n)| self.weight(op) * n as f64).sum()
    }
}
