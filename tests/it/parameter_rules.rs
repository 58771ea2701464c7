//! The parameter rules are one table (`delta_runtime::params::PARAMS` and
//! `RELATIONS`): the runtime's `Params::validate`, the generator's
//! `check_params` (which the Builder applies to named values) and the
//! emitted C and Structured Text checks all read it. This test holds the
//! two ways in, typed and named, to what each row of the table says, written
//! out here independently of the code that applies it.

use delta_codegen::signature::{check_params, Relation, Rule, PARAMS, RELATIONS};
use delta_runtime::{Param, ParamProblem, Params};

fn named(p: &Params) -> Vec<(String, f64)> {
    p.fields().iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

fn with(param: Param, v: f64) -> Params {
    let mut p = Params::d3_1200();
    p.set(param, v);
    p
}

#[test]
fn the_table_names_every_field_once_in_order() {
    let names: Vec<&str> = PARAMS.iter().map(|p| p.name).collect();
    assert_eq!(names[..4], ["r_f", "r_e", "l1", "l2"]);
    assert_eq!(names[9..12], ["I1", "I2", "I3"]);
    for (k, spec) in PARAMS.iter().enumerate() {
        assert_eq!(spec.id.index(), k, "{}", spec.name);
        assert_eq!(Param::from_name(spec.name), Some(spec.id));
        // get and set reach the field the row names, and no other.
        let mut p = Params::d3_1200();
        p.set(spec.id, 123.0);
        let changed: Vec<usize> =
            (0..PARAMS.len()).filter(|&j| p.values()[j] != Params::d3_1200().values()[j]).collect();
        assert_eq!(changed, [k], "{}", spec.name);
        assert_eq!(Params::from_values(p.values()), p);
    }
    assert_eq!(Param::from_name("mass"), None);
}

#[test]
fn each_parameter_is_refused_as_its_rule_says_by_both_ways_in() {
    for spec in PARAMS {
        for v in [0.0, -1e-3, f64::NAN, f64::INFINITY, 1e-3, 2e6] {
            let p = with(spec.id, v);
            let runtime = p.validate();
            let generator = check_params(&named(&p));
            assert_eq!(runtime.is_ok(), generator.is_ok(), "{} = {v}: {runtime:?} vs {generator:?}", spec.name);
            let expect_ok = v.is_finite()
                && v.abs() <= 1e6
                && match spec.rule {
                    Rule::Positive => v > 0.0,
                    Rule::NonNegative => v >= 0.0,
                };
            // A small positive value may still break a relation (r_e < r_f, a1 <= l1, ...).
            if !expect_ok {
                let e = runtime.expect_err(spec.name);
                assert_eq!(e.param, spec.id, "{} = {v} blames {}", spec.name, e.param);
                let problem = if !v.is_finite() {
                    ParamProblem::NotFinite
                } else if v.abs() > 1e6 {
                    ParamProblem::OutOfRange
                } else if spec.rule == Rule::Positive {
                    ParamProblem::NotPositive
                } else {
                    ParamProblem::Negative
                };
                assert_eq!(e.problem, problem, "{} = {v}", spec.name);
                assert_eq!(generator.unwrap_err(), e.to_string());
            }
        }
    }
}

#[test]
fn each_relation_is_enforced_by_both_ways_in() {
    for r in RELATIONS {
        let (a, b) = match r {
            Relation::Below(a, b) | Relation::AtMost(a, b) => (a, b),
        };
        let d3 = Params::d3_1200();
        let equal = with(a, d3.get(b));
        let above = with(a, 1.01 * d3.get(b));
        let strict = matches!(r, Relation::Below(..));
        assert_eq!(equal.validate().is_ok(), !strict, "{r:?} at equality");
        assert_eq!(check_params(&named(&equal)).is_ok(), !strict, "{r:?} at equality");
        assert_eq!(above.validate().map_err(|e| e.param), Err(a), "{r:?} above");
        assert!(check_params(&named(&above)).is_err(), "{r:?} above");
    }
}

#[test]
fn named_values_must_be_complete_known_and_single() {
    let mut missing = named(&Params::d3_1200());
    missing.retain(|(k, _)| k != "m0");
    assert_eq!(check_params(&missing).unwrap_err(), "parameter m0 is missing");
    let mut twice = named(&Params::d3_1200());
    twice.push(("l1".into(), 0.3));
    assert_eq!(check_params(&twice).unwrap_err(), "parameter l1 is given twice");
}
