//! `delta torque`: motor torques along a trajectory.

use crate::cli::{ImplArg, InputForm, ModelArg, Projection, TorqueArgs};
use crate::trajectory_csv::{self, Outcome, Row};
use delta_runtime::geometry::consistency_tol;
use delta_runtime::kinematics::constraint_residuals;
use delta_runtime::{CartesianState, Error, Full, InverseDynamics, JointState, MixedState, Params, Simplified};
use std::process::ExitCode;

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &TorqueArgs) -> Result<ExitCode, String> {
    let inputs = [(Some(args.input.as_path()), "--input"), (args.params.as_deref(), "--params")];
    crate::outputs::check_not_an_input(&args.out, &inputs)?;
    if args.prefix.is_empty() || args.prefix.contains([',', '"', '\n']) {
        return Err(format!("--prefix must be a column name, not '{}'", args.prefix));
    }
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
    let mixed = args.input_form == InputForm::Mixed;
    if !mixed && (args.project.is_some() || args.consistency_tol.is_some()) {
        return Err("--project and --consistency-tol apply to mixed input (--form mixed)".into());
    }
    let tol = args.consistency_tol.unwrap_or_else(consistency_tol::<f64>);
    if !(tol.is_finite() && tol > 0.0) {
        return Err(format!("--consistency-tol must be a positive number, not {tol}"));
    }
    let rows = trajectory_csv::read(&args.input, args.input_form)?;
    let checks = args.plausibility.checks();
    let angles = match args.input_form {
        InputForm::Mixed => Some(9),
        InputForm::Joint => Some(0),
        InputForm::Cartesian => None,
    };
    if let Some(k) = angles {
        for (n, r) in rows.iter().enumerate() {
            // Line n + 2: the header is line 1.
            checks.angles(&format_args!("{}: line {}", args.input.display(), n + 2), &r.values[k..k + 3])?;
        }
    }
    let mut outcomes: Vec<Outcome> = Vec::with_capacity(rows.len());
    let mut reported = 0;
    for (n, r) in rows.iter().enumerate() {
        let outcome = if mixed {
            evaluate_mixed(model.as_ref(), &params, r, args.project, tol)
        } else {
            evaluate(model.as_ref(), args.input_form, &r.values, r.force)
        };
        // Say which arm is off and by how much for the first few rows.
        if let Err(Error::Inconsistent { arm, residual: f }) = outcome {
            if reported < 5 {
                let rel = f / (params.l2 * params.l2);
                eprintln!(
                    "delta: row {}: inconsistent: arm {arm} violates |x - j'| = l2 by {f:e} m^2 ({rel:e} of l2^2; \
                     accepted: {tol:e}); see --consistency-tol and --project",
                    n + 1
                );
                reported += 1;
            }
        }
        outcomes.push(outcome);
    }
    let carried = carried_columns(args, &rows)?;
    trajectory_csv::write(&args.out, &outcomes, carried.as_ref(), &args.prefix)?;
    let failed = outcomes.iter().filter(|o| o.is_err()).count();
    if failed == 0 {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!("delta: {failed} of {} rows could not be computed (see the status column)", outcomes.len());
        Ok(ExitCode::from(3))
    }
}

/// The mixed state of the 18 values of a mixed row, in column order.
fn mixed_state(v: &[f64]) -> MixedState<f64> {
    let t = |k: usize| [v[k], v[k + 1], v[k + 2]];
    MixedState { x: t(0), xd: t(3), xdd: t(6), th: t(9), thd: t(12), thdd: t(15) }
}

/// A mixed row: projected when asked; otherwise checked against `tol`, and
/// evaluated in the mixed form, or from its joint half when it is within
/// `tol` but beyond the models' own tolerance.
fn evaluate_mixed(
    model: &dyn InverseDynamics<f64>,
    p: &Params,
    row: &Row,
    project: Option<Projection>,
    tol: f64,
) -> Outcome {
    let s = mixed_state(&row.values);
    match project {
        Some(Projection::Joint) => return model.tau_joint_ext(&s.joint(), row.force),
        Some(Projection::Cartesian) => return model.tau_cartesian_ext(&s.cartesian(), row.force),
        None => {}
    }
    // Beyond the input bound the residuals could overflow and call the row
    // inconsistent: it is refused as the models refuse it.
    if !s.is_bounded() {
        return Err(Error::InvalidInput);
    }
    let scale = p.l2 * p.l2;
    let residuals = constraint_residuals(p, s.x, s.th);
    if let Some(arm) = residuals.iter().position(|f| !(f.abs() <= tol * scale)) {
        return Err(Error::Inconsistent { arm: arm as u8 + 1, residual: residuals[arm] });
    }
    if residuals.iter().all(|f| f.abs() <= consistency_tol::<f64>() * scale) {
        model.tau_mixed_ext(&s, row.force)
    } else {
        model.tau_joint_ext(&s.joint(), row.force)
    }
}

/// The torques of `model` for the state columns `v` of `form` (in
/// [`trajectory_csv::required_columns`] order) and the force `h`.
pub(crate) fn evaluate(model: &dyn InverseDynamics<f64>, form: InputForm, v: &[f64], h: Option<[f64; 3]>) -> Outcome {
    let t = |k: usize| [v[k], v[k + 1], v[k + 2]];
    match form {
        InputForm::Mixed => model.tau_mixed_ext(&mixed_state(v), h),
        InputForm::Joint => model.tau_joint_ext(&JointState { th: t(0), thd: t(3), thdd: t(6) }, h),
        InputForm::Cartesian => model.tau_cartesian_ext(&CartesianState { x: t(0), xd: t(3), xdd: t(6) }, h),
    }
}

/// The input columns the output carries: all of them with `--keep` (read
/// again as text, so that they are copied as written), else `t` when the
/// input has it.
fn carried_columns(args: &TorqueArgs, rows: &[Row]) -> Result<Option<trajectory_csv::Carried>, String> {
    if args.keep {
        let cols = crate::columns::Columns::read(&args.input)?;
        let header = cols.header().to_vec();
        // Measured torques, or an earlier run's, under the names this run
        // writes: keeping both would name a column twice.
        let ours = trajectory_csv::result_columns(&args.prefix);
        if let Some(name) = header.iter().find(|h| ours.contains(h)) {
            return Err(format!(
                "{}: line 1: the input has a column '{name}' already (measured torques, or an earlier run's): \
                 --prefix names the columns this run writes, e.g. --prefix {}_{}",
                args.input.display(),
                args.prefix,
                args.model.name()
            ));
        }
        let cells = (0..cols.len()).map(|r| cols.cells(r).to_vec()).collect();
        return Ok(Some((header, cells)));
    }
    if rows.iter().all(|r| r.t.is_none()) {
        return Ok(None);
    }
    let t = rows.iter().map(|r| vec![r.t.map_or(String::new(), |t| t.to_string())]).collect();
    Ok(Some((vec!["t".into()], t)))
}
