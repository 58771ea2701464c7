//! The on-target self-test that the C and Structured Text backends write
//! (`delta_<m>_selftest`): its cases (computed by
//! `pipeline::Optimized::selftest`), and the layout of its calls, which
//! arrays each is given, which results it compares and with what bound.
//! Each backend only spells it.

pub use super::program::{RobotTest, SelfCase, SelfTest};

use super::program::{EntryProgram, Float};
use crate::signature::{Signature, Status};

/// The tolerance of a self-test comparison in the double build, relative to
/// the largest magnitude of the compared group (at least 1).
pub const TOL_F64: f64 = 1e-12;
/// The same in the float build.
pub const TOL_F32: f64 = 1e-4;

/// The bound of a comparison within `group` (the results of one array):
/// `tol` relative to the group's largest magnitude, absolute below 1.
pub fn selftest_bound(tol: f64, group: &[f64]) -> f64 {
    tol * group.iter().fold(1.0f64, |m, v| m.max(v.abs()))
}

/// One call of the self-test, ready to be spelled.
pub(crate) struct Call<'a> {
    /// The entry point's interface.
    pub sig: &'a Signature,
    /// The case.
    pub case: &'a SelfCase,
    /// Each input group's name and values.
    pub inputs: Vec<(&'static str, Vec<f64>)>,
    /// Whether the other half of the state is asked for.
    pub with_state: bool,
    /// The primary results compared: index, expected value, bound.
    pub results: Vec<(usize, f64, f64)>,
    /// The state results compared: group, index, expected value, bound.
    pub state: Vec<(&'static str, usize, f64, f64)>,
}

/// The tolerance of the build.
pub(crate) fn tolerance(float: Float) -> f64 {
    match float {
        Float::F64 => TOL_F64,
        Float::F32 => TOL_F32,
    }
}

/// The calls of one robot of a model's self-test (`entries` the model's
/// entry points), in order, with the bounds of a `float` build.
pub(crate) fn calls<'a>(
    entries: &'a [EntryProgram],
    test: &'a RobotTest,
    float: Float,
) -> Result<Vec<Call<'a>>, String> {
    let tol = tolerance(float);
    test.cases
        .iter()
        .map(|case| {
            let entry = entries.iter().find(|e| e.signature.name == case.entry);
            let sig = &entry.ok_or(format!("the self-test calls {}, which is not emitted", case.entry))?.signature;
            let mut values = case.inputs.iter();
            let inputs =
                sig.groups().map(|g| (g.name, values.by_ref().take(g.slots.len()).copied().collect())).collect();
            let bound = selftest_bound;
            let results = case.primary.iter().enumerate().map(|(i, &v)| (i, v, bound(tol, &case.primary))).collect();
            let mut state = Vec::new();
            let mut rest = case.state.iter();
            for g in sig.state_groups() {
                let group: Vec<f64> = rest.by_ref().take(g.slots.len()).copied().collect();
                state.extend(group.iter().enumerate().map(|(i, &v)| (g.name, i, v, bound(tol, &group))));
            }
            let with_state = case.status == Status::Ok && !sig.state_groups().is_empty();
            Ok(Call { sig, case, inputs, with_state, results, state })
        })
        .collect()
}

/// The sentence of the emitted documentation that says what the self-test does.
pub(crate) fn describe(test: &SelfTest, float: Float, folded: bool) -> String {
    let robot = if folded {
        "the folded parameters"
    } else {
        "the parameters it was generated with and with a synthetic robot whose every parameter is non-zero and distinct"
    };
    format!(
        "On-target self-test: calls the entry points on {} states embedded by the generator, with {robot}, and \
         returns the number of results further than {:e} times the largest magnitude of their group (at least 1) \
         from what the generator computed for them, a wrong status counting as one (a call that must fail must \
         leave its results as they were). 0: this build computes what the generator validated. Call it once after porting to a new target or compiler.",
        test.cases(),
        tolerance(float)
    )
}
