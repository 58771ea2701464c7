//! `delta compare`: per-joint error statistics between an actual torque and
//! one or more estimates, error = actual - estimate, in the layout of the
//! paper's Tables 3-5.

use crate::cli::{CompareArgs, EstimatesArgs, InputForm, ModelArg};
use crate::io::columns::Columns;
use crate::io::trajectory_csv;
use crate::lab::error_stats::ErrorStats;
use delta_runtime::{Error, InverseDynamics};
use serde_json::Value;
use std::process::ExitCode;

/// Where an estimate comes from.
enum Source {
    /// Three columns of the file.
    Columns([usize; 3]),
    /// A model evaluated on the file's state columns.
    Model(Box<dyn InverseDynamics<f64>>),
}

/// The three columns `PREFIX1..PREFIX3`.
fn prefix_columns(cols: &Columns, prefix: &str, purpose: &str) -> Result<[usize; 3], String> {
    let mut k = [0usize; 3];
    for (j, slot) in k.iter_mut().enumerate() {
        *slot = cols.index(&format!("{prefix}{}", j + 1), purpose)?;
    }
    Ok(k)
}

/// The model's name in the tables.
fn model_name(m: ModelArg) -> &'static str {
    match m {
        ModelArg::S => "M_s",
        ModelArg::F => "M_f",
        ModelArg::Fp => "M_fp",
    }
}

/// One estimate along the file: per row, the estimate, or why there is none.
pub struct Series {
    /// The estimate's name (its prefix, or `M_s`, `M_f`, `M_fp`).
    pub name: String,
    /// Per row: `None` for a blank cell, `Some(Err)` where the model could
    /// not evaluate the state.
    pub rows: Vec<Option<Result<[f64; 3], Error>>>,
}

/// The actual torques and every estimate of a file, as `delta compare` and
/// `delta plot` read them.
pub struct Loaded {
    /// The file's `t` column, when it has one.
    pub t: Option<Vec<Option<f64>>>,
    /// The actual torques per row (`None`: a blank cell).
    pub actual: Vec<Option<[f64; 3]>>,
    /// The estimates, `--estimate` columns first, then `--model`s.
    pub estimates: Vec<Series>,
}

/// The options both commands share.
pub struct Selection<'a> {
    /// The file.
    pub input: &'a std::path::Path,
    /// The actual torques' prefix.
    pub actual: &'a str,
    /// Estimates in the file's columns.
    pub estimate: &'a [String],
    /// Estimates by a model from the file's state columns.
    pub model: &'a [ModelArg],
    /// The parameters for the models.
    pub params: Option<&'a std::path::Path>,
    /// The state columns the models read.
    pub input_form: InputForm,
}

