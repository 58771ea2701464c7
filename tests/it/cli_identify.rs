//! `delta identify` end to end: synthetic logs of a robot other than the
//! nominal one on the excitation trajectory (noise-free and with 0.5 N m of
//! Gaussian torque noise), the base parameters it finds, the parameter file
//! it writes (read back by `delta torque`), its predictions on another
//! trajectory, and its refusals.

use crate::common;

use crate::common::cli::{assert_refused, delta};
use delta_dynamics::cli::FrictionArg;
use delta_dynamics::lab::base_params::{free_columns, BaseParams};
use delta_runtime::regressor::standard_values;
use delta_runtime::sample::SplitMix64;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    common::cli::scratch("cli_identify", name)
}

/// The robot the logs come from: the D3-1200's geometry with other masses,
/// centres of mass, inertias, a rotor behind a gear, a payload and friction.
const TRUTH: &str = "r_f = 0.25\nr_e = 0.1\nl1 = 0.375\nl2 = 0.9\na1 = 0.14\na2 = 0.40\nm0 = 1.1\nm1 = 1.55\n\
                     m2 = 0.45\nI1 = 0.042\nI2 = 0.03\nI3 = 0.0005\nkr = 10.0\nm_p = 0.3\n\
                     fv = [0.8, 1.0, 0.6]\nfc = [0.5, 0.3, 0.7]\n";
const NOMINAL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/d3-1200.toml");

fn truth_file() -> PathBuf {
    let path = tmp("truth.toml");
    std::fs::write(&path, TRUTH).unwrap();
    path
}

