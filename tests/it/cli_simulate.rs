//! `delta simulate` end to end: torques in, states out that `delta torque`
//! reads back; the tracking experiment; exit codes and messages for bad input.

use crate::common;

use crate::common::cli::{assert_refused, delta};
use std::path::{Path, PathBuf};
use std::process::Output;

fn tmp(name: &str) -> PathBuf {
    common::cli::scratch("cli_simulate", name)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The D3-1200's joint angle at rest at x = [0, 0, -0.9] (docs/model.md section
/// 6: 0.405845 rad), and the M_f torque that holds it there (-4.40220 N m).
fn rest() -> (f64, f64) {
    use delta_runtime::{JointState, Params};
    let p = Params::d3_1200();
    let th = delta_runtime::kinematics::inverse_kinematics(&p, [0.0, 0.0, -0.9]).unwrap();
    let tau = delta_generated::Full::<f64>::new(&p).unwrap();
    let tau = tau.tau_joint(&JointState { th, thd: [0.0; 3], thdd: [0.0; 3] }).unwrap();
    (th[0], tau[0])
}

/// `t, tau1, tau2, tau3`: the holding torque at 2 kHz.
fn holding_torques(rows: usize) -> String {
    let tau = rest().1;
    let mut csv = String::from("t,tau1,tau2,tau3\n");
    for k in 0..rows {
        csv += &format!("{},{tau},{tau},{tau}\n", k as f64 * 5e-4);
    }
    csv
}

/// The pick-and-place example, the reference of the tracking runs.
const REFERENCE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/trajectories/pick-and-place.csv");

/// `delta simulate --track` on the example reference, with `extra` options.
fn track(extra: &[&str]) -> Output {
    let mut args = vec!["simulate", "--track", REFERENCE, "--form", "cartesian"];
    args.extend(extra);
    delta(&args)
}

fn simulate(input: &Path, out: &Path, extra: &[&str]) -> Output {
    let th = rest().0;
    let initial = format!("{th},{th},{th},0,0,0");
    let mut args = vec!["simulate", "--model", "f", "--input", input.to_str().unwrap(), "--initial", &initial];
    args.extend(["--out", out.to_str().unwrap()]);
    args.extend(extra);
    delta(&args)
}

#[test]
fn holding_torques_keep_the_robot_at_rest_and_torque_reads_the_states_back() {
    let input = tmp("hold.csv");
    std::fs::write(&input, holding_torques(201)).unwrap();
    let out = tmp("hold-states.csv");
    let o = simulate(&input, &out, &["--substeps", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t,x,y,z,xd,yd,zd,xdd,ydd,zdd,th1,th2,th3,thd1,thd2,thd3,thdd1,thdd2,thdd3,tau1,tau2,tau3")
    );
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 201);
    let (th, tau_rest) = rest();
    for r in &rows {
        // docs/model.md's rest pose, held: the platform stays at [0, 0, -0.9].
        assert!((r[3] + 0.9).abs() < 1e-9 && r[1].abs() < 1e-9 && r[2].abs() < 1e-9, "{r:?}");
        assert!((r[10] - th).abs() < 1e-9, "{r:?}");
    }
    // The states are consistent mixed rows: `delta torque` gives back the
    // torques that produced them.
    let tau = tmp("hold-tau.csv");
    let o = delta(&["torque", "--model", "f", "--input", out.to_str().unwrap(), "--out", tau.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&tau).unwrap();
    // The time stamps are carried through.
    assert_eq!(text.lines().next(), Some("t,tau1,tau2,tau3,status"));
    for (k, line) in text.lines().skip(1).enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[0].parse::<f64>().unwrap(), rows[k][0]);
        assert_eq!(cells[4], "ok");
        for c in &cells[1..4] {
            let v: f64 = c.parse().unwrap();
            assert!((v - tau_rest).abs() < 1e-6, "{line}");
        }
    }
}

#[test]
fn leaving_the_workspace_stops_with_the_time_and_keeps_the_rows() {
    let input = tmp("lift.csv");
    let csv: String = std::iter::once("t,tau1,tau2,tau3\n".to_string())
        .chain((0..4001).map(|k| format!("{},-200,-200,-200\n", k as f64 * 5e-4)))
        .collect();
    std::fs::write(&input, csv).unwrap();
    let out = tmp("lift-states.csv");
    let o = simulate(&input, &out, &[]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("simulation stopped at t = ") && err.contains("rows computed before it are kept"), "{err}");
    let rows = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    assert!(rows > 1 && rows < 4001, "{rows} rows");
}

#[test]
fn gains_too_stiff_for_the_step_stop_with_the_remedy() {
    let o = track(&["--feedforward", "f", "--kp", "1e9", "--kd", "1e5"]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("no longer finite numbers") && err.contains("more substeps shorten it"), "{err}");
}

