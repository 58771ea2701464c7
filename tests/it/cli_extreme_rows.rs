//! Every command that reads rows, fed finite but extreme ones (a rate or an
//! acceleration of 1e300, a torque of 1e300): no command writes a torque,
//! a state or a parameter that is not a finite number, and each says which
//! rows it could not use. `delta torque` gives the same statuses with either
//! `--impl` (M_s and M_f; M_fp has only the generated one): both refuse
//! every input beyond the bound of 1e9 (SI units).

use crate::common::cli::{assert_refused, delta, scratch, torque};
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    scratch("cli_extreme_rows", name)
}

fn run_ok(args: &[&str]) {
    let o = delta(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

/// A CSV's header and rows.
fn read(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().map(|l| l.split(',').map(str::to_owned).collect::<Vec<_>>());
    (lines.next().unwrap(), lines.collect())
}

fn write(path: &Path, header: &[String], rows: &[Vec<String>]) {
    let mut text = header.join(",") + "\n";
    for r in rows {
        text += &(r.join(",") + "\n");
    }
    std::fs::write(path, text).unwrap();
}

/// Every cell of the file is empty, a word, or a finite number.
#[track_caller]
fn every_number_is_finite(path: &Path) {
    let (_, rows) = read(path);
    for (n, row) in rows.iter().enumerate() {
        for cell in row {
            if let Ok(v) = cell.parse::<f64>() {
                assert!(v.is_finite(), "{}: line {}: {cell}", path.display(), n + 2);
            }
        }
    }
}

/// The excitation trajectory at 20 Hz (mixed-form columns and `t`), with
/// `extreme` values set: (row, column, value).
fn states_with(name: &str, extreme: &[(usize, &str, &str)]) -> (PathBuf, Vec<usize>) {
    let states = tmp(&format!("{name}-clean.csv"));
    run_ok(&["trajectory", "--preset", "excitation", "--rate", "20", "--out", states.to_str().unwrap()]);
    let (header, mut rows) = read(&states);
    for &(row, column, value) in extreme {
        let k = header.iter().position(|h| h == column).unwrap();
        rows[row][k] = value.to_string();
    }
    let path = tmp(&format!("{name}.csv"));
    write(&path, &header, &rows);
    (path, extreme.iter().map(|e| e.0).collect())
}

/// The columns of `form`, with `t`, as `delta torque --form` reads them.
fn columns_of(path: &Path, form: &str, name: &str) -> PathBuf {
    let (header, rows) = read(path);
    let wanted = |h: &str| {
        let c = h.trim_end_matches(char::is_numeric);
        h == "t"
            || match form {
                "joint" => ["th", "thd", "thdd"].contains(&c),
                "cartesian" => ["x", "y", "z", "xd", "yd", "zd", "xdd", "ydd", "zdd"].contains(&h),
                _ => true,
            }
    };
    let keep: Vec<usize> = (0..header.len()).filter(|&k| wanted(&header[k])).collect();
    let pick = |r: &Vec<String>| keep.iter().map(|&k| r[k].clone()).collect::<Vec<_>>();
    let out = tmp(name);
    write(&out, &pick(&header), &rows.iter().map(pick).collect::<Vec<_>>());
    out
}

#[test]
fn torque_refuses_extreme_rows_with_either_implementation_in_every_model_and_form() {
    // Per form, rows whose value of 1e300 (or -1e300, or 1e200, or 2e9: just
    // beyond the bound) is one of that form's inputs.
    let forms = [
        // A position of 2e9 m is refused as input, not measured against the
        // constraints (whose residuals it would overflow) as inconsistent.
        (
            "mixed",
            vec![(3, "thd1", "1e300"), (4, "xdd", "1e300"), (5, "zd", "-1e300"), (6, "thdd3", "2e9"), (7, "x", "2e9")],
        ),
        ("joint", vec![(3, "thd1", "1e300"), (6, "thdd3", "1e200"), (7, "th2", "2e9")]),
        ("cartesian", vec![(4, "xdd", "1e300"), (5, "zd", "-1e300"), (8, "y", "2e9")]),
    ];
    for (form, extreme) in forms {
        let (states, bad) = states_with(&format!("torque-{form}"), &extreme);
        let input = columns_of(&states, form, &format!("torque-{form}-input.csv"));
        for model in ["s", "f", "fp"] {
            let mut statuses = Vec::new();
            // M_fp has no hand-derived runtime.
            let implementations: &[&str] = if model == "fp" { &["generated"] } else { &["runtime", "generated"] };
            for &implementation in implementations {
                let out = tmp(&format!("torque-{form}-{model}-{implementation}.csv"));
                let o = torque(implementation, model, form, &input, &out);
                let what = format!("{model} {form} --impl {implementation}");
                let err = String::from_utf8_lossy(&o.stderr);
                assert_eq!(o.status.code(), Some(3), "{what}: {err}");
                assert!(err.contains(&format!("{} of", bad.len())), "{what}: {err}");
                every_number_is_finite(&out);
                let (header, rows) = read(&out);
                let status = header.iter().position(|h| h == "status").unwrap();
                for &r in &bad {
                    assert_eq!(rows[r][status], "invalid-input", "{what}: row {r}");
                    for tau in ["tau1", "tau2", "tau3"] {
                        let k = header.iter().position(|h| h == tau).unwrap();
                        assert_eq!(rows[r][k], "", "{what}: row {r}, {tau}");
                    }
                }
                statuses.push(rows.iter().map(|r| r[status].clone()).collect::<Vec<_>>());
            }
            assert!(statuses.windows(2).all(|w| w[0] == w[1]), "{model} {form}: the two implementations' statuses");
        }
    }
}

#[test]
fn simulate_stops_at_an_extreme_torque_and_keeps_only_finite_rows() {
    let input = tmp("simulate-torques.csv");
    let rows: Vec<String> = (0..20)
        .map(|k| {
            let tau = if k == 10 { "1e300".to_string() } else { "-4.4".to_string() };
            format!("{},{tau},-4.4,-4.4", k as f64 * 5e-4)
        })
        .collect();
    std::fs::write(&input, format!("t,tau1,tau2,tau3\n{}\n", rows.join("\n"))).unwrap();
    let simulate = |initial: &str, out: &Path| {
        delta(&["simulate", "--input", input.to_str().unwrap(), "--initial", initial, "--out", out.to_str().unwrap()])
    };
    let out = tmp("simulate-states.csv");
    let o = simulate("0.4,0.4,0.4,0,0,0", &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("simulation stopped at t = 0.00") && err.contains("no longer finite"), "{err}");
    every_number_is_finite(&out);
    let (_, kept) = read(&out);
    assert!(!kept.is_empty() && kept.len() <= 11, "{} rows kept", kept.len());
    // An extreme initial state is refused before any step.
    let none = tmp("simulate-none.csv");
    let o = simulate("0.4,0.4,0.4,1e300,0,0", &none);
    assert_ne!(o.status.code(), Some(0), "an initial rate of 1e300 is refused");
    assert!(!none.exists() || read(&none).1.is_empty(), "no state is written");
}

#[test]
fn identify_refuses_an_extreme_state_or_torque_naming_its_line() {
    // A log of the excitation trajectory with the D3-1200's torques.
    let (states, _) = states_with("identify-states", &[]);
    let log = tmp("identify-torques.csv");
    run_ok(&["torque", "--model", "f", "--input", states.to_str().unwrap(), "--out", log.to_str().unwrap(), "--keep"]);
    let (header, rows) = read(&log);
    let status = header.iter().position(|h| h == "status").unwrap();
    let drop = |r: &Vec<String>| r.iter().enumerate().filter(|&(k, _)| k != status).map(|(_, c)| c.clone()).collect();
    let header: Vec<String> = drop(&header);
    let clean: Vec<Vec<String>> = rows.iter().map(drop).collect();
    let params = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/d3-1200.toml");
    for (column, value, message) in [
        ("thd2", "1e300", "line 9"),
        ("xdd", "1e200", "line 9"),
        ("tau1", "1e300", "line 9: tau1 is 1e300, beyond 1e9 N m"),
        ("tau3", "-2e9", "line 9: tau3 is -2e9, beyond 1e9 N m"),
    ] {
        let mut rows = clean.clone();
        let k = header.iter().position(|h| h == column).unwrap();
        rows[7][k] = value.to_string();
        let input = tmp(&format!("identify-{column}.csv"));
        write(&input, &header, &rows);
        let out = tmp(&format!("identify-{column}.toml"));
        let o = delta(&[
            "identify",
            "--input",
            input.to_str().unwrap(),
            "--params",
            params,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_refused(&o, &out, message, column);
    }
}
