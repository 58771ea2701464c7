//! The optimiser: exact folding, extraction that counts sharing once,
//! translation validation, determinism, and the operation-count targets.

use crate::derive::Model;
use crate::graph::op::Op;
use crate::graph::Graph;
use crate::optimize::analysis::{exact_add, exact_div, exact_mul};
use crate::optimize::validate::{validate, Case};
use crate::optimize::{convert, cost::CostModel, extract, optimize, split_counts, Options};
use crate::pipeline;

#[test]
fn constant_folding_is_exact_or_absent() {
    assert_eq!(exact_add(0.5, 0.25), Some(0.75));
    assert_eq!(exact_add(0.1, 0.2), None);
    assert_eq!(exact_mul(1.5, 4.0), Some(6.0));
    assert_eq!(exact_mul(0.1, 3.0), None);
    assert_eq!(exact_div(1.0, 4.0), Some(0.25));
    assert_eq!(exact_div(1.0, 3.0), None);
    assert_eq!(exact_div(1.0, 0.0), None);
}

#[test]
fn extraction_counts_a_shared_subexpression_once() {
    let mut g = Graph::new();
    let (x, y) = (g.input("x"), g.input("y"));
    let s = g.sin(x); // weight 8, used twice
    let a = g.mul(s, y);
    let b = g.add(s, a);
    let c = g.sub(b, s);
    let conv = convert::to_egraph(&g, &[c], &[]);
    let sel = extract::extract_dag(&conv.egraph, conv.root, &CostModel::default()).unwrap();
    let (g2, roots) = convert::from_selection(&g, &conv.egraph, &sel).unwrap();
    // sin once (8) + mul + add + sub: a tree extractor would pay sin three times.
    assert_eq!(CostModel::default().weigh(&split_counts(&g2, &roots).0), 11.0);
    assert_eq!(g2.eval(&roots, &[0.4, 2.0], &[]), g.eval(&[c], &[0.4, 2.0], &[]));
}

#[test]
fn extraction_prefers_what_another_output_already_pays_for() {
    // o1 = sin(x) y needs sin(x). o2 is given two forms (declared equal; the
    // extractor does not care whether they are): sin(x) + y, a tree of weight
    // 9, and x y + (x - y), weight 3. A tree extractor picks the second;
    // counted as a DAG the first costs one addition on top of o1.
    let mut g = Graph::new();
    let (x, y) = (g.input("x"), g.input("y"));
    let s = g.sin(x);
    let o1 = g.mul(s, y);
    let with_sin = g.add(s, y);
    let (xy, dxy) = (g.mul(x, y), g.sub(x, y));
    let without = g.add(xy, dxy);
    let conv = convert::to_egraph(&g, &[o1, with_sin], &[(with_sin, without)]);
    let cost = CostModel::default();
    let sel = extract::extract_dag(&conv.egraph, conv.root, &cost).unwrap();
    let (g2, roots) = convert::from_selection(&g, &conv.egraph, &sel).unwrap();
    assert_eq!(cost.weigh(&split_counts(&g2, &roots).0), 10.0, "sin, one product, one sum");
    assert_eq!(split_counts(&g2, &[roots[1]]).0[Op::Sin], 1, "o2 shares o1's sine");
    // egg's tree extractor, with the same weights, chooses the other form.
    struct Weights(CostModel);
    impl egg::CostFunction<crate::optimize::language::Math> for Weights {
        type Cost = f64;
        fn cost<C: FnMut(egg::Id) -> f64>(&mut self, n: &crate::optimize::language::Math, mut c: C) -> f64 {
            use egg::Language;
            self.0.node(n, None) + n.children().iter().map(|&i| c(i)).sum::<f64>()
        }
    }
    let tree = egg::Extractor::new(&conv.egraph, Weights(cost));
    let o2_class = conv.egraph.lookup_expr(&"(+ in:y (sin in:x))".parse().unwrap());
    let (tree_cost, _) = tree.find_best(o2_class.unwrap());
    assert_eq!(tree_cost, 3.0, "the tree extractor takes x y + (x - y)");
}

