//! The one CSV reader: a file read as named columns, from which every
//! command picks the columns it needs (trajectory files, torque logs, the
//! columns `compare`, `plot`, `smooth` and `identify` read) and reads past
//! the rest. Every error names the file, the line and the column.

use std::path::Path;

/// Checks that the time `t` on `line` of `file` follows `last` (the previous
/// row's), strictly: the time-series commands all need it.
pub fn check_follows(file: &dyn std::fmt::Display, line: usize, t: f64, last: Option<f64>) -> Result<(), String> {
    match last {
        Some(last) if !(t > last) => {
            Err(format!("{file}: line {line}: t = {t} does not follow {last}: times must increase strictly"))
        }
        _ => Ok(()),
    }
}

/// Says on stderr, in one line, which columns of `file` a command used and
/// which it read past: a misspelt optional column (`fx` for `hx`) is then
/// seen, not silently ignored.
pub fn say_used(file: &dyn std::fmt::Display, used: &[String], past: &[String]) {
    let mut line = format!("delta: {file}: used {}", used.join(","));
    if !past.is_empty() {
        line += &format!("; read past {}", past.join(","));
    }
    eprintln!("{line}");
}

/// [`say_used`] for the columns at `used` of `header`, in the header's
/// order, the others read past.
pub fn say_used_of(file: &dyn std::fmt::Display, header: &[String], used: &[usize]) {
    let names = |keep: bool| -> Vec<String> {
        header.iter().enumerate().filter(|(k, _)| used.contains(k) == keep).map(|(_, h)| h.clone()).collect()
    };
    say_used(file, &names(true), &names(false));
}

/// That a header about to be written names no column twice (every reader
/// refuses such a file): `Err` names the file and the column.
pub fn check_unique(file: &dyn std::fmt::Display, header: &[String]) -> Result<(), String> {
    match header.iter().enumerate().find(|(k, h)| header[..*k].contains(h)) {
        Some((_, h)) => Err(format!("{file}: not written: the header would name column '{h}' twice")),
        None => Ok(()),
    }
}

/// A CSV file: its header and its records, cells trimmed.
#[derive(Clone, Debug)]
pub struct Columns {
    file: String,
    header: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

impl Columns {
    /// Reads `path`: a header without duplicate names, then records with as
    /// many fields as the header.
    pub fn read(path: &Path) -> Result<Columns, String> {
        let file = path.display().to_string();
        let text = std::fs::read(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
        Columns::parse(&file, &text)
    }

    /// Reads `text`, the contents of the file called `file`.
    pub fn parse(file: &str, text: &[u8]) -> Result<Columns, String> {
        let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text);
        let header: Vec<String> =
            reader.headers().map_err(|e| format!("{file}: line 1: {e}"))?.iter().map(str::to_owned).collect();
        if header.iter().all(String::is_empty) {
            return Err(format!("{file}: line 1: the file is empty (no header line)"));
        }
        for (k, h) in header.iter().enumerate() {
            if header[..k].contains(h) {
                return Err(format!("{file}: line 1, column {}: column '{h}' appears twice", k + 1));
            }
        }
        let mut rows: Vec<(usize, Vec<String>)> = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| match e.position() {
                Some(p) => format!("{file}: line {}: {e}", p.line()),
                None => format!("{file}: after line {}: {e}", rows.last().map_or(1, |r| r.0)),
            })?;
            let line = record.position().map_or(0, |p| p.line() as usize);
            rows.push((line, record.iter().map(str::to_owned).collect()));
        }
        Ok(Columns { file: file.into(), header, rows })
    }

    /// Says on stderr which columns the command used (the columns at
    /// `used`) and which it read past.
    pub fn say_used(&self, used: &[usize]) {
        say_used_of(&self.file, &self.header, used);
    }

    /// The name of the file, as errors name it.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The column names.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// The cells of record `row`, as written.
    pub fn cells(&self, row: usize) -> &[String] {
        &self.rows[row].1
    }

    /// The number of records.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no records.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The line of record `row` in the file.
    pub fn line(&self, row: usize) -> usize {
        self.rows[row].0
    }

    /// The position of column `name`, or an error naming it and what it is for.
    pub fn index(&self, name: &str, purpose: &str) -> Result<usize, String> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("{}: line 1: missing column '{name}' ({purpose})", self.file))
    }

    /// The number in column `k` of record `row`: `None` for an empty cell
    /// (a value that was not computed), an error for text or a non-finite
    /// number.
    pub fn number(&self, row: usize, k: usize) -> Result<Option<f64>, String> {
        let text = self.rows[row].1.get(k).map(String::as_str).unwrap_or("");
        if text.is_empty() {
            return Ok(None);
        }
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(self.cell_error(row, k, "is not a finite number")),
        }
    }

    /// The cell in column `k` of record `row` as an `f64`, NaN and infinity
    /// included (the entry points refuse those row by row, with a status);
    /// an empty cell or text is an error.
    pub fn value(&self, row: usize, k: usize) -> Result<f64, String> {
        let text = self.rows[row].1.get(k).map(String::as_str).unwrap_or("");
        text.parse::<f64>().map_err(|_| self.cell_error(row, k, "is not a number"))
    }

    /// The finite number in column `k` of record `row`; an empty cell, text
    /// or a non-finite number is an error.
    pub fn finite(&self, row: usize, k: usize) -> Result<f64, String> {
        self.number(row, k)?.ok_or_else(|| self.cell_error(row, k, "is not a finite number"))
    }

    /// The error of the cell in column `k` of record `row`: `what` it is.
    fn cell_error(&self, row: usize, k: usize, what: &str) -> String {
        let (line, cells) = &self.rows[row];
        let text = cells.get(k).map(String::as_str).unwrap_or("");
        format!("{}: line {line}, column {} ('{}'): '{text}' {what}", self.file, k + 1, self.header[k])
    }

    /// The numbers in columns `ks` of record `row`; `None` if any is empty.
    pub fn numbers<const N: usize>(&self, row: usize, ks: &[usize; N]) -> Result<Option<[f64; N]>, String> {
        let mut out = [0.0; N];
        for (o, &k) in out.iter_mut().zip(ks) {
            match self.number(row, k)? {
                Some(v) => *o = v,
                None => return Ok(None),
            }
        }
        Ok(Some(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_numbers_blanks_or_named_errors() {
        let c = Columns::parse("f.csv", b"a,b\n1,\n2,x\n").unwrap();
        assert_eq!(c.len(), 2);
        let (a, b) = (c.index("a", "test").unwrap(), c.index("b", "test").unwrap());
        assert_eq!(c.number(0, a), Ok(Some(1.0)));
        assert_eq!(c.number(0, b), Ok(None));
        assert_eq!(c.number(1, b).unwrap_err(), "f.csv: line 3, column 2 ('b'): 'x' is not a finite number");
        assert_eq!(c.index("c", "the estimate").unwrap_err(), "f.csv: line 1: missing column 'c' (the estimate)");
        assert!(Columns::parse("f.csv", b"a,a\n1,2\n").unwrap_err().contains("appears twice"));
        assert!(Columns::parse("f.csv", b"").unwrap_err().contains("empty"));
        assert!(Columns::parse("f.csv", b"a\nNaN\n").unwrap().number(0, 0).is_err());
    }
}
