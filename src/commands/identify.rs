//! `delta identify`: base parameters and joint friction from recorded
//! torques, by weighted least squares on the generated regressor, and a
//! parameter file that reproduces them.
//!
//! 1. Each row of the log gives `Y_b(state) theta = tau_measured - tau_fixed`,
//!    where `tau_fixed` is what does not depend on the unknowns (friction
//!    terms not fitted, at their nominal values, and the external force).
//! 2. Ordinary least squares, then every joint's rows weighted by the
//!    inverse standard deviation of that joint's residual, solved again (the
//!    usual one iteration). Standard deviations come from
//!    `s^2 (A^T A)^-1` of the weighted problem.
//! 3. The excitation is checked before any fit: a base parameter whose
//!    column is zero on the log, or a weighted, column-normalised regressor
//!    with condition number above [`COND_LIMIT`], is refused with the
//!    combination it cannot see.
//! 4. The physical parameters: the nominal ones, changed as little as the
//!    identified base parameters require (see [`physical`]).

use crate::cli::{IdentifyArgs, InputForm};
use crate::io::columns::Columns;
use crate::io::trajectory_csv::required_columns;
use crate::lab::base_params::{free_columns, BaseParams};
use crate::lab::error_stats::ErrorStats;
use crate::lab::refit::{physical, Bounds, Physical};
use crate::lab::simulation::Dynamics;
use delta_codegen::emit::checks::INPUT_BOUND;
use delta_runtime::kinematics::{cartesian_to_mixed, joint_to_mixed};
use delta_runtime::regressor::{standard_values, COLUMNS};
use delta_runtime::{CartesianState, JointState, MixedState, Params};
use nalgebra::{DMatrix, DVector};
use serde_json::{json, Value};
use std::process::ExitCode;

/// Largest accepted condition number of the weighted regressor with unit
/// columns: above it, some combination of base parameters is too weakly
/// excited to be identified.
pub const COND_LIMIT: f64 = 1e4;

/// One row of the log: the state, the measured torques and the torques that
/// do not depend on the unknowns.
struct Sample {
    state: MixedState<f64>,
    measured: [f64; 3],
    force: Option<[f64; 3]>,
    /// The line of the log it was read from, for the messages.
    line: usize,
}

/// What the fit found.
pub struct Fit {
    /// The base parameters.
    pub base: BaseParams,
    /// Their identified values.
    pub theta: Vec<f64>,
    /// Their standard deviations.
    pub std: Vec<f64>,
    /// Their nominal values.
    pub nominal: Vec<f64>,
    /// Condition number of the column-normalised regressor (weighted when
    /// `weighted`).
    pub cond: f64,
    /// The per-joint residual standard deviations of the unweighted fit.
    pub sigma: [f64; 3],
    /// Whether the rows were weighted by the reciprocals of `sigma`: not
    /// when one of them is zero (a noise-free log, which the unweighted fit
    /// reproduces exactly).
    pub weighted: bool,
}