#[test]
fn pythagoras_needs_the_trig_rules_when_normal_forms_are_off() {
    // (sin^2 x + cos^2 x) y: only the Trig group reduces it to y.
    let mut g = Graph::new();
    let (x, y) = (g.input("x"), g.input("y"));
    let (s, c) = (g.sin(x), g.cos(x));
    let (s2, c2) = (g.powi(s, 2), g.powi(c, 2));
    let one = g.add(s2, c2);
    let f = g.mul(one, y);
    let cases: Vec<Case> =
        (0..8).map(|i| Case { inputs: vec![0.3 * i as f64, 1.0 - 0.2 * i as f64], params: vec![] }).collect();
    let ops_with = |groups: Vec<crate::optimize::rules::Group>| {
        let opts = Options { groups, normal_forms: false, ..Options::default() };
        let o = optimize(&g, &[("f", f)], &[], &cases, &opts).unwrap();
        split_counts(&o.graph, &[o.outputs[0].1]).0.total()
    };
    use crate::optimize::rules::Group;
    assert_eq!(ops_with(Group::DEFAULT.to_vec()), 0);
    let without_trig: Vec<Group> = Group::DEFAULT.into_iter().filter(|g| *g != Group::Trig).collect();
    assert!(ops_with(without_trig) > 0, "without the Trig group sin^2 + cos^2 stays");
}

fn cases(n: usize) -> Vec<Case> {
    (0..n)
        .map(|k| Case { inputs: vec![0.1 * k as f64 - 0.7, 1.0 + 0.3 * k as f64], params: vec![0.5 + 0.1 * k as f64] })
        .collect()
}

#[test]
fn translation_validation_rejects_a_wrong_graph() {
    let mut g = Graph::new();
    let (x, y) = (g.input("x"), g.input("y"));
    let good = g.mul(x, y);
    let mut h = Graph::new();
    let (hx, hy) = (h.input("x"), h.input("y"));
    let bad = h.add(hx, hy);
    let err = validate((&g, &[good]), (&h, &[bad]), &["f".to_string()], &cases(4)).unwrap_err();
    assert_eq!((err.output.as_str(), err.case), ("f", 0));
    assert!(validate((&g, &[good]), (&g, &[good]), &["f".to_string()], &cases(4)).is_ok());
}

#[test]
fn normal_forms_remove_pythagoras_and_cancellations() {
    // (sin^2 x + cos^2 x) * y + k z - k z  ->  y
    let mut g = Graph::new();
    let (x, y, z) = (g.input("x"), g.input("y"), g.input("z"));
    let k = g.param("k");
    let (s, c) = (g.sin(x), g.cos(x));
    let (s2, c2) = (g.powi(s, 2), g.powi(c, 2));
    let one = g.add(s2, c2);
    let t = g.mul(one, y);
    let kz = g.mul(k, z);
    let zk = g.mul(z, k);
    let u = g.add(t, kz);
    let f = g.sub(u, zk);
    let cases: Vec<Case> =
        (0..8).map(|i| Case { inputs: vec![0.3 * i as f64, 1.0 - 0.2 * i as f64, 0.5], params: vec![1.5] }).collect();
    let o = optimize(&g, &[("f", f)], &[f], &cases, &Options::default()).unwrap();
    let (per_eval, _) = split_counts(&o.graph, &[o.outputs[0].1]);
    assert_eq!(per_eval.total(), 0, "f = y needs no operation");
    assert!(!o.report.fell_back);
    // The normal forms do it: with neither them nor any rule, the work stays.
    let bare = Options { normal_forms: false, groups: Vec::new(), ..Options::default() };
    let o = optimize(&g, &[("f", f)], &[f], &cases, &bare).unwrap();
    assert!(split_counts(&o.graph, &[o.outputs[0].1]).0.total() > 0);
}

#[test]
fn optimisation_is_deterministic_and_never_costlier() {
    for model in Model::ALL {
        let d = pipeline::derive(model).unwrap();
        let a = d.optimize(&Options::default()).unwrap();
        let b = d.optimize(&Options::default()).unwrap();
        let (pa, pb) = (a.elaborate(None).unwrap(), b.elaborate(None).unwrap());
        assert_eq!(format!("{pa:?}"), format!("{pb:?}"), "{model}");
        let report = a.report("tau_mixed").unwrap();
        // Real savings, not the fall-back to the input.
        assert!(!report.fell_back && report.cost_after < 0.9 * report.cost_before, "{model}: {report:?}");
        assert!(report.validated_cases >= 64 && report.max_rel_error <= 1e-9, "{model}: {report:?}");
        assert!(!report.hit_time_limit, "{model}");
    }
}

