//! The excitation trajectory for identification (`delta trajectory --preset
//! excitation`): a finite Fourier series of the platform position about the
//! centre of the workspace, the usual choice for identification
//! (periodic, smooth, band-limited), faded in and out over one period each
//! by a quintic window, so that it starts and ends at rest.
//!
//! Every axis carries five harmonics with its own phases, so that the
//! joints move both ways at many speeds and accelerations, and the platform
//! height changes (gravity against inertia). The positions are written for
//! the D3-1200; every sample is checked to be reachable and away from the
//! singular poses.

use crate::lab::samples::{checked, last_index, Samples};
use delta_runtime::{CartesianState, Params};

/// The period of the series (s).
pub const PERIOD: f64 = 2.0;
/// Fade in, four full periods, fade out.
pub const DURATION: f64 = 6.0 * PERIOD;
/// The centre of the motion (m).
const CENTRE: [f64; 3] = [0.0, 0.0, -0.95];
/// Amplitude of harmonic `k` on each axis (m) and its phase (rad).
const SERIES: [[(f64, f64); 5]; 3] = [
    [(0.16, 0.0), (0.06, 1.1), (0.03, 2.3), (0.018, 0.4), (0.010, 1.9)],
    [(0.14, 1.6), (0.07, 0.2), (0.025, 2.9), (0.015, 1.2), (0.010, 0.6)],
    [(0.08, 0.8), (0.04, 2.0), (0.02, 0.3), (0.012, 2.6), (0.008, 1.4)],
];
/// The smallest singularity margin accepted along the way.
const MARGIN: f64 = 0.05;

/// The window `w(t)`, `w'(t)`, `w''(t)`: 0 at both ends with zero slope and
/// curvature, 1 in between.
fn window(t: f64) -> [f64; 3] {
    let ramp = |s: f64| -> [f64; 3] {
        // 10 s^3 - 15 s^4 + 6 s^5 and its derivatives in s.
        let s = s.clamp(0.0, 1.0);
        [
            s * s * s * (10.0 - 15.0 * s + 6.0 * s * s),
            30.0 * s * s * (1.0 - s) * (1.0 - s),
            60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
        ]
    };
    if t < PERIOD {
        let r = ramp(t / PERIOD);
        [r[0], r[1] / PERIOD, r[2] / (PERIOD * PERIOD)]
    } else if t > DURATION - PERIOD {
        let r = ramp((DURATION - t) / PERIOD);
        [r[0], -r[1] / PERIOD, r[2] / (PERIOD * PERIOD)]
    } else {
        [1.0, 0.0, 0.0]
    }
}

/// The Cartesian state at time `t`.
pub fn state(t: f64) -> CartesianState<f64> {
    let w = 2.0 * std::f64::consts::PI / PERIOD;
    let [g, gd, gdd] = window(t);
    let mut cs = CartesianState { x: CENTRE, xd: [0.0; 3], xdd: [0.0; 3] };
    for (axis, series) in SERIES.iter().enumerate() {
        let (mut f, mut fd, mut fdd) = (0.0, 0.0, 0.0);
        for (k, (a, phase)) in series.iter().enumerate() {
            let wk = w * (k + 1) as f64;
            let (s, c) = (wk * t + phase).sin_cos();
            f += a * s;
            fd += a * wk * c;
            fdd -= a * wk * wk * s;
        }
        cs.x[axis] += g * f;
        cs.xd[axis] = g * fd + gd * f;
        cs.xdd[axis] = g * fdd + 2.0 * gd * fd + gdd * f;
    }
    cs
}

/// The samples at `rate` Hz, each checked.
pub fn sample(rate: f64, p: &Params) -> Result<Samples, String> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(format!("the sample rate must be a positive number of Hz, not {rate}"));
    }
    let n = last_index(DURATION, rate)?;
    // As a spec's samples: every k / rate, then the end itself when the
    // duration is not a whole number of steps (the series ends at rest).
    let mut times: Vec<f64> = (0..=n).map(|k| k as f64 / rate).collect();
    if DURATION - times[n] > 1e-9 / rate {
        times.push(DURATION);
    }
    times.into_iter().map(|t| Ok((t, checked(p, &state(t), MARGIN, &format!("excitation at t = {t} s"))?))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_starts_and_ends_at_rest_and_its_rates_are_derivatives() {
        for t in [0.0, DURATION] {
            let s = state(t);
            assert_eq!(s.x, CENTRE, "{t}");
            assert!(s.xd.iter().chain(&s.xdd).all(|v| v.abs() < 1e-12), "{t}: {s:?}");
        }
        let h = 1e-5;
        for t in [1.3, 5.0, 9.7, 14.2] {
            let (a, b, c) = (state(t - h), state(t), state(t + h));
            for k in 0..3 {
                assert!(((c.x[k] - a.x[k]) / (2.0 * h) - b.xd[k]).abs() < 1e-6);
                assert!(((c.xd[k] - a.xd[k]) / (2.0 * h) - b.xdd[k]).abs() < 1e-5);
            }
        }
    }
}
