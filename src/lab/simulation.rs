//! Simulation with the generated forward dynamics: the joint-space equations
//! `thdd = A(th)^-1 (tau - b(th, thd))` integrated by fixed-step RK4.
//!
//! The joint angles are independent coordinates of the closed chain (every
//! joint state below the workspace's singular surfaces has exactly one
//! platform pose on the lower branch), so the integration has no constraint
//! to drift from; the platform follows from forward kinematics.

use delta_codegen::Model;
use delta_runtime::{Error, ForwardDynamics, InverseDynamics};

/// A generated model: what the simulator integrates, a controller inverts
/// and identification regresses on.
pub trait Dynamics: ForwardDynamics<f64> + InverseDynamics<f64> + delta_runtime::Regressor<f64> {}
impl<T: ForwardDynamics<f64> + InverseDynamics<f64> + delta_runtime::Regressor<f64>> Dynamics for T {}

/// The generated model `model` for `params`.
pub fn generated(model: Model, params: &delta_runtime::Params) -> Result<Box<dyn Dynamics>, String> {
    let e = |e: Error| e.to_string();
    Ok(match model {
        Model::Simplified => Box::new(delta_generated::Simplified::new(params).map_err(e)?),
        Model::Full => Box::new(delta_generated::Full::new(params).map_err(e)?),
        Model::PaperForm => Box::new(delta_generated::PaperForm::new(params).map_err(e)?),
    })
}

/// Joint angles (rad) and rates (rad/s): the state of the equations of motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phase {
    /// Joint angles.
    pub th: [f64; 3],
    /// Joint rates.
    pub thd: [f64; 3],
}

/// The rates of change of a [`Phase`]: `(thd, thdd)`.
type Rates = ([f64; 3], [f64; 3]);

impl Phase {
    /// `self + h * d`.
    fn step(&self, h: f64, d: &Rates) -> Phase {
        Phase { th: add(self.th, h, d.0), thd: add(self.thd, h, d.1) }
    }
}

fn add(a: [f64; 3], h: f64, b: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i] + h * b[i])
}

/// One simulated sample: the state at `t`, the motor torques applied there
/// (friction acts on top of them) and the joint accelerations they cause.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// The state.
    pub phase: Phase,
    /// Joint accelerations (rad/s^2).
    pub thdd: [f64; 3],
    /// Motor torques (N m).
    pub tau: [f64; 3],
}

/// Why a run stopped early.
#[derive(Clone, Debug, PartialEq)]
pub struct Stop {
    /// The time of the step that failed (s).
    pub t: f64,
    /// What happened, as a sentence.
    pub reason: String,
}

/// A run: the samples computed, and why it stopped if it did not reach the end.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// One per output time reached.
    pub samples: Vec<Sample>,
    /// `None` when every output time was reached.
    pub stop: Option<Stop>,
}

/// The torques applied at time `t` to the plant in state `phase`; an error
/// (a controller's reference out of reach, say) stops the run.
pub type Drive<'a> = dyn FnMut(f64, &Phase) -> Result<[f64; 3], String> + 'a;

/// What a failed forward-dynamics evaluation means for a simulated robot.
fn describe(e: Error) -> String {
    match e {
        Error::Unreachable { .. } => "the joint angles have no platform pose (the robot left its workspace)".into(),
        Error::Singular => "the pose is singular (forward dynamics has no unique solution)".into(),
        // Stiff gains or fast dynamics make a fixed RK4 step diverge: the
        // user's remedy is a shorter step.
        Error::InvalidInput => {
            "the state or the torques are no longer finite numbers (the integration diverged: a step too \
             long for the gains or the dynamics; more substeps shorten it)"
                .into()
        }
        other => other.to_string(),
    }
}

/// Integrates `plant` (its joint friction is its parameters') from `initial` at `times[0]`
/// through every later output time, with `substeps` RK4 steps between
/// consecutive times, the torques from `drive` at every stage.
///
/// `times` must be finite and strictly increasing and `substeps` at least 1
/// (the caller's input checks say so by name; here they are an error too).
pub fn simulate(
    plant: &dyn ForwardDynamics<f64>,
    initial: Phase,
    times: &[f64],
    substeps: usize,
    drive: &mut Drive<'_>,
) -> Result<Run, String> {
    if substeps == 0 {
        return Err("substeps must be at least 1".into());
    }
    if let Some(k) = (1..times.len()).find(|&k| !(times[k] > times[k - 1])) {
        return Err(format!("the times must increase strictly: {} follows {}", times[k], times[k - 1]));
    }
    if let Some(t) = times.iter().find(|t| !t.is_finite()) {
        return Err(format!("a time is not a finite number: {t}"));
    }
    let mut samples = Vec::with_capacity(times.len());
    let rate = |t: f64, y: &Phase, drive: &mut Drive<'_>| -> Result<(Rates, [f64; 3]), Stop> {
        let stop = |reason: String| Stop { t, reason };
        let tau = drive(t, y).map_err(stop)?;
        let thdd = plant.forward_joint(&y.th, &y.thd, &tau).map_err(|e| stop(describe(e)))?;
        Ok(((y.thd, thdd), tau))
    };
    let mut y = initial;
    for (k, &t) in times.iter().enumerate() {
        let ((_, thdd), tau) = match rate(t, &y, drive) {
            Ok(r) => r,
            Err(stop) => return Ok(Run { samples, stop: Some(stop) }),
        };
        samples.push(Sample { t, phase: y, thdd, tau });
        let Some(&next) = times.get(k + 1) else { break };
        let h = (next - t) / substeps as f64;
        for j in 0..substeps {
            let s = t + j as f64 * h;
            let step = |y: &Phase, drive: &mut Drive<'_>| -> Result<Phase, Stop> {
                let k1 = rate(s, y, drive)?.0;
                let k2 = rate(s + h / 2.0, &y.step(h / 2.0, &k1), drive)?.0;
                let k3 = rate(s + h / 2.0, &y.step(h / 2.0, &k2), drive)?.0;
                let k4 = rate(s + h, &y.step(h, &k3), drive)?.0;
                let combine = |a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]| {
                    [0, 1, 2].map(|i| (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]) / 6.0)
                };
                let d = (combine(k1.0, k2.0, k3.0, k4.0), combine(k1.1, k2.1, k3.1, k4.1));
                Ok(y.step(h, &d))
            };
            y = match step(&y, drive) {
                Ok(next) => next,
                Err(stop) => return Ok(Run { samples, stop: Some(stop) }),
            };
        }
    }
    Ok(Run { samples, stop: None })
}

/// How torques given at sample times are applied between them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Interpolation {
    /// Each sample's torque until the next sample (a zero-order hold, as a
    /// drive with a fixed update rate applies them).
    Hold,
    /// Linear between samples.
    Linear,
}

/// The torque at `t` from samples `(times, torques)` (times strictly
/// increasing; `t` within them, else the nearest end).
pub fn interpolate(times: &[f64], torques: &[[f64; 3]], t: f64, how: Interpolation) -> [f64; 3] {
    // The last sample at or before t.
    let k = times.partition_point(|&s| s <= t).saturating_sub(1).min(times.len() - 1);
    if how == Interpolation::Hold || k + 1 == times.len() {
        return torques[k];
    }
    let w = ((t - times[k]) / (times[k + 1] - times[k])).clamp(0.0, 1.0);
    [0, 1, 2].map(|i| torques[k][i] + w * (torques[k + 1][i] - torques[k][i]))
}
