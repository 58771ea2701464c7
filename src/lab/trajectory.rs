//! Test trajectories for the experiments (`delta trajectory`), from a preset
//! or a TOML spec: straight segments between waypoints with quintic
//! (minimum-jerk) timing, the segment's duration the shortest that keeps
//! its velocity, acceleration and jerk limits; the platform stops at every
//! waypoint and may dwell there, or rounds it when the waypoint is blended
//! (the next segment starts early and the motions add). Every sample is turned
//! into a consistent mixed state and checked for reachability and for a
//! margin to the singular poses.

use crate::lab::samples::{checked, last_index, Samples};
use clap::ValueEnum;
use delta_runtime::{CartesianState, Params};
use serde::Deserialize;
use std::path::Path;

/// The built-in trajectories, in the spirit of the paper's Y1, Y2, Y3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// Y1: pick and place over a conveyor, and back.
    PickPlace,
    /// Y2: short moves in the middle of the workspace, at high and low accelerations.
    Center,
    /// Y3: stops near the limits of the workspace.
    Limits,
    /// For identification: a Fourier series in every axis, faded in and
    /// out, that excites every base parameter and the friction (12 s).
    Excitation,
}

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
    /// Corner blending (s): the segment that leaves this waypoint starts this
    /// long before the one arriving here ends, so the platform rounds the
    /// corner without stopping (its path passes inside the waypoint). Not
    /// with a dwell; at most the shorter of the two segments.
    #[serde(default)]
    pub blend: f64,
}

/// A trajectory spec, as the TOML file writes it.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Sample rate (Hz); the command line's `--rate` when absent.
    pub rate: Option<f64>,
    /// The smallest accepted distance to a singular pose (see [`margins`](crate::lab::samples::margins));
    /// 0.05 when absent.
    pub margin: Option<f64>,
    /// The default limits.
    pub limits: Limits,
    /// At least two.
    pub waypoints: Vec<Waypoint>,
}

fn wp(x: [f64; 3], dwell: f64, limits: Option<Limits>) -> Waypoint {
    Waypoint { x, dwell, limits, blend: 0.0 }
}

/// A waypoint the platform rounds, blended over `blend` seconds.
fn corner(x: [f64; 3], blend: f64) -> Waypoint {
    Waypoint { x, dwell: 0.0, limits: None, blend }
}

impl Preset {
    /// The preset's spec (positions for the D3-1200's workspace); `None`
    /// for the excitation, which is a Fourier series, not waypoints.
    pub fn spec(self) -> Option<Spec> {
        let limits = Limits { velocity: 3.0, acceleration: 30.0, jerk: 1500.0 };
        let waypoints = match self {
            // Y1: pick at one side of a conveyor, place at the other, and
            // back, rounding the corners above the conveyor.
            Preset::PickPlace => vec![
                wp([-0.3, -0.1, -1.0], 0.05, None),
                corner([-0.3, -0.1, -0.9], 0.08),
                corner([0.3, 0.1, -0.9], 0.08),
                wp([0.3, 0.1, -1.0], 0.1, None),
                corner([0.3, 0.1, -0.9], 0.08),
                corner([-0.3, -0.1, -0.9], 0.08),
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
            Preset::Excitation => return None,
        };
        Some(Spec { rate: None, margin: None, limits, waypoints })
    }
}

/// Reads a spec from TOML; unknown keys are errors that name them.
pub fn read_spec(path: &Path) -> Result<Spec, String> {
    let file = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
    toml::from_str(&text).map_err(|e| format!("{file}: {}", e.to_string().trim_end()))
}

/// A straight segment with quintic timing.
struct Segment {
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

    /// The distance travelled along the segment at time `t` and its first
    /// three derivatives (0 before the start, the length after the end).
    fn progress(&self, t: f64) -> [f64; 4] {
        let (l, d) = (self.length, self.duration);
        let u = ((t - self.start) / d).clamp(0.0, 1.0);
        let moving = if (0.0..1.0).contains(&u) && t >= self.start { 1.0 } else { 0.0 };
        [
            l * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u),
            moving * l / d * 30.0 * u * u * (1.0 - u) * (1.0 - u),
            moving * l / (d * d) * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
            moving * l / (d * d * d) * 60.0 * (1.0 - 6.0 * u + 6.0 * u * u),
        ]
    }
}

