//! Plausibility checks on what files and flags give: values that a delta
//! robot cannot have in SI units, and that are most often another unit
//! (degrees for radians, milliseconds for seconds). An angle refuses the
//! command (exit 2) unless `--no-plausibility` turns it into a warning; a
//! time step only warns, since a slow or a fast log can be real.

use delta_codegen::emit::checks::INPUT_BOUND;
use delta_runtime::kinematics::{forward_kinematics, inverse_kinematics};
use delta_runtime::Params;
use std::f64::consts::TAU;
use std::fmt::Display;

/// Points per axis of the grid [`joint_range`] samples the workspace on.
pub const GRID: usize = 28;

/// How far (rad) beyond the sampled range an angle still passes: more than
/// the grid's spacing moves an arm (a few centimetres of a 1.3 m reach), so
/// that no reachable pose is refused, and far less than a degree-valued
/// angle's error.
pub const RANGE_MARGIN: f64 = 0.25;

/// The joint angles (rad) the arms of `p` take over its workspace, widened
/// by [`RANGE_MARGIN`]: every pose on the working branches (elbows out, the
/// platform below the elbows) sampled on a grid over the box the arms can
/// reach. `None` when no sampled point is reachable.
pub fn joint_range(p: &Params) -> Option<(f64, f64)> {
    sampled_range(p, GRID, 0.5).map(|(lo, hi)| (lo - RANGE_MARGIN, hi + RANGE_MARGIN))
}