fn run_ok(args: &[&str]) -> String {
    let o = delta(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// The torques of `params` along the trajectory `states` (M_f, generated),
/// as CSV with every input column kept.
fn torques(states: &Path, params: &Path, out: &Path) -> Vec<Vec<String>> {
    let (s, p, o) = (states.to_str().unwrap(), params.to_str().unwrap(), out.to_str().unwrap());
    run_ok(&["torque", "--model", "f", "--impl", "generated", "--params", p, "--input", s, "--out", o, "--keep"]);
    let text = std::fs::read_to_string(out).unwrap();
    text.lines().map(|l| l.split(',').map(str::to_owned).collect()).collect()
}

/// The column `name` of a CSV read by [`torques`].
fn column(rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let k = rows[0].iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    rows[1..].iter().map(|r| r[k].parse().unwrap()).collect()
}

/// A log of the true robot on the excitation trajectory (at 2 kHz), with
/// Gaussian noise of standard deviation `noise` on every torque; and the
/// trajectory alone (the log without its torques).
fn excitation_log(name: &str, noise: f64) -> (PathBuf, PathBuf) {
    let states = tmp(&format!("{name}-states.csv"));
    run_ok(&["trajectory", "--preset", "excitation", "--rate", "2000", "--out", states.to_str().unwrap()]);
    let rows = torques(&states, &truth_file(), &tmp(&format!("{name}-true.csv")));
    let status = rows[0].iter().position(|h| h == "status").unwrap();
    let mut rng = SplitMix64::new(2024);
    let mut gauss = move || {
        // Box-Muller.
        let (u, v) = (rng.uniform(f64::MIN_POSITIVE, 1.0), rng.uniform(0.0, 1.0));
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    };
    let taus: Vec<usize> =
        ["tau1", "tau2", "tau3"].iter().map(|n| rows[0].iter().position(|h| h == n).unwrap()).collect();
    let mut csv = String::new();
    for (r, row) in rows.iter().enumerate() {
        let mut cells: Vec<String> = Vec::new();
        for (k, cell) in row.iter().enumerate() {
            if k == status {
                continue;
            }
            if r > 0 && taus.contains(&k) {
                cells.push((cell.parse::<f64>().unwrap() + noise * gauss()).to_string());
            } else {
                cells.push(cell.clone());
            }
        }
        csv += &(cells.join(",") + "\n");
    }
    let log = tmp(&format!("{name}-log.csv"));
    std::fs::write(&log, csv).unwrap();
    (log, states)
}

/// Runs `delta identify` (M_f, both friction terms) and returns its JSON report.
fn identify(log: &Path, out: &Path) -> Value {
    let text = run_ok(&[
        "identify",
        "--model",
        "f",
        "--input",
        log.to_str().unwrap(),
        "--params",
        NOMINAL,
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    serde_json::from_str(&text).unwrap()
}

/// The true base parameters: the nominal robot's combinations (its
/// geometry is the truth's) evaluated at the true physical parameters.
fn true_base() -> Vec<f64> {
    let nominal = delta_codegen::params_file::load(Some(Path::new(NOMINAL))).unwrap();
    let truth = delta_codegen::params_file::parse("truth.toml", TRUTH).unwrap();
    let model = delta_dynamics::lab::simulation::generated(delta_codegen::Model::Full, &nominal).unwrap();
    let base = BaseParams::derive(model.as_ref(), &nominal, &free_columns(FrictionArg::Both)).unwrap();
    base.values(&standard_values(&truth))
}

fn values(report: &Value, key: &str) -> Vec<f64> {
    report["base"].as_array().unwrap().iter().map(|b| b[key].as_f64().unwrap()).collect()
}

#[test]
fn noise_free_logs_give_the_true_base_parameters_and_a_file_that_reproduces_them() {
    let (log, states) = excitation_log("clean", 0.0);
    let out = tmp("clean-identified.toml");
    let report = identify(&log, &out);
    let (got, want) = (values(&report, "value"), true_base());
    assert_eq!(got.len(), 10);
    for (j, (g, w)) in got.iter().zip(&want).enumerate() {
        assert!((g - w).abs() <= 1e-9 * w.abs(), "theta{}: {g} vs {w}", j + 1);
    }
    // The written file reproduces the log's torques through delta torque
    // (the round trip), and names every key a parameter file has.
    let identified = torques(&states, &out, &tmp("clean-replay.csv"));
    let log_rows: Vec<Vec<String>> =
        std::fs::read_to_string(&log).unwrap().lines().map(|l| l.split(',').map(str::to_owned).collect()).collect();
    for i in ["tau1", "tau2", "tau3"] {
        let (measured, replay) = (column(&log_rows, i), column(&identified, i));
        let worst = measured.iter().zip(&replay).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst <= 1e-8, "{i}: the identified file replays the log within {worst:e} N m");
    }
    // The same log as joint states only: the same base parameters.
    let joint: Vec<String> = log_rows
        .iter()
        .map(|r| {
            let keep =
                |k: usize| !["x", "y", "z", "xd", "yd", "zd", "xdd", "ydd", "zdd"].contains(&log_rows[0][k].as_str());
            r.iter().enumerate().filter(|(k, _)| keep(*k)).map(|(_, c)| c.as_str()).collect::<Vec<_>>().join(",")
        })
        .collect();
    let joint_log = tmp("clean-joint-log.csv");
    std::fs::write(&joint_log, joint.join("\n") + "\n").unwrap();
    let (jl, jout) = (joint_log.to_str().unwrap(), tmp("clean-joint.toml"));
    let args = ["identify", "--model", "f", "--input", jl, "--form", "joint", "--params", NOMINAL, "--json"];
    let text = run_ok(&[&args[..], &["--out", jout.to_str().unwrap()]].concat());
    let from_joints = values(&serde_json::from_str(&text).unwrap(), "value");
    for (j, (a, b)) in from_joints.iter().zip(&got).enumerate() {
        assert!((a - b).abs() <= 1e-9 * b.abs(), "theta{} from joint states: {a} vs {b}", j + 1);
    }
    let params = delta_codegen::params_file::load(Some(&out)).unwrap();
    assert!(params.validate().is_ok());
    assert_eq!((params.l1, params.l2, params.kr, params.g), (0.375, 0.9, 1.0, 9.81), "geometry, gear and g kept");
    assert!((report["cond"].as_f64().unwrap()) < 100.0, "{}", report["cond"]);
}

#[test]
fn noisy_logs_recover_the_base_parameters_within_three_standard_deviations() {
    let (log, _) = excitation_log("noisy", 0.5);
    let out = tmp("noisy-identified.toml");
    let report = identify(&log, &out);
    let (got, std, want) = (values(&report, "value"), values(&report, "std"), true_base());
    for j in 0..got.len() {
        let z = (got[j] - want[j]) / std[j];
        assert!(z.abs() <= 3.0, "theta{}: {} vs true {} (std {}, {z:.2} sigma)", j + 1, got[j], want[j], std[j]);
    }
    // The weights are the residual standard deviations: the noise.
    for s in report["sigma"].as_array().unwrap() {
        assert!((s.as_f64().unwrap() - 0.5).abs() < 0.05, "{s}");
    }
    // On another trajectory, the identified parameters predict the true
    // robot's noise-free torques; the nominal ones do not.
    let pick = tmp("pick-place.csv");
    run_ok(&["trajectory", "--preset", "pick-place", "--rate", "500", "--out", pick.to_str().unwrap()]);
    let truth = torques(&pick, &truth_file(), &tmp("pick-true.csv"));
    let identified = torques(&pick, &out, &tmp("pick-identified.csv"));
    let nominal = torques(&pick, Path::new(NOMINAL), &tmp("pick-nominal.csv"));
    for i in ["tau1", "tau2", "tau3"] {
        let t = column(&truth, i);
        let rms =
            |other: &[f64]| (t.iter().zip(other).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / t.len() as f64).sqrt();
        let (rms_identified, rms_nominal) = (rms(&column(&identified, i)), rms(&column(&nominal, i)));
        println!("pick-place {i}: RMS error identified {rms_identified:.4} N m, nominal {rms_nominal:.4} N m");
        assert!(rms_identified < 0.05, "{i}: identified RMS {rms_identified}");
        assert!(rms_nominal > 20.0 * rms_identified, "{i}: nominal RMS {rms_nominal}");
    }
}

#[test]
fn bad_logs_and_files_are_refused_by_name_and_nothing_is_written() {
    let (log, _) = excitation_log("bad", 0.0);
    let text = std::fs::read_to_string(&log).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let header = lines[0];
    let out = tmp("bad-identified.toml");
    let try_log = |name: &str, csv: String, extra: &[&str], message: &str| {
        let path = tmp(name);
        std::fs::write(&path, csv).unwrap();
        let mut args = vec!["identify", "--input", path.to_str().unwrap(), "--params", NOMINAL];
        args.extend(["--out", out.to_str().unwrap()]);
        args.extend(extra);
        assert_refused(&delta(&args), &out, message, name);
    };
    // Too few rows.
    try_log("few.csv", lines[..6].join("\n") + "\n", &[], "too few to identify 10 base parameters");
    // Missing torque columns: another prefix.
    try_log("prefix.csv", text.clone(), &["--actual", "meas"], "missing column 'meas1' (the measured torque)");
    // A robot at rest: every row the first (at rest at the centre).
    let rest: String = std::iter::once(header).chain(std::iter::repeat_n(lines[1], 200)).collect::<Vec<_>>().join("\n");
    try_log("rest.csv", rest + "\n", &[], "does not excite");
    // A NaN in a row.
    let mut nan: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let cells: Vec<&str> = nan[7].split(',').collect();
    let k = header.split(',').position(|h| h == "thd2").unwrap();
    nan[7] = cells.iter().enumerate().map(|(j, c)| if j == k { "NaN" } else { c }).collect::<Vec<_>>().join(",");
    try_log("nan.csv", nan.join("\n") + "\n", &[], "line 8, column");
    // A torque column of zeros (a sensor or a column mix-up).
    let k = header.split(',').position(|h| h == "tau2").unwrap();
    let zeros: Vec<String> = lines
        .iter()
        .enumerate()
        .map(|(n, l)| {
            let cells = l.split(',').enumerate();
            cells.map(|(j, c)| if j == k && n > 0 { "0" } else { c }).collect::<Vec<_>>().join(",")
        })
        .collect();
    try_log("zeros.csv", zeros.join("\n") + "\n", &[], "tau2 is zero in every row");
    // An invalid nominal file.
    let bad = tmp("bad-nominal.toml");
    std::fs::write(&bad, TRUTH.replace("m1 = 1.55", "m1 = -1.55")).unwrap();
    let args = ["identify", "--input", log.to_str().unwrap(), "--params", bad.to_str().unwrap(), "--out"];
    assert_refused(&delta(&[&args[..], &[out.to_str().unwrap()]].concat()), &out, "parameter m1", "nominal");
}

#[test]
fn sign_flipped_torques_are_refused_as_not_physical_unless_allowed() {
    let (log, _) = excitation_log("flip-source", 0.0);
    let rows: Vec<Vec<String>> =
        std::fs::read_to_string(&log).unwrap().lines().map(|l| l.split(',').map(str::to_owned).collect()).collect();
    let taus: Vec<usize> =
        ["tau1", "tau2", "tau3"].iter().map(|n| rows[0].iter().position(|h| h == n).unwrap()).collect();
    let mut csv = rows[0].join(",") + "\n";
    for row in &rows[1..] {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(k, c)| if taus.contains(&k) { (-c.parse::<f64>().unwrap()).to_string() } else { c.clone() })
            .collect();
        csv += &(cells.join(",") + "\n");
    }
    let flipped = tmp("flipped-log.csv");
    std::fs::write(&flipped, csv).unwrap();
    let out = tmp("flipped-identified.toml");
    let _ = std::fs::remove_file(&out);
    let args = ["identify", "--model", "f", "--input", flipped.to_str().unwrap(), "--params", NOMINAL];
    let o = delta(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_refused(&o, &out, "the fit is not physical, so", "flipped torques");
    assert!(err.contains("is not written: theta") && err.contains("came out negative"), "{err}");
    assert!(err.contains("are the measured torques' signs flipped?"), "{err}");
    assert!(err.contains("--allow-nonphysical writes it anyway"), "{err}");
    // Allowed: the file is written, and the warning says why it is suspect.
    let o = delta(&[&args[..], &["--out", out.to_str().unwrap(), "--allow-nonphysical"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("written although the fit is not physical"));
    assert!(out.exists());
}

#[test]
fn bounds_hold_a_parameter_and_say_so_and_bad_bounds_are_refused_by_key() {
    let (log, _) = excitation_log("bounds", 0.0);
    let out = tmp("bounds-identified.toml");
    let bounds = tmp("bounds.toml");
    // The platform mass the data ask for is above 1 kg (the truth's m0 and
    // m_p are 1.1 and 0.3 kg): held at 1, and said; no upper bound on I3.
    std::fs::write(&bounds, "m0 = [0.5, 1.0]\nI3 = [0.0, inf]\n").unwrap();
    let (l, o, b) = (log.to_str().unwrap(), out.to_str().unwrap(), bounds.to_str().unwrap());
    let text = run_ok(&["identify", "--input", l, "--params", NOMINAL, "--bounds", b, "--out", o, "--json"]);
    let report: Value = serde_json::from_str(&text).unwrap();
    let warnings: Vec<&str> = report["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(
        warnings.iter().any(|w| w.contains("the data push m0 to its bound (1) (from --bounds); it is held there")),
        "{warnings:?}"
    );
    let identified = delta_codegen::params_file::load(Some(&out)).unwrap();
    assert_eq!(identified.m0, 1.0);
    for (name, file, message) in [
        ("unknown", "mass = [0.1, 0.2]\n", "mass: not a parameter"),
        ("geometry", "l1 = [0.3, 0.4]\n", "l1: identification does not change it"),
        ("one-number", "m2 = [0.5]\n", "m2: give [min, max], two numbers"),
        ("inverted", "m2 = [0.5, 0.1]\n", "m2: [0.5, 0.1] is not a range"),
        (
            "unphysical",
            "a1 = [0.5, 0.6]\n",
            "a1: [0.5, 0.6] holds no physical value (the physical range is [0, 0.375])",
        ),
        ("not-toml", "m2 = [0.1, \n", "bad-unknown"),
    ] {
        let path = tmp(&format!("bad-{name}.toml"));
        std::fs::write(&path, file).unwrap();
        let bad_out = tmp(&format!("bad-bounds-{name}.toml"));
        let p = path.to_str().unwrap();
        let args = ["identify", "--input", l, "--params", NOMINAL, "--bounds", p, "--out", bad_out.to_str().unwrap()];
        let o = delta(&args);
        let message = if name == "not-toml" { p } else { message };
        assert_refused(&o, &bad_out, message, name);
        assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("{p}: ")), "{name}: names the file");
    }
}