/// Reads the file and evaluates every estimate.
pub fn load(sel: &Selection<'_>) -> Result<Loaded, String> {
    if sel.estimate.is_empty() && sel.model.is_empty() {
        return Err("give at least one --estimate PREFIX or --model s|f|fp".into());
    }
    let params = crate::params_file::load(sel.params)?;
    let cols = Columns::read(sel.input)?;
    if cols.is_empty() {
        return Err(format!("{}: no data rows", sel.input.display()));
    }
    let actual = prefix_columns(&cols, sel.actual, "the actual torque, --actual")?;
    let mut sources: Vec<(String, Source)> = Vec::new();
    for p in sel.estimate {
        sources.push((p.clone(), Source::Columns(prefix_columns(&cols, p, "an estimate, --estimate")?)));
    }
    for &m in sel.model {
        let model = crate::lab::simulation::generated(m.model(), &params)?;
        sources.push((model_name(m).into(), Source::Model(model)));
    }
    // The state columns, read only when a model needs them.
    let state: Vec<usize> = if sel.model.is_empty() {
        Vec::new()
    } else {
        let purpose = format!("the state of --form {}", sel.input_form.form().name());
        trajectory_csv::required_columns(sel.input_form)
            .iter()
            .map(|n| cols.index(n, &purpose))
            .collect::<Result<_, _>>()?
    };
    let force = ["hx", "hy", "hz"].map(|n| cols.index(n, "force").ok());
    let force = match force {
        [Some(a), Some(b), Some(c)] => Some([a, b, c]),
        [None, None, None] => None,
        _ => return Err(format!("{}: the force columns hx,hy,hz come all three or not at all", sel.input.display())),
    };
    let t = match cols.index("t", "time") {
        Ok(k) => Some((0..cols.len()).map(|row| cols.number(row, k)).collect::<Result<Vec<_>, _>>()?),
        Err(_) => None,
    };
    let mut used: Vec<usize> = actual.to_vec();
    used.extend(sources.iter().filter_map(|(_, s)| if let Source::Columns(k) = s { Some(*k) } else { None }).flatten());
    if !sel.model.is_empty() {
        used.extend(state.iter().chain(force.iter().flatten()));
    }
    used.extend(cols.index("t", "time").ok());
    cols.say_used(&used);
    let actual = (0..cols.len()).map(|row| cols.numbers(row, &actual)).collect::<Result<Vec<_>, _>>()?;
    let mut estimates = Vec::new();
    for (name, source) in &sources {
        let mut rows = Vec::with_capacity(cols.len());
        for row in 0..cols.len() {
            rows.push(match source {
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
                    values.map(|v| crate::commands::torque::evaluate(m.as_ref(), sel.input_form, &v, h))
                }
            });
        }
        estimates.push(Series { name: name.clone(), rows });
    }
    Ok(Loaded { t, actual, estimates })
}

/// The statistics of `actual - estimate` over the rows that have both, with
/// the counts of the rows left out (blank cells; per status, the rows the
/// model could not evaluate), reported on stderr. An estimate with no row
/// to compare is an error.
pub fn statistics(loaded: &Loaded) -> Result<Vec<(String, ErrorStats)>, String> {
    let mut out = Vec::new();
    for series in &loaded.estimates {
        let mut errors = Vec::new();
        let (mut blank, mut failed) = (0usize, Vec::<(&'static str, usize)>::new());
        for (a, e) in loaded.actual.iter().zip(&series.rows) {
            match (a, e) {
                (Some(a), Some(Ok(e))) => errors.push([0, 1, 2].map(|i| a[i] - e[i])),
                (Some(_), Some(Err(e))) => {
                    let status = trajectory_csv::status(&Err(*e));
                    match failed.iter_mut().find(|f| f.0 == status) {
                        Some(f) => f.1 += 1,
                        None => failed.push((status, 1)),
                    }
                }
                _ => blank += 1,
            }
        }
        let mut skipped: Vec<String> = failed.iter().map(|(s, n)| format!("{n} {s}")).collect();
        if blank > 0 {
            skipped.push(format!("{blank} with a blank cell"));
        }
        if !skipped.is_empty() {
            eprintln!("delta: {}: rows left out of the statistics: {}", series.name, skipped.join(", "));
        }
        let stats = ErrorStats::of(&errors).ok_or(format!("{}: no row could be compared", series.name))?;
        out.push((series.name.clone(), stats));
    }
    Ok(out)
}

impl EstimatesArgs {
    /// The selection of estimates the arguments make.
    pub fn selection(&self) -> Selection<'_> {
        Selection {
            input: &self.input,
            actual: &self.actual,
            estimate: &self.estimate,
            model: &self.model,
            params: self.robot.params.as_deref(),
            input_form: self.input_form,
        }
    }
}

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &CompareArgs) -> Result<ExitCode, String> {
    let loaded = load(&args.estimates.selection())?;
    let stats = statistics(&loaded)?;
    let stats: Vec<(&str, ErrorStats)> = stats.iter().map(|(n, s)| (n.as_str(), *s)).collect();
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
        print!("{}", table(&args.estimates.actual, &stats));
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
