//! `delta trajectory`: presets and TOML specs give consistent samples whose
//! rates are the derivatives of their positions, within their limits; bad
//! specs are refused by name and nothing is written.

use crate::common;

use crate::common::cli::{assert_refused, delta};
use delta_runtime::kinematics::constraint_residuals;
use delta_runtime::Params;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    common::cli::scratch("cli_trajectory", name)
}

/// The samples: `t` and the 18 mixed-form values per row.
fn read(path: &Path) -> Vec<[f64; 19]> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y,z,xd,yd,zd,xdd,ydd,zdd,th1,th2,th3,thd1,thd2,thd3,thdd1,thdd2,thdd3"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            std::array::from_fn(|k| v[k])
        })
        .collect()
}

/// Checks consistency and that the rates of `rows` are the central
/// differences of the values they are the rates of; returns the largest
/// speed, acceleration and (differenced) jerk of the platform.
fn check(rows: &[[f64; 19]], rate: f64, what: &str) -> (f64, f64, f64) {
    let p = Params::d3_1200();
    let h = 1.0 / rate;
    let v3 = |r: &[f64; 19], k: usize| [r[k], r[k + 1], r[k + 2]];
    for (n, r) in rows.iter().enumerate() {
        let f = constraint_residuals(&p, v3(r, 1), v3(r, 10));
        assert!(f.iter().all(|f| f.abs() < 1e-12), "{what}: row {n} residuals {f:?}");
    }
    // Every step is 1 / rate but the last, which ends the file at the end
    // of the trajectory and may be shorter.
    let last = rows.len() - 1;
    for (n, r) in rows[..last].iter().enumerate() {
        assert!((r[0] - n as f64 * h).abs() < 1e-9, "{what}: row {n} at t = {}", r[0]);
    }
    let end = rows[last][0] - rows[last - 1][0];
    assert!(end > 0.0 && end <= h * (1.0 + 1e-9), "{what}: the last step is {end} s");
    let rows = if end < h * (1.0 - 1e-9) { &rows[..last] } else { rows };
    // (value column, rate column): positions and velocities, velocities and
    // accelerations, and the same for the joints. The central difference of
    // the values is within the rate's own change over one step of the rate
    // (to first order: the jerk jumps where a segment starts or stops, so
    // the accelerations' differences are first order there), and much
    // closer where the motion is smooth.
    let pairs = [(1, 4), (4, 7), (10, 13), (13, 16)];
    for (value, rate_col) in pairs {
        let scale = rows.iter().flat_map(|r| (0..3).map(move |i| r[rate_col + i].abs())).fold(1e-3, f64::max);
        let (mut worst, mut sum) = (0.0f64, 0.0);
        for n in 1..rows.len() - 1 {
            for i in 0..3 {
                let rate = |k: usize| rows[k][rate_col + i];
                let fd = (rows[n + 1][value + i] - rows[n - 1][value + i]) / (2.0 * h);
                let e = (fd - rate(n)).abs();
                let step = (rate(n + 1) - rate(n)).abs().max((rate(n) - rate(n - 1)).abs());
                assert!(
                    e <= step + 1e-9 * scale,
                    "{what}: row {n}, column {}: difference {fd} vs {} ({e:e}, step {step:e})",
                    rate_col + i,
                    rate(n)
                );
                worst = worst.max(e / scale);
                sum += e / scale;
            }
        }
        let mean = sum / (3.0 * (rows.len() - 2) as f64);
        assert!(mean < 1e-4, "{what}: columns {value}/{rate_col}: mean relative difference {mean:e} (worst {worst:e})");
    }
    peaks(rows, rate)
}

/// The largest speed, acceleration and (differenced) jerk of the platform.
fn peaks(rows: &[[f64; 19]], rate: f64) -> (f64, f64, f64) {
    let v3 = |r: &[f64; 19], k: usize| [r[k], r[k + 1], r[k + 2]];
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let speed = rows.iter().map(|r| norm(v3(r, 4))).fold(0.0, f64::max);
    let accel = rows.iter().map(|r| norm(v3(r, 7))).fold(0.0, f64::max);
    let jerk = rows.windows(2).map(|w| norm([0, 1, 2].map(|i| (w[1][7 + i] - w[0][7 + i]) * rate))).fold(0.0, f64::max);
    (speed, accel, jerk)
}

