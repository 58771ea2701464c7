//! The operators, declared once.
//!
//! One row per operator gives everything the generator knows about it apart
//! from its derivative (in `diff.rs`) and its algebra (in the
//! optimiser's rules): its name in the e-graph language, its column in the
//! operation counts, its arity, how emitted code writes it, its default cost
//! weight, and its evaluation. The graph nodes (`graph::Node`), the
//! e-graph language, the elaborated program, [`crate::graph::ops::OpCounts`] and the
//! default cost model are all built on [`Op`], so adding an operator is one
//! row here, its derivative, and (where a backend spells calls specially) its
//! spelling there.
//!
//! ```
//! use delta_codegen::op::{Notation, Op};
//! assert_eq!(Op::from_name("atan2"), Some(Op::Atan2));
//! assert_eq!(Op::Mul.notation(), Notation::Infix("*", 2));
//! assert_eq!(Op::Div.eval(1.0, 4.0), 0.25);
//! ```
//!
//! Integer powers are not operators: a `Powi` node is a chain of
//! multiplications (and one division for a negative exponent), and is counted
//! and weighed as such.

/// How emitted code writes an operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Notation {
    /// `a op b`, with a binding strength (higher binds tighter).
    Infix(&'static str, u8),
    /// `op a`.
    Prefix(&'static str),
    /// A call of the elementary function of this name: `name(a)` in C,
    /// `a.name()` (or `a.name(b)`) in Rust.
    Call(&'static str),
}

macro_rules! operators {
    ($(
        $(#[doc = $doc:literal])*
        $variant:ident {
            name: $name:literal, column: $column:literal, arity: $arity:literal,
            notation: $notation:expr, weight: $weight:literal, table6: $table6:literal,
            eval: |$a:ident, $b:ident| $eval:expr $(,)?
        }
    )*) => {
        /// An operator of the expression graph.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Op {
            $($(#[doc = $doc])* $variant,)*
        }

        impl Op {
            /// Every operator, in table order (the order of the count columns).
            pub const ALL: [Op; [$(Op::$variant),*].len()] = [$(Op::$variant),*];

            /// The name in the e-graph language and in rewrite rules (`+`, `neg`, `sin`).
            pub const fn name(self) -> &'static str {
                match self { $(Op::$variant => $name,)* }
            }

            /// The operation-count column (`add`, `neg`, `sin`); the runtime's
            /// counting scalar has a field of the same name.
            pub const fn column(self) -> &'static str {
                match self { $(Op::$variant => $column,)* }
            }

            /// The number of operands.
            pub const fn arity(self) -> usize {
                match self { $(Op::$variant => $arity,)* }
            }

            /// How emitted code writes it.
            pub const fn notation(self) -> Notation {
                match self { $(Op::$variant => $notation,)* }
            }

            /// The default cost weight (a multiply costs 1).
            pub const fn default_weight(self) -> f64 {
                match self { $(Op::$variant => $weight,)* }
            }

            /// Whether the paper's Table 6 has a column for it (the others
            /// are reported together as `other`).
            pub const fn in_table6(self) -> bool {
                match self { $(Op::$variant => $table6,)* }
            }

            /// Its value; `b` is ignored by unary operators.
            #[allow(unused_variables)]
            pub fn eval(self, first: f64, second: f64) -> f64 {
                match self { $(Op::$variant => { let ($a, $b) = (first, second); $eval })* }
            }
        }
    };
}

use Notation::{Call, Infix, Prefix};

operators! {
    /// `a + b`.
    Add { name: "+", column: "add", arity: 2, notation: Infix("+", 1), weight: 1.0, table6: true, eval: |a, b| a + b }
    /// `a - b`.
    Sub { name: "-", column: "sub", arity: 2, notation: Infix("-", 1), weight: 1.0, table6: true, eval: |a, b| a - b }
    /// `a * b`.
    Mul { name: "*", column: "mul", arity: 2, notation: Infix("*", 2), weight: 1.0, table6: true, eval: |a, b| a * b }
    /// `a / b`.
    Div { name: "/", column: "div", arity: 2, notation: Infix("/", 2), weight: 4.0, table6: true, eval: |a, b| a / b }
    /// `-a`.
    Neg { name: "neg", column: "neg", arity: 1, notation: Prefix("-"), weight: 1.0, table6: true, eval: |a, b| -a }
    /// `sin(a)`.
    Sin { name: "sin", column: "sin", arity: 1, notation: Call("sin"), weight: 8.0, table6: true, eval: |a, b| a.sin() }
    /// `cos(a)`.
    Cos { name: "cos", column: "cos", arity: 1, notation: Call("cos"), weight: 8.0, table6: true, eval: |a, b| a.cos() }
    /// `sqrt(a)`.
    Sqrt { name: "sqrt", column: "sqrt", arity: 1, notation: Call("sqrt"), weight: 4.0, table6: false, eval: |a, b| a.sqrt() }
    /// `asin(a)`.
    Asin { name: "asin", column: "asin", arity: 1, notation: Call("asin"), weight: 16.0, table6: false, eval: |a, b| a.asin() }
    /// `acos(a)`.
    Acos { name: "acos", column: "acos", arity: 1, notation: Call("acos"), weight: 16.0, table6: false, eval: |a, b| a.acos() }
    /// `atan2(y, x)`: the angle of the point `(x, y)`.
    Atan2 { name: "atan2", column: "atan2", arity: 2, notation: Call("atan2"), weight: 16.0, table6: false, eval: |a, b| a.atan2(b) }
    /// `sign(a)`: 1 for positive, -1 for negative, 0 for zero (and for NaN,
    /// which the entry points refuse before any arithmetic). The Coulomb
    /// friction term's direction.
    Sign { name: "sign", column: "sign", arity: 1, notation: Call("sign"), weight: 1.0, table6: false, eval: |a, b| sign(a) }
}

/// `sign(v)` as [`Op::Sign`] defines it.
pub fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Op {
    /// The number of operators.
    pub const COUNT: usize = Op::ALL.len();

    /// The operator named `name` in the e-graph language.
    pub fn from_name(name: &str) -> Option<Op> {
        Op::ALL.into_iter().find(|op| op.name() == name)
    }

    /// The operator whose count column is `column`.
    pub fn from_column(column: &str) -> Option<Op> {
        Op::ALL.into_iter().find(|op| op.column() == column)
    }

    /// Its position in [`Op::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for Op {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Op {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Op::from_name(s).ok_or_else(|| format!("unknown operator {s}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_order_is_the_enum_order_and_names_are_unique() {
        for (k, op) in Op::ALL.into_iter().enumerate() {
            assert_eq!(op.index(), k);
            assert_eq!(Op::from_name(op.name()), Some(op));
            assert_eq!(Op::from_column(op.column()), Some(op));
        }
    }

    #[test]
    fn evaluation_follows_the_notation() {
        let (a, b) = (0.3, -1.7);
        assert_eq!(Op::Sub.eval(a, b), a - b);
        assert_eq!(Op::Neg.eval(a, b), -a);
        assert_eq!(Op::Atan2.eval(a, b), a.atan2(b));
        assert!(Op::ALL
            .into_iter()
            .all(|op| (op.arity() == 2) == matches!(op.notation(), Infix(..)) || op == Op::Atan2));
    }
}
