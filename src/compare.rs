//! `delta compare`: per-joint error statistics between an actual torque and
//! one or more estimates, error = actual - estimate, in the layout of the
//! paper's Tables 3-5.

use crate::cli::{CompareArgs, InputForm, ModelArg};
use crate::columns::Columns;
use crate::error_stats::ErrorStats;
use crate::trajectory_csv;
use delta_runtime::{CartesianState, Error, InverseDynamics, JointState, MixedState};
use serde_json::Value;
use std::process::ExitCode;

/// Where an estimate comes from.
enum Source {
    /// Three columns of the file.
    Columns([usize; 3]),
    /// A model evaluated on the file's state columns.
    Model(Box<dyn InverseDynamics<f64>>),
}

/// One estimate's outcome over the file.
struct Outcome {
    name: String,
    stats: Option<ErrorStats>,
    /// Rows left out: a blank actual or estimate cell, and per status the
    /// rows the model could not evaluate.
    blank: usize,
    failed: Vec<(&'static str, usize)>,
}

/// The three columns `PREFIX1..PREFIX3`.
fn prefix_columns(cols: &Columns, prefix: &str, purpose: &str) -> Result<[usize; 3], String> {
    Ok([cols.index(&format!("{prefix}1"), purpose)?, cols.index(&format!("{prefix}2"), purpose)?, {
        cols.index(&format!("{prefix}3"), purpose)?
    }])
}

/// The model's name in the tables.
fn model_name(m: ModelArg) -> &'static str {
    match m {
        ModelArg::S => "M_s",
        ModelArg::F => "M_f",
        ModelArg::Fp => "M_fp",
    }
}

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &CompareArgs) -> Result<ExitCode, String> {
    if args.estimate.is_empty() && args.model.is_empty() {
        return Err("give at least one --estimate PREFIX or --model s|f|fp".into());
    }
    let params = crate::params_file::load(args.params.as_deref())?;
    let cols = Columns::read(&args.input)?;
    if cols.is_empty() {
        return Err(format!("{}: no data rows", args.input.display()));
    }
    let actual = prefix_columns(&cols, &args.actual, "the actual torque, --actual")?;
    let mut sources: Vec<(String, Source)> = Vec::new();
    for p in &args.estimate {
        sources.push((p.clone(), Source::Columns(prefix_columns(&cols, p, "an estimate, --estimate")?)));
    }
    for &m in &args.model {
        let model = crate::simulation::generated(m, &params)?;
        sources.push((model_name(m).into(), Source::Model(model)));
    }
    // The state columns, read only when a model needs them.
    let state: Vec<usize> = if args.model.is_empty() {
        Vec::new()
    } else {
        let purpose = format!("the state of --input-form {}", args.input_form.form().name());
        trajectory_csv::required_columns(args.input_form)
            .iter()
            .map(|n| cols.index(n, &purpose))
            .collect::<Result<_, _>>()?
    };
    let force = ["hx", "hy", "hz"].map(|n| cols.index(n, "force").ok());
    let force = match force {
        [Some(a), Some(b), Some(c)] => Some([a, b, c]),
        [None, None, None] => None,
        _ => return Err(format!("{}: the force columns hx,hy,hz come all three or not at all", args.input.display())),
    };
    let mut outcomes = Vec::new();
    for (name, source) in &sources {
        let mut errors = Vec::new();
        let (mut blank, mut failed) = (0usize, Vec::<(&'static str, usize)>::new());
        for row in 0..cols.len() {
            let Some(a) = cols.numbers(row, &actual)? else {
                blank += 1;
                continue;
            };
            let estimate = match source {
                Source::Columns(k) => cols.numbers(row, k)?.map(Ok),
                Source::Model(m) => {
                    let h = match force {
                        Some(k) => cols.numbers(row, &k)?,
                        None => None,
                    };
                    let mut values = Vec::with_capacity(state.len());
                    for &k in &state {
                        values.push(cols.number(row, k)?);
                    }
                    let values: Option<Vec<f64>> = values.into_iter().collect();
                    values.map(|v| evaluate(m.as_ref(), args.input_form, &v, h))
                }
            };
            match estimate {
                None => blank += 1,
                Some(Ok(e)) => errors.push([0, 1, 2].map(|i| a[i] - e[i])),
                Some(Err(e)) => {
                    let status = trajectory_csv::status(&Err(e));
                    match failed.iter_mut().find(|f| f.0 == status) {
                        Some(f) => f.1 += 1,
                        None => failed.push((status, 1)),
                    }
                }
            }
        }
        outcomes.push(Outcome { name: name.clone(), stats: ErrorStats::of(&errors), blank, failed });
    }
    for o in &outcomes {
        let mut skipped: Vec<String> = o.failed.iter().map(|(s, n)| format!("{n} {s}")).collect();
        if o.blank > 0 {
            skipped.push(format!("{} with a blank cell", o.blank));
        }
        if !skipped.is_empty() {
            eprintln!("delta: {}: rows left out of the statistics: {}", o.name, skipped.join(", "));
        }
        if o.stats.is_none() {
            return Err(format!("{}: no row could be compared", o.name));
        }
    }
    let stats: Vec<(&str, ErrorStats)> = outcomes.iter().filter_map(|o| Some((o.name.as_str(), o.stats?))).collect();
    if args.json {
        let v = match &stats[..] {
            [(_, s)] => s.json(),
            several => Value::Array(
                several
                    .iter()
                    .map(|(name, s)| {
                        let mut j = s.json();
                        j["estimate"] = (*name).into();
                        j
                    })
                    .collect(),
            ),
        };
        println!("{v}");
    } else {
        print!("{}", table(&args.actual, &stats));
    }
    Ok(ExitCode::SUCCESS)
}

/// The paper's layout: one row per estimate, the mean and standard
/// deviation of the error per joint (N m).
fn table(actual: &str, stats: &[(&str, ErrorStats)]) -> String {
    let mut s = format!("error = {actual} - estimate (N m)\n");
    s += &format!("{:<12}", "estimate");
    for j in 1..=3 {
        s += &format!(" {:>11} {:>11}", format!("mean {j}"), format!("std {j}"));
    }
    s += &format!(" {:>7}\n", "rows");
    for (name, st) in stats {
        s += &format!("{name:<12}");
        for j in 0..3 {
            s += &format!(" {:>11.4} {:>11.4}", st.mean[j], st.std[j]);
        }
        s += &format!(" {:>7}\n", st.rows);
    }
    s
}

/// The torques of `model` for one row's state columns.
fn evaluate(
    model: &dyn InverseDynamics<f64>,
    form: InputForm,
    v: &[f64],
    h: Option<[f64; 3]>,
) -> Result<[f64; 3], Error> {
    let t = |k: usize| [v[k], v[k + 1], v[k + 2]];
    match form {
        InputForm::Mixed => {
            let s = MixedState { x: t(0), xd: t(3), xdd: t(6), th: t(9), thd: t(12), thdd: t(15) };
            model.tau_mixed_ext(&s, h)
        }
        InputForm::Joint => model.tau_joint_ext(&JointState { th: t(0), thd: t(3), thdd: t(6) }, h),
        InputForm::Cartesian => model.tau_cartesian_ext(&CartesianState { x: t(0), xd: t(3), xdd: t(6) }, h),
    }
}
