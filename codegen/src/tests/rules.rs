//! One row per rewrite rule, in the manner of egg's `test_fn!`: a start
//! expression and a different goal expression, neither of them the rule's
//! own pattern, such that the rule is a step of the proof that the two are
//! equal. Only the start is given to the e-graph, and the goal must then
//! appear in its class: with every rule the row proves, without its own
//! rule it does not (so a rule that stops firing, or that another rule has
//! made redundant, fails its row), and both sides have the same value (bit
//! for bit where the rule claims to be exact in `f64`). A rule without a
//! row fails the completeness check.

use crate::optimize::analysis::ConstFold;
use crate::optimize::language::{Leaf, Math};
use crate::optimize::rules::{rewrites, Group, RULES};
use egg::{Language, RecExpr, Rewrite, Runner};

/// `(rule, start, goal)`; leaves `in:a`, `in:b`, `in:c`, `in:x`.
const ROWS: &[(&str, &str, &str)] = &[
    ("add-0", "(* in:c (+ (sin in:a) 0))", "(* in:c (sin in:a))"),
    ("0-add", "(- (+ 0 (* in:a in:b)) in:c)", "(- (* in:a in:b) in:c)"),
    ("sub-0", "(sin (- (* in:a in:b) 0))", "(sin (* in:a in:b))"),
    ("0-sub", "(* in:c (- 0 (+ in:a in:b)))", "(* in:c (neg (+ in:a in:b)))"),
    ("mul-1", "(+ (* (cos in:x) 1) in:a)", "(+ (cos in:x) in:a)"),
    ("1-mul", "(/ (* 1 (- in:a in:b)) in:c)", "(/ (- in:a in:b) in:c)"),
    ("mul-m1", "(+ in:c (* (sin in:x) -1))", "(- in:c (sin in:x))"),
    ("m1-mul", "(+ (* -1 in:a) in:b)", "(- in:b in:a)"),
    ("div-1", "(* in:a (/ (+ in:b in:c) 1))", "(* in:a (+ in:b in:c))"),
    ("neg-neg", "(* in:a (neg (neg (sin in:x))))", "(* in:a (sin in:x))"),
    ("pow-1", "(+ (pow (* in:a in:b) 1) in:c)", "(+ (* in:a in:b) in:c)"),
    ("add-neg", "(+ (* in:a in:b) (neg (cos in:x)))", "(- (* in:a in:b) (cos in:x))"),
    ("neg-add", "(+ (neg (sin in:x)) (* in:a in:b))", "(- (* in:a in:b) (sin in:x))"),
    ("sub-neg", "(- (sin in:x) (neg (* in:a in:b)))", "(+ (sin in:x) (* in:a in:b))"),
    ("neg-sub", "(sin (neg (- in:a in:b)))", "(sin (- in:b in:a))"),
    ("neg-left-mul", "(+ in:c (* (neg in:a) in:b))", "(- in:c (* in:a in:b))"),
    ("neg-right-mul", "(+ in:c (* in:a (neg in:b)))", "(- in:c (* in:a in:b))"),
    ("neg-into-mul", "(sin (neg (* (cos in:x) in:b)))", "(sin (* (neg (cos in:x)) in:b))"),
    ("neg-div", "(+ in:c (/ (neg in:a) in:b))", "(- in:c (/ in:a in:b))"),
    ("sub-of-neg", "(* in:c (- (neg in:a) in:b))", "(* in:c (neg (+ in:a in:b)))"),
    ("distribute-add", "(- (* (sin in:x) (+ in:a in:b)) in:c)", "(- (+ (* (sin in:x) in:a) (* (sin in:x) in:b)) in:c)"),
    ("distribute-sub", "(+ (* (cos in:x) (- in:a in:b)) in:c)", "(+ (- (* (cos in:x) in:a) (* (cos in:x) in:b)) in:c)"),
    ("factor-add-ll", "(sin (+ (* in:x in:a) (* in:x in:b)))", "(sin (* in:x (+ in:a in:b)))"),
    ("factor-add-rr", "(sin (+ (* in:a in:x) (* in:b in:x)))", "(sin (* in:x (+ in:a in:b)))"),
    ("factor-add-lr", "(sin (+ (* in:x in:a) (* in:b in:x)))", "(sin (* in:x (+ in:a in:b)))"),
    ("factor-add-rl", "(sin (+ (* in:a in:x) (* in:x in:b)))", "(sin (* in:x (+ in:a in:b)))"),
    ("factor-sub-ll", "(cos (- (* in:x in:a) (* in:x in:b)))", "(cos (* in:x (- in:a in:b)))"),
    ("factor-sub-rr", "(cos (- (* in:a in:x) (* in:b in:x)))", "(cos (* in:x (- in:a in:b)))"),
    ("factor-sub-lr", "(cos (- (* in:x in:a) (* in:b in:x)))", "(cos (* in:x (- in:a in:b)))"),
    ("factor-sub-rl", "(cos (- (* in:a in:x) (* in:x in:b)))", "(cos (* in:x (- in:a in:b)))"),
    ("factor-div", "(* in:c (+ (/ in:a in:x) (/ in:b in:x)))", "(* in:c (/ (+ in:a in:b) in:x))"),
    ("sin-odd", "(* in:a (sin (neg in:x)))", "(neg (* in:a (sin in:x)))"),
    ("cos-even", "(+ in:a (cos (neg in:x)))", "(+ in:a (cos in:x))"),
    ("pythagoras", "(* in:a (+ (pow (sin in:x) 2) (pow (cos in:x) 2)))", "in:a"),
    ("pythagoras-rev", "(+ in:b (+ (pow (cos in:x) 2) (pow (sin in:x) 2)))", "(+ in:b 1)"),
    ("one-minus-sin2", "(* in:a (- 1 (pow (sin in:x) 2)))", "(* in:a (pow (cos in:x) 2))"),
    ("one-minus-cos2", "(+ in:a (- 1 (pow (cos in:x) 2)))", "(+ in:a (pow (sin in:x) 2))"),
    ("square", "(+ (* (sin in:x) (sin in:x)) in:a)", "(+ (pow (sin in:x) 2) in:a)"),
    ("cube-l", "(+ in:c (* (sin in:x) (pow (sin in:x) 2)))", "(+ in:c (pow (sin in:x) 3))"),
    ("cube-r", "(- (* (pow (cos in:x) 2) (cos in:x)) in:c)", "(- (pow (cos in:x) 3) in:c)"),
    ("recip", "(+ in:c (/ in:a in:b))", "(+ in:c (* in:a (/ 1 in:b)))"),
    ("recip-recip", "(* in:c (/ 1 (/ 1 in:a)))", "(* in:c in:a)"),
    ("div-div", "(sin (/ (/ in:a in:b) in:c))", "(sin (/ in:a (* in:b in:c)))"),
    ("mul-0", "(+ in:c (* (sin in:x) 0))", "in:c"),
    ("0-mul", "(- in:c (* 0 in:a))", "in:c"),
    ("div-self", "(* in:c (/ (+ in:a in:b) (+ in:a in:b)))", "in:c"),
    ("assoc-add", "(+ (+ in:a in:b) (neg in:c))", "(+ in:a (- in:b in:c))"),
    ("assoc-add-rev", "(+ in:a (+ in:b (neg in:c)))", "(- (+ in:a in:b) in:c)"),
    ("assoc-mul", "(* (* in:a in:b) (neg in:c))", "(* in:a (neg (* in:b in:c)))"),
    ("assoc-mul-rev", "(* (sin in:x) (* in:a in:b))", "(* (* (sin in:x) in:a) in:b)"),
];

