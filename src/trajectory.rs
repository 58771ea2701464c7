//! `delta trajectory`: test trajectories for the experiments, from a preset
//! or a TOML spec: straight segments between waypoints with quintic
//! (minimum-jerk) timing, the segment's duration the shortest that keeps
//! its velocity, acceleration and jerk limits; the platform stops at every
//! waypoint (no corner blending) and may dwell there. Every sample is turned
//! into a consistent mixed state and checked for reachability and for a
//! margin to the singular poses.

use crate::cli::{Preset, TrajectoryArgs};
use delta_runtime::kinematics::{arm_poses, cartesian_to_mixed, cramer};
use delta_runtime::vec3::V3;
use delta_runtime::{CartesianState, MixedState, Params};
use serde::Deserialize;
use std::path::Path;
use std::process::ExitCode;

/// Velocity, acceleration and jerk limits of the platform along a segment.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// m/s.
    pub velocity: f64,
    /// m/s^2.
    pub acceleration: f64,
    /// m/s^3.
    pub jerk: f64,
}

/// A waypoint: where the platform stops, how long it stays, and optionally
/// other limits for the segment that ends here.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// Platform position (m).
    pub x: [f64; 3],
    /// Time at rest here (s).
    #[serde(default)]
    pub dwell: f64,
    /// Limits of the segment that ends here, instead of the spec's.
    pub limits: Option<Limits>,
}

/// A trajectory spec, as the TOML file writes it.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Sample rate (Hz); the command line's `--rate` when absent.
    pub rate: Option<f64>,
    /// The smallest accepted distance to a singular pose (see [`margins`]);
    /// 0.05 when absent.
    pub margin: Option<f64>,
    /// The default limits.
    pub limits: Limits,
    /// At least two.
    pub waypoints: Vec<Waypoint>,
}

fn wp(x: [f64; 3], dwell: f64, limits: Option<Limits>) -> Waypoint {
    Waypoint { x, dwell, limits }
}

impl Preset {
    /// The preset's spec (positions for the D3-1200's workspace).
    pub fn spec(self) -> Spec {
        let limits = Limits { velocity: 3.0, acceleration: 30.0, jerk: 1500.0 };
        let waypoints = match self {
            // Y1: pick at one side of a conveyor, place at the other, and back.
            Preset::PickPlace => vec![
                wp([-0.3, -0.1, -1.0], 0.05, None),
                wp([-0.3, -0.1, -0.9], 0.0, None),
                wp([0.3, 0.1, -0.9], 0.0, None),
                wp([0.3, 0.1, -1.0], 0.1, None),
                wp([0.3, 0.1, -0.9], 0.0, None),
                wp([-0.3, -0.1, -0.9], 0.0, None),
                wp([-0.3, -0.1, -1.0], 0.05, None),
            ],
            // Y2: short moves in the middle of the workspace, alternately at
            // high and at low acceleration.
            Preset::Center => {
                let slow = Some(Limits { velocity: 0.5, acceleration: 2.0, jerk: 20.0 });
                let fast = Some(Limits { velocity: 4.0, acceleration: 60.0, jerk: 3000.0 });
                vec![
                    wp([0.0, 0.0, -0.9], 0.05, None),
                    wp([0.15, 0.0, -0.9], 0.05, fast),
                    wp([0.15, 0.15, -0.95], 0.05, slow),
                    wp([-0.15, 0.1, -0.85], 0.05, fast),
                    wp([-0.1, -0.15, -0.95], 0.05, slow),
                    wp([0.0, 0.0, -0.9], 0.05, fast),
                ]
            }
            // Y3: stops near the limits of the workspace, low and wide.
            Preset::Limits => vec![
                wp([0.0, 0.0, -0.9], 0.05, None),
                wp([0.42, 0.0, -1.05], 0.1, None),
                wp([-0.2, 0.35, -1.1], 0.1, None),
                wp([-0.25, -0.35, -0.95], 0.1, None),
                wp([0.0, 0.0, -1.2], 0.1, None),
                wp([0.0, 0.0, -0.9], 0.05, None),
            ],
        };
        Spec { rate: None, margin: None, limits, waypoints }
    }
}

/// Reads a spec from TOML; unknown keys are errors that name them.
pub fn read_spec(path: &Path) -> Result<Spec, String> {
    let file = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
    toml::from_str(&text).map_err(|e| format!("{file}: {}", e.to_string().trim_end()))
}

/// The distances of `x` (angles `th`) to the singular poses, relative:
/// `min_i |d_i . w_i| / l2` (0 where a rod is at right angles to its arm's
/// tangent, the arm's singularity) and `|det [d_1; d_2; d_3]| / l2^3` (0
/// where the rods are coplanar, the platform's).
pub fn margins(p: &Params, x: [f64; 3], th: [f64; 3]) -> (f64, f64) {
    let arms = arm_poses(p, x, th);
    let pivot = arms.iter().map(|a| a.d_dot_w().abs() / p.l2).fold(f64::INFINITY, f64::min);
    let d: [V3<f64>; 3] = arms.map(|a| a.d);
    let det = cramer(p, d).map_or(0.0, |(det, _)| det.abs() / p.l2.powi(3));
    (pivot, det)
}

/// The mixed state of `cs`, if it is reachable and at least `margin` from
/// the singular poses; the error names `at` (a waypoint, a time).
fn checked(p: &Params, cs: &CartesianState<f64>, margin: f64, at: &str) -> Result<MixedState<f64>, String> {
    let m = cartesian_to_mixed(p, cs).map_err(|e| format!("{at}: {:?}: {e}", cs.x))?;
    let (pivot, det) = margins(p, cs.x, m.th);
    if pivot < margin || det < margin {
        return Err(format!(
            "{at}: {:?} is within the margin {margin} of a singular pose (arm {pivot:.3}, platform {det:.3})",
            cs.x
        ));
    }
    Ok(m)
}

