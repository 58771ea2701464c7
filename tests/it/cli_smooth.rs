//! `delta smooth`: rates and accelerations from noisy joint positions, far
//! better than finite differences; torques from the smoothed log close to
//! the true ones; bad logs refused by name.

use crate::common;

use crate::common::cli::{assert_refused, delta};
use delta_runtime::sample::SplitMix64;
use delta_runtime::{JointState, Params};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    common::cli::scratch("cli_smooth", name)
}

/// Rows of a mixed-form CSV with `t` (as `delta trajectory` writes it).
fn read(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect())
}

/// Standard normal numbers (Box-Muller).
fn gaussian(rng: &mut SplitMix64) -> f64 {
    let (u, v) = (rng.uniform(0.0, 1.0).max(1e-300), rng.uniform(0.0, 1.0));
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

fn rms(e: &[f64]) -> f64 {
    (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
}

#[test]
fn smoothed_accelerations_beat_finite_differences_and_give_the_torques() {
    let truth = tmp("truth.csv");
    let o = delta(&["trajectory", "--preset", "pick-place", "--out", truth.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    let (_, rows) = read(&truth);
    // The log: time, angles with white noise of 1e-5 rad, and the true M_f
    // torques as "measured" columns to pass through.
    let p = Params::d3_1200();
    let model = delta_generated::Full::<f64>::new(&p).unwrap();
    let joint =
        |r: &[f64]| JointState { th: [r[10], r[11], r[12]], thd: [r[13], r[14], r[15]], thdd: [r[16], r[17], r[18]] };
    let mut rng = SplitMix64::new(11);
    let mut log = String::from("t,th1,th2,th3,tau1,tau2,tau3\n");
    let mut noisy = Vec::new();
    for r in &rows {
        let th: Vec<f64> = (10..13).map(|k| r[k] + 1e-5 * gaussian(&mut rng)).collect();
        let tau = model.tau_joint(&joint(r)).unwrap();
        log += &format!("{},{},{},{},{},{},{}\n", r[0], th[0], th[1], th[2], tau[0], tau[1], tau[2]);
        noisy.push(th);
    }
    let input = tmp("log.csv");
    std::fs::write(&input, log).unwrap();
    let out = tmp("smoothed.csv");
    let o = delta(&["smooth", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, smoothed) = read(&out);
    assert_eq!(header.len(), 19 + 3, "t, the mixed state, the torques passed through");
    assert_eq!(header[19..], ["tau1", "tau2", "tau3"]);
    assert_eq!(smoothed.len(), rows.len());
    // Accelerations away from the ends (the smoother has data on both sides).
    let h = rows[1][0] - rows[0][0];
    let inner = 20..rows.len() - 20;
    let (mut e_smooth, mut e_fd) = (Vec::new(), Vec::new());
    for n in inner.clone() {
        for j in 0..3 {
            e_smooth.push(smoothed[n][16 + j] - rows[n][16 + j]);
            let fd = (noisy[n + 1][j] - 2.0 * noisy[n][j] + noisy[n - 1][j]) / (h * h);
            e_fd.push(fd - rows[n][16 + j]);
        }
    }
    let (rs, rf) = (rms(&e_smooth), rms(&e_fd));
    println!("thdd RMS error: smoothed {rs:.4} rad/s^2, central difference {rf:.4} rad/s^2");
    assert!(rs * 20.0 < rf, "smoothed {rs} vs finite difference {rf}");
    // Torques from the smoothed log: within 0.5 N m RMS of the true ones.
    let mut e_tau = Vec::new();
    for n in inner {
        let tau = model.tau_joint(&joint(&smoothed[n])).unwrap();
        let want = model.tau_joint(&joint(&rows[n])).unwrap();
        e_tau.extend((0..3).map(|j| tau[j] - want[j]));
        // The passed-through torques are the log's.
        assert!((smoothed[n][19] - want[0]).abs() < 1e-9);
    }
    let rt = rms(&e_tau);
    println!("torque RMS error from the smoothed log: {rt:.4} N m");
    assert!(rt < 0.5, "{rt}");
    // The constant-acceleration model (white jerk) works too, less well on
    // a trajectory whose jerk jumps.
    let o = delta(&[
        "smooth",
        "--input",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--model",
        "acceleration",
        "--q",
        "1e3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, ca) = read(&out);
    let e: Vec<f64> = (20..rows.len() - 20)
        .flat_map(|n| (0..3).map(move |j| (n, j)))
        .map(|(n, j)| ca[n][16 + j] - rows[n][16 + j])
        .collect();
    let ra = rms(&e);
    println!("thdd RMS error, constant-acceleration model: {ra:.4} rad/s^2");
    assert!(ra * 5.0 < rf, "{ra} vs {rf}");
}

#[test]
fn bad_logs_are_refused_by_name() {
    let good: String = std::iter::once("t,th1,th2,th3\n".to_string())
        .chain((0..20).map(|k| format!("{},0.4,0.4,0.4\n", f64::from(k) * 5e-4)))
        .collect();
    let cases = [
        ("non-increasing", good.replace("\n0.001,", "\n0.0005,"), "times must increase strictly"),
        ("gap", good.replace("\n0.0095,", "\n0.5,"), "a gap of"),
        ("missing", good.replacen("th3", "th4", 1), "missing column 'th3'"),
        ("nan", good.replacen("0.001,0.4", "0.001,NaN", 1), "'NaN' is not a finite number"),
        ("blank", good.replacen("0.001,0.4", "0.001,", 1), "a blank cell"),
        ("short", "t,th1,th2,th3\n0,0.4,0.4,0.4\n".to_string(), "at least three"),
        ("empty", String::new(), "empty"),
    ];
    for (name, text, message) in cases {
        let input = tmp(&format!("bad-{name}.csv"));
        std::fs::write(&input, text).unwrap();
        let out = tmp(&format!("bad-{name}-out.csv"));
        let o = delta(&["smooth", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_refused(&o, &out, message, name);
    }
    let input = tmp("bad-q.csv");
    std::fs::write(&input, &good).unwrap();
    let out = tmp("bad-q-out.csv");
    let o = delta(&["smooth", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap(), "--q", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--q must be a positive number"));
    // A gap bound below one median step would call every step a gap.
    let o = delta(&["smooth", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap(), "--max-gap", "0.5"]);
    assert_refused(&o, &out, "--max-gap must be a number of median steps, at least 1, not 0.5", "max-gap");
}

#[test]
fn an_outlier_is_left_out_and_reported() {
    let mut log = String::from("t,th1,th2,th3\n");
    for k in 0..400 {
        let t = f64::from(k) * 5e-4;
        let th1 = 0.4 + 0.1 * t + if k == 200 { 0.01 } else { 0.0 };
        log += &format!("{t},{th1},0.4,0.4\n");
    }
    let input = tmp("spike.csv");
    std::fs::write(&input, log).unwrap();
    let out = tmp("spike-out.csv");
    let o = delta(&["smooth", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("1 outlying measurements were left out"));
    let (_, rows) = read(&out);
    // The spike (1e-2 rad, a thousand times the noise) leaves no trace.
    assert!((rows[200][10] - (0.4 + 0.1 * 0.1)).abs() < 1e-6, "{}", rows[200][10]);
    assert!((rows[200][13] - 0.1).abs() < 1e-2, "rate {}", rows[200][13]);
}
