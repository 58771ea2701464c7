//! The tracking experiment: a joint-space PD controller plus a model's
//! feedforward torques drive a simulated plant along a reference
//! trajectory, and the tracking error tells what the better model buys.

use crate::lab::error_stats::ErrorStats;
use crate::lab::simulation::{simulate, Dynamics, Phase, Run};
use delta_runtime::JointState;

/// A reference trajectory in joint space, sampled at strictly increasing times.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Sample times (s).
    pub times: Vec<f64>,
    /// The joint state at each time.
    pub states: Vec<JointState<f64>>,
}

impl Reference {
    /// The reference at `t`: angles and rates by cubic Hermite interpolation
    /// (each with its derivative as the slope, so angle and rate stay
    /// consistent between samples), accelerations linear. Clamped to the ends.
    pub fn at(&self, t: f64) -> JointState<f64> {
        let n = self.times.len();
        let k = self.times.partition_point(|&s| s <= t).saturating_sub(1).min(n - 1);
        if k + 1 == n {
            return self.states[k];
        }
        let (a, b) = (&self.states[k], &self.states[k + 1]);
        let h = self.times[k + 1] - self.times[k];
        let u = ((t - self.times[k]) / h).clamp(0.0, 1.0);
        // Hermite basis functions and their derivatives (per unit u).
        let (h00, h10, h01, h11) = (
            2.0 * u * u * u - 3.0 * u * u + 1.0,
            u * u * u - 2.0 * u * u + u,
            -2.0 * u * u * u + 3.0 * u * u,
            u * u * u - u * u,
        );
        let hermite = |p0: [f64; 3], m0: [f64; 3], p1: [f64; 3], m1: [f64; 3]| {
            [0, 1, 2].map(|i| h00 * p0[i] + h10 * h * m0[i] + h01 * p1[i] + h11 * h * m1[i])
        };
        JointState {
            th: hermite(a.th, a.thd, b.th, b.thd),
            thd: hermite(a.thd, a.thdd, b.thd, b.thdd),
            thdd: [0, 1, 2].map(|i| a.thdd[i] + u * (b.thdd[i] - a.thdd[i])),
        }
    }
}

/// Joint-space PD gains, per joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Stiffness (N m / rad).
    pub kp: [f64; 3],
    /// Damping (N m s / rad).
    pub kd: [f64; 3],
}

/// What a tracking run gives: the plant's run and the tracking error
/// `reference - plant` of the joint angles at the reference's sample times.
#[derive(Clone, Debug)]
pub struct Tracking {
    /// The simulated plant.
    pub run: Run,
    /// Statistics of the angle error (rad) over the samples reached.
    pub error: Option<ErrorStats>,
}

/// Runs the plant (with its parameters' joint friction) from the reference's first state, with
/// `tau = tau_ff(reference) + kp (th_ref - th) + kd (thd_ref - thd)` at every
/// integrator stage (`tau_ff = 0` without a feedforward model). `progress`
/// hears the time of every stage.
pub fn track(
    plant: &dyn Dynamics,
    feedforward: Option<&dyn Dynamics>,
    reference: &Reference,
    gains: Gains,
    substeps: usize,
    progress: &dyn Fn(f64),
) -> Result<Tracking, String> {
    let first = reference.states.first().ok_or("the reference trajectory has no rows")?;
    let initial = Phase { th: first.th, thd: first.thd };
    let mut drive = |t: f64, y: &Phase| -> Result<[f64; 3], String> {
        progress(t);
        let r = reference.at(t);
        let ff = match feedforward {
            Some(m) => m.tau_joint(&r).map_err(|e| format!("the feedforward at the reference: {e}"))?,
            None => [0.0; 3],
        };
        Ok([0, 1, 2].map(|i| ff[i] + gains.kp[i] * (r.th[i] - y.th[i]) + gains.kd[i] * (r.thd[i] - y.thd[i])))
    };
    let run = simulate(plant, initial, &reference.times, substeps, &mut drive)?;
    let errors: Vec<[f64; 3]> =
        run.samples.iter().zip(&reference.states).map(|(s, r)| [0, 1, 2].map(|i| r.th[i] - s.phase.th[i])).collect();
    Ok(Tracking { error: ErrorStats::of(&errors), run })
}
