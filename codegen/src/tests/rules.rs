//! One row per rewrite rule, in the manner of egg's `test_fn!`: a start
//! expression, the expression the rule must prove it equal to, and a check
//! that both have the same value (bit for bit where the rule claims to be
//! exact in `f64`). A rule that does not fire, or that is unsound, fails its
//! row; a rule without a row fails the completeness check.

use crate::optimize::analysis::ConstFold;
use crate::optimize::language::Math;
use crate::optimize::rules::{rewrites, RULES};
use egg::{EGraph, Language, RecExpr, Runner};

/// `(rule, start, goal)`; leaves `in:a`, `in:b`, `in:c`, `in:x`.
const ROWS: &[(&str, &str, &str)] = &[
    ("add-0", "(+ in:a 0)", "in:a"),
    ("0-add", "(+ 0 in:a)", "in:a"),
    ("sub-0", "(- in:a 0)", "in:a"),
    ("0-sub", "(- 0 in:a)", "(neg in:a)"),
    ("mul-1", "(* in:a 1)", "in:a"),
    ("1-mul", "(* 1 in:a)", "in:a"),
    ("mul-m1", "(* in:a -1)", "(neg in:a)"),
    ("m1-mul", "(* -1 in:a)", "(neg in:a)"),
    ("div-1", "(/ in:a 1)", "in:a"),
    ("neg-neg", "(neg (neg in:a))", "in:a"),
    ("pow-1", "(pow in:a 1)", "in:a"),
    ("add-neg", "(+ in:a (neg in:b))", "(- in:a in:b)"),
    ("neg-add", "(+ (neg in:a) in:b)", "(- in:b in:a)"),
    ("sub-neg", "(- in:a (neg in:b))", "(+ in:a in:b)"),
    ("neg-sub", "(neg (- in:a in:b))", "(- in:b in:a)"),
    ("neg-left-mul", "(* (neg in:a) in:b)", "(neg (* in:a in:b))"),
    ("neg-right-mul", "(* in:a (neg in:b))", "(neg (* in:a in:b))"),
    ("neg-into-mul", "(neg (* in:a in:b))", "(* (neg in:a) in:b)"),
    ("neg-div", "(/ (neg in:a) in:b)", "(neg (/ in:a in:b))"),
    ("sub-of-neg", "(- (neg in:a) in:b)", "(neg (+ in:a in:b))"),
    ("distribute-add", "(* in:a (+ in:b in:c))", "(+ (* in:a in:b) (* in:a in:c))"),
    ("distribute-sub", "(* in:a (- in:b in:c))", "(- (* in:a in:b) (* in:a in:c))"),
    ("factor-add-ll", "(+ (* in:a in:b) (* in:a in:c))", "(* in:a (+ in:b in:c))"),
    ("factor-add-rr", "(+ (* in:b in:a) (* in:c in:a))", "(* in:a (+ in:b in:c))"),
    ("factor-add-lr", "(+ (* in:a in:b) (* in:c in:a))", "(* in:a (+ in:b in:c))"),
    ("factor-add-rl", "(+ (* in:b in:a) (* in:a in:c))", "(* in:a (+ in:b in:c))"),
    ("factor-sub-ll", "(- (* in:a in:b) (* in:a in:c))", "(* in:a (- in:b in:c))"),
    ("factor-sub-rr", "(- (* in:b in:a) (* in:c in:a))", "(* in:a (- in:b in:c))"),
    ("factor-sub-lr", "(- (* in:a in:b) (* in:c in:a))", "(* in:a (- in:b in:c))"),
    ("factor-sub-rl", "(- (* in:b in:a) (* in:a in:c))", "(* in:a (- in:b in:c))"),
    ("factor-div", "(+ (/ in:a in:c) (/ in:b in:c))", "(/ (+ in:a in:b) in:c)"),
    ("sin-odd", "(sin (neg in:x))", "(neg (sin in:x))"),
    ("cos-even", "(cos (neg in:x))", "(cos in:x)"),
    ("pythagoras", "(+ (pow (sin in:x) 2) (pow (cos in:x) 2))", "1"),
    ("pythagoras-rev", "(+ (pow (cos in:x) 2) (pow (sin in:x) 2))", "1"),
    ("one-minus-sin2", "(- 1 (pow (sin in:x) 2))", "(pow (cos in:x) 2)"),
    ("one-minus-cos2", "(- 1 (pow (cos in:x) 2))", "(pow (sin in:x) 2)"),
    ("square", "(* in:a in:a)", "(pow in:a 2)"),
    ("cube-l", "(* in:a (pow in:a 2))", "(pow in:a 3)"),
    ("cube-r", "(* (pow in:a 2) in:a)", "(pow in:a 3)"),
    ("recip", "(/ in:a in:b)", "(* in:a (/ 1 in:b))"),
    ("recip-recip", "(/ 1 (/ 1 in:a))", "in:a"),
    ("div-div", "(/ (/ in:a in:b) in:c)", "(/ in:a (* in:b in:c))"),
    ("mul-0", "(* in:a 0)", "0"),
    ("0-mul", "(* 0 in:a)", "0"),
    ("div-self", "(/ in:a in:a)", "1"),
    ("assoc-add", "(+ (+ in:a in:b) in:c)", "(+ in:a (+ in:b in:c))"),
    ("assoc-add-rev", "(+ in:a (+ in:b in:c))", "(+ (+ in:a in:b) in:c)"),
    ("assoc-mul", "(* (* in:a in:b) in:c)", "(* in:a (* in:b in:c))"),
    ("assoc-mul-rev", "(* in:a (* in:b in:c))", "(* (* in:a in:b) in:c)"),
];

