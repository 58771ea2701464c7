//! The generator's graphs, evaluated by the pipeline's interpreter, behind
//! the runtime's [`InverseDynamics`] trait with the runtime's input checks
//! and tolerances, so that a test can hold any stage (as derived, or after
//! the optimiser) to the same oracles as the runtime and the emitted code.

// `!(a <= tol)` is deliberate: a NaN fails the check instead of passing it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use delta_codegen::optimize::Options;
use delta_codegen::pipeline::{self, Derived, Optimized, PipelineError};
use delta_codegen::Model;
use delta_runtime::geometry::{consistency_tol, singular_tol};
use delta_runtime::kinematics::{cartesian_to_mixed, joint_to_mixed};
use delta_runtime::real::all_finite;
use delta_runtime::{CartesianState, Error, InverseDynamics, JointState, MixedState, Params};
use std::sync::Arc;

/// Which stage of a model to evaluate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// As derived (hash-consed, locally folded).
    Derived,
    /// After the optimiser: what the emitters write.
    Optimized,
}

enum Graphs {
    Derived(Arc<Derived>),
    Optimized(Arc<Optimized>),
}

impl Graphs {
    /// The named outputs of `entry`.
    fn evaluate(&self, entry: &str, inputs: &[f64], params: &[f64]) -> Result<Vec<(String, f64)>, PipelineError> {
        let (values, sig) = match self {
            Graphs::Derived(d) => (d.evaluate(entry, inputs, params)?, d.signatures().find(|s| s.name == entry)),
            Graphs::Optimized(o) => (o.evaluate(entry, inputs, params)?, o.signatures().find(|s| s.name == entry)),
        };
        let sig = sig.ok_or_else(|| PipelineError::Evaluate(format!("no entry point {entry}")))?;
        Ok(sig.outputs.iter().map(|o| o.id.to_string()).zip(values).collect())
    }
}

/// A model's graphs at one stage, with a parameter set.
pub struct Interpreted {
    params: Params,
    values: Vec<f64>,
    graphs: Graphs,
}

impl Interpreted {
    /// The optimised graphs of `model` for `params` (validated).
    pub fn new(model: Model, params: &Params) -> Result<Self, String> {
        Self::at_stage(model, params, Stage::Optimized)
    }

    /// The graphs of `model` at `stage`, for `params` (validated).
    pub fn at_stage(model: Model, params: &Params, stage: Stage) -> Result<Self, String> {
        params.validate().map_err(|e| Error::from(e).to_string())?;
        let graphs = match stage {
            Stage::Derived => Graphs::Derived(pipeline::derived(model).map_err(|e| e.to_string())?),
            Stage::Optimized => {
                Graphs::Optimized(pipeline::optimized(model, &Options::default()).map_err(|e| e.to_string())?)
            }
        };
        Ok(Interpreted { params: *params, values: params.fields().map(|(_, v)| v).to_vec(), graphs })
    }

    /// Evaluates a mixed state; `check` adds the consistency test of the
    /// mixed entry point. Outputs: `tau1..3, det_phi_x, F1..3`.
    fn eval(&self, s: &MixedState<f64>, h: Option<[f64; 3]>, check: bool) -> Result<[f64; 3], Error> {
        let mut inputs: Vec<f64> = [s.x, s.xd, s.xdd, s.th, s.thd, s.thdd].concat();
        let entry = match h {
            Some(h) => {
                inputs.extend(h);
                "tau_mixed_ext"
            }
            None => "tau_mixed",
        };
        let v = self.graphs.evaluate(entry, &inputs, &self.values).map_err(|_| Error::InvalidInput)?;
        let get = |name: &str| v.iter().find(|(n, _)| n == name).map_or(f64::NAN, |o| o.1);
        let l2 = self.params.l2;
        if check {
            let tol = consistency_tol::<f64>() * l2 * l2;
            for i in 0..3 {
                let f = get(&format!("F{}", i + 1));
                if !(f.abs() <= tol) {
                    return Err(Error::Inconsistent { arm: i as u8 + 1, residual: f });
                }
            }
        }
        // det Phi_x = det D (the constraints are halved), as the runtime bounds it.
        if !(get("det_phi_x").abs() > singular_tol::<f64>() * l2 * l2 * l2) {
            return Err(Error::Singular);
        }
        Ok([get("tau1"), get("tau2"), get("tau3")])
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