#[test]
fn presets_are_consistent_and_their_rates_are_derivatives() {
    for preset in ["pick-place", "center", "limits"] {
        let out = tmp(&format!("{preset}.csv"));
        let o = delta(&["trajectory", "--preset", preset, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let rows = read(&out);
        assert!(rows.len() > 1000, "{preset}: {} rows", rows.len());
        let (speed, accel, jerk) = check(&rows, 2000.0, preset);
        // The presets' largest limits: 4 m/s, 60 m/s^2, 3000 m/s^3.
        assert!(
            speed <= 4.0 + 1e-9 && accel <= 60.0 + 1e-9 && jerk <= 3000.0 * 1.01,
            "{preset}: {speed} {accel} {jerk}"
        );
        assert!(speed > 0.1, "{preset} moves");
        // At rest where it starts and ends.
        for r in [rows[0], rows[rows.len() - 1]] {
            assert!(r[4..10].iter().all(|v| v.abs() < 1e-12), "{preset}: {r:?}");
        }
    }
}

#[test]
fn a_spec_keeps_its_limits_and_rate() {
    let spec = tmp("spec.toml");
    std::fs::write(
        &spec,
        "rate = 1000.0\n[limits]\nvelocity = 1.5\nacceleration = 12.0\njerk = 300.0\n\n\
         [[waypoints]]\nx = [0.0, 0.0, -0.9]\ndwell = 0.02\n\n\
         [[waypoints]]\nx = [0.2, -0.1, -1.0]\n\n\
         [[waypoints]]\nx = [-0.1, 0.2, -0.85]\ndwell = 0.05\nlimits = { velocity = 0.5, acceleration = 4.0, jerk = 100.0 }\n",
    )
    .unwrap();
    let out = tmp("spec.csv");
    let o = delta(&["trajectory", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = read(&out);
    let (speed, accel, jerk) = check(&rows, 1000.0, "spec");
    assert!(speed <= 1.5 + 1e-9 && accel <= 12.0 + 1e-9 && jerk <= 300.0 * 1.01, "{speed} {accel} {jerk}");
    // Each limit is reached by the segment it binds (quintic timing is the
    // shortest within all three).
    assert!(speed > 1.4 || accel > 11.0 || jerk > 290.0, "{speed} {accel} {jerk}");
    // The slow segment: after the second waypoint.
    let t_second = rows.iter().position(|r| (r[1] - 0.2).abs() < 1e-12 && (r[3] + 1.0).abs() < 1e-12).unwrap();
    let slow = &rows[t_second..];
    let (s, a, _) = peaks(slow, 1000.0);
    assert!(s <= 0.5 + 1e-9 && a <= 4.0 + 1e-9, "{s} {a}");
    // --rate overrides the spec's.
    let o = delta(&["trajectory", "--spec", spec.to_str().unwrap(), "--rate", "500", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    assert!((read(&out)[1][0] - 0.002).abs() < 1e-15);
}

#[test]
fn a_blended_corner_is_rounded_without_stopping_within_the_limits() {
    let spec = tmp("blend.toml");
    let body = "[limits]\nvelocity = 1.5\nacceleration = 12.0\njerk = 300.0\n\n\
                [[waypoints]]\nx = [-0.2, 0.0, -1.0]\n\n\
                [[waypoints]]\nx = [-0.2, 0.0, -0.9]\nblend = 0.1\n\n\
                [[waypoints]]\nx = [0.2, 0.0, -0.9]\n";
    std::fs::write(&spec, body).unwrap();
    let out = tmp("blend.csv");
    let o = delta(&["trajectory", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = read(&out);
    let (speed, accel, jerk) = check(&rows, 2000.0, "blend");
    assert!(speed <= 1.5 + 1e-9 && accel <= 12.0 + 1e-9 && jerk <= 300.0 * 1.01, "{speed} {accel} {jerk}");
    // Where it comes nearest to the corner it still moves, and it passes
    // inside the corner rather than through it.
    let distance = |r: &[f64; 19]| ((r[1] + 0.2).powi(2) + r[2].powi(2) + (r[3] + 0.9).powi(2)).sqrt();
    let nearest = (0..rows.len()).min_by(|&a, &b| distance(&rows[a]).total_cmp(&distance(&rows[b]))).unwrap();
    let r = &rows[nearest];
    let speed_there = (r[4] * r[4] + r[5] * r[5] + r[6] * r[6]).sqrt();
    assert!(speed_there > 0.1, "stops at the corner: {speed_there} m/s");
    assert!(distance(r) > 1e-3, "the path passes inside the corner, {} m from it", distance(r));
    // Not with a dwell, nor longer than the segments.
    for (name, text, message) in [
        ("blend-dwell", body.replace("blend = 0.1", "blend = 0.1\ndwell = 0.1"), "not with a dwell"),
        ("blend-long", body.replace("blend = 0.1", "blend = 5.0"), "is longer than the segments it joins"),
        (
            "blend-end",
            body.replacen("x = [-0.2, 0.0, -1.0]", "x = [-0.2, 0.0, -1.0]\nblend = 0.1", 1),
            "nor at either end",
        ),
    ] {
        std::fs::write(&spec, text).unwrap();
        let bad = tmp(&format!("{name}.csv"));
        let o = delta(&["trajectory", "--spec", spec.to_str().unwrap(), "--out", bad.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(message), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!bad.exists());
    }
}

#[test]
fn bad_specs_are_refused_by_name_and_nothing_is_written() {
    let head = "[limits]\nvelocity = 1.0\nacceleration = 10.0\njerk = 100.0\n";
    let two = "[[waypoints]]\nx = [0.0, 0.0, -0.9]\n[[waypoints]]\nx = [0.1, 0.0, -0.9]\n";
    let cases = [
        ("unknown-key", format!("{head}speed = 3\n{two}"), "unknown field `speed`"),
        (
            "unknown-waypoint-key",
            format!("{head}[[waypoints]]\nx = [0.0, 0.0, -0.9]\nwait = 1\n"),
            "unknown field `wait`",
        ),
        (
            "outside",
            format!("{head}[[waypoints]]\nx = [0.0, 0.0, -0.9]\n[[waypoints]]\nx = [0.0, 0.0, -2.0]\n"),
            "waypoint 2: [0.0, 0.0, -2.0]: unreachable pose",
        ),
        (
            "zero-velocity",
            format!("[limits]\nvelocity = 0.0\nacceleration = 10.0\njerk = 100.0\n{two}"),
            "limits.velocity must be a positive number, not 0",
        ),
        (
            "negative-jerk",
            format!("[limits]\nvelocity = 1.0\nacceleration = 10.0\njerk = -5.0\n{two}"),
            "limits.jerk must be a positive number, not -5",
        ),
        ("one-waypoint", format!("{head}[[waypoints]]\nx = [0.0, 0.0, -0.9]\n"), "at least two waypoints"),
        (
            "same-point",
            format!("{head}[[waypoints]]\nx = [0.0, 0.0, -0.9]\n[[waypoints]]\nx = [0.0, 0.0, -0.9]\n"),
            "waypoints 1 and 2 are the same point",
        ),
        (
            "negative-dwell",
            format!("{head}[[waypoints]]\nx = [0.0, 0.0, -0.9]\ndwell = -1.0\n[[waypoints]]\nx = [0.1, 0.0, -0.9]\n"),
            "waypoint 1: dwell must be",
        ),
        ("missing-limits", two.to_string(), "missing field `limits`"),
        ("zero-rate", format!("rate = 0.0\n{head}{two}"), "the rate must be a positive number"),
        // A typo in the rate: refused before the samples are allocated.
        ("huge-rate", format!("rate = 1e9\n{head}{two}"), "more than the 10000000 this command writes"),
        ("tiny-rate", format!("rate = 1e-9\n{head}{two}"), "gives one sample over the trajectory's"),
        (
            "margin",
            format!("margin = 0.99\n{head}{two}"),
            "waypoint 1: [0.0, 0.0, -0.9] is within the margin 0.99 of a singular pose",
        ),
    ];
    for (name, text, message) in cases {
        let spec = tmp(&format!("bad-{name}.toml"));
        std::fs::write(&spec, text).unwrap();
        let out = tmp(&format!("bad-{name}.csv"));
        let o = delta(&["trajectory", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_refused(&o, &out, message, name);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("{}: ", spec.display())), "{name}: the error names the spec file: {err}");
    }
    // The excitation preset checks its rate the same way.
    let out = tmp("bad-excitation-rate.csv");
    let o = delta(&["trajectory", "--preset", "excitation", "--rate", "1e9", "--out", out.to_str().unwrap()]);
    assert_refused(&o, &out, "12000000001 samples over the trajectory's 12 s", "excitation rate");
    // Neither a preset nor a spec.
    let out = tmp("no-preset.csv");
    let o = delta(&["trajectory", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("give one of --preset"));
}

#[test]
fn every_trajectory_ends_at_its_end_at_rest_at_any_rate() {
    let spec = tmp("end.toml");
    // 0.3373... s of motion and dwell: no rate below makes it a whole number of steps.
    std::fs::write(
        &spec,
        "[limits]\nvelocity = 1.0\nacceleration = 10.0\njerk = 250.0\n\n\
         [[waypoints]]\nx = [0.0, 0.0, -0.9]\n\n\
         [[waypoints]]\nx = [0.13, -0.07, -0.97]\ndwell = 0.0123\n",
    )
    .unwrap();
    for rate in ["100", "997", "4000"] {
        for source in ["pick-place", "center", "limits", "excitation", "spec"] {
            let out = tmp(&format!("end-{source}-{rate}.csv"));
            let given = if source == "spec" { ["--spec", spec.to_str().unwrap()] } else { ["--preset", source] };
            let o = delta(&[&["trajectory"][..], &given, &["--rate", rate, "--out", out.to_str().unwrap()]].concat());
            assert_eq!(o.status.code(), Some(0), "{source} {rate}: {}", String::from_utf8_lossy(&o.stderr));
            let rows = read(&out);
            let (before, last) = (rows[rows.len() - 2], rows[rows.len() - 1]);
            let h = 1.0 / rate.parse::<f64>().unwrap();
            assert!(last[0] > before[0] && last[0] - before[0] <= h * (1.0 + 1e-9), "{source} {rate}: the last step");
            assert!(last[4..10].iter().all(|v| v.abs() < 1e-9), "{source} {rate}: not at rest at the end: {last:?}");
            if source == "spec" {
                let goal = [0.13, -0.07, -0.97];
                assert!((0..3).all(|i| (last[1 + i] - goal[i]).abs() < 1e-12), "{rate}: ends at {last:?}");
            }
        }
    }
}
