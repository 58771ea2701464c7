//! The parameter rules are written once for the generated code
//! (`delta_codegen::signature`: the Builder's checks, the Rust emitter's
//! field names and the C `delta_params_valid` all come from it) and once in
//! the runtime (`Params::validate`, which does not depend on the generator).
//! This test holds the two tables to the same rules, field by field.

use delta_codegen::signature::{check_params, Relation, Rule, PARAMS, RELATIONS};
use delta_runtime::Params;

fn named(p: &Params) -> Vec<(String, f64)> {
    p.fields().iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

fn with(field: &str, v: f64) -> Params {
    let mut f = Params::d3_1200().fields();
    for e in f.iter_mut().filter(|e| e.0 == field) {
        e.1 = v;
    }
    Params::from_values(f.map(|e| e.1))
}

#[test]
fn both_tables_name_the_same_parameters_in_the_same_order() {
    let runtime: Vec<&str> = Params::d3_1200().fields().iter().map(|f| f.0).collect();
    let generator: Vec<&str> = PARAMS.iter().map(|p| p.name).collect();
    assert_eq!(runtime, generator);
}

#[test]
fn each_parameter_is_refused_by_both_or_by_neither() {
    for spec in PARAMS {
        for v in [0.0, -1e-3, f64::NAN, f64::INFINITY, 1e-3] {
            let p = with(spec.name, v);
            let runtime = p.validate().map_err(|e| e.field);
            let generator = check_params(&named(&p));
            assert_eq!(runtime.is_ok(), generator.is_ok(), "{} = {v}: {runtime:?} vs {generator:?}", spec.name);
            if let (Err(field), Err(msg)) = (&runtime, &generator) {
                assert!(
                    msg.contains(field),
                    "{} = {v}: the runtime blames {field}, the generator says {msg}",
                    spec.name
                );
            }
            let expect_ok = v.is_finite()
                && match spec.rule {
                    Rule::Positive => v > 0.0,
                    Rule::NonNegative => v >= 0.0,
                };
            // A small positive value may still break a relation (r_e < r_f, a1 <= l1, ...).
            if !expect_ok {
                assert!(runtime.is_err(), "{} = {v} must be refused", spec.name);
            }
        }
    }
}

#[test]
fn each_relation_is_enforced_by_both() {
    for r in RELATIONS {
        let (a, b) = match r {
            Relation::Below(a, b) | Relation::AtMost(a, b) => (a, b),
        };
        let d3 = Params::d3_1200();
        let value_of = |name: &str| d3.fields().iter().find(|f| f.0 == name).map(|f| f.1).unwrap();
        let equal = with(a, value_of(b));
        let above = with(a, 1.01 * value_of(b));
        let strict = matches!(r, Relation::Below(..));
        assert_eq!(equal.validate().is_ok(), !strict, "{r:?} at equality");
        assert_eq!(check_params(&named(&equal)).is_ok(), !strict, "{r:?} at equality");
        assert!(above.validate().is_err() && check_params(&named(&above)).is_err(), "{r:?} above");
    }
}
