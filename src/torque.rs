//! `delta torque`: motor torques along a trajectory.

use crate::cli::{ImplArg, InputForm, ModelArg, TorqueArgs};
use crate::trajectory_csv::{self, Outcome, Row};
use delta_runtime::{CartesianState, Full, InverseDynamics, JointState, MixedState, Simplified};
use std::process::ExitCode;

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &TorqueArgs) -> Result<ExitCode, String> {
    let params = crate::params_file::load(args.params.as_deref())?;
    let model: Box<dyn InverseDynamics<f64>> = match (args.implementation, args.model) {
        (ImplArg::Runtime, ModelArg::S) => Box::new(Simplified::new(&params).map_err(|e| e.to_string())?),
        (ImplArg::Runtime, ModelArg::F) => Box::new(Full::new(&params).map_err(|e| e.to_string())?),
        (ImplArg::Runtime, ModelArg::Fp) => {
            return Err("--model fp has no hand-derived runtime; use --impl generated".into())
        }
        (ImplArg::Generated, ModelArg::S) => {
            Box::new(delta_generated::Simplified::new(&params).map_err(|e| e.to_string())?)
        }
        (ImplArg::Generated, ModelArg::F) => Box::new(delta_generated::Full::new(&params).map_err(|e| e.to_string())?),
        (ImplArg::Generated, ModelArg::Fp) => {
            Box::new(delta_generated::PaperForm::new(&params).map_err(|e| e.to_string())?)
        }
    };
    let rows = trajectory_csv::read(&args.input, args.input_form)?;
    let outcomes: Vec<Outcome> = rows.iter().map(|r| evaluate(model.as_ref(), args.input_form, r)).collect();
    trajectory_csv::write(&args.output, &outcomes)?;
    let failed = outcomes.iter().filter(|o| o.is_err()).count();
    if failed == 0 {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!("delta: {failed} of {} rows could not be computed (see the status column)", outcomes.len());
        Ok(ExitCode::from(3))
    }
}

fn evaluate(model: &dyn InverseDynamics<f64>, form: InputForm, row: &Row) -> Outcome {
    let v = &row.values;
    let t = |k: usize| [v[k], v[k + 1], v[k + 2]];
    match form {
        InputForm::Mixed => {
            let s = MixedState { x: t(0), xd: t(3), xdd: t(6), th: t(9), thd: t(12), thdd: t(15) };
            model.tau_mixed_ext(&s, row.force)
        }
        InputForm::Joint => model.tau_joint_ext(&JointState { th: t(0), thd: t(3), thdd: t(6) }, row.force),
        InputForm::Cartesian => model.tau_cartesian_ext(&CartesianState { x: t(0), xd: t(3), xdd: t(6) }, row.force),
    }
}
