//! The rewrite rules, as data: grouped, each marked with whether it is exact
//! in `f64` or only in real arithmetic. The engine (`egg::Runner`, in [`super`]) turns
//! them into egg rewrites; translation validation checks the result
//! numerically whichever groups ran.
//!
//! There is no unbounded commutativity or associativity: the graph puts the
//! operands of `+` and `*` in a canonical order, and the factoring rules come
//! in the four operand orders instead.

use super::analysis::ConstFold;
use super::language::Math;
use egg::{Pattern, Rewrite};

/// Rule groups.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Group {
    /// `x + 0`, `x * 1`, `--x`, ...
    Identities,
    /// Negation and subtraction normal forms: negations move to where they
    /// are free (onto prepared coefficients) or vanish into subtractions.
    Negation,
    /// `a (b + c) = a b + a c`: exposes cancellations.
    Distribute,
    /// `a b + a c = a (b + c)`: shares work.
    Factor,
    /// Odd and even symmetry, `sin^2 + cos^2 = 1`.
    Trig,
    /// `x x = x^2`, one reciprocal for a shared denominator, ...
    Powers,
    /// Exact in real arithmetic but not in floating point (`x * 0 = 0`,
    /// `x / x = 1`, reassociation): off by default.
    RealOnly,
}

impl Group {
    /// The groups run by default.
    pub const DEFAULT: [Group; 6] =
        [Group::Identities, Group::Negation, Group::Distribute, Group::Factor, Group::Trig, Group::Powers];
}

/// One rule.
#[derive(Clone, Copy, Debug)]
pub struct Rule {
    /// Unique name.
    pub name: &'static str,
    /// Its group.
    pub group: Group,
    /// Whether it holds exactly in `f64` (not only in real arithmetic).
    pub exact_in_f64: bool,
    /// Left-hand side (an egg pattern).
    pub lhs: &'static str,
    /// Right-hand side.
    pub rhs: &'static str,
}

const fn rule(name: &'static str, group: Group, exact_in_f64: bool, lhs: &'static str, rhs: &'static str) -> Rule {
    Rule { name, group, exact_in_f64, lhs, rhs }
}

use Group::*;

