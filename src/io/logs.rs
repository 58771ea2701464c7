//! Torque logs and state files: the torque file `delta simulate` reads
//! (`t, tau1..3`, and a first joint state when present), and the
//! mixed-form state file that `delta trajectory`, `delta smooth` and `delta
//! simulate` write and `delta torque` reads.

use crate::cli::InputForm;
use crate::io::columns::{check_follows, Columns};
use crate::io::trajectory_csv;
use crate::lab::simulation::Phase;
use delta_runtime::MixedState;
use std::path::Path;

/// The columns of a torque file.
const TORQUE_COLUMNS: [&str; 4] = ["t", "tau1", "tau2", "tau3"];

/// The joint state columns a torque file may also have (a log, or a
/// `delta torque --keep` output): the first row's are the default initial
/// state.
const STATE_COLUMNS: [&str; 6] = ["th1", "th2", "th3", "thd1", "thd2", "thd3"];

/// A torque file as `delta simulate` uses it.
pub struct TorqueLog {
    /// Sample times (s), strictly increasing.
    pub times: Vec<f64>,
    /// The torques at those times (N m).
    pub torques: Vec<[f64; 3]>,
    /// The first row's joint state, when the file has its columns.
    pub first_state: Option<Phase>,
}

/// Reads `t, tau1, tau2, tau3` and, when present, the first row's joint
/// state (other columns are read past, and stderr says which were used): at
/// least two rows, every cell a finite number, `t` strictly increasing.
pub fn read_torques(path: &Path) -> Result<TorqueLog, String> {
    let cols = Columns::read(path)?;
    let file = path.display();
    let mut index = [0usize; 4];
    for (slot, name) in index.iter_mut().zip(TORQUE_COLUMNS) {
        *slot = cols.index(name, "expected t,tau1,tau2,tau3")?;
    }
    let state: Option<Vec<usize>> = STATE_COLUMNS.iter().map(|n| cols.index(n, "").ok()).collect();
    let mut first_state = None;
    let (mut times, mut torques) = (Vec::with_capacity(cols.len()), Vec::with_capacity(cols.len()));
    for row in 0..cols.len() {
        let cell = |k: usize| cols.finite(row, k);
        let t = cell(index[0])?;
        check_follows(&file, cols.line(row), t, times.last().copied())?;
        if let (Some(ks), true) = (&state, times.is_empty()) {
            let v = ks.iter().map(|&k| cell(k)).collect::<Result<Vec<f64>, String>>()?;
            first_state = Some(Phase { th: [v[0], v[1], v[2]], thd: [v[3], v[4], v[5]] });
        }
        times.push(t);
        torques.push([cell(index[1])?, cell(index[2])?, cell(index[3])?]);
    }
    if times.len() < 2 {
        return Err(format!("{file}: {} data rows; a simulation needs at least two", times.len()));
    }
    let mut used: Vec<usize> = index.to_vec();
    used.extend(state.iter().flatten());
    cols.say_used(&used);
    Ok(TorqueLog { times, torques, first_state })
}

/// Writes `t` and the mixed-form columns, the layout `delta torque` reads.
pub(crate) fn write_states(path: &Path, rows: &[(f64, MixedState<f64>)]) -> Result<(), String> {
    let rows: Vec<(f64, MixedState<f64>, Vec<String>)> = rows.iter().map(|(t, m)| (*t, *m, Vec::new())).collect();
    write_states_with(path, &rows, &[])
}

/// The columns [`write_states_with`] writes before its extra ones.
pub(crate) fn state_columns() -> Vec<&'static str> {
    let mut header = vec!["t"];
    header.extend(trajectory_csv::required_columns(InputForm::Mixed));
    header
}

/// Writes `t`, the mixed-form columns, then the `extra` columns (cells as
/// given, one list per row).
pub(crate) fn write_states_with(
    path: &Path,
    rows: &[(f64, MixedState<f64>, Vec<String>)],
    extra: &[String],
) -> Result<(), String> {
    let file = path.display();
    let err = |e: csv::Error| format!("{file}: cannot write: {e}");
    let mut header: Vec<String> = state_columns().into_iter().map(String::from).collect();
    header.extend(extra.iter().cloned());
    crate::io::columns::check_unique(&file, &header)?;
    let mut w = csv::Writer::from_path(path).map_err(err)?;
    w.write_record(&header).map_err(err)?;
    for (t, m, cells) in rows {
        let values = [m.x, m.xd, m.xdd, m.th, m.thd, m.thdd].concat();
        let mut record: Vec<String> = std::iter::once(*t).chain(values).map(crate::io::numbers::cell).collect();
        record.extend(cells.iter().cloned());
        w.write_record(&record).map_err(err)?;
    }
    w.flush().map_err(|e| format!("{file}: cannot write: {e}"))
}