/// What the joint friction `fv_i thd_i + fc_i sign(thd_i)`, added to each
/// torque, costs: 3 signs, 6 products and 6 sums.
const FRICTION_OPS: u64 = 15;

#[test]
fn optimised_models_meet_their_operation_targets() {
    // docs/model.md / issue targets for the rigid-body torques: M_s at most 126,
    // M_f at most 194 per evaluation; the joint friction adds its own
    // FRICTION_OPS (a sign per joint among them).
    for (model, target) in [(Model::Simplified, 126), (Model::Full, 194)] {
        let o = pipeline::optimized(model, &Options::default()).unwrap();
        let per_eval = o.counts("tau_mixed").unwrap().0.per_eval;
        assert!(per_eval.total() <= target + FRICTION_OPS, "{model}: {per_eval}");
        assert_eq!(per_eval[Op::Sign], 3, "{model}: {per_eval}");
        assert_eq!((per_eval[Op::Sin], per_eval[Op::Cos], per_eval[Op::Div]), (3, 3, 1), "{model}: {per_eval}");
    }
    // Issue 11: M_fp at most 500, with its rotational terms in their rational
    // form on the manifold (derive::paper): one reciprocal per arm besides
    // the determinant's, and no inverse trigonometric function left.
    let o = pipeline::optimized(Model::PaperForm, &Options::default()).unwrap();
    let per_eval = o.counts("tau_mixed").unwrap().0.per_eval;
    assert!(per_eval.total() <= 500 + FRICTION_OPS, "M_fp: {per_eval}");
    assert_eq!((per_eval[Op::Asin], per_eval[Op::Atan2], per_eval[Op::Div]), (0, 0, 4), "M_fp: {per_eval}");
}

#[test]
fn joint_and_cartesian_forms_hold_their_counts() {
    // Issue 10's targets are M_f 300, M_s 260, M_fp 900 in both forms; the
    // limits are today's counts (all within the targets), so that a change
    // that loses ground fails. The Cartesian torque path has no
    // trigonometric call, and the joint form three reciprocals, all in its
    // forward kinematics (of n_z, of |n|^2, and of the scaled discriminant,
    // which gives 1 / det Phi_x). With the joint friction's FRICTION_OPS
    // included. The joint limits include the five operations of the
    // division-free discriminant, which the float build's statuses need.
    let limits = [(Model::Simplified, 257, 243), (Model::Full, 305, 291), (Model::PaperForm, 678, 655)]
        .map(|(m, j, c)| (m, j + FRICTION_OPS, c + FRICTION_OPS));
    for (model, joint, cartesian) in limits {
        let o = pipeline::optimized(model, &Options::default()).unwrap();
        let j = o.counts("tau_joint").unwrap().0.per_eval;
        let c = o.counts("tau_cartesian").unwrap().0.per_eval;
        assert!(j.total() <= joint, "{model} joint: {j}");
        assert!(c.total() <= cartesian, "{model} Cartesian: {c}");
        assert_eq!((c[Op::Sin], c[Op::Cos]), (0, 0), "{model} Cartesian: {c}");
        if model != Model::PaperForm {
            assert_eq!(j[Op::Div], 3, "{model} joint: {j}");
        }
    }
}

#[test]
fn builder_errors_name_the_problem() {
    use crate::{BuildError, Builder};
    assert!(matches!(Builder::all().models(&[]).programs(), Err(BuildError::NoModels)));
    let err = Builder::new(Model::Simplified).fold_params(true).programs().err().map(|e| e.to_string());
    assert_eq!(err.as_deref(), Some("invalid parameters: folding needs parameter values"));
    let mut values: Vec<(String, f64)> = crate::derive::PARAMS
        .iter()
        .zip(crate::pipeline::validation::D3_1200)
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    values[3].1 = -0.9; // l2
    let err = Builder::new(Model::Simplified)
        .params(values.clone())
        .fold_params(true)
        .programs()
        .err()
        .map(|e| e.to_string());
    assert_eq!(err.as_deref(), Some("invalid parameters: parameter l2 must be greater than zero"));
    values.push(("mass".into(), 1.0));
    let err = Builder::new(Model::Simplified).params(values).fold_params(true).programs().err().map(|e| e.to_string());
    assert_eq!(err.as_deref(), Some("invalid parameters: unknown parameter mass"));
}
