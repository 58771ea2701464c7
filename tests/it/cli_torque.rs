//! `delta torque` end to end: the CSV contract, exit codes and messages.

use crate::common;

use crate::common::cli::delta;
use std::path::{Path, PathBuf};
use std::process::Output;

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_torque");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const MIXED_HEADER: &str = "x,y,z,xd,yd,zd,xdd,ydd,zdd,th1,th2,th3,thd1,thd2,thd3,thdd1,thdd2,thdd3";

fn join(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",")
}

fn read_output(path: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("tau1,tau2,tau3,status"));
    lines.map(|l| l.split(',').map(str::to_owned).collect()).collect()
}

fn torque(model: &str, form: &str, input: &Path, output: &Path) -> Output {
    torque_with("runtime", model, form, input, output)
}

fn torque_with(implementation: &str, model: &str, form: &str, input: &Path, output: &Path) -> Output {
    common::cli::torque(implementation, model, form, input, output)
}

#[test]
fn mixed_rows_of_the_reference_vectors_give_reference_torques() {
    let vectors: Vec<_> =
        common::vectors::load().into_iter().filter(|v| v.kind == "random" || v.kind == "rest").collect();
    let mut csv = format!("{MIXED_HEADER}\n");
    for v in &vectors {
        let s = &v.reachable.as_ref().unwrap().state;
        csv += &join(&[s.x, s.xd, s.xdd, s.th, s.thd, s.thdd].concat());
        csv += "\n";
    }
    let (input, output) = (tmp("mixed.csv"), tmp("mixed.out.csv"));
    std::fs::write(&input, csv).unwrap();
    for (model, pick) in [("s", 0), ("f", 1)] {
        let o = torque(model, "mixed", &input, &output);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let rows = read_output(&output);
        assert_eq!(rows.len(), vectors.len());
        for (row, v) in rows.iter().zip(&vectors) {
            let r = v.reachable.as_ref().unwrap();
            let want = if pick == 0 { r.tau_s } else { r.tau_f };
            let got: Vec<f64> = row[..3].iter().map(|c| c.parse().unwrap()).collect();
            common::assert_close(&got, &want, 1e-9, 1e-9, &format!("vector {}", v.id));
            assert_eq!(row[3], "ok");
        }
    }
}

#[test]
fn generated_implementation_gives_reference_torques_for_all_models() {
    let vectors: Vec<_> = common::vectors::load().into_iter().filter(|v| v.kind == "random").collect();
    let mut csv = format!("{MIXED_HEADER}\n");
    for v in &vectors {
        let s = &v.reachable.as_ref().unwrap().state;
        csv += &join(&[s.x, s.xd, s.xdd, s.th, s.thd, s.thdd].concat());
        csv += "\n";
    }
    let (input, output) = (tmp("gen.csv"), tmp("gen.out.csv"));
    std::fs::write(&input, csv).unwrap();
    for model in ["s", "f", "fp"] {
        let o = torque_with("generated", model, "mixed", &input, &output);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        for (row, v) in read_output(&output).iter().zip(&vectors) {
            let r = v.reachable.as_ref().unwrap();
            let want = match model {
                "s" => r.tau_s,
                "f" => r.tau_f,
                _ => r.tau_fp,
            };
            let got: Vec<f64> = row[..3].iter().map(|c| c.parse().unwrap()).collect();
            common::assert_close(&got, &want, 1e-9, 1e-9, &format!("{model} vector {}", v.id));
        }
    }
}

#[test]
fn generated_and_runtime_report_the_same_statuses() {
    let csv = "th1,th2,th3,thd1,thd2,thd3,thdd1,thdd2,thdd3\n\
               0.4,0.5,0.6,1,2,3,10,20,30\n\
               2.3,1.4,-0.1,0,0,0,0,0,0\n\
               0.4,inf,0.6,0,0,0,0,0,0\n";
    let (input, out_r, out_g) = (tmp("st.csv"), tmp("st.r.csv"), tmp("st.g.csv"));
    std::fs::write(&input, csv).unwrap();
    let r = torque_with("runtime", "f", "joint", &input, &out_r);
    let g = torque_with("generated", "f", "joint", &input, &out_g);
    assert_eq!((r.status.code(), g.status.code()), (Some(3), Some(3)));
    let (rr, gg) = (read_output(&out_r), read_output(&out_g));
    let status = |rows: &[Vec<String>]| rows.iter().map(|r| r[3].clone()).collect::<Vec<_>>();
    assert_eq!(status(&rr), ["ok", "unreachable", "invalid-input"]);
    assert_eq!(status(&rr), status(&gg));
    let a: Vec<f64> = rr[0][..3].iter().map(|c| c.parse().unwrap()).collect();
    let b: Vec<f64> = gg[0][..3].iter().map(|c| c.parse().unwrap()).collect();
    common::assert_close(&a, &b, 1e-9, 1e-9, "row 1");
}