/// A straight segment with quintic timing.
struct Segment {
    from: [f64; 3],
    dir: [f64; 3],
    length: f64,
    start: f64,
    duration: f64,
}

impl Segment {
    /// The shortest quintic duration within `l`: the quintic's peaks are
    /// 1.875 L/T, 10/sqrt(3) L/T^2 and 60 L/T^3.
    fn duration(length: f64, l: &Limits) -> f64 {
        let v = 1.875 * length / l.velocity;
        let a = (10.0 / 3f64.sqrt() * length / l.acceleration).sqrt();
        let j = (60.0 * length / l.jerk).cbrt();
        v.max(a).max(j)
    }

    /// Position, velocity, acceleration at time `t` within the segment.
    fn at(&self, t: f64) -> CartesianState<f64> {
        let (l, d) = (self.length, self.duration);
        let u = ((t - self.start) / d).clamp(0.0, 1.0);
        let s = l * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        let sd = l / d * 30.0 * u * u * (1.0 - u) * (1.0 - u);
        let sdd = l / (d * d) * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
        let along = |k: f64| self.dir.map(|c| c * k);
        let x = [0, 1, 2].map(|i| self.from[i] + self.dir[i] * s);
        CartesianState { x, xd: along(sd), xdd: along(sdd) }
    }
}

/// The limits a spec value must meet: finite and positive.
fn check_positive(v: f64, what: &str) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{what} must be a positive number, not {v}"))
    }
}

fn check_limits(l: &Limits, at: &str) -> Result<(), String> {
    check_positive(l.velocity, &format!("{at}velocity"))?;
    check_positive(l.acceleration, &format!("{at}acceleration"))?;
    check_positive(l.jerk, &format!("{at}jerk"))
}

/// The trajectory of `spec` sampled at `rate`: `(t, state)` per sample,
/// every one checked. Errors name the waypoint or the time.
pub fn sample(spec: &Spec, rate: f64, p: &Params) -> Result<Vec<(f64, MixedState<f64>)>, String> {
    check_positive(rate, "the rate")?;
    check_limits(&spec.limits, "limits.")?;
    let margin = spec.margin.unwrap_or(0.05);
    if !(margin.is_finite() && margin >= 0.0) {
        return Err(format!("margin must be a number not below zero, not {margin}"));
    }
    if spec.waypoints.len() < 2 {
        return Err(format!("a trajectory needs at least two waypoints, not {}", spec.waypoints.len()));
    }
    for (k, w) in spec.waypoints.iter().enumerate() {
        let at = format!("waypoint {}", k + 1);
        if w.x.iter().any(|c| !c.is_finite()) {
            return Err(format!("{at}: x must be three finite numbers"));
        }
        if !(w.dwell.is_finite() && w.dwell >= 0.0) {
            return Err(format!("{at}: dwell must be a number not below zero, not {}", w.dwell));
        }
        if let Some(l) = &w.limits {
            check_limits(l, &format!("{at}: limits."))?;
        }
        checked(p, &CartesianState { x: w.x, xd: [0.0; 3], xdd: [0.0; 3] }, margin, &at)?;
    }
    // The timeline: dwell at the first waypoint, then each segment and the
    // dwell at its end.
    let mut segments = Vec::new();
    let mut t = spec.waypoints[0].dwell;
    for (k, pair) in spec.waypoints.windows(2).enumerate() {
        let (a, b) = (&pair[0], &pair[1]);
        let delta = [0, 1, 2].map(|i| b.x[i] - a.x[i]);
        let length = delta.iter().map(|c| c * c).sum::<f64>().sqrt();
        if length == 0.0 {
            return Err(format!("waypoints {} and {} are the same point", k + 1, k + 2));
        }
        let duration = Segment::duration(length, b.limits.as_ref().unwrap_or(&spec.limits));
        segments.push(Segment { from: a.x, dir: delta.map(|c| c / length), length, start: t, duration });
        t += duration + b.dwell;
    }
    let total = t;
    let n = (total * rate).floor() as usize;
    let mut out = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let t = k as f64 / rate;
        // The last segment that started at or before t (at rest before the first).
        let seg = segments.iter().rev().find(|s| s.start <= t).unwrap_or(&segments[0]);
        out.push((t, checked(p, &seg.at(t), margin, &format!("t = {t} s"))?));
    }
    Ok(out)
}

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &TrajectoryArgs) -> Result<ExitCode, String> {
    let params = crate::params_file::load(args.params.as_deref())?;
    let spec = match (&args.preset, &args.spec) {
        (Some(p), None) => p.spec(),
        (None, Some(path)) => read_spec(path)?,
        _ => return Err("give one of --preset NAME or --spec FILE.toml".into()),
    };
    let rate = args.rate.or(spec.rate).unwrap_or(2000.0);
    let rows = sample(&spec, rate, &params)?;
    crate::simulate::write_states(&args.out, &rows)?;
    let end = rows.last().map_or(0.0, |r| r.0);
    let (pivot, det) = rows
        .iter()
        .map(|(_, m)| margins(&params, m.x, m.th))
        .fold((f64::INFINITY, f64::INFINITY), |a, b| (a.0.min(b.0), a.1.min(b.1)));
    eprintln!(
        "delta: wrote {} samples at {rate} Hz over {end} s to {}; closest to a singular pose: arm {pivot:.3}, platform {det:.3}",
        rows.len(),
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
