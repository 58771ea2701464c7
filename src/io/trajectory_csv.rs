//! Trajectory files: named columns in (through the one reader,
//! [`Columns`]), torques and a status per row out.

use crate::io::columns::Columns;
use clap::ValueEnum;
use std::path::Path;

/// The columns of the input file, or the entry point's form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum InputForm {
    /// x..zdd and th1..thdd3 (the paper's form).
    Mixed,
    /// th1..thdd3 only.
    Joint,
    /// x..zdd only.
    Cartesian,
}

impl InputForm {
    /// The generator's form.
    pub fn form(self) -> delta_codegen::signature::Form {
        use delta_codegen::signature::Form;
        match self {
            InputForm::Mixed => Form::Mixed,
            InputForm::Joint => Form::Joint,
            InputForm::Cartesian => Form::Cartesian,
        }
    }
}

const CARTESIAN: [&str; 9] = ["x", "y", "z", "xd", "yd", "zd", "xdd", "ydd", "zdd"];
const JOINT: [&str; 9] = ["th1", "th2", "th3", "thd1", "thd2", "thd3", "thdd1", "thdd2", "thdd3"];
/// Optional external force on the platform (N).
const FORCE: [&str; 3] = ["hx", "hy", "hz"];
/// The optional time stamp (s): read past by `delta torque`, required by
/// the commands that integrate in time.
const TIME: [&str; 1] = ["t"];

/// The required column names of an input form, in order.
pub fn required_columns(form: InputForm) -> Vec<&'static str> {
    match form {
        InputForm::Mixed => CARTESIAN.iter().chain(JOINT.iter()).copied().collect(),
        InputForm::Joint => JOINT.to_vec(),
        InputForm::Cartesian => CARTESIAN.to_vec(),
    }
}

/// One input row: the required values in [`required_columns`] order, the
/// optional force, and the line it came from.
#[derive(Debug, Clone)]
pub struct Row {
    pub values: Vec<f64>,
    pub force: Option<[f64; 3]>,
    /// The time stamp, when the file has a `t` column.
    pub t: Option<f64>,
}

/// The rows of a file, and which of its columns they were read from.
#[derive(Debug, Clone)]
pub struct Table {
    /// One per data line.
    pub rows: Vec<Row>,
    /// The columns read, in the file's order.
    pub used: Vec<String>,
    /// The columns read past (measured torques, a previous run's results,
    /// anything else the file carries).
    pub past: Vec<String>,
}

/// Reads every row of `path`, and says on stderr which columns it used.
/// Errors (exit code 2) name the file, the line and the column.
pub fn read(path: &Path, form: InputForm) -> Result<Vec<Row>, String> {
    let text = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let table = parse(&path.display().to_string(), &text, form)?;
    crate::io::columns::say_used(&path.display(), &table.used, &table.past);
    Ok(table.rows)
}

/// Reads every row of `text`, the contents of the file called `file`. Every
/// error names the file and the line (and the column where there is one).
/// Columns other than the form's, the force and the time are read past.
pub fn parse(file: &str, text: &[u8], form: InputForm) -> Result<Table, String> {
    let cols = Columns::parse(file, text)?;
    let header = cols.header();
    let required = required_columns(form);
    let (mut used, mut past) = (Vec::new(), Vec::new());
    for h in header {
        let known = required.contains(&h.as_str()) || FORCE.contains(&h.as_str()) || TIME.contains(&h.as_str());
        if known { &mut used } else { &mut past }.push(h.clone());
    }
    let find = |name: &str| header.iter().position(|h| h == name);
    let mut index = Vec::with_capacity(required.len());
    for name in &required {
        index.push(find(name).ok_or_else(|| format!("{file}: line 1: missing column '{name}'"))?);
    }
    let time_index = find(TIME[0]);
    let force_index: Vec<Option<usize>> = FORCE.iter().map(|n| find(n)).collect();
    let force_index = match force_index.iter().filter(|i| i.is_some()).count() {
        0 => None,
        3 => Some(force_index.iter().flatten().copied().collect::<Vec<_>>()),
        _ => return Err(format!("{file}: line 1: the force columns hx,hy,hz come all three or not at all")),
    };
    let mut rows = Vec::with_capacity(cols.len());
    for row in 0..cols.len() {
        let cell = |k: usize| cols.value(row, k);
        let values = index.iter().map(|&k| cell(k)).collect::<Result<Vec<_>, _>>()?;
        let force = match &force_index {
            Some(ix) => Some([cell(ix[0])?, cell(ix[1])?, cell(ix[2])?]),
            None => None,
        };
        let t = time_index.map(cell).transpose()?;
        rows.push(Row { values, force, t });
    }
    Ok(Table { rows, used, past })
}

/// The outcome of one row.
pub type Outcome = Result<[f64; 3], delta_runtime::Error>;

/// The status word of an outcome.
pub fn status(outcome: &Outcome) -> &'static str {
    use delta_runtime::Error;
    match outcome {
        Ok(_) => "ok",
        Err(Error::Unreachable { .. }) => "unreachable",
        Err(Error::Singular) => "singular",
        Err(Error::Inconsistent { .. }) => "inconsistent",
        Err(Error::InvalidInput | Error::Params(_)) => "invalid-input",
    }
}

/// Input columns carried into the output, before the torques: a header and
/// one row of cells per outcome.
pub type Carried = (Vec<String>, Vec<Vec<String>>);

/// The columns `write` adds for the torque prefix `prefix`:
/// `PREFIX1,PREFIX2,PREFIX3` and the status, `status` for the default
/// prefix `tau` and `PREFIX_status` for any other, so that a second model's
/// results can sit beside the first's.
pub fn result_columns(prefix: &str) -> [String; 4] {
    let status = if prefix == "tau" { "status".to_string() } else { format!("{prefix}_status") };
    [format!("{prefix}1"), format!("{prefix}2"), format!("{prefix}3"), status]
}

/// Writes the [`result_columns`] of `prefix`, one line per outcome, torques
/// empty when not ok, after the `carried` input columns (if any), which
/// must not share a name with them.
pub fn write(path: &Path, outcomes: &[Outcome], carried: Option<&Carried>, prefix: &str) -> Result<(), String> {
    let file = path.display();
    let mut header: Vec<String> = carried.map(|c| c.0.clone()).unwrap_or_default();
    header.extend(result_columns(prefix));
    crate::io::columns::check_unique(&file, &header)?;
    let mut w = csv::Writer::from_path(path).map_err(|e| format!("{file}: cannot write: {e}"))?;
    let err = |e: csv::Error| format!("{file}: cannot write: {e}");
    w.write_record(&header).map_err(err)?;
    for (k, o) in outcomes.iter().enumerate() {
        let tau = match o {
            Ok(t) => t.map(crate::io::numbers::cell),
            Err(_) => [String::new(), String::new(), String::new()],
        };
        let mut cells: Vec<String> = carried.map(|c| c.1[k].clone()).unwrap_or_default();
        cells.extend(tau);
        cells.push(status(o).into());
        w.write_record(&cells).map_err(err)?;
    }
    w.flush().map_err(|e| format!("{file}: cannot write: {e}"))
}
