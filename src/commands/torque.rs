//! `delta torque`: motor torques along a trajectory.

use crate::cli::{ImplArg, InputForm, ModelArg, Projection, TorqueArgs};
use crate::io::trajectory_csv::{self, Outcome, Row};
use delta_runtime::geometry::consistency_tol;
use delta_runtime::kinematics::{arm_poses, constraint_residuals};
use delta_runtime::vec3::V3;
use delta_runtime::{CartesianState, Error, Full, InverseDynamics, JointState, MixedState, Params, Simplified};
use std::process::ExitCode;

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &TorqueArgs) -> Result<ExitCode, String> {
    let inputs = [(Some(args.input.as_path()), "--input"), (args.robot.params.as_deref(), "--params")];
    crate::io::outputs::check_not_an_input(&args.out, &inputs)?;
    if args.prefix.is_empty() || args.prefix.contains([',', '"', '\n']) {
        return Err(format!("--prefix must be a column name, not '{}'", args.prefix));
    }
    let params = args.robot.load()?;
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
    if !mixed && (args.project.is_some() || args.consistency_tol.is_some() || args.rate_tol.is_some()) {
        return Err("--project, --consistency-tol and --rate-tol apply to mixed input (--form mixed)".into());
    }
    let tol = args.consistency_tol.unwrap_or_else(consistency_tol::<f64>);
    if !(tol.is_finite() && tol > 0.0) {
        return Err(format!("--consistency-tol must be a positive number, not {tol}"));
    }
    let rows = trajectory_csv::read(&args.input, args.input_form)?;
    let checks = args.plausibility.checks(&params);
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
    let rate_tol = args.rate_tol.unwrap_or(RATE_TOL);
    if !(rate_tol.is_finite() && rate_tol > 0.0) {
        return Err(format!("--rate-tol must be a positive number, not {rate_tol}"));
    }
    let tols = Tolerances { position: tol, rate: rate_tol };
    let mut outcomes: Vec<Outcome> = Vec::with_capacity(rows.len());
    let mut reported = 0;
    for (n, r) in rows.iter().enumerate() {
        let (outcome, why) = if mixed {
            evaluate_mixed(model.as_ref(), &params, r, args.project, &tols)
        } else {
            (evaluate(model.as_ref(), args.input_form, &r.values, r.force), None)
        };
        // Say which arm is off and by how much for the first few rows.
        if let Some(why) = why.filter(|_| reported < 5) {
            eprintln!("delta: row {}: inconsistent: {why}", n + 1);
            reported += 1;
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

/// The default `--rate-tol`: a mixed row's rates may disagree with its
/// velocities and accelerations through the rate maps by this much,
/// relative to the terms of the constraint they break (the files the
/// commands write agree to rounding, some 1e-15).
pub const RATE_TOL: f64 = 1e-6;

/// How far a mixed row may be from consistent.
pub struct Tolerances {
    /// Of the position constraints, relative to `l2^2` (`--consistency-tol`).
    pub position: f64,
    /// Of the velocity and acceleration constraints, relative (`--rate-tol`).
    pub rate: f64,
}

/// A mixed row: projected when asked; otherwise checked against `tols` (its
/// positions, then its rates), and evaluated in the mixed form, or from its
/// joint half when it is within the position tolerance but beyond the
/// models' own. An inconsistent row comes with what is wrong with it.
fn evaluate_mixed(
    model: &dyn InverseDynamics<f64>,
    p: &Params,
    row: &Row,
    project: Option<Projection>,
    tols: &Tolerances,
) -> (Outcome, Option<String>) {
    let s = mixed_state(&row.values);
    match project {
        Some(Projection::Joint) => return (model.tau_joint_ext(&s.joint(), row.force), None),
        Some(Projection::Cartesian) => return (model.tau_cartesian_ext(&s.cartesian(), row.force), None),
        None => {}
    }
    // Beyond the input bound the residuals could overflow and call the row
    // inconsistent: it is refused as the models refuse it.
    if !s.is_bounded() {
        return (Err(Error::InvalidInput), None);
    }
    let scale = p.l2 * p.l2;
    let residuals = constraint_residuals(p, s.x, s.th);
    if let Some(arm) = residuals.iter().position(|f| !(f.abs() <= tols.position * scale)) {
        let f = residuals[arm];
        let why = format!(
            "arm {} violates |x - j'| = l2 by {f:e} m^2 ({:e} of l2^2; accepted: {:e}); see --consistency-tol and \
             --project",
            arm + 1,
            f / scale,
            tols.position
        );
        return (Err(Error::Inconsistent { arm: arm as u8 + 1, residual: f }), Some(why));
    }
    if let Some((arm, what, rel)) = rate_mismatch(p, &s, tols.rate) {
        let why = format!(
            "arm {arm}: {what} disagrees with the row's other half through the rate map by {rel:e} (relative; \
             accepted: {:e}); see --rate-tol and --project",
            tols.rate
        );
        return (Err(Error::Inconsistent { arm: arm as u8, residual: rel }), Some(why));
    }
    let outcome = if residuals.iter().all(|f| f.abs() <= consistency_tol::<f64>() * scale) {
        model.tau_mixed_ext(&s, row.force)
    } else {
        model.tau_joint_ext(&s.joint(), row.force)
    };
    (outcome, None)
}

/// The first arm whose joint rate or acceleration disagrees with the
/// platform's velocity and acceleration through the constraints' time
/// derivatives (docs/model.md section 1: `d.xd = l1 (d.w) thd` and its
/// derivative), by more than `tol` relative to the size of the terms:
/// `(arm, "thd2" or "thdd2", relative residual)`. The models read only one
/// half of a mixed row's rates, so a row whose halves disagree would get
/// torques for a motion it does not describe.
fn rate_mismatch(p: &Params, s: &MixedState<f64>, tol: f64) -> Option<(usize, String, f64)> {
    let (xd, xdd) = (V3::from_array(s.xd), V3::from_array(s.xdd));
    for (i, a) in arm_poses(p, s.x, s.th).iter().enumerate() {
        let (thd, thdd) = (s.thd[i], s.thdd[i]);
        let k = p.l1 * a.d_dot_w();
        let size = a.d.norm2().sqrt();
        let velocity = a.d.dot(xd) - k * thd;
        let velocity_scale = size * (xd.norm2().sqrt() + p.l1 * thd.abs());
        let dd = xd - a.w.scale(p.l1 * thd);
        let bend = p.l1 * thd * thd * a.d.dot(a.wp);
        let acceleration = a.d.dot(xdd) + dd.norm2() - bend - k * thdd;
        let acceleration_scale = size * (xdd.norm2().sqrt() + p.l1 * thdd.abs()) + dd.norm2() + bend.abs();
        for (what, r, scale) in [("thd", velocity, velocity_scale), ("thdd", acceleration, acceleration_scale)] {
            let rel = if scale > 0.0 { r.abs() / scale } else { 0.0 };
            if !(rel <= tol) {
                return Some((i + 1, format!("{what}{}", i + 1), rel));
            }
        }
    }
    None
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
        let cols = crate::io::columns::Columns::read(&args.input)?;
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
    let t = rows.iter().map(|r| vec![r.t.map_or(String::new(), crate::io::numbers::cell)]).collect();
    Ok(Some((vec!["t".into()], t)))
}