#[test]
fn tracking_is_reproducible_and_the_full_model_tracks_best() {
    let run = |ff: &str| {
        let o = track(&["--feedforward", ff, "--kp", "400", "--kd", "20", "--json"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        String::from_utf8(o.stdout).unwrap()
    };
    let s = run("s");
    assert_eq!(run("s"), s, "the same command gives the same output");
    let rms = |text: &str| -> Vec<f64> {
        let v: serde_json::Value = serde_json::from_str(text).unwrap();
        assert_eq!(v["rows"], 251);
        v["rms"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let (s, f) = (rms(&s), rms(&run("f")));
    for j in 0..3 {
        assert!(f[j] * 100.0 < s[j], "joint {j}: M_f {} vs M_s {}", f[j], s[j]);
    }
    // The table form names the plant, the feedforward and the gains.
    let o = track(&["--feedforward", "none", "--kp", "400", "--kd", "20"]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("plant f, feedforward none") && text.contains("rms"), "{text}");
}

#[test]
fn bad_input_is_refused_and_nothing_is_written() {
    let good = holding_torques(10);
    let (th, tau) = rest();
    let initial = format!("{th},{th},{th},0,0,0");
    let cases: Vec<(&str, String, Vec<String>, &str)> = vec![
        ("non-increasing", good.replace("\n0.0015,", "\n0.0005,"), vec![], "times must increase strictly"),
        ("duplicate-t", good.replace("\n0.001,", "\n0.0005,"), vec![], "line 4: t = 0.0005 does not follow 0.0005"),
        (
            "duplicate-column",
            good.replacen("t,tau1,tau2,tau3", "t,tau1,tau2,tau3,tau1", 1),
            vec![],
            "column 'tau1' appears twice",
        ),
        ("missing-column", good.replacen("t,tau1,tau2,tau3", "t,tau1,tau2,tau4", 1), vec![], "missing column 'tau3'"),
        (
            "nan",
            good.replacen(&format!("0.001,{tau}"), "0.001,NaN", 1),
            vec![],
            "line 4, column 2 ('tau1'): 'NaN' is not a finite number",
        ),
        ("text", good.replacen(&format!("0.001,{tau}"), "0.001,abc", 1), vec![], "'abc' is not a finite number"),
        ("one-row", holding_torques(1), vec![], "at least two"),
        ("empty", String::new(), vec![], "line 1: the file is empty (no header line)"),
        (
            "substeps",
            good.clone(),
            vec!["--substeps".into(), "0".into()],
            "--substeps must be at least 1 and at most 1000, not 0",
        ),
        (
            "substeps-many",
            good.clone(),
            vec!["--substeps".into(), "1001".into()],
            "--substeps must be at least 1 and at most 1000, not 1001",
        ),
        (
            "unreachable",
            good.clone(),
            vec!["--initial".into(), "2.3,1.38,-0.07,0,0,0".into()],
            "the initial state cannot be simulated",
        ),
        ("initial-count", good.clone(), vec!["--initial".into(), "0.4,0.4,0.4".into()], "--initial takes six values"),
        (
            "initial-nan",
            good.clone(),
            vec!["--initial".into(), "0.4,NaN,0.4,0,0,0".into()],
            "value 2 (NaN) is not a finite number",
        ),
        (
            "tracking-flag",
            good.clone(),
            vec!["--kp".into(), "10".into()],
            "the argument '--input <INPUT>' cannot be used with '--kp <KP>'",
        ),
    ];
    for (name, csv, extra, message) in cases {
        let input = tmp(&format!("bad-{name}.csv"));
        std::fs::write(&input, csv).unwrap();
        let out = tmp(&format!("bad-{name}-states.csv"));
        let mut args = vec!["simulate".to_string(), "--input".into(), input.to_str().unwrap().into()];
        args.extend(["--out".into(), out.to_str().unwrap().into()]);
        if !extra.iter().any(|a| a == "--initial") {
            args.extend(["--initial".into(), initial.clone()]);
        }
        args.extend(extra);
        let o = delta(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_refused(&o, &out, message, name);
    }
    // Tracking needs its gains, and refuses negative ones.
    let o = track(&["--feedforward", "f", "--kp", "400"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--track needs --kd"), "{}", stderr(&o));
    let o = track(&["--feedforward", "f", "--kp", "-1", "--kd", "2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--kp must be finite and not negative"), "{}", stderr(&o));
    // A reference without time stamps.
    let no_t = tmp("no-t.csv");
    std::fs::write(&no_t, "x,y,z,xd,yd,zd,xdd,ydd,zdd\n0,0,-0.9,0,0,0,0,0,0\n0,0,-0.9,0,0,0,0,0,0\n").unwrap();
    let args = ["simulate", "--track", no_t.to_str().unwrap(), "--form", "cartesian", "--feedforward", "f"];
    let o = delta(&[&args[..], &["--kp", "1", "--kd", "1"]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("needs a 't' column"), "{}", stderr(&o));
}