#[test]
fn rows_that_cannot_be_computed_get_a_status_and_exit_code_3() {
    let csv = "x,y,z,xd,yd,zd,xdd,ydd,zdd,hx,hy,hz\n\
               0,0,-0.9,0,0,0,0,0,0,0,0,0\n\
               0,0,-1.5,0,0,0,0,0,0,0,0,0\n\
               0,0,-0.9,NaN,0,0,0,0,0,0,0,0\n\
               0,0,-0.9,0,0,0,0,0,0,0,0,5\n";
    let (input, output) = (tmp("statuses.csv"), tmp("statuses.out.csv"));
    std::fs::write(&input, csv).unwrap();
    let o = torque("f", "cartesian", &input, &output);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("2 of 4 rows"), "{}", stderr(&o));
    let rows = read_output(&output);
    let status: Vec<&str> = rows.iter().map(|r| r[3].as_str()).collect();
    assert_eq!(status, ["ok", "unreachable", "invalid-input", "ok"]);
    assert_eq!(&rows[1][..3], ["", "", ""]);
    let tau0: f64 = rows[0][0].parse().unwrap();
    let tau3: f64 = rows[3][0].parse().unwrap();
    assert!((tau0 + 4.40220).abs() < 1e-5, "{tau0}");
    // An upward push on the platform relieves the motors.
    assert!(tau3 > tau0);

    let singular = "th1,th2,th3,thd1,thd2,thd3,thdd1,thdd2,thdd3\n0,0,0,0,0,0,0,0,0\n";
    std::fs::write(&input, singular).unwrap();
    let params = tmp("stretched.toml");
    std::fs::write(&params, "r_f=0.25\nr_e=0.1\nl1=0.375\nl2=0.525\na1=0.122\na2=0.2\nm0=1\nm1=1\nm2=0.4\nI1=0.03\n")
        .unwrap();
    let o = delta(&[
        "torque",
        "--model",
        "s",
        "--form",
        "joint",
        "--params",
        params.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert_eq!(read_output(&output)[0][3], "singular");
}

#[test]
fn unusable_files_exit_2_naming_file_line_and_column() {
    let (input, output) = (tmp("bad.csv"), tmp("bad.out.csv"));
    std::fs::write(&input, "x,y,z,xd,yd,zd,xdd,ydd\n0,0,-0.9,0,0,0,0,0\n").unwrap();
    let o = torque("f", "cartesian", &input, &output);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bad.csv: line 1: missing column 'zdd'"), "{}", stderr(&o));

    std::fs::write(&input, "x,y,z,xd,yd,zd,xdd,ydd,zdd\n0,0,-0.9,0,0,0,0,0,0\n0,0,abc,0,0,0,0,0,0\n").unwrap();
    let o = torque("f", "cartesian", &input, &output);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bad.csv: line 3, column 3 ('z'): 'abc' is not a number"), "{}", stderr(&o));

    // A column the form does not use is read past, and stderr says so.
    std::fs::write(&input, "x,y,z,xd,yd,zd,xdd,ydd,zdd,speed\n0,0,-0.9,0,0,0,0,0,0,3\n").unwrap();
    let o = torque("f", "cartesian", &input, &output);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("bad.csv: used x,y,z,xd,yd,zd,xdd,ydd,zdd; read past speed"), "{}", stderr(&o));

    let o = torque("f", "cartesian", &tmp("missing.csv"), &output);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing.csv: cannot read"), "{}", stderr(&o));

    std::fs::write(&input, "x,y,z,xd,yd,zd,xdd,ydd,zdd\n0,0,-0.9,0,0,0,0,0,0\n").unwrap();
    let o = torque("f", "cartesian", &input, &tmp("no/such/dir/out.csv"));
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("out.csv: cannot write"), "{}", stderr(&o));
}

#[test]
fn parameter_files_are_checked_key_by_key() {
    let (input, output) = (tmp("p.csv"), tmp("p.out.csv"));
    std::fs::write(&input, "x,y,z,xd,yd,zd,xdd,ydd,zdd\n0,0,-0.9,0,0,0,0,0,0\n").unwrap();
    let shipped = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/d3-1200.toml");
    let run = |params: &str| {
        delta(&[
            "torque",
            "--model",
            "f",
            "--form",
            "cartesian",
            "--params",
            params,
            "--input",
            input.to_str().unwrap(),
            "--out",
            output.to_str().unwrap(),
        ])
    };
    let o = run(shipped);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let base = std::fs::read_to_string(shipped).unwrap();
    let cases = [
        (base.replace("kr = 1.0", "kr = 1.0\nmass = 3"), "unknown field `mass`"),
        (base.replace("l2 = 0.9 ", "l2 = -0.9 "), "parameter l2 must be greater than zero"),
        (base.replace("r_e = 0.1 ", "r_e = 0.3 "), "parameter r_e must be smaller than r_f"),
        (base.replace("I1 = 0.035", ""), "the top-level table has no key 'I1'"),
        (base.replace("m1 = 1.40", "m1 = \"heavy\""), "line 9: key 'm1': invalid type"),
        // A defaulted I2 that overflows names its default.
        (
            base.replace("l2 = 0.9 ", "l2 = 1e300 "),
            "parameter I2 must be a finite number: the file gives none, and its default m2 l2^2 / 12 is inf",
        ),
    ];
    for (k, (text, msg)) in cases.iter().enumerate() {
        let path = tmp(&format!("bad{k}.toml"));
        std::fs::write(&path, text).unwrap();
        let o = run(path.to_str().unwrap());
        assert_eq!(o.status.code(), Some(2), "case {k}");
        let err = stderr(&o);
        assert!(err.contains(&format!("bad{k}.toml")) && err.contains(msg), "case {k}: {err}");
    }
}