/// Runs the command.
pub fn run(args: &IdentifyArgs) -> Result<ExitCode, String> {
    let inputs = [
        (Some(args.input.as_path()), "--input"),
        (Some(args.params.as_path()), "--params"),
        (args.bounds.as_deref(), "--bounds"),
    ];
    crate::io::outputs::check_not_an_input(&args.out, &inputs)?;
    let nominal = crate::params_file::load(Some(&args.params))?;
    let model = crate::lab::simulation::generated(args.model.model(), &nominal)?;
    let samples = read_log(args, &nominal)?;
    let base = BaseParams::derive(model.as_ref(), &nominal, &free_columns(args.friction))?;
    let fit = fit(model.as_ref(), &nominal, &base, &samples, &args.input.display().to_string())?;
    let bounds = match &args.bounds {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
            Bounds::parse(&path.display().to_string(), &text, &nominal)?
        }
        None => Bounds::default(),
    };
    let Physical { params: identified, mut warnings, at_floor } = physical(&nominal, &base, &fit.theta, &bounds)?;
    let why = nonphysical(&fit, &base, &at_floor);
    if !why.is_empty() {
        let cause = if looks_flipped(&fit) {
            "most base parameters that must be positive came out negative: are the measured torques' signs flipped? \
             (docs/model.md: a positive tau_i turns th_i, the angle below the horizontal, downwards; the D3-1200 \
             at rest needs -4.40 N m on each joint)"
        } else {
            "the log may not excite them, or the model may not fit this robot"
        };
        let listed = why.iter().take(4).cloned().collect::<Vec<_>>().join("; ");
        let more = if why.len() > 4 { format!(" (and {} more)", why.len() - 4) } else { String::new() };
        if !args.allow_nonphysical {
            return Err(format!(
                "the fit is not physical, so {} is not written: {listed}{more}; {cause}; --allow-nonphysical writes it anyway",
                args.out.display()
            ));
        }
        warnings.insert(
            0,
            format!("written although the fit is not physical (--allow-nonphysical): {listed}{more}; {cause}"),
        );
    }
    // Before and after, both through the regressor (the same arithmetic as
    // the generated torques, to rounding).
    let errors = |p: &Params| -> Result<Vec<[f64; 3]>, String> {
        let phi = standard_values(p);
        samples
            .iter()
            .map(|s| {
                let tau = predict(model.as_ref(), s, &phi)?;
                Ok([0, 1, 2].map(|i| s.measured[i] - tau[i]))
            })
            .collect()
    };
    let before = ErrorStats::of(&errors(&nominal)?).ok_or("the log has no rows")?;
    let after = ErrorStats::of(&errors(&identified)?).ok_or("the log has no rows")?;
    let text = crate::params_file::to_toml(&identified);
    crate::params_file::parse(&args.out.display().to_string(), &text)?;
    let header = format!(
        "# Identified by delta identify --model {} from {} ({} rows), nominal {}.\n",
        args.model.name(),
        args.input.display(),
        samples.len(),
        args.params.display()
    );
    std::fs::write(&args.out, header + &text).map_err(|e| format!("{}: cannot write: {e}", args.out.display()))?;
    if args.json {
        let out = report_json(&fit, &before, &after, &warnings, &identified);
        println!("{}", serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?);
    } else {
        print!("{}", report_text(args, &fit, &before, &after, &warnings));
    }
    for w in &warnings {
        eprintln!("delta: warning: {w}");
    }
    Ok(ExitCode::SUCCESS)
}

/// The rows of the log as states and measured torques; every error names
/// the file and line.
fn read_log(args: &IdentifyArgs, p: &Params) -> Result<Vec<Sample>, String> {
    let cols = Columns::read(&args.input)?;
    let file = args.input.display().to_string();
    let state_ix: Vec<usize> =
        required_columns(args.input_form).iter().map(|n| cols.index(n, "the state")).collect::<Result<_, _>>()?;
    let measured_ix: [usize; 3] = {
        let names = [1, 2, 3].map(|i| format!("{}{i}", args.actual));
        let ix: Vec<usize> = names.iter().map(|n| cols.index(n, "the measured torque")).collect::<Result<_, _>>()?;
        [ix[0], ix[1], ix[2]]
    };
    let force_ix: Vec<usize> = ["hx", "hy", "hz"].iter().filter_map(|n| cols.index(n, "").ok()).collect();
    if !(force_ix.is_empty() || force_ix.len() == 3) {
        return Err(format!("{file}: line 1: the force columns hx,hy,hz come all three or not at all"));
    }
    cols.say_used(&[&state_ix[..], &measured_ix[..], &force_ix[..]].concat());
    let checks = args.plausibility.checks(p);
    let mut samples = Vec::with_capacity(cols.len());
    for row in 0..cols.len() {
        let line = cols.line(row);
        let values: Vec<f64> = state_ix
            .iter()
            .map(|&k| cols.number(row, k)?.ok_or_else(|| format!("{file}: line {line}: an empty state cell")))
            .collect::<Result<_, String>>()?;
        let measured = cols
            .numbers(row, &measured_ix)?
            .ok_or_else(|| format!("{file}: line {line}: an empty measured torque ({}1..3)", args.actual))?;
        let force = match force_ix.as_slice() {
            [a, b, c] => Some(cols.numbers(row, &[*a, *b, *c])?.ok_or(format!("{file}: line {line}: empty force"))?),
            _ => None,
        };
        // The state goes through the model's own input checks; the torques
        // and forces only into the fit, where one value of 1e300 would turn
        // the normal matrix into infinities and the error into a
        // misleading "singular".
        let bounded = |names: [String; 3], v: &[f64; 3], unit: &str| -> Result<(), String> {
            match v.iter().position(|x| !(x.abs() <= INPUT_BOUND)) {
                Some(i) => Err(format!(
                    "{file}: line {line}: {} is {:e}, beyond {INPUT_BOUND:e} {unit} (the bound of every input)",
                    names[i], v[i]
                )),
                None => Ok(()),
            }
        };
        bounded([1, 2, 3].map(|i| format!("{}{i}", args.actual)), &measured, "N m")?;
        if let Some(h) = &force {
            bounded(["hx", "hy", "hz"].map(String::from), h, "N")?;
        }
        let t = |k: usize| [values[k], values[k + 1], values[k + 2]];
        match args.input_form {
            InputForm::Mixed => checks.angles(&format_args!("{file}: line {line}"), &t(9))?,
            InputForm::Joint => checks.angles(&format_args!("{file}: line {line}"), &t(0))?,
            InputForm::Cartesian => {}
        }
        let state = match args.input_form {
            InputForm::Mixed => MixedState { x: t(0), xd: t(3), xdd: t(6), th: t(9), thd: t(12), thdd: t(15) },
            InputForm::Joint => joint_to_mixed(p, &JointState { th: t(0), thd: t(3), thdd: t(6) })
                .map_err(|e| format!("{file}: line {line}: {e}"))?,
            InputForm::Cartesian => cartesian_to_mixed(p, &CartesianState { x: t(0), xd: t(3), xdd: t(6) })
                .map_err(|e| format!("{file}: line {line}: {e}"))?,
        };
        samples.push(Sample { state, measured, force, line });
    }
    // A motor that carries its arm needs torque somewhere along a log: a
    // column of zeros is a sensor or a column mix-up, which the fit would
    // turn into a massless robot.
    if let Some(i) = (0..3).find(|&i| !samples.is_empty() && samples.iter().all(|s| s.measured[i] == 0.0)) {
        return Err(format!(
            "{file}: {}{} is zero in every row: no robot that carries its arms runs without torque; check --actual",
            args.actual,
            i + 1
        ));
    }
    Ok(samples)
}