/// The platform at time `t`: the first waypoint plus every segment's
/// displacement so far (blended segments overlap in time, and their motions
/// add), with the jerk.
fn state_at(start: [f64; 3], segments: &[Segment], t: f64) -> (CartesianState<f64>, [f64; 3]) {
    let mut v = [start, [0.0; 3], [0.0; 3], [0.0; 3]];
    for seg in segments {
        let p = seg.progress(t);
        for (row, pk) in v.iter_mut().zip(p) {
            for (c, d) in row.iter_mut().zip(seg.dir) {
                *c += d * pk;
            }
        }
    }
    (CartesianState { x: v[0], xd: v[1], xdd: v[2] }, v[3])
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
pub fn sample(spec: &Spec, rate: f64, p: &Params) -> Result<Samples, String> {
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
        if !(w.blend.is_finite() && w.blend >= 0.0) {
            return Err(format!("{at}: blend must be a number not below zero, not {}", w.blend));
        }
        if w.blend > 0.0 && (w.dwell > 0.0 || k == 0 || k + 1 == spec.waypoints.len()) {
            return Err(format!(
                "{at}: blend rounds a corner the platform passes: not with a dwell, nor at either end"
            ));
        }
        checked(p, &CartesianState { x: w.x, xd: [0.0; 3], xdd: [0.0; 3] }, margin, &at)?;
    }
    // A blended corner adds the motions of the two segments it joins; where
    // the sum would break a limit, both are slowed down (5 per cent at a
    // time) until it holds.
    let mut stretch = vec![1.0; spec.waypoints.len() - 1];
    for _ in 0..60 {
        let (segments, limits, total) = plan(spec, &stretch)?;
        match sample_plan(spec, p, rate, margin, &segments, &limits, total)? {
            Sampled::Done(rows) => return Ok(rows),
            Sampled::Broken(active) => active.iter().for_each(|&k| stretch[k] *= 1.05),
        }
    }
    Err("the blended corners cannot be kept within the limits: shorten the blends".into())
}

/// The segments of `spec` with their durations multiplied by `stretch`, the
/// limits of each, and the end time.
fn plan(spec: &Spec, stretch: &[f64]) -> Result<(Vec<Segment>, Vec<Limits>, f64), String> {
    let mut segments: Vec<Segment> = Vec::new();
    let mut limits = Vec::new();
    let mut t = spec.waypoints[0].dwell;
    for (k, pair) in spec.waypoints.windows(2).enumerate() {
        let (a, b) = (&pair[0], &pair[1]);
        let delta = [0, 1, 2].map(|i| b.x[i] - a.x[i]);
        let length = delta.iter().map(|c| c * c).sum::<f64>().sqrt();
        if length == 0.0 {
            return Err(format!("waypoints {} and {} are the same point", k + 1, k + 2));
        }
        let l = *b.limits.as_ref().unwrap_or(&spec.limits);
        let duration = Segment::duration(length, &l) * stretch[k];
        if a.blend > 0.0 {
            let previous = segments.last().map_or(0.0, |s| s.duration);
            if a.blend > previous.min(duration) {
                return Err(format!(
                    "waypoint {}: blend {} s is longer than the segments it joins ({previous} s, {duration} s)",
                    k + 1,
                    a.blend
                ));
            }
            t -= a.blend;
        }
        segments.push(Segment { dir: delta.map(|c| c / length), length, start: t, duration });
        limits.push(l);
        t += duration + b.dwell;
    }
    Ok((segments, limits, t))
}

/// What sampling a plan gave.
enum Sampled {
    /// Every sample, within the limits.
    Done(Samples),
    /// Blended segments broke a limit: those moving when they did.
    Broken(Vec<usize>),
}

/// The samples of a plan, each checked for reachability and margin (an
/// error), and for the limits where blended segments overlap.
fn sample_plan(
    spec: &Spec,
    p: &Params,
    rate: f64,
    margin: f64,
    segments: &[Segment],
    limits: &[Limits],
    total: f64,
) -> Result<Sampled, String> {
    let n = last_index(total, rate)?;
    // The samples at k / rate, and the end itself when the duration is not
    // a whole number of steps: the file ends at the last waypoint, at rest,
    // after its dwell (one shorter step), not up to a step before it.
    let mut times: Vec<f64> = (0..=n).map(|k| k as f64 / rate).collect();
    if total - times[n] > 1e-9 / rate {
        times.push(total);
    }
    let mut out = Vec::with_capacity(times.len());
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    for t in times {
        let (cs, jerk) = state_at(spec.waypoints[0].x, segments, t);
        let active: Vec<usize> = (0..segments.len())
            .filter(|&j| t > segments[j].start && t < segments[j].start + segments[j].duration)
            .collect();
        if active.len() > 1 {
            // The larger of the overlapping segments' limits must hold.
            let bound = |f: fn(&Limits) -> f64| active.iter().map(|&j| f(&limits[j])).fold(0.0, f64::max);
            let slack = 1.0 + 1e-9;
            if norm(cs.xd) > bound(|l| l.velocity) * slack
                || norm(cs.xdd) > bound(|l| l.acceleration) * slack
                || norm(jerk) > bound(|l| l.jerk) * slack
            {
                return Ok(Sampled::Broken(active));
            }
        }
        out.push((t, checked(p, &cs, margin, &format!("t = {t} s"))?));
    }
    Ok(Sampled::Done(out))
}
