//! `delta compare` end to end: its statistics against a direct computation,
//! a model against its own torques, rows it cannot evaluate, bad input.

use crate::common::cli::delta;
use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::Params;
use serde_json::Value;
use std::path::PathBuf;
use std::process::Output;

fn tmp(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_compare");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn json(o: &Output) -> Value {
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("JSON")
}

fn vec3(v: &Value) -> [f64; 3] {
    [0, 1, 2].map(|i| v[i].as_f64().unwrap())
}

#[test]
fn statistics_equal_a_direct_computation() {
    // Synthetic: actual and estimate columns among others, errors known.
    let mut csv = String::from("t,tau1,tau2,tau3,note,est1,est2,est3\n");
    let mut errors = Vec::new();
    for k in 0..50 {
        let x = f64::from(k);
        let a = [x.sin() * 5.0, x.cos() - 2.0, 0.1 * x];
        let e = [a[0] - 0.3 * (x * 0.7).sin(), a[1] + 0.01 * x, a[2] - 1.0];
        errors.push([0, 1, 2].map(|i| a[i] - e[i]));
        csv += &format!("{},{:?},{:?},{:?},n,{:?},{:?},{:?}\n", x * 0.01, a[0], a[1], a[2], e[0], e[1], e[2]);
    }
    let f = tmp("synthetic.csv", &csv);
    let v =
        json(&delta(&["compare", "--input", f.to_str().unwrap(), "--actual", "tau", "--estimate", "est", "--json"]));
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys.len(), 6, "exactly the documented fields: {keys:?}");
    assert_eq!(v["rows"], 50);
    let n = 50.0;
    for j in 0..3 {
        let e: Vec<f64> = errors.iter().map(|r| r[j]).collect();
        let mean = e.iter().sum::<f64>() / n;
        let std = (e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        let mean_abs = e.iter().map(|x| x.abs()).sum::<f64>() / n;
        let rms = (e.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
        let max_abs = e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (field, want) in [("mean", mean), ("std", std), ("mean_abs", mean_abs), ("rms", rms), ("max_abs", max_abs)]
        {
            let got = vec3(&v[field])[j];
            assert!((got - want).abs() <= 1e-12 * (1.0 + want.abs()), "{field}[{j}]: {got} vs {want}");
        }
    }
    // Several estimates: a list, each named.
    let o = delta(&["compare", "--input", f.to_str().unwrap(), "--estimate", "est", "--estimate", "tau", "--json"]);
    let v = json(&o);
    assert_eq!(v[0]["estimate"], "est");
    assert_eq!(v[1]["estimate"], "tau");
    assert_eq!(vec3(&v[1]["max_abs"]), [0.0; 3], "tau against itself");
    // The table: a row per estimate, mean and std per joint.
    let o = delta(&["compare", "--input", f.to_str().unwrap(), "--estimate", "est"]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("mean 1") && text.contains("std 3") && text.lines().any(|l| l.starts_with("est ")), "{text}");
}

#[test]
fn a_model_against_its_own_torques_gives_zeros_and_unreachable_rows_are_counted() {
    let p = Params::d3_1200();
    let m = delta_generated::Full::<f64>::new(&p).unwrap();
    let mut csv = String::from("x,y,z,xd,yd,zd,xdd,ydd,zdd,tau1,tau2,tau3\n");
    let states = consistent_states(&p, 5, 40, &Limits::default());
    for s in &states {
        let tau = m.tau_cartesian(&s.cartesian()).unwrap();
        let v = [s.x, s.xd, s.xdd, tau].concat();
        csv += &(v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",") + "\n");
    }
    // Out of reach, and a row whose torques were not computed.
    csv += "0,0,-2.5,0,0,0,0,0,0,1,2,3\n";
    csv += "0,0,-0.9,0,0,0,0,0,0,,,\n";
    let f = tmp("own.csv", &csv);
    let args = ["compare", "--input", f.to_str().unwrap(), "--model", "f", "--form", "cartesian", "--json"];
    let o = delta(&args);
    let v = json(&o);
    assert_eq!(v["rows"], 40);
    assert!(vec3(&v["max_abs"]).iter().all(|e| *e <= 1e-9), "{v}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("M_f: rows left out of the statistics: 1 unreachable, 1 with a blank cell"), "{err}");
    // M_s against M_f's torques: not zero.
    let args = ["compare", "--input", f.to_str().unwrap(), "--model", "s", "--form", "cartesian", "--json"];
    let v = json(&delta(&args));
    assert!(vec3(&v["rms"]).iter().all(|e| *e > 1e-3), "{v}");
}

#[test]
fn bad_input_names_the_problem() {
    let good = "tau1,tau2,tau3,e1,e2,e3\n1,2,3,1,2,3\n";
    let cases = [
        (
            "missing",
            "tau1,tau2,e1,e2,e3\n1,2,1,2,3\n",
            vec!["--estimate", "e"],
            "missing column 'tau3' (the actual torque, --actual)",
        ),
        ("estimate-missing", good, vec!["--estimate", "f"], "missing column 'f1' (an estimate, --estimate)"),
        ("duplicate", "tau1,tau2,tau3,tau1\n1,2,3,4\n", vec!["--estimate", "tau"], "column 'tau1' appears twice"),
        (
            "text",
            "tau1,tau2,tau3,e1,e2,e3\n1,2,x,1,2,3\n",
            vec!["--estimate", "e"],
            "line 2, column 3 ('tau3'): 'x' is not a finite number",
        ),
        ("nan", "tau1,tau2,tau3,e1,e2,e3\n1,2,3,NaN,2,3\n", vec!["--estimate", "e"], "'NaN' is not a finite number"),
        ("empty", "", vec!["--estimate", "e"], "empty"),
        ("no-rows", "tau1,tau2,tau3,e1,e2,e3\n", vec!["--estimate", "e"], "no data rows"),
        ("no-estimate", good, vec![], "give at least one --estimate"),
        ("no-state", good, vec!["--model", "f"], "missing column 'x' (the state of --form mixed)"),
    ];
    for (name, text, extra, message) in cases {
        let f = tmp(&format!("bad-{name}.csv"), text);
        let mut args = vec!["compare", "--input", f.to_str().unwrap()];
        args.extend(extra);
        let o = delta(&args);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(message), "{name}: {err}");
    }
}
