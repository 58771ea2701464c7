//! The commands chained as a user runs them, each reading the file the one
//! before it wrote, with no editing in between: trajectory, torque,
//! simulate, smooth, torque, compare, identify, and torque with the
//! identified robot. Along the way every reader reads past the columns it
//! does not use and says which it used, and no file names a column twice.

use crate::common::cli::{delta, scratch};
use std::path::Path;
use std::process::Output;

fn ok(args: &[&str]) -> Output {
    let o = delta(args);
    assert_eq!(o.status.code(), Some(0), "delta {}: {}", args.join(" "), String::from_utf8_lossy(&o.stderr));
    o
}

/// The header of `path`, checked for duplicate names.
fn header(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let names: Vec<String> = text.lines().next().unwrap().split(',').map(String::from).collect();
    for (k, n) in names.iter().enumerate() {
        assert!(!names[..k].contains(n), "{}: column {n} twice", path.display());
    }
    names
}

/// Column `name` of `path` as numbers (blank cells as NaN).
fn column(path: &Path, name: &str) -> Vec<f64> {
    let k = header(path).iter().position(|h| h == name).unwrap_or_else(|| panic!("{}: no {name}", path.display()));
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().skip(1).map(|l| l.split(',').nth(k).unwrap().parse().unwrap_or(f64::NAN)).collect()
}

#[test]
fn files_pass_from_command_to_command() {
    let p = |name: &str| scratch("cli_chain", name);
    let (trajectory, torques, simulated, smoothed) = (p("y1.csv"), p("y1-f.csv"), p("sim.csv"), p("smoothed.csv"));
    let (estimated, identified, predicted) = (p("estimated.csv"), p("identified.toml"), p("predicted.csv"));
    let s = |path: &Path| path.to_str().unwrap().to_string();
    let nominal = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/d3-1200.toml");

    ok(&["trajectory", "--preset", "pick-place", "--rate", "500", "--out", &s(&trajectory)]);
    // M_f's torques along it, every input column kept.
    ok(&["torque", "--model", "f", "--impl", "generated", "--keep", "--input", &s(&trajectory), "--out", &s(&torques)]);
    // Applied open loop from the file's first state: simulate reads t and
    // tau1..3 and the first row's joint state, past the rest.
    let o = ok(&["simulate", "--model", "f", "--input", &s(&torques), "--substeps", "4", "--out", &s(&simulated)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("used t,th1,th2,th3,thd1,thd2,thd3,tau1,tau2,tau3; read past x,"), "{err}");
    assert!(err.contains("the initial state is the first row's"), "{err}");
    assert!(header(&simulated).ends_with(&["tau1".into(), "tau2".into(), "tau3".into()]), "the applied torques");
    // The simulated log smoothed: its state replaced, its torques carried.
    let o = ok(&["smooth", "--input", &s(&simulated), "--out", &s(&smoothed)]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("the smoothed state replaces the file's x,y,z,"));
    assert_eq!(header(&smoothed), header(&simulated));
    // M_f's torques along the smoothed log, beside the applied ones: the
    // same names would clash, and --prefix is what the refusal names.
    let keep = ["torque", "--model", "f", "--impl", "generated", "--keep", "--input", &s(&smoothed)];
    let clash = delta(&[&keep[..], &["--out", &s(&estimated)]].concat());
    assert_eq!(clash.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&clash.stderr).contains("has a column 'tau1' already"));
    assert!(!estimated.exists());
    ok(&[&keep[..], &["--prefix", "tau_f", "--out", &s(&estimated)]].concat());
    let o = ok(&["compare", "--input", &s(&estimated), "--estimate", "tau_f", "--json"]);
    let stats: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for j in 0..3 {
        let rms = stats["rms"][j].as_f64().unwrap();
        assert!(rms < 0.5, "joint {}: M_f along its own simulated motion, smoothed: rms {rms} N m", j + 1);
    }
    // Identified from the smoothed log and the applied torques, then used.
    ok(&["identify", "--input", &s(&smoothed), "--params", nominal, "--out", &s(&identified)]);
    ok(&["torque", "--model", "f", "--params", &s(&identified), "--input", &s(&smoothed), "--out", &s(&predicted)]);
    let (applied, again) = (column(&smoothed, "tau1"), column(&predicted, "tau1"));
    assert_eq!(applied.len(), again.len());
    let rms = (applied.iter().zip(&again).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / applied.len() as f64).sqrt();
    assert!(rms < 0.5, "the identified robot's torques: rms {rms} N m from the applied ones");
}

#[test]
fn simulate_without_an_initial_state_names_what_is_missing() {
    let input = scratch("cli_chain", "torques-only.csv");
    std::fs::write(&input, "t,tau1,tau2,tau3\n0,0,0,0\n0.001,0,0,0\n").unwrap();
    let out = scratch("cli_chain", "torques-only-states.csv");
    let o = delta(&["simulate", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("has no th1..3, thd1..3 columns to start from"));
    assert!(!out.exists());
}
