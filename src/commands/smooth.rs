//! `delta smooth`: joint rates and accelerations from recorded joint
//! positions, by a Rauch-Tung-Striebel smoother per joint, and the platform
//! state through forward kinematics and the rate maps (the paper's data
//! pipeline, section 5).
//!
//! Each joint is a chain of integrators driven by white noise: constant
//! jerk (state angle, rate, acceleration, jerk; white snap of spectral
//! density `q`) or constant acceleration (white jerk). The angle is measured
//! with white noise of standard deviation `r`. The steps may be irregular:
//! the transition and process noise follow each step's length.

use crate::cli::{SmoothArgs, SmoothModel};
use crate::columns::Columns;
use delta_runtime::kinematics::joint_to_mixed;
use delta_runtime::{JointState, MixedState};
use nalgebra::{SMatrix, SVector};
use std::process::ExitCode;

type M4 = SMatrix<f64, 4, 4>;
type V4 = SVector<f64, 4>;

/// The filter's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The motion model.
    pub model: SmoothModel,
    /// Spectral density of the driving noise (rad^2/s^7 for constant jerk,
    /// rad^2/s^5 for constant acceleration).
    pub q: f64,
    /// Standard deviation of the angle measurement (rad).
    pub r: f64,
    /// A measurement whose innovation exceeds this many of its standard
    /// deviations is an outlier: left out of the update, and counted.
    pub outlier: f64,
}

impl Settings {
    /// The number of states in use (3 or 4; the state vector has room for 4).
    fn order(&self) -> usize {
        match self.model {
            SmoothModel::Jerk => 4,
            SmoothModel::Acceleration => 3,
        }
    }

    /// Transition and process noise over a step of `h` seconds.
    fn step(&self, h: f64) -> (M4, M4) {
        let n = self.order();
        let factorial = |k: i32| (1..=k).map(f64::from).product::<f64>();
        let mut f = M4::identity();
        for i in 0..n {
            for j in i + 1..n {
                let k = (j - i) as i32;
                f[(i, j)] = h.powi(k) / factorial(k);
            }
        }
        // Q_ij = q h^(2m - i - j + 1) / ((m - i)! (m - j)! (2m - i - j + 1)),
        // m = n - 1 the order of the white-noise derivative's integrator.
        let m = n as i32 - 1;
        let mut q = M4::zeros();
        for i in 0..n as i32 {
            for j in 0..n as i32 {
                let p = 2 * m - i - j + 1;
                q[(i as usize, j as usize)] = self.q * h.powi(p) / (factorial(m - i) * factorial(m - j) * f64::from(p));
            }
        }
        (f, q)
    }
}

/// What the smoother did with one joint's series.
#[derive(Clone, Debug, PartialEq)]
pub struct Smoothed {
    /// Angle, rate and acceleration at each time.
    pub states: Vec<[f64; 3]>,
    /// The rows whose measurement was left out as an outlier.
    pub outliers: Vec<usize>,
}

/// Smooths one joint's angles `y` at times `t` (strictly increasing).
pub fn smooth(t: &[f64], y: &[f64], s: &Settings) -> Result<Smoothed, String> {
    let n = s.order();
    let mut x = V4::zeros();
    x[0] = y[0];
    // Wide initial uncertainty on the derivatives: the data decide them.
    let mut p = M4::zeros();
    let spread = [s.r * s.r, 1e2, 1e6, 1e10];
    for i in 0..n {
        p[(i, i)] = spread[i];
    }
    let r2 = s.r * s.r;
    let (mut xp, mut pp, mut xf, mut pf, mut fs) = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut outliers = Vec::new();
    for k in 0..t.len() {
        if k > 0 {
            let (f, q) = s.step(t[k] - t[k - 1]);
            x = f * x;
            p = f * p * f.transpose() + q;
            fs.push(f);
        }
        xp.push(x);
        pp.push(p);
        let innovation = y[k] - x[0];
        let variance = p[(0, 0)] + r2;
        if k > 0 && innovation.abs() > s.outlier * variance.sqrt() {
            outliers.push(k);
        } else {
            let gain = p.column(0) / variance;
            x += gain * innovation;
            p -= gain * p.row(0);
            p = (p + p.transpose()) * 0.5;
        }
        xf.push(x);
        pf.push(p);
    }
    // Backward pass.
    let mut xs = xf.clone();
    for k in (0..t.len().saturating_sub(1)).rev() {
        let h = t[k + 1] - t[k];
        let inv =
            invert(&pp[k + 1], n, h).ok_or(format!("the smoother's covariance became singular at row {}", k + 2))?;
        let c = pf[k] * fs[k].transpose() * inv;
        xs[k] = xf[k] + c * (xs[k + 1] - xp[k + 1]);
    }
    let states = xs.iter().map(|v| [v[0], v[1], v[2]]).collect();
    Ok(Smoothed { states, outliers })
}

/// The inverse of the leading `n x n` block of the covariance `m` (the
/// states in use), embedded in a 4x4. The angle's variance and the jerk's
/// differ by twenty orders of magnitude; scaled by `diag(1, h, h^2, h^3)`
/// (each state as its contribution over one step `h`) the matrix is well
/// conditioned, and `m^-1 = D (D m D)^-1 D`.
fn invert(m: &M4, n: usize, h: f64) -> Option<M4> {
    let d = M4::from_diagonal(&V4::new(1.0, h, h * h, h * h * h));
    let mut scaled = d * m * d;
    for i in n..4 {
        scaled[(i, i)] = 1.0; // unused states: an identity block
    }
    let mut inv = d * scaled.cholesky()?.inverse() * d;
    for i in n..4 {
        inv[(i, i)] = 0.0;
    }
    Some(inv)
}

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &SmoothArgs) -> Result<ExitCode, String> {
    let inputs = [(Some(args.input.as_path()), "--input"), (args.params.as_deref(), "--params")];
    crate::outputs::check_not_an_input(&args.out, &inputs)?;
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
    let params = crate::params_file::load(args.params.as_deref())?;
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
        crate::columns::check_follows(&file, cols.line(row), v[0], t.last().copied())?;
        t.push(v[0]);
        for j in 0..3 {
            th[j].push(v[1 + j]);
        }
    }
    let checks = args.plausibility.checks();
    for row in 0..cols.len() {
        let th = [th[0][row], th[1][row], th[2][row]];
        checks.angles(&format_args!("{file}: line {}", cols.line(row)), &th)?;
    }
    crate::plausible::time_steps(&file, &t);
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
    let written = crate::simulate::state_columns();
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
    crate::simulate::write_states_with(&args.out, &rows, &extra)?;
    if outliers > 0 {
        eprintln!("delta: {outliers} outlying measurements were left out of the smoother's updates");
    }
    Ok(ExitCode::SUCCESS)
}