/// The torques of the standard parameters `phi` at `s` (with its force).
fn predict(model: &dyn Dynamics, s: &Sample, phi: &[f64; COLUMNS]) -> Result<[f64; 3], String> {
    let y = model.regressor_mixed(&s.state).map_err(|e| e.to_string())?;
    let mut tau = delta_runtime::regressor::predict(&y, phi);
    if let Some(h) = s.force {
        let f = force_torques(model, &s.state, h)?;
        tau = [0, 1, 2].map(|i| tau[i] + f[i]);
    }
    Ok(tau)
}

/// The torques the external force `h` adds at `s`: they depend on the
/// geometry only, so the difference of two inverse-dynamics calls.
fn force_torques(model: &dyn Dynamics, s: &MixedState<f64>, h: [f64; 3]) -> Result<[f64; 3], String> {
    let with = model.tau_mixed_ext(s, Some(h)).map_err(|e| e.to_string())?;
    let without = model.tau_mixed(s).map_err(|e| e.to_string())?;
    Ok([0, 1, 2].map(|i| with[i] - without[i]))
}

/// The weighted least-squares fit of the base parameters to the log.
fn fit(
    model: &dyn Dynamics,
    nominal: &Params,
    base: &BaseParams,
    samples: &[Sample],
    file: &str,
) -> Result<Fit, String> {
    let b = base.len();
    let needed = 2 * b.max(1);
    if samples.len() < needed {
        return Err(format!(
            "{file}: {} rows are too few to identify {b} base parameters (at least {needed} rows)",
            samples.len()
        ));
    }
    let phi_nominal = standard_values(nominal);
    // The fixed standard parameters keep their nominal values.
    let mut phi_fixed = [0.0; COLUMNS];
    for &c in &base.fixed {
        phi_fixed[c] = phi_nominal[c];
    }
    let n = samples.len();
    let mut a = DMatrix::<f64>::zeros(3 * n, b);
    let mut rhs = DVector::<f64>::zeros(3 * n);
    for (r, s) in samples.iter().enumerate() {
        let y = model.regressor_mixed(&s.state).map_err(|e| format!("{file}: line {}: {e}", s.line))?;
        let yb = base.reduce(&y);
        let mut fixed = delta_runtime::regressor::predict(&y, &phi_fixed);
        if let Some(h) = s.force {
            let f = force_torques(model, &s.state, h)?;
            fixed = [0, 1, 2].map(|i| fixed[i] + f[i]);
        }
        for i in 0..3 {
            for (j, v) in yb[i].iter().enumerate() {
                a[(3 * r + i, j)] = *v;
            }
            rhs[3 * r + i] = s.measured[i] - fixed[i];
        }
    }
    check_excitation(base, &a, file)?;
    let ols = solve(&a, &rhs)?;
    let sigma = joint_sigma(&a, &rhs, &ols, b);
    if sigma.iter().any(|s| !(*s > 0.0)) {
        // A noise-free log: unweighted is exact, keep it.
        return finish(base, &a, &rhs, ols, sigma, false, &phi_nominal);
    }
    let weight = |k: usize| 1.0 / sigma[k % 3];
    let aw = DMatrix::from_fn(3 * n, b, |r, c| a[(r, c)] * weight(r));
    let rw = DVector::from_fn(3 * n, |r, _| rhs[r] * weight(r));
    let wls = solve(&aw, &rw)?;
    finish(base, &aw, &rw, wls, sigma, true, &phi_nominal)
}

