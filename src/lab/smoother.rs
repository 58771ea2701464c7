//! Joint rates and accelerations from recorded joint positions, by a
//! Rauch-Tung-Striebel smoother per joint (the paper's data pipeline,
//! section 5; `delta smooth` adds the platform state).
//!
//! Each joint is a chain of integrators driven by white noise: constant
//! jerk (state angle, rate, acceleration, jerk; white snap of spectral
//! density `q`) or constant acceleration (white jerk). The angle is measured
//! with white noise of standard deviation `r`. The steps may be irregular:
//! the transition and process noise follow each step's length.

use clap::ValueEnum;
use nalgebra::{SMatrix, SVector};

/// The motion model of the smoother.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SmoothModel {
    /// Constant jerk between samples (white snap): angle, rate, acceleration, jerk.
    Jerk,
    /// Constant acceleration between samples (white jerk): angle, rate, acceleration.
    Acceleration,
}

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