/// The value of `e` with the leaves `in:NAME` taken from `vals`.
fn eval(e: &RecExpr<Math>, vals: &[(&str, f64)]) -> f64 {
    let mut v: Vec<f64> = Vec::with_capacity(e.as_ref().len());
    for node in e.as_ref() {
        let c = |k: usize| v[usize::from(node.children()[k])];
        let x = match node {
            Math::Num(k) => k.value(),
            Math::Leaf(s) => {
                let name = s.as_str().trim_start_matches("in:");
                vals.iter().find(|(n, _)| *n == name).map_or(f64::NAN, |p| p.1)
            }
            Math::Op1(op, _) => op.eval(c(0), 0.0),
            Math::Op2(op, _) => op.eval(c(0), c(1)),
            Math::Pow(_) => crate::graph::eval_powi(c(0), c(1) as i32),
            Math::Root(_) => f64::NAN,
        };
        v.push(x);
    }
    v.last().copied().unwrap_or(f64::NAN)
}

#[test]
fn every_rule_has_a_row() {
    for r in RULES {
        assert!(ROWS.iter().any(|row| row.0 == r.name), "rule {} has no row", r.name);
    }
    assert_eq!(ROWS.len(), RULES.len());
}

#[test]
fn each_rule_proves_its_row_and_keeps_its_value() {
    let points = [[0.7, -1.3, 2.1, 0.4], [-2.5, 0.6, -0.9, 1.9], [3.0, 0.25, 1.5, -0.8]];
    for &(name, start, goal) in ROWS {
        let rule = RULES.iter().find(|r| r.name == name).unwrap_or_else(|| panic!("no rule {name}"));
        let (start, goal): (RecExpr<Math>, RecExpr<Math>) = (start.parse().unwrap(), goal.parse().unwrap());
        // Only this rule runs: the row fails if it does not fire.
        let mut egraph = EGraph::<Math, ConstFold>::default();
        let (s, g) = (egraph.add_expr(&start), egraph.add_expr(&goal));
        let only = rewrites(&[rule.group]).into_iter().filter(|rw| rw.name.as_str() == name).collect::<Vec<_>>();
        let runner = Runner::default().with_egraph(egraph).with_iter_limit(2).run(&only);
        assert_eq!(runner.egraph.find(s), runner.egraph.find(g), "rule {name} does not prove its row");
        for p in points {
            let vals = [("a", p[0]), ("b", p[1]), ("c", p[2]), ("x", p[3])];
            let (a, b) = (eval(&start, &vals), eval(&goal, &vals));
            if rule.exact_in_f64 {
                assert_eq!(a.to_bits(), b.to_bits(), "rule {name} claims to be exact in f64: {a} vs {b}");
            } else {
                assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "rule {name}: {a} vs {b}");
            }
        }
    }
}