/// Every group, the real-only one included: a row is proved by the whole
/// rule set, whichever groups a build runs.
const ALL_GROUPS: [Group; 7] =
    [Group::Identities, Group::Negation, Group::Distribute, Group::Factor, Group::Trig, Group::Powers, Group::RealOnly];

/// Rows proved without a group because the group proves them another way:
/// the rule still matters to builds that leave that group out.
const WITHOUT_GROUP: &[(&str, Group)] = &[
    // `recip`, constant folding and `mul-1` also turn `a / 1` into `a`.
    ("div-1", Group::Powers),
];

/// Whether running `rules` on `start` alone puts `goal` in its class.
fn proves(rules: &[Rewrite<Math, ConstFold>], start: &RecExpr<Math>, goal: &RecExpr<Math>) -> bool {
    let runner =
        Runner::<Math, ConstFold>::default().with_expr(start).with_iter_limit(10).with_node_limit(20_000).run(rules);
    let root = runner.egraph.find(runner.roots[0]);
    runner.egraph.lookup_expr(goal).is_some_and(|g| runner.egraph.find(g) == root)
}

/// The value of `e` with the leaves `in:NAME` taken from `vals`.
fn eval(e: &RecExpr<Math>, vals: &[(&str, f64)]) -> f64 {
    let mut v: Vec<f64> = Vec::with_capacity(e.as_ref().len());
    for node in e.as_ref() {
        let c = |k: usize| v[usize::from(node.children()[k])];
        let x = match node {
            Math::Num(k) => k.value(),
            Math::Leaf(Leaf::Input(s)) => vals.iter().find(|(n, _)| *n == s.as_str()).map_or(f64::NAN, |p| p.1),
            Math::Leaf(_) => f64::NAN,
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
fn each_row_needs_its_rule_and_keeps_its_value() {
    let points = [[0.7, -1.3, 2.1, 0.4], [-2.5, 0.6, -0.9, 1.9], [3.0, 0.25, 1.5, -0.8]];
    let mut failures = Vec::new();
    for &(name, start, goal) in ROWS {
        let rule = RULES.iter().find(|r| r.name == name).unwrap_or_else(|| panic!("no rule {name}"));
        let (start_text, goal_text) = (start, goal);
        let (start, goal): (RecExpr<Math>, RecExpr<Math>) = (start.parse().unwrap(), goal.parse().unwrap());
        assert_ne!(start, goal, "row {name}: start and goal are one expression");
        let pattern = |p: &str| p.replace('?', "in:");
        assert!(
            !(start_text == pattern(rule.lhs) && goal_text == pattern(rule.rhs)),
            "row {name} is the rule's own pattern pair"
        );
        let groups: Vec<Group> = ALL_GROUPS
            .into_iter()
            .filter(|g| !WITHOUT_GROUP.iter().any(|&(row, off)| row == name && off == *g))
            .collect();
        let all = rewrites(&groups);
        if !proves(&all, &start, &goal) {
            failures.push(format!("row {name}: the rules together do not prove {start} = {goal}"));
        }
        let without: Vec<_> = all.into_iter().filter(|rw| rw.name.as_str() != name).collect();
        if proves(&without, &start, &goal) {
            failures.push(format!("row {name}: proved without its rule (the rule is redundant, or the row too weak)"));
        }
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
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
