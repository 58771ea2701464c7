//! The cases of the on-target self-test (`delta_<m>_selftest` in C and
//! Structured Text): a few states for the robot the code is generated for,
//! and what the validated graphs give for them, statuses included.
//!
//! The expected values come from the optimised graph of each entry point,
//! the program translation validation held to the derived one; the emitted
//! code is an elaboration of that same graph. A port that reproduces them
//! computes what the generator validated.

use super::validation::{param, state, Rng, Robot};
use super::{Optimized, PipelineError};
use crate::elaborate::selftest::{RobotTest, SelfCase};
use crate::signature::{Form, Kind, OutputId, OutputKind, Signature, Status, Test, GROUPS, PARAMS};
use delta_runtime::params::Param;
use delta_runtime::Params;

/// The status the emitted code returns for outputs `v` of `sig` (all of
/// them, in signature order) from finite inputs: the first guard that fails
/// names it, as in the emitted guard chain.
fn status_of(sig: &Signature, v: &[f64]) -> Result<Status, String> {
    let value =
        |id: OutputId| sig.outputs.iter().position(|o| o.id == id).map(|i| v[i]).ok_or(format!("no output {id}"));
    for g in &sig.guards {
        let x = value(g.output)?;
        let tol = match &g.tolerance {
            Some(t) => t.factor.value(f64::EPSILON) * value(t.scale)?,
            None => 0.0,
        };
        let pass = match g.test {
            Test::AbsAtMost => x.abs() <= tol,
            Test::AbsAbove => x.abs() > tol,
            Test::Above => x > tol,
            Test::AtLeast => x >= -tol,
            Test::Finite => x.is_finite(),
        };
        if !pass {
            return Ok(g.status);
        }
    }
    Ok(Status::Ok)
}

/// The self-test's synthetic robot in [`PARAMS`] order: every parameter
/// non-zero and distinct (each arm's friction its own, the masses unequal),
/// so that a flipped Coulomb sign, a wrong viscous or rotor term or two
/// arms swapped change its torques.
pub const SYNTHETIC: Robot = Params {
    r_f: 0.23,
    r_e: 0.07,
    l1: 0.34,
    l2: 0.83,
    a1: 0.15,
    a2: 0.37,
    m0: 1.13,
    m1: 1.61,
    m2: 0.47,
    i1: 0.043,
    i2: 0.029,
    i3: 0.0031,
    kr: 5.3,
    m_p: 0.71,
    g: 9.79,
    fv1: 0.11,
    fv2: 0.17,
    fv3: 0.23,
    fc1: 0.31,
    fc2: 0.29,
    fc3: 0.37,
}
.values();

impl Optimized {
    /// The self-test of this model for the robot `params` ([`PARAMS`]
    /// order): for every entry point a consistent state well inside the
    /// workspace (with the other half of the state asked for, and an
    /// external force or motor torques where it takes them), and a pose far
    /// below the base for the Cartesian entry point, which must be
    /// unreachable.
    pub fn selftest(&self, what: &'static str, params: &[f64]) -> Result<RobotTest, PipelineError> {
        let fail = |m: String| PipelineError::Elaborate(self.model, format!("self-test: {m}"));
        let robot: Robot =
            params.try_into().map_err(|_| fail(format!("{} parameters, not {}", params.len(), PARAMS.len())))?;
        let mut rng = Rng(0x5e1f_7e57);
        let mut cases = Vec::new();
        for e in &self.entries {
            let sig = &e.signature;
            let case = |values: &[(&str, f64)], what| -> Result<SelfCase, PipelineError> {
                let inputs: Vec<f64> = sig
                    .inputs()
                    .map(|n| values.iter().find(|(m, _)| *m == n).map(|v| v.1).ok_or(format!("no value for {n}")))
                    .collect::<Result<_, _>>()
                    .map_err(fail)?;
                let v = self.evaluate(&sig.name, &inputs, params)?;
                let status = status_of(sig, &v).map_err(fail)?;
                let pick = |kind| -> Vec<f64> {
                    sig.outputs.iter().zip(&v).filter(|(o, _)| o.kind == kind).map(|(_, &x)| x).collect()
                };
                let ok = status == Status::Ok;
                // A call that fails must leave its results as they were: zero.
                let (primary, state) = if ok {
                    (pick(OutputKind::Primary), pick(OutputKind::State))
                } else {
                    (vec![0.0; sig.outputs_of(OutputKind::Primary).count()], vec![])
                };
                Ok(SelfCase { entry: sig.name.clone(), what, inputs, status, primary, state })
            };
            // A state at least 0.3 l2 from the singular poses: far enough
            // that the float build agrees within its tolerance.
            let mut found = None;
            for _ in 0..1000 {
                let Some(s) = state(&robot, &mut rng, 0.3) else { continue };
                let h = [0; 3].map(|_| rng.next(-20.0, 20.0));
                let tau = [0; 3].map(|_| rng.next(-20.0, 20.0));
                let values: Vec<(&str, f64)> = GROUPS
                    .iter()
                    .zip(s.iter().chain([&h, &tau]))
                    .flat_map(|(g, v)| g.slots.into_iter().zip(*v))
                    .collect();
                let c = case(&values, "a consistent state")?;
                if c.status == Status::Ok && c.primary.iter().chain(&c.state).all(|x| x.is_finite()) {
                    found = Some(c);
                    break;
                }
            }
            cases.push(found.ok_or_else(|| {
                fail(format!(
                    "{}: no state at least 0.3 l2 from a singular pose was found in 1000 draws for this robot \
                     (generate without the self-test: --no-selftest, Builder::selftest(false))",
                    sig.name
                ))
            })?);
            if sig.form == Form::Cartesian && sig.kind == Kind::Inverse && sig.extra.is_empty() {
                let depth = 10.0 * (param(&robot, Param::L1) + param(&robot, Param::L2) + param(&robot, Param::Rf));
                let values: Vec<(&str, f64)> = GROUPS[0..3]
                    .iter()
                    .flat_map(|g| g.slots.into_iter().zip(if g.name == "x" { [0.0, 0.0, -depth] } else { [0.0; 3] }))
                    .collect();
                let c = case(&values, "a pose far below the base")?;
                if c.status != Status::Unreachable {
                    return Err(fail(format!("{}: a pose far below the base gives {:?}", sig.name, c.status)));
                }
                cases.push(c);
            }
        }
        Ok(RobotTest { what, params: params.to_vec(), cases })
    }
}
