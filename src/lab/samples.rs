//! Timed mixed states, each checked to be reachable and away from the
//! singular poses: what `delta trajectory` writes, from a spec
//! (`trajectory`) or from the excitation series (`excitation`).

use delta_runtime::kinematics::cartesian_to_mixed;
use delta_runtime::{CartesianState, MixedState, Params};

/// Timed states, in time order.
pub type Samples = Vec<(f64, MixedState<f64>)>;

/// The distances to the singular poses `delta trajectory` measures its
/// margin in (the test sampler's measure).
pub use delta_runtime::sample::singularity_margins as margins;

/// The most samples `delta trajectory` writes: ten million rows take about
/// 1.5 GB in memory (a state is 19 numbers) and 4 GB of CSV.
pub(crate) const MAX_SAMPLES: usize = 10_000_000;

/// The index of the last whole step of a trajectory of `duration` seconds
/// at `rate` Hz (a sample at `t = k / rate` for `k` in `0..=last`; the
/// samplers add the end itself when it falls between). Refuses a rate that gives fewer
/// than two samples or more than [`MAX_SAMPLES`], before anything is
/// allocated.
pub(crate) fn last_index(duration: f64, rate: f64) -> Result<usize, String> {
    let last = (duration * rate).floor();
    if !(last >= 1.0) {
        return Err(format!(
            "the rate {rate} Hz gives one sample over the trajectory's {duration} s: at least two are needed"
        ));
    }
    if last + 1.0 > MAX_SAMPLES as f64 {
        return Err(format!(
            "the rate {rate} Hz gives {:.0} samples over the trajectory's {duration} s, more than the \
             {MAX_SAMPLES} this command writes: lower the rate",
            last + 1.0
        ));
    }
    Ok(last as usize)
}

/// The mixed state of `cs`, if it is reachable and at least `margin` from
/// the singular poses; the error names `at` (a waypoint, a time).
pub(crate) fn checked(p: &Params, cs: &CartesianState<f64>, margin: f64, at: &str) -> Result<MixedState<f64>, String> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rate_must_give_between_two_samples_and_the_cap() {
        assert_eq!(last_index(2.5, 2000.0), Ok(5000));
        assert_eq!(last_index(12.0, 0.1), Ok(1));
        let few = last_index(12.0, 1e-9).unwrap_err();
        assert!(few.contains("gives one sample") && few.contains("12 s"), "{few}");
        let many = last_index(2.5, 1e9).unwrap_err();
        assert!(many.contains("2500000001 samples") && many.contains("lower the rate"), "{many}");
        // The cap counts samples, the last index plus one.
        assert!(last_index(1.0, MAX_SAMPLES as f64 - 1.0).is_ok());
        assert!(last_index(1.0, MAX_SAMPLES as f64).is_err());
    }
}
