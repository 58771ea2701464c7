//! `delta ops`: the JSON contract and the relations between the stages.

use serde_json::Value;
use std::process::Command;
use std::sync::OnceLock;

/// `delta ops --model model --json`, run once per model and shared by the
/// tests (each run optimises the model afresh, seconds for M_fp).
fn ops(model: &str) -> Value {
    static REPORTS: [OnceLock<Value>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    let k = ["s", "f", "fp"].iter().position(|m| *m == model).expect("a model");
    REPORTS[k]
        .get_or_init(|| {
            let o =
                Command::new(env!("CARGO_BIN_EXE_delta")).args(["ops", "--model", model, "--json"]).output().unwrap();
            assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
            serde_json::from_slice(&o.stdout).expect("JSON")
        })
        .clone()
}

#[test]
fn json_report_has_every_stage_and_field() {
    for model in ["s", "f", "fp"] {
        let v = ops(model);
        assert_eq!(v["model"], model);
        let stages = &v["stages"];
        for stage in ["tree", "dag", "egraph"] {
            for field in ["add", "sub", "mul", "div", "neg", "sin", "cos", "other", "total", "prepare", "weighted"] {
                assert!(stages[stage][field].is_number(), "{model} {stage} {field}");
            }
            let s = &stages[stage];
            let sum: u64 = ["add", "sub", "mul", "div", "neg", "sin", "cos", "other"]
                .iter()
                .map(|f| s[*f].as_u64().unwrap())
                .sum();
            assert_eq!(sum, s["total"].as_u64().unwrap(), "{model} {stage}");
        }
        let total = |s: &str| stages[s]["total"].as_u64().unwrap();
        let weighted = |s: &str| stages[s]["weighted"].as_f64().unwrap();
        // The optimiser must find real savings over the derived DAG (which
        // it would keep if it found none): at least a tenth of the weighted cost.
        assert!(weighted("egraph") < 0.9 * weighted("dag"), "{model}: {} vs {}", weighted("egraph"), weighted("dag"));
        assert!(total("dag") < total("tree"), "{model}");
        assert_eq!(stages["runtime"].is_null(), model == "fp", "{model}");
    }
}

#[test]
fn optimised_full_model_is_no_costlier_than_hand_derived() {
    for model in ["s", "f"] {
        let v = ops(model);
        let total = |s: &str| v["stages"][s]["total"].as_u64().unwrap();
        if model == "f" {
            assert!(total("egraph") <= total("runtime"), "M_f: {} > {}", total("egraph"), total("runtime"));
        }
        // The targets for the rigid-body torques (M_f 194, M_s 126), and the
        // 15 operations of the joint friction.
        assert!(total("egraph") <= if model == "f" { 194 + 15 } else { 126 + 15 });
    }
}

#[test]
fn table_names_the_stages_and_the_paper() {
    let o = Command::new(env!("CARGO_BIN_EXE_delta")).args(["ops", "--model", "f"]).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    for label in ["paper (Table 6)", "5218", "hash-consed DAG", "after the e-graph", "hand-derived runtime"] {
        assert!(text.contains(label), "{text}");
    }
}

#[test]
fn counting_scalar_agrees_with_the_generator_on_the_emitted_rust() {
    for model in ["s", "f", "fp"] {
        let v = ops(model);
        let stages = &v["stages"];
        for field in ["add", "sub", "mul", "div", "neg", "sin", "cos", "other", "total"] {
            assert_eq!(
                stages["emitted_counted"][field], stages["egraph_with_checks"][field],
                "{model} {field}: counted vs generator"
            );
        }
    }
}

#[test]
fn forward_dynamics_entry_points_are_counted() {
    for entry in ["forward", "mass", "energy"] {
        let o = Command::new(env!("CARGO_BIN_EXE_delta"))
            .args(["ops", "--model", "f", "--entry", entry, "--json"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["entry"], format!("{entry}_joint"));
        let stages = &v["stages"];
        assert!(stages["runtime"].is_null(), "no hand-derived {entry}");
        let total = |s: &str| stages[s]["total"].as_u64().unwrap();
        // The energies are written with the short kinematics already and
        // leave the e-graph nothing to find; the optimiser then keeps what
        // it was given, and never returns anything costlier.
        match entry {
            "energy" => assert!(total("egraph") <= total("dag"), "{entry}: the optimiser grew it"),
            _ => assert!(total("egraph") < total("dag"), "{entry}: the optimiser shrinks it"),
        }
        // The counting scalar sees exactly what the optimiser counted.
        assert_eq!(total("emitted_counted"), total("egraph_with_checks"), "{entry}");
    }
    let o = Command::new(env!("CARGO_BIN_EXE_delta"))
        .args(["ops", "--model", "f", "--entry", "forward", "--form", "cartesian"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--form applies to --entry inverse"));
}
