//! The e-graph language: the operators of [`crate::graph::op`], plus integer powers,
//! one root and the leaves.
//!
//! Leaves are constants ([`Constant`]) and typed [`Leaf`]s: an input, a
//! parameter, or a prepared coefficient (a parameter-only subexpression of
//! the source graph, kept out of the e-graph because it costs nothing per
//! evaluation), written `in:NAME`, `p:NAME` and `k:N` in s-expressions.
//! `root` gathers all outputs so that they share one e-graph and one
//! extraction.

use crate::graph::op::Op;
use egg::{FromOp, FromOpError, Id, Language, Symbol};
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

/// Arithmetic over reals: the operators of [`Op`], integer powers, one
/// `root` over all outputs, constants and leaf symbols.
///
/// Written by hand rather than with `define_language!`, so that the operator
/// set comes from the one table in [`crate::graph::op`]: `(sin ?x)` parses because
/// `sin` is a row there.
#[derive(Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Clone)]
pub enum Math {
    /// A unary operator.
    Op1(Op, [Id; 1]),
    /// A binary operator.
    Op2(Op, [Id; 2]),
    /// `(pow a n)`: the exponent is a constant child.
    Pow([Id; 2]),
    /// All outputs.
    Root(Box<[Id]>),
    /// A constant.
    Num(Constant),
    /// An input, parameter or coefficient.
    Leaf(Leaf),
}

/// What distinguishes e-nodes apart from their children.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Discriminant {
    /// An operator.
    Op(Op),
    /// `pow`.
    Pow,
    /// `root` with this many children.
    Root(usize),
    /// A constant.
    Num(Constant),
    /// A leaf.
    Leaf(Leaf),
}

impl Language for Math {
    type Discriminant = Discriminant;

    fn discriminant(&self) -> Discriminant {
        match self {
            Math::Op1(op, _) | Math::Op2(op, _) => Discriminant::Op(*op),
            Math::Pow(_) => Discriminant::Pow,
            Math::Root(c) => Discriminant::Root(c.len()),
            Math::Num(k) => Discriminant::Num(*k),
            Math::Leaf(s) => Discriminant::Leaf(*s),
        }
    }

    fn matches(&self, other: &Self) -> bool {
        self.discriminant() == other.discriminant()
    }

    fn children(&self) -> &[Id] {
        match self {
            Math::Op1(_, c) => c,
            Math::Op2(_, c) | Math::Pow(c) => c,
            Math::Root(c) => c,
            Math::Num(_) | Math::Leaf(_) => &[],
        }
    }

    fn children_mut(&mut self) -> &mut [Id] {
        match self {
            Math::Op1(_, c) => c,
            Math::Op2(_, c) | Math::Pow(c) => c,
            Math::Root(c) => c,
            Math::Num(_) | Math::Leaf(_) => &mut [],
        }
    }
}

impl fmt::Display for Math {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Math::Op1(op, _) | Math::Op2(op, _) => f.write_str(op.name()),
            Math::Pow(_) => f.write_str("pow"),
            Math::Root(_) => f.write_str("root"),
            Math::Num(k) => write!(f, "{k}"),
            Math::Leaf(s) => write!(f, "{s}"),
        }
    }
}

impl FromOp for Math {
    type Error = FromOpError;

    fn from_op(op: &str, children: Vec<Id>) -> Result<Self, Self::Error> {
        let node = match (op, children.as_slice()) {
            ("pow", &[a, n]) => Some(Math::Pow([a, n])),
            ("root", _) => Some(Math::Root(children.clone().into_boxed_slice())),
            (name, &[a]) => Op::from_name(name).filter(|o| o.arity() == 1).map(|o| Math::Op1(o, [a])),
            (name, &[a, b]) => Op::from_name(name).filter(|o| o.arity() == 2).map(|o| Math::Op2(o, [a, b])),
            (leaf, &[]) => match leaf.parse::<Constant>() {
                Ok(k) => Some(Math::Num(k)),
                Err(_) => leaf.parse::<Leaf>().ok().map(Math::Leaf),
            },
            _ => None,
        };
        node.ok_or_else(|| FromOpError::new(op, children))
    }
}

impl Math {
    /// The e-node of operator `op` on `children` (as many as its arity).
    pub fn op(op: Op, children: &[Id]) -> Option<Math> {
        match (op.arity(), children) {
            (1, &[a]) => Some(Math::Op1(op, [a])),
            (2, &[a, b]) => Some(Math::Op2(op, [a, b])),
            _ => None,
        }
    }

    /// The operator, if this is one.
    pub fn as_op(&self) -> Option<Op> {
        match self {
            Math::Op1(op, _) | Math::Op2(op, _) => Some(*op),
            _ => None,
        }
    }
}

/// What a leaf stands for; the names are those of the source graph's
/// inputs and parameters, and a coefficient is a source graph node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Leaf {
    /// A per-evaluation input (`in:NAME`).
    Input(Symbol),
    /// A robot parameter (`p:NAME`).
    Param(Symbol),
    /// A prepared coefficient: source graph node index (`k:N`).
    Coef(u32),
}

impl fmt::Display for Leaf {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Leaf::Input(n) => write!(f, "in:{n}"),
            Leaf::Param(n) => write!(f, "p:{n}"),
            Leaf::Coef(k) => write!(f, "k:{k}"),
        }
    }
}

impl FromStr for Leaf {
    type Err = String;
    /// `in:x`, `p:l1` or `k:12`; anything else is not a leaf.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if let Some(n) = s.strip_prefix("in:") {
            Ok(Leaf::Input(Symbol::from(n)))
        } else if let Some(n) = s.strip_prefix("p:") {
            Ok(Leaf::Param(Symbol::from(n)))
        } else {
            s.strip_prefix("k:").and_then(|k| k.parse().ok()).map(Leaf::Coef).ok_or_else(|| format!("not a leaf: {s}"))
        }
    }
}
