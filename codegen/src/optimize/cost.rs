//! The cost model: a weight per operation kind. On a PLC a division or a sine
//! costs far more than a multiply; the weights say how much more.

use super::language::Math;
use crate::ops::OpCounts;

/// Weights per operation kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostModel {
    /// `+`, `-`, `*` and negation.
    pub arith: f64,
    /// Division.
    pub div: f64,
    /// Square root.
    pub sqrt: f64,
    /// Sine and cosine.
    pub trig: f64,
    /// asin, acos and atan2.
    pub inverse_trig: f64,
}

impl Default for CostModel {
    /// `+ - *` and negation 1, `/` 4, sqrt 4, sin and cos 8, asin, acos and atan2 16.
    fn default() -> Self {
        CostModel { arith: 1.0, div: 4.0, sqrt: 4.0, trig: 8.0, inverse_trig: 16.0 }
    }
}

impl CostModel {
    /// The weight of one e-node; `exponent` is the constant exponent of a `pow`.
    pub fn node(&self, n: &Math, exponent: Option<f64>) -> f64 {
        match n {
            Math::Add(_) | Math::Sub(_) | Math::Mul(_) | Math::Neg(_) => self.arith,
            Math::Div(_) => self.div,
            Math::Pow(_) => match exponent {
                Some(e) if e >= 2.0 => self.arith * (e - 1.0),
                Some(e) if e <= -1.0 => self.arith * (-e - 1.0) + self.div,
                _ => f64::INFINITY,
            },
            Math::Sqrt(_) => self.sqrt,
            Math::Sin(_) | Math::Cos(_) => self.trig,
            Math::Asin(_) | Math::Acos(_) | Math::Atan2(_) => self.inverse_trig,
            Math::Root(_) | Math::Num(_) | Math::Leaf(_) => 0.0,
        }
    }

    /// The weighted cost of a set of operation counts.
    pub fn weigh(&self, c: &OpCounts) -> f64 {
        self.arith * (c.add + c.sub + c.mul + c.neg) as f64
            + self.div * c.div as f64
            + self.sqrt * c.sqrt as f64
            + self.trig * (c.sin + c.cos) as f64
            + self.inverse_trig * (c.asin + c.acos + c.atan2) as f64
    }
}