#[test]
fn unavailable_combinations_and_bad_arguments_exit_2() {
    let (input, output) = (tmp("u.csv"), tmp("u.out.csv"));
    std::fs::write(&input, "x,y,z,xd,yd,zd,xdd,ydd,zdd\n0,0,-0.9,0,0,0,0,0,0\n").unwrap();
    let o = torque("fp", "cartesian", &input, &output);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--model fp has no hand-derived runtime"), "{}", stderr(&o));
    let o = delta(&["torque", "--model", "q", "--input", "a", "--out", "b"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn hand_typed_mixed_input_is_named_inconsistent_and_can_be_accepted_or_projected() {
    // docs/model.md's own check value, rounded to six digits: th = 0.405845 at x = [0, 0, -0.9].
    let (input, output) = (tmp("typed.csv"), tmp("typed.out.csv"));
    std::fs::write(&input, format!("{MIXED_HEADER}\n0,0,-0.9,0,0,0,0,0,0,0.405845,0.405845,0.405845,0,0,0,0,0,0\n"))
        .unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["torque", "--model", "f", "--impl", "generated", "--input", input.to_str().unwrap()];
        args.extend(["--out", output.to_str().unwrap()]);
        args.extend(extra);
        delta(&args)
    };
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(3));
    assert_eq!(read_output(&output)[0][3], "inconsistent");
    let err = stderr(&o);
    assert!(err.contains("row 1: inconsistent: arm 1") && err.contains("m^2"), "{err}");
    for extra in [&["--consistency-tol", "1e-6"][..], &["--project", "cartesian"], &["--project", "joint"]] {
        let o = run(extra);
        assert_eq!(o.status.code(), Some(0), "{extra:?}: {}", stderr(&o));
        let row = &read_output(&output)[0];
        assert_eq!(row[3], "ok");
        let tau: f64 = row[0].parse().unwrap();
        assert!((tau + 4.40220).abs() < 1e-4, "{extra:?}: {tau}");
    }
    let o = run(&["--consistency-tol", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--consistency-tol must be a positive number"));
}

#[test]
fn output_carries_the_time_and_with_keep_every_input_column() {
    let input = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/trajectories/pick-and-place.csv");
    let plain = tmp("carried.csv");
    let o = torque_with("generated", "f", "cartesian", Path::new(input), &plain);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&plain).unwrap();
    assert_eq!(text.lines().next(), Some("t,tau1,tau2,tau3,status"));
    assert!(text.lines().nth(2).unwrap().starts_with("0.002,"), "{}", text.lines().nth(2).unwrap());
    let kept = tmp("kept.csv");
    let o = delta(&[
        "torque",
        "--model",
        "f",
        "--impl",
        "generated",
        "--form",
        "cartesian",
        "--input",
        input,
        "--out",
        kept.to_str().unwrap(),
        "--keep",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&kept).unwrap();
    let source = std::fs::read_to_string(input).unwrap();
    assert_eq!(text.lines().next().unwrap(), format!("{},tau1,tau2,tau3,status", source.lines().next().unwrap()));
    // Copied as written, and the result feeds `delta compare` directly:
    // the model against its own torques.
    assert!(text.lines().nth(2).unwrap().starts_with(source.lines().nth(2).unwrap()));
    let o = delta(&["compare", "--input", kept.to_str().unwrap(), "--model", "f", "--form", "cartesian", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["max_abs"].as_array().unwrap().iter().all(|e| e.as_f64().unwrap() < 1e-9), "{v}");
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let input = tmp("own-output.csv");
    let text = format!("{MIXED_HEADER}\n{}\n", join(&[0.0; 18]));
    std::fs::write(&input, &text).unwrap();
    // The same file by another spelling of its path.
    let same = input.parent().unwrap().join(".").join("own-output.csv");
    for (out, what) in [(&input, "itself"), (&same, "another spelling")] {
        let o = delta(&["torque", "--model", "f", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{what}: {}", stderr(&o));
        assert!(stderr(&o).contains("the output is the file --input reads"), "{what}: {}", stderr(&o));
        assert_eq!(std::fs::read_to_string(&input).unwrap(), text, "{what}: the input is kept");
    }
}
