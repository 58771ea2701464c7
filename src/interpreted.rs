//! The generated graphs evaluated by the interpreter, behind the runtime's
//! [`InverseDynamics`] trait, with the runtime's input checks and tolerances,
//! so that invalid states are reported exactly as the runtime reports them.

use delta_codegen::graph::{Graph, Id};
use delta_codegen::models::{build, evaluate_outputs, Model, INPUTS};
use delta_codegen::optimize::Options;
use delta_runtime::geometry::{consistency_tol, singular_tol};
use delta_runtime::kinematics::{cartesian_to_mixed, joint_to_mixed};
use delta_runtime::real::all_finite;
use delta_runtime::{CartesianState, Error, InverseDynamics, JointState, MixedState, Params};

/// A model's graph (as derived, or optimised) with a parameter set.
pub struct Interpreted {
    params: Params,
    values: [f64; 15],
    without_force: (Graph, Vec<Id>),
    with_force: (Graph, Vec<Id>),
}

/// Which graph of a model to evaluate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// As derived (hash-consed, locally folded).
    Derived,
    /// After the optimiser: what the emitters write.
    Optimized,
}

fn graph_of(model: Model, with_force: bool, stage: Stage) -> Result<(Graph, Vec<Id>), String> {
    let m = build(model, with_force);
    match stage {
        Stage::Derived => Ok((m.graph.clone(), m.outputs().iter().map(|o| o.1).collect())),
        Stage::Optimized => {
            let o = m.optimize(&Options::default()).map_err(|e| format!("{model}: {e}"))?;
            Ok((o.graph, o.outputs.iter().map(|o| o.1).collect()))
        }
    }
}

/// The parameter values in `delta_codegen::models::PARAMS` order.
pub fn param_values(p: &Params) -> [f64; 15] {
    p.fields().map(|(_, v)| v)
}

impl Interpreted {
    /// The optimised graphs of `model` for `params` (validated).
    pub fn new(model: Model, params: &Params) -> Result<Self, String> {
        Self::at_stage(model, params, Stage::Optimized)
    }

    /// The graphs of `model` at `stage`, for `params` (validated).
    pub fn at_stage(model: Model, params: &Params, stage: Stage) -> Result<Self, String> {
        params.validate().map_err(|e| Error::from(e).to_string())?;
        Ok(Interpreted {
            params: *params,
            values: param_values(params),
            without_force: graph_of(model, false, stage)?,
            with_force: graph_of(model, true, stage)?,
        })
    }

    /// Evaluates a consistent mixed state; `check` adds the consistency test
    /// of the mixed entry point.
    fn eval(&self, s: &MixedState<f64>, h: Option<[f64; 3]>, check: bool) -> Result<[f64; 3], Error> {
        let mut inputs = [0.0; 21];
        let parts = [s.x, s.xd, s.xdd, s.th, s.thd, s.thdd, h.unwrap_or([0.0; 3])];
        for (k, part) in parts.iter().enumerate() {
            inputs[3 * k..3 * k + 3].copy_from_slice(part);
        }
        debug_assert_eq!(INPUTS[18], "hx");
        let (graph, outputs) = if h.is_some() { &self.with_force } else { &self.without_force };
        let ev = evaluate_outputs(graph, outputs, &inputs, &self.values);
        let l2 = self.params.l2;
        if check {
            let tol = consistency_tol::<f64>() * l2 * l2;
            for (i, f) in ev.residuals.iter().enumerate() {
                if !(f.abs() <= tol) {
                    return Err(Error::Inconsistent { arm: i as u8 + 1 });
                }
            }
        }
        // det Phi_x = det D (the constraints are halved), as the runtime bounds it.
        if !(ev.det_phi_x.abs() > singular_tol::<f64>() * l2 * l2 * l2) {
            return Err(Error::Singular);
        }
        Ok(ev.tau)
    }
}

fn force_ok(h: &Option<[f64; 3]>) -> Result<(), Error> {
    match h {
        Some(h) if !all_finite(h) => Err(Error::InvalidInput),
        _ => Ok(()),
    }
}

impl InverseDynamics<f64> for Interpreted {
    fn tau_mixed_ext(&self, s: &MixedState<f64>, h: Option<[f64; 3]>) -> Result<[f64; 3], Error> {
        force_ok(&h)?;
        if !s.is_finite() {
            return Err(Error::InvalidInput);
        }
        self.eval(s, h, true)
    }

    fn tau_joint_ext(&self, s: &JointState<f64>, h: Option<[f64; 3]>) -> Result<[f64; 3], Error> {
        force_ok(&h)?;
        self.eval(&joint_to_mixed(&self.params, s)?, h, false)
    }

    fn tau_cartesian_ext(&self, s: &CartesianState<f64>, h: Option<[f64; 3]>) -> Result<[f64; 3], Error> {
        force_ok(&h)?;
        self.eval(&cartesian_to_mixed(&self.params, s)?, h, false)
    }
}
