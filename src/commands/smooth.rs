//! `delta smooth`: joint rates and accelerations from recorded joint
//! positions by the smoother of `crate::lab::smoother`, and the platform
//! state through forward kinematics and the rate maps.

use crate::cli::SmoothArgs;
use crate::io::columns::Columns;
use crate::lab::smoother::{smooth, Settings, Smoothed};
use delta_runtime::kinematics::joint_to_mixed;
use delta_runtime::{JointState, MixedState};
use std::process::ExitCode;

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &SmoothArgs) -> Result<ExitCode, String> {
    let inputs = [(Some(args.input.as_path()), "--input"), (args.robot.params.as_deref(), "--params")];
    crate::io::outputs::check_not_an_input(&args.out, &inputs)?;
    let settings = Settings { model: args.model, q: args.q, r: args.r, outlier: args.outlier };
    for (v, name) in [(args.q, "--q"), (args.r, "--r"), (args.outlier, "--outlier")] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} must be a positive number, not {v}"));
        }
    }
    // Below 1 even the median step would be a gap; NaN would pass every one.
    if !(args.max_gap.is_finite() && args.max_gap >= 1.0) {
        return Err(format!("--max-gap must be a number of median steps, at least 1, not {}", args.max_gap));
    }
    let params = args.robot.load()?;
    let cols = Columns::read(&args.input)?;
    let file = args.input.display();
    if cols.len() < 3 {
        return Err(format!("{file}: {} data rows; smoothing needs at least three", cols.len()));
    }
    let purpose = "a joint-position log: t, th1, th2, th3";
    let k: Vec<usize> = ["t", "th1", "th2", "th3"].iter().map(|n| cols.index(n, purpose)).collect::<Result<_, _>>()?;
    let k = [k[0], k[1], k[2], k[3]];
    let mut t = Vec::with_capacity(cols.len());
    let mut th: [Vec<f64>; 3] = Default::default();
    for row in 0..cols.len() {
        let v = cols
            .numbers(row, &k)?
            .ok_or_else(|| format!("{file}: line {}: a blank cell in t, th1, th2 or th3", cols.line(row)))?;
        crate::io::columns::check_follows(&file, cols.line(row), v[0], t.last().copied())?;
        t.push(v[0]);
        for j in 0..3 {
            th[j].push(v[1 + j]);
        }
    }
    let checks = args.plausibility.checks(&params);
    for row in 0..cols.len() {
        let th = [th[0][row], th[1][row], th[2][row]];
        checks.angles(&format_args!("{file}: line {}", cols.line(row)), &th)?;
    }
    crate::io::plausible::time_steps(&file, &t);
    // Irregular steps are handled; a gap far beyond the typical step is a
    // break in the log, which the smoother would bridge with a guess.
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    if let Some(w) = (1..t.len()).find(|&w| t[w] - t[w - 1] > args.max_gap * median) {
        return Err(format!(
            "{file}: line {}: a gap of {} s after t = {} ({} times the median step {median} s; --max-gap {}): split the log there",
            cols.line(w),
            t[w] - t[w - 1],
            t[w - 1],
            (t[w] - t[w - 1]) / median,
            args.max_gap
        ));
    }
    let smoothed: Vec<Smoothed> = th.iter().map(|y| smooth(&t, y, &settings)).collect::<Result<_, _>>()?;
    let outliers: usize = smoothed.iter().map(|s| s.outliers.len()).sum();
    if outliers * 100 > cols.len() {
        return Err(format!(
            "{file}: {outliers} of {} measurements are outliers (beyond {} standard deviations): is --r right?",
            cols.len() * 3,
            args.outlier
        ));
    }
    // Every other column is passed through as written (measured torques),
    // except the state columns written here: the smoothed state replaces a
    // state the file already had (a simulated or an earlier smoothed log).
    let written = crate::io::logs::state_columns();
    let replaced: Vec<&String> = cols
        .header()
        .iter()
        .filter(|h| written.contains(&h.as_str()) && !["t", "th1", "th2", "th3"].contains(&h.as_str()))
        .collect();
    let pass: Vec<usize> =
        (0..cols.header().len()).filter(|c| !k.contains(c) && !written.contains(&cols.header()[*c].as_str())).collect();
    cols.say_used(&k);
    if !replaced.is_empty() {
        let names: Vec<&str> = replaced.iter().map(|h| h.as_str()).collect();
        eprintln!("delta: the smoothed state replaces the file's {}", names.join(","));
    }
    let mut rows = Vec::with_capacity(t.len());
    for (n, &time) in t.iter().enumerate() {
        let part = |i: usize| [0, 1, 2].map(|j| smoothed[j].states[n][i]);
        let js = JointState { th: part(0), thd: part(1), thdd: part(2) };
        let m: MixedState<f64> =
            joint_to_mixed(&params, &js).map_err(|e| format!("{file}: line {}: {e}", cols.line(n)))?;
        rows.push((time, m, pass.iter().map(|&c| cols.cells(n)[c].clone()).collect::<Vec<_>>()));
    }
    let extra: Vec<String> = pass.iter().map(|&c| cols.header()[c].clone()).collect();
    crate::io::logs::write_states_with(&args.out, &rows, &extra)?;
    if outliers > 0 {
        eprintln!("delta: {outliers} outlying measurements were left out of the smoother's updates");
    }
    Ok(ExitCode::SUCCESS)
}
