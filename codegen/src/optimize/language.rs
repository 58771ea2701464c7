// The variants are the operators their strings name (see `crate::graph::Node`).
#![allow(missing_docs)]

//! The e-graph language: the node kinds of [`crate::graph`], defined once.
//!
//! Leaves are constants ([`Constant`]) and symbols: `in:NAME` for an input,
//! `p:NAME` for a parameter and `k:N` for a prepared coefficient (a
//! parameter-only subexpression of the source graph, node `N`, kept out of
//! the e-graph because it costs nothing per evaluation). `root` gathers all
//! outputs so that they share one e-graph and one extraction.

use egg::{define_language, Id, Symbol};
use std::fmt;
use std::str::FromStr;

/// An `f64` constant, compared and hashed by its bits (`-0.0` normalised).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Constant(u64);

impl Constant {
    /// The constant `v` (which must not be NaN).
    pub fn new(v: f64) -> Self {
        Constant(if v == 0.0 { 0 } else { v.to_bits() })
    }
    /// Its value.
    pub fn value(self) -> f64 {
        f64::from_bits(self.0)
    }
}

impl fmt::Display for Constant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.value())
    }
}

impl FromStr for Constant {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let v: f64 = s.parse().map_err(|_| format!("not a number: {s}"))?;
        if v.is_nan() {
            return Err("NaN is not a constant".into());
        }
        Ok(Constant::new(v))
    }
}

define_language! {
    /// Arithmetic over reals, as in [`crate::graph::Node`].
    pub enum Math {
        "+" = Add([Id; 2]),
        "-" = Sub([Id; 2]),
        "*" = Mul([Id; 2]),
        "/" = Div([Id; 2]),
        "neg" = Neg([Id; 1]),
        // `(pow a n)`: the exponent is a constant child.
        "pow" = Pow([Id; 2]),
        "sqrt" = Sqrt([Id; 1]),
        "sin" = Sin([Id; 1]),
        "cos" = Cos([Id; 1]),
        "asin" = Asin([Id; 1]),
        "acos" = Acos([Id; 1]),
        "atan2" = Atan2([Id; 2]),
        "root" = Root(Box<[Id]>),
        Num(Constant),
        Leaf(Symbol),
    }
}

/// What a leaf symbol stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LeafKind<'a> {
    /// A per-evaluation input.
    Input(&'a str),
    /// A robot parameter.
    Param(&'a str),
    /// A prepared coefficient: source graph node index.
    Coef(u32),
}

/// Parses a leaf symbol (`in:x`, `p:l1`, `k:12`).
pub fn leaf_kind(s: &str) -> Option<LeafKind<'_>> {
    if let Some(n) = s.strip_prefix("in:") {
        Some(LeafKind::Input(n))
    } else if let Some(n) = s.strip_prefix("p:") {
        Some(LeafKind::Param(n))
    } else {
        s.strip_prefix("k:").and_then(|k| k.parse().ok()).map(LeafKind::Coef)
    }
}