/// Every rule.
pub const RULES: &[Rule] = &[
    // Identities: exact in f64 for finite values.
    rule("add-0", Identities, true, "(+ ?a 0)", "?a"),
    rule("0-add", Identities, true, "(+ 0 ?a)", "?a"),
    rule("sub-0", Identities, true, "(- ?a 0)", "?a"),
    rule("0-sub", Identities, true, "(- 0 ?a)", "(neg ?a)"),
    rule("mul-1", Identities, true, "(* ?a 1)", "?a"),
    rule("1-mul", Identities, true, "(* 1 ?a)", "?a"),
    rule("mul-m1", Identities, true, "(* ?a -1)", "(neg ?a)"),
    rule("m1-mul", Identities, true, "(* -1 ?a)", "(neg ?a)"),
    rule("div-1", Identities, true, "(/ ?a 1)", "?a"),
    rule("neg-neg", Identities, true, "(neg (neg ?a))", "?a"),
    rule("pow-1", Identities, true, "(pow ?a 1)", "?a"),
    // Negation normal forms: exact in f64 (negation is exact).
    rule("add-neg", Negation, true, "(+ ?a (neg ?b))", "(- ?a ?b)"),
    rule("neg-add", Negation, true, "(+ (neg ?a) ?b)", "(- ?b ?a)"),
    rule("sub-neg", Negation, true, "(- ?a (neg ?b))", "(+ ?a ?b)"),
    rule("neg-sub", Negation, true, "(neg (- ?a ?b))", "(- ?b ?a)"),
    rule("neg-left-mul", Negation, true, "(* (neg ?a) ?b)", "(neg (* ?a ?b))"),
    rule("neg-right-mul", Negation, true, "(* ?a (neg ?b))", "(neg (* ?a ?b))"),
    rule("neg-into-mul", Negation, true, "(neg (* ?a ?b))", "(* (neg ?a) ?b)"),
    rule("neg-div", Negation, true, "(/ (neg ?a) ?b)", "(neg (/ ?a ?b))"),
    rule("sub-of-neg", Negation, true, "(- (neg ?a) ?b)", "(neg (+ ?a ?b))"),
    // Distributivity, expanding: exact in real arithmetic.
    rule("distribute-add", Distribute, false, "(* ?a (+ ?b ?c))", "(+ (* ?a ?b) (* ?a ?c))"),
    rule("distribute-sub", Distribute, false, "(* ?a (- ?b ?c))", "(- (* ?a ?b) (* ?a ?c))"),
    // Factoring, in the four operand orders.
    rule("factor-add-ll", Factor, false, "(+ (* ?a ?b) (* ?a ?c))", "(* ?a (+ ?b ?c))"),
    rule("factor-add-rr", Factor, false, "(+ (* ?b ?a) (* ?c ?a))", "(* ?a (+ ?b ?c))"),
    rule("factor-add-lr", Factor, false, "(+ (* ?a ?b) (* ?c ?a))", "(* ?a (+ ?b ?c))"),
    rule("factor-add-rl", Factor, false, "(+ (* ?b ?a) (* ?a ?c))", "(* ?a (+ ?b ?c))"),
    rule("factor-sub-ll", Factor, false, "(- (* ?a ?b) (* ?a ?c))", "(* ?a (- ?b ?c))"),
    rule("factor-sub-rr", Factor, false, "(- (* ?b ?a) (* ?c ?a))", "(* ?a (- ?b ?c))"),
    rule("factor-sub-lr", Factor, false, "(- (* ?a ?b) (* ?c ?a))", "(* ?a (- ?b ?c))"),
    rule("factor-sub-rl", Factor, false, "(- (* ?b ?a) (* ?a ?c))", "(* ?a (- ?b ?c))"),
    rule("factor-div", Factor, false, "(+ (/ ?a ?c) (/ ?b ?c))", "(/ (+ ?a ?b) ?c)"),
    // Trigonometry: exact in real arithmetic.
    rule("sin-odd", Trig, true, "(sin (neg ?x))", "(neg (sin ?x))"),
    rule("cos-even", Trig, true, "(cos (neg ?x))", "(cos ?x)"),
    rule("pythagoras", Trig, false, "(+ (pow (sin ?x) 2) (pow (cos ?x) 2))", "1"),
    rule("pythagoras-rev", Trig, false, "(+ (pow (cos ?x) 2) (pow (sin ?x) 2))", "1"),
    rule("one-minus-sin2", Trig, false, "(- 1 (pow (sin ?x) 2))", "(pow (cos ?x) 2)"),
    rule("one-minus-cos2", Trig, false, "(- 1 (pow (cos ?x) 2))", "(pow (sin ?x) 2)"),
    // Powers and reciprocals.
    rule("square", Powers, true, "(* ?a ?a)", "(pow ?a 2)"),
    rule("cube-l", Powers, false, "(* ?a (pow ?a 2))", "(pow ?a 3)"),
    rule("cube-r", Powers, false, "(* (pow ?a 2) ?a)", "(pow ?a 3)"),
    rule("recip", Powers, false, "(/ ?a ?b)", "(* ?a (/ 1 ?b))"),
    rule("recip-recip", Powers, false, "(/ 1 (/ 1 ?a))", "?a"),
    rule("div-div", Powers, false, "(/ (/ ?a ?b) ?c)", "(/ ?a (* ?b ?c))"),
    // Exact in real arithmetic only, and riskier for the e-graph's size.
    rule("mul-0", RealOnly, false, "(* ?a 0)", "0"),
    rule("0-mul", RealOnly, false, "(* 0 ?a)", "0"),
    rule("div-self", RealOnly, false, "(/ ?a ?a)", "1"),
    rule("assoc-add", RealOnly, false, "(+ (+ ?a ?b) ?c)", "(+ ?a (+ ?b ?c))"),
    rule("assoc-add-rev", RealOnly, false, "(+ ?a (+ ?b ?c))", "(+ (+ ?a ?b) ?c)"),
    rule("assoc-mul", RealOnly, false, "(* (* ?a ?b) ?c)", "(* ?a (* ?b ?c))"),
    rule("assoc-mul-rev", RealOnly, false, "(* ?a (* ?b ?c))", "(* (* ?a ?b) ?c)"),
];

/// The egg rewrites of the rules in `groups`.
pub fn rewrites(groups: &[Group]) -> Vec<Rewrite<Math, ConstFold>> {
    RULES
        .iter()
        .filter(|r| groups.contains(&r.group))
        .map(|r| {
            let lhs: Pattern<Math> = r.lhs.parse().unwrap_or_else(|e| panic!("rule {}: {e}", r.name));
            let rhs: Pattern<Math> = r.rhs.parse().unwrap_or_else(|e| panic!("rule {}: {e}", r.name));
            Rewrite::new(r.name, lhs, rhs).unwrap_or_else(|e| panic!("rule {}: {e}", r.name))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_rule_parses_and_names_are_unique() {
        let all = [Identities, Negation, Distribute, Factor, Trig, Powers, RealOnly];
        assert_eq!(rewrites(&all).len(), RULES.len());
        let mut names: Vec<_> = RULES.iter().map(|r| r.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), RULES.len());
    }

    #[test]
    fn real_only_rules_are_not_exact_in_f64() {
        assert!(RULES.iter().filter(|r| r.group == RealOnly).all(|r| !r.exact_in_f64));
        assert!(!Group::DEFAULT.contains(&RealOnly));
    }
}
