//! Fuzz tests of the input-file readers, run with the other tests on stable
//! Rust with a bounded number of cases: trajectory CSV and parameter TOML, as
//! arbitrary text and as valid files with one thing broken. The readers must
//! never panic, must name the line (CSV) or the key or line (TOML) of every
//! problem, and every file they accept must round-trip.

use delta_dynamics::cli::InputForm;
use delta_dynamics::io::trajectory_csv::{self, required_columns};
use delta_dynamics::params_file;
use delta_runtime::Params;
use proptest::prelude::*;

const FILE: &str = "in.csv";

fn forms() -> impl Strategy<Value = InputForm> {
    prop_oneof![Just(InputForm::Mixed), Just(InputForm::Joint), Just(InputForm::Cartesian)]
}

/// Text that looks like CSV: header words, numbers, junk, separators.
fn csv_like() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        Just("x".to_string()),
        Just("th1".to_string()),
        Just("hx".to_string()),
        Just("t".to_string()),
        Just(",".to_string()),
        Just("\n".to_string()),
        Just("\"".to_string()),
        Just("NaN".to_string()),
        any::<f64>().prop_map(|v| v.to_string()),
        "[ -~]{0,6}",
        any::<char>().prop_map(|c| c.to_string()),
    ];
    prop::collection::vec(token, 0..60).prop_map(|t| t.concat())
}

/// A valid file of `form` (columns shuffled, optional t and force columns),
/// and its rows as numbers.
fn valid_csv() -> impl Strategy<Value = (InputForm, String, Vec<Vec<f64>>)> {
    (forms(), any::<bool>(), any::<bool>(), 1usize..5, any::<u64>()).prop_flat_map(|(form, t, force, n, seed)| {
        let mut cols: Vec<String> = required_columns(form).iter().map(|c| c.to_string()).collect();
        if t {
            cols.push("t".into());
        }
        if force {
            cols.extend(["hx", "hy", "hz"].map(String::from));
        }
        // A fixed shuffle from the seed: the reader finds columns by name.
        let mut order: Vec<usize> = (0..cols.len()).collect();
        let mut s = seed | 1;
        for k in (1..order.len()).rev() {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            order.swap(k, (s % (k as u64 + 1)) as usize);
        }
        let cols: Vec<String> = order.iter().map(|&k| cols[k].clone()).collect();
        let width = cols.len();
        prop::collection::vec(prop::collection::vec(-1e6f64..1e6, width), n).prop_map(move |rows| {
            let mut text = cols.join(",") + "\n";
            for r in &rows {
                text += &r.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(",");
                text += "\n";
            }
            let named: Vec<Vec<f64>> = rows
                .iter()
                .map(|r| {
                    required_columns(form)
                        .iter()
                        .map(|c| r[cols.iter().position(|h| h == c).unwrap_or(usize::MAX)])
                        .collect()
                })
                .collect();
            (form, text, named)
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn csv_reader_never_panics_and_names_the_line(text in csv_like(), form in forms()) {
        match trajectory_csv::parse(FILE, text.as_bytes(), form) {
            Ok(table) => {
                let width = required_columns(form).len();
                prop_assert!(table.rows.iter().all(|r| r.values.len() == width));
            }
            Err(e) => {
                prop_assert!(e.starts_with("in.csv: "), "{e}");
                prop_assert!(e.contains("line "), "no line in: {e}");
            }
        }
    }

    #[test]
    fn valid_csv_is_read_exactly((form, text, rows) in valid_csv()) {
        let read = trajectory_csv::parse(FILE, text.as_bytes(), form).map_err(TestCaseError::fail)?.rows;
        prop_assert_eq!(read.len(), rows.len());
        for (r, want) in read.iter().zip(&rows) {
            prop_assert_eq!(&r.values, want);
        }
    }

    #[test]
    fn a_broken_cell_is_named_by_line_and_column((form, text, rows) in valid_csv(), row in 0usize..4, junk in "[a-z!?]{1,4}") {
        // "inf" and "nan" are numbers to the reader (the row's status says so later).
        prop_assume!(junk.parse::<f64>().is_err());
        let row = row % rows.len();
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let header: Vec<&str> = lines[0].split(',').collect();
        let col = header.iter().position(|h| *h == required_columns(form)[0]).unwrap_or(0);
        let mut cells: Vec<String> = lines[row + 1].split(',').map(String::from).collect();
        cells[col] = junk.clone();
        lines[row + 1] = cells.join(",");
        let broken = lines.join("\n");
        match trajectory_csv::parse(FILE, broken.as_bytes(), form) {
            Ok(_) => prop_assert!(false, "accepted a non-number"),
            Err(e) => {
                prop_assert!(e.contains(&format!("line {}, column {}", row + 2, col + 1)), "{e}");
                prop_assert!(e.contains(&junk), "{e}");
            }
        }
    }

    #[test]
    fn toml_reader_never_panics_and_names_the_key_or_line(text in "[ -~\n]{0,200}") {
        if let Err(e) = params_file::parse("p.toml", &text) {
            prop_assert!(e.starts_with("p.toml: "), "{e}");
            prop_assert!(e.contains("line ") || e.contains("key") || e.contains("parameter"), "{e}");
        }
    }

    #[test]
    fn parameter_files_round_trip(scale in prop::collection::vec(0.5f64..1.5, 21)) {
        let d = Params::d3_1200();
        let mut f = d.fields();
        for (k, s) in scale.iter().enumerate() {
            f[k].1 *= s;
        }
        f[1].1 = f[1].1.min(0.9 * f[0].1);
        f[4].1 = f[4].1.min(f[2].1);
        f[5].1 = f[5].1.min(f[3].1);
        // Friction is zero on the D3-1200: give it values of its own.
        for (k, e) in f.iter_mut().enumerate().skip(15) {
            e.1 = 0.1 * k as f64 * scale[k];
        }
        let p = Params::from_values(f.map(|e| e.1));
        let back = params_file::parse("p.toml", &params_file::to_toml(&p)).map_err(TestCaseError::fail)?;
        prop_assert_eq!(back, p);
    }

    #[test]
    fn a_broken_parameter_file_names_the_key(which in 0usize..15, how in 0usize..3) {
        let d = Params::d3_1200();
        let key = d.fields()[which].0;
        let text = params_file::to_toml(&d);
        let broken: String = text
            .lines()
            .filter_map(|l| {
                let is_key = l.split('=').next().map(str::trim) == Some(key);
                match (is_key, how) {
                    (true, 0) => None,                                  // missing
                    (true, 1) => Some(format!("{key} = \"heavy\"\n")), // wrong type
                    (true, _) => Some(format!("{l}\n{key}_typo = 1.0\n")), // unknown key
                    (false, _) => Some(format!("{l}\n")),
                }
            })
            .collect();
        match params_file::parse("p.toml", &broken) {
            // A missing optional key takes its default.
            Ok(_) => prop_assert!(how == 0 && ["I2", "I3", "kr", "m_p", "g"].contains(&key)),
            Err(e) => {
                let named = if how == 2 { format!("{key}_typo") } else { key.to_string() };
                prop_assert!(e.contains(&named), "{e}");
                if how == 0 {
                    prop_assert!(e.contains("top-level table"), "{e}");
                } else {
                    prop_assert!(e.contains("line "), "{e}");
                }
            }
        }
    }
}