/// The least and greatest joint angle over the reachable points of a grid
/// of `n` points per axis over the box the arms can reach, each at
/// `offset` (0 to 1) of its cell.
fn sampled_range(p: &Params, n: usize, offset: f64) -> Option<(f64, f64)> {
    let reach = p.r() + p.l1 + p.l2;
    let at = |k: usize| reach * (2.0 * (k as f64 + offset) / n as f64 - 1.0);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, j, k) in (0..n).flat_map(|i| (0..n).flat_map(move |j| (0..n).map(move |k| (i, j, k)))) {
        let x = [at(i), at(j), at(k)];
        let Ok(th) = inverse_kinematics(p, x) else { continue };
        // The platform below the elbows: forward kinematics gives x back.
        let Ok(back) = forward_kinematics(p, th) else { continue };
        if back.iter().zip(x).any(|(b, x)| (b - x).abs() > 1e-9 * reach) {
            continue;
        }
        for a in th {
            (lo, hi) = (lo.min(a), hi.max(a));
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// The smallest and largest median sample step (s) that pass without a
/// warning: 100 kHz and 1 Hz.
pub const STEP_RANGE: (f64, f64) = (1e-5, 1.0);

/// How the checks of one command report.
#[derive(Clone, Copy, Debug)]
pub struct Plausibility {
    /// Refuse (`true`), or only warn (`--no-plausibility`).
    pub strict: bool,
    /// The robot's [`joint_range`].
    pub range: Option<(f64, f64)>,
}

impl Plausibility {
    /// From the command's `--no-plausibility` flag, for the robot `p`.
    pub fn new(no_plausibility: bool, p: &Params) -> Self {
        Plausibility { strict: !no_plausibility, range: joint_range(p) }
    }

    /// Joint angles (rad) within one turn either way (no delta arm turns
    /// further, and degrees usually do) and within the robot's
    /// [`joint_range`]. `what` names the file and line, or the flag. Values
    /// beyond the input bound (1e9) and non-finite ones are not angles in
    /// another unit: every entry point refuses them row by row as invalid
    /// input.
    pub fn angles(&self, what: &dyn Display, th: &[f64]) -> Result<(), String> {
        let angle = |a: f64| a.is_finite() && a.abs() <= INPUT_BOUND;
        let message = if let Some(i) = th.iter().position(|&a| angle(a) && a.abs() > TAU) {
            format!("{what}: th{} = {} rad is beyond one turn (2 pi = 6.283)", i + 1, th[i])
        } else if let Some(((lo, hi), i)) = self
            .range
            .and_then(|(lo, hi)| Some(((lo, hi), th.iter().position(|&a| angle(a) && !(lo..=hi).contains(&a))?)))
        {
            format!("{what}: th{} = {} rad is outside the range the arms reach ({lo:.2} to {hi:.2} rad)", i + 1, th[i])
        } else {
            return Ok(());
        };
        let message = format!("{message}: degrees? The angles are in radians (--no-plausibility accepts them)");
        if self.strict {
            Err(message)
        } else {
            eprintln!("delta: warning: {message}");
            Ok(())
        }
    }
}

/// Warns when the median step of the times `t` of `file` is outside
/// [`STEP_RANGE`], naming the unit it suggests.
pub fn time_steps(file: &dyn Display, t: &[f64]) {
    if let Some(message) = step_warning(file, t) {
        eprintln!("delta: warning: {message}");
    }
}

/// The warning of [`time_steps`], if any.
pub fn step_warning(file: &dyn Display, t: &[f64]) -> Option<String> {
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).filter(|h| h.is_finite()).collect();
    if steps.is_empty() {
        return None;
    }
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    let (low, high) = STEP_RANGE;
    if median > high {
        Some(format!(
            "{file}: the median time step is {median} s, above {high} s: is t in milliseconds? t is in seconds"
        ))
    } else if median < low {
        Some(format!(
            "{file}: the median time step is {median} s, below {low:e} s (above 100 kHz): is t in minutes or hours? \
             t is in seconds"
        ))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degrees_are_refused_or_warned_and_radians_pass() {
        let strict = Plausibility::new(false, &Params::d3_1200());
        assert_eq!(strict.angles(&"run.csv: line 2", &[0.4, 0.5, -0.2]), Ok(()));
        assert_eq!(
            strict.angles(&"run.csv: line 2", &[0.4, 65.6, 25.6]).unwrap_err(),
            "run.csv: line 2: th2 = 65.6 rad is beyond one turn (2 pi = 6.283): degrees? The angles are in radians \
             (--no-plausibility accepts them)"
        );
        assert_eq!(Plausibility::new(true, &Params::d3_1200()).angles(&"run.csv: line 2", &[65.6, 0.0, 0.0]), Ok(()));
        // Within a turn but where no arm of the D3-1200 goes (its arms reach
        // nearly all round, up and inward): 5 degrees.
        assert_eq!(
            strict.angles(&"run.csv: line 2", &[0.4, 5.0, 0.3]).unwrap_err(),
            "run.csv: line 2: th2 = 5 rad is outside the range the arms reach (-2.79 to 3.15 rad): degrees? The \
             angles are in radians (--no-plausibility accepts them)"
        );
        // Beyond the input bound, or not a number: the rows' own status says so.
        assert_eq!(strict.angles(&"run.csv: line 2", &[2e9, f64::INFINITY, f64::NAN]), Ok(()));
    }

    #[test]
    fn the_range_holds_every_pose_a_finer_grid_finds() {
        // The working branches at the centre and near the workspace's ends.
        let p = Params::d3_1200();
        let (lo, hi) = joint_range(&p).unwrap();
        for x in [[0.0, 0.0, -0.9], [0.0, 0.0, -1.26], [0.0, 0.0, -0.51], [0.5, 0.3, -1.0], [-0.6, 0.0, -0.7]] {
            if let Ok(th) = inverse_kinematics(&p, x) {
                assert!(th.iter().all(|a| (lo..=hi).contains(a)), "{x:?}: {th:?} outside {lo}..{hi}");
            }
        }
        // What a grid twice as fine finds, for every test robot, stays inside.
        for p in delta_codegen::pipeline::OTHER_ROBOTS.iter().chain([&p]) {
            let (lo, hi) = joint_range(p).unwrap();
            let fine = sampled_range(p, 2 * GRID, 0.37).expect("the finer grid reaches poses");
            assert!(fine.0 < fine.1, "the finer grid reaches poses");
            assert!(fine.0 >= lo && fine.1 <= hi, "{fine:?} outside {lo}..{hi}");
        }
    }

    #[test]
    fn steps_outside_the_range_name_a_unit() {
        let ms: Vec<f64> = (0..10).map(|k| 2.0 * k as f64).collect();
        assert_eq!(
            step_warning(&"log.csv", &ms).unwrap(),
            "log.csv: the median time step is 2 s, above 1 s: is t in milliseconds? t is in seconds"
        );
        let hours: Vec<f64> = (0..10).map(|k| k as f64 * 0.002 / 3600.0).collect();
        assert!(step_warning(&"log.csv", &hours).unwrap().contains("is t in minutes or hours?"));
        let seconds: Vec<f64> = (0..10).map(|k| k as f64 * 0.0005).collect();
        assert_eq!(step_warning(&"log.csv", &seconds), None);
    }
}
