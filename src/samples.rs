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