/// The fit's statistics from the (weighted) problem `a theta = rhs`.
fn finish(
    base: &BaseParams,
    a: &DMatrix<f64>,
    rhs: &DVector<f64>,
    theta: DVector<f64>,
    sigma: [f64; 3],
    weighted: bool,
    phi_nominal: &[f64; COLUMNS],
) -> Result<Fit, String> {
    let (m, b) = (a.nrows(), a.ncols());
    let residual = rhs - a * &theta;
    let s2 = residual.norm_squared() / (m - b) as f64;
    let normal = a.transpose() * a;
    let inv = normal.try_inverse().ok_or("the regressor's normal matrix is singular")?;
    let std: Vec<f64> = (0..b).map(|j| (s2 * inv[(j, j)]).max(0.0).sqrt()).collect();
    Ok(Fit {
        base: base.clone(),
        theta: theta.iter().copied().collect(),
        std,
        nominal: base.values(phi_nominal),
        cond: normalized_cond(a),
        sigma,
        weighted,
    })
}

/// Least squares by SVD.
fn solve(a: &DMatrix<f64>, rhs: &DVector<f64>) -> Result<DVector<f64>, String> {
    a.clone().svd(true, true).solve(rhs, 0.0).map_err(|e| format!("least squares: {e}"))
}

/// The residual standard deviation of each joint's rows.
fn joint_sigma(a: &DMatrix<f64>, rhs: &DVector<f64>, theta: &DVector<f64>, b: usize) -> [f64; 3] {
    let r = rhs - a * theta;
    let rows = r.len() / 3;
    [0, 1, 2].map(|i| {
        let ss: f64 = (0..rows).map(|k| r[3 * k + i].powi(2)).sum();
        // Each joint carries its share of the fitted parameters' degrees of freedom.
        (ss / (rows as f64 - b as f64 / 3.0)).sqrt()
    })
}

/// The condition number of `a` with every column scaled to unit norm.
fn normalized_cond(a: &DMatrix<f64>) -> f64 {
    let mut u = a.clone();
    for mut c in u.column_iter_mut() {
        let n = c.norm();
        if n > 0.0 {
            c /= n;
        }
    }
    let sv = u.singular_values();
    let (hi, lo) = (sv.max(), sv.min());
    if lo > 0.0 {
        hi / lo
    } else {
        f64::INFINITY
    }
}

/// Refuses a log that leaves a base parameter, or a combination of them,
/// unexcited, naming it.
fn check_excitation(base: &BaseParams, a: &DMatrix<f64>, file: &str) -> Result<(), String> {
    let norms: Vec<f64> = a.column_iter().map(|c| c.norm()).collect();
    let largest = norms.iter().copied().fold(0.0, f64::max);
    let dead: Vec<String> = (0..base.len())
        .filter(|&j| !(norms[j] > 1e-9 * largest))
        .map(|j| format!("theta{} = {}", j + 1, base.formula(j)))
        .collect();
    if !dead.is_empty() {
        return Err(format!(
            "{file}: the log does not excite {} (its regressor column is zero): record a trajectory that moves \
             every joint both ways, with varying speed and acceleration (delta trajectory --preset excitation)",
            dead.join("; ")
        ));
    }
    let cond = normalized_cond(a);
    if !(cond <= COND_LIMIT) {
        let mut u = a.clone();
        for (mut c, n) in u.column_iter_mut().zip(&norms) {
            c /= *n;
        }
        let svd = u.svd(false, true);
        let vt = svd.v_t.ok_or("SVD failed")?;
        let k = svd.singular_values.imin();
        let v = vt.row(k);
        let mut parts: Vec<(f64, usize)> = v.iter().enumerate().map(|(j, x)| (x.abs(), j)).collect();
        parts.sort_by(|x, y| y.0.total_cmp(&x.0));
        let named: Vec<String> = parts
            .iter()
            .take_while(|(w, _)| *w >= 0.2)
            .map(|(_, j)| format!("theta{} = {}", j + 1, base.formula(*j)))
            .collect();
        return Err(format!(
            "{file}: the log excites the base parameters too weakly to identify them (condition number {cond:.3e}, \
             limit {COND_LIMIT:e}); the least excited combination involves {}",
            named.join("; ")
        ));
    }
    Ok(())
}

