//! Plausibility checks on what files and flags give: values that a delta
//! robot cannot have in SI units, and that are most often another unit
//! (degrees for radians, milliseconds for seconds). An angle refuses the
//! command (exit 2) unless `--no-plausibility` turns it into a warning; a
//! time step only warns, since a slow or a fast log can be real.

use delta_codegen::emit::checks::INPUT_BOUND;
use std::f64::consts::TAU;
use std::fmt::Display;

/// The smallest and largest median sample step (s) that pass without a
/// warning: 100 kHz and 1 Hz.
pub const STEP_RANGE: (f64, f64) = (1e-5, 1.0);

/// How the checks of one command report.
#[derive(Clone, Copy, Debug)]
pub struct Plausibility {
    /// Refuse (`true`), or only warn (`--no-plausibility`).
    pub strict: bool,
}

impl Plausibility {
    /// From the command's `--no-plausibility` flag.
    pub fn new(no_plausibility: bool) -> Self {
        Plausibility { strict: !no_plausibility }
    }

    /// Joint angles (rad) within one turn either way: no delta arm turns
    /// further, and degrees usually do. `what` names the file and line, or
    /// the flag. Values beyond the input bound (1e9) and non-finite ones are
    /// not angles in another unit: every entry point refuses them row by
    /// row as invalid input.
    pub fn angles(&self, what: &dyn Display, th: &[f64]) -> Result<(), String> {
        let Some(i) = th.iter().position(|a| a.abs() > TAU && a.abs() <= INPUT_BOUND) else { return Ok(()) };
        let message = format!(
            "{what}: th{} = {} rad is beyond one turn (2 pi = 6.283): degrees? The angles are in radians \
             (--no-plausibility accepts them)",
            i + 1,
            th[i]
        );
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
        let strict = Plausibility::new(false);
        assert_eq!(strict.angles(&"run.csv: line 2", &[0.4, 0.5, -0.2]), Ok(()));
        assert_eq!(
            strict.angles(&"run.csv: line 2", &[0.4, 65.6, 25.6]).unwrap_err(),
            "run.csv: line 2: th2 = 65.6 rad is beyond one turn (2 pi = 6.283): degrees? The angles are in radians \
             (--no-plausibility accepts them)"
        );
        assert_eq!(Plausibility::new(true).angles(&"run.csv: line 2", &[65.6, 0.0, 0.0]), Ok(()));
        // Beyond the input bound, or not a number: the rows' own status says so.
        assert_eq!(strict.angles(&"run.csv: line 2", &[2e9, f64::INFINITY, f64::NAN]), Ok(()));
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