/// Why a fit is not physical, for the refusal: base parameters that are
/// positive for the nominal robot and came out zero or negative, and the
/// parameters held at their floor. Empty when it is physical.
fn nonphysical(fit: &Fit, base: &BaseParams, at_floor: &[(&str, f64)]) -> Vec<String> {
    let mut why: Vec<String> = (0..fit.theta.len())
        .filter(|&j| fit.nominal[j] > 0.0 && fit.theta[j] <= 0.0)
        .map(|j| {
            format!("theta{} = {} is {:.6e} (nominal {:.6e})", j + 1, base.formula(j), fit.theta[j], fit.nominal[j])
        })
        .collect();
    why.extend(at_floor.iter().map(|(n, v)| format!("{n} is held at its floor {v:e}")));
    why
}

/// Whether the measured torques look sign-flipped: most of the base
/// parameters that are positive for the nominal robot came out negative.
fn looks_flipped(fit: &Fit) -> bool {
    let positive: Vec<usize> = (0..fit.theta.len()).filter(|&j| fit.nominal[j] > 0.0).collect();
    let negative = positive.iter().filter(|&&j| fit.theta[j] < 0.0).count();
    !positive.is_empty() && 2 * negative > positive.len()
}

/// `std / |value|`: zero for a value known exactly (`std` zero, the value
/// zero included), infinite for a value of exactly zero with a spread
/// (printed as `inf`, and as `null` in the JSON), never NaN.
fn relative(std: f64, value: f64) -> f64 {
    if std == 0.0 {
        // Known exactly, zero included.
        0.0
    } else if value == 0.0 {
        f64::INFINITY
    } else {
        std / value.abs()
    }
}

fn report_text(args: &IdentifyArgs, fit: &Fit, before: &ErrorStats, after: &ErrorStats, warnings: &[String]) -> String {
    let mut s = format!(
        "{} base parameters of {} from {} rows; condition number {:.3e} ({}unit columns; limit {COND_LIMIT:e})\n",
        fit.base.len(),
        args.model.model(),
        before.rows,
        fit.cond,
        if fit.weighted { "weighted, " } else { "" }
    );
    let [s1, s2, s3] = fit.sigma;
    s += &if fit.weighted {
        format!("joint weights: residual std {s1:.4e} {s2:.4e} {s3:.4e} N m\n")
    } else {
        format!("unweighted: residual std {s1:.4e} {s2:.4e} {s3:.4e} N m (a joint's torques are fitted exactly)\n")
    };
    s += &format!("{:<8} {:>13} {:>11} {:>9} {:>13}  formula\n", "", "identified", "std", "rel std", "nominal");
    for j in 0..fit.base.len() {
        let rel = 100.0 * relative(fit.std[j], fit.theta[j]);
        s += &format!(
            "theta{:<3} {:>13.6e} {:>11.3e} {:>8.2}% {:>13.6e}  {}\n",
            j + 1,
            fit.theta[j],
            fit.std[j],
            rel,
            fit.nominal[j],
            fit.base.formula(j)
        );
    }
    s += &format!("\ntorque error, measured - model, nominal parameters:\n{}", before.table("N m"));
    s += &format!("\ntorque error, measured - model, identified parameters:\n{}", after.table("N m"));
    s += &format!("\nwrote {}\n", args.out.display());
    if !warnings.is_empty() {
        s += &format!("{} warning(s), on standard error\n", warnings.len());
    }
    s
}

fn report_json(fit: &Fit, before: &ErrorStats, after: &ErrorStats, warnings: &[String], p: &Params) -> Value {
    let base: Vec<Value> = (0..fit.base.len())
        .map(|j| {
            json!({
                "formula": fit.base.formula(j),
                "value": fit.theta[j],
                "std": fit.std[j],
                "rel_std": Some(relative(fit.std[j], fit.theta[j])).filter(|r| r.is_finite()),
                "nominal": fit.nominal[j],
            })
        })
        .collect();
    let params: serde_json::Map<String, Value> = p.fields().iter().map(|(k, v)| (k.to_string(), json!(v))).collect();
    json!({
        "base": base,
        "cond": fit.cond,
        "sigma": fit.sigma,
        "weighted": fit.weighted,
        "before": before.json(),
        "after": after.json(),
        "params": params,
        "warnings": warnings,
    })
}
