//! The emitted C, compiled with gcc under strict warnings (double and float,
//! with sanitizers, with contraction off), called on the same states as the
//! emitted Rust, and checked for its documented statuses. Also: the C checked
//! in under generated/c is exactly what the generator writes.

use crate::common;

use crate::common::{GCC_SANITIZED, GCC_STRICT};

use delta_codegen::builder::write_all;
use delta_codegen::emit::{Float, Trig};
use delta_codegen::Builder;
use delta_generated::{Full, PaperForm, Simplified};
use delta_runtime::sample::{consistent_states, Limits, SplitMix64};
use delta_runtime::{CartesianState, Error, ForwardDynamics, InverseDynamics, MixedState, Params};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex, OnceLock};

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("emitted_c").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The harness for every model in `float` with `trig`, compiled with
/// `extra`: built once per test run and shared, since several tests call
/// the same build (gcc takes seconds on the three models, more under the
/// sanitizers).
fn build_harness(float: Float, trig: Trig, extra: &'static [&'static str]) -> PathBuf {
    /// A build's key and the harness it produced, once produced.
    type Built = (Float, Trig, &'static [&'static str], Arc<OnceLock<PathBuf>>);
    static BUILT: Mutex<Vec<Built>> = Mutex::new(Vec::new());
    let (k, slot) = {
        let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
        let k = built.iter().position(|b| (b.0, b.1, b.2) == (float, trig, extra)).unwrap_or_else(|| {
            built.push((float, trig, extra, Arc::default()));
            built.len() - 1
        });
        (k, built[k].3.clone())
    };
    slot.get_or_init(|| build_harness_with(&dir(&format!("shared-{k}")), Builder::all().float(float).trig(trig), extra))
        .clone()
}

fn build_harness_with(out: &Path, builder: Builder, extra: &[&str]) -> PathBuf {
    let (_, files) = builder.c_files().unwrap();
    write_all(out, &files).unwrap();
    let harness = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/harness.c");
    let exe = out.join("harness");
    let mut cmd = Command::new("gcc");
    cmd.args(GCC_STRICT).args(extra).arg("-I").arg(out).arg(&harness);
    // The header-only form (--c-inline) writes no .c files.
    for f in files.iter().filter(|f| f.path.ends_with(".c")) {
        cmd.arg(out.join(&f.path));
    }
    let o = cmd.arg("-o").arg(&exe).arg("-lm").output().expect("gcc runs");
    assert!(o.status.success(), "gcc {extra:?} failed:\n{}", String::from_utf8_lossy(&o.stderr));
    exe
}

fn fmt(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(" ")
}

/// One harness input: model index, optional external force, state.
type Line = (usize, Option<[f64; 3]>, MixedState<f64>);

/// Runs the harness on mixed-form `lines` and returns (prepare statuses, rows).
fn run(exe: &Path, params: &Params, lines: &[Line]) -> (String, Vec<(i32, [f64; 3])>) {
    let lines: Vec<FormLine> = lines.iter().map(|&(m, h, s)| (m, 0, h, s)).collect();
    let (prepare, rows) = run_forms(exe, params, &lines);
    (prepare, rows.into_iter().map(|r| (r.0, r.1)).collect())
}

/// One harness input with its form: model, form (0 mixed, 1 joint, 2
/// Cartesian; the form's half of the state is sent), force, state.
type FormLine = (usize, usize, Option<[f64; 3]>, MixedState<f64>);

/// Runs the harness: per line the status, the torques and the state returned.
/// The harness's answer to one line: status, torques, the state returned.
type Row = (i32, [f64; 3], [f64; 9]);

fn run_forms(exe: &Path, params: &Params, lines: &[FormLine]) -> (String, Vec<Row>) {
    let raw: Vec<RawLine> = lines
        .iter()
        .map(|(model, form, h, s)| {
            let v: Vec<f64> = match form {
                0 => [s.x, s.xd, s.xdd, s.th, s.thd, s.thdd].concat(),
                1 => [s.th, s.thd, s.thdd].concat(),
                _ => [s.x, s.xd, s.xdd].concat(),
            };
            (*model, *form, *h, v)
        })
        .collect();
    run_raw(exe, params, &raw)
}

/// One harness input as the values it sends: model, form, force, values.
type RawLine = (usize, usize, Option<[f64; 3]>, Vec<f64>);

/// Runs the harness on `lines` (see tests/c/harness.c for the forms).
fn run_raw(exe: &Path, params: &Params, lines: &[RawLine]) -> (String, Vec<Row>) {
    let (prepare, rows) = run_values(exe, params, lines);
    let rows =
        rows.into_iter().map(|(status, v)| (status, [v[0], v[1], v[2]], std::array::from_fn(|k| v[3 + k]))).collect();
    (prepare, rows)
}

/// Runs the harness on `lines`: the prepare line, and per line the status
/// and every value printed after it.
fn run_values(exe: &Path, params: &Params, lines: &[RawLine]) -> (String, Vec<(i32, Vec<f64>)>) {
    let mut input = fmt(&params.fields().map(|f| f.1));
    input.push('\n');
    for (model, form, h, v) in lines {
        let mut v = v.clone();
        if let Some(h) = h {
            v.extend(h);
        }
        input += &format!("{model} {form} {} {}\n", u8::from(h.is_some()), fmt(&v));
    }
    let mut child =
        Command::new(exe).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    // Written from another thread: the harness's output would otherwise fill
    // its pipe while this one still writes the input.
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    assert!(out.status.success(), "harness failed: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut it = text.lines();
    let prepare = it.next().unwrap().to_string();
    let rows = it
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (f[0].parse().unwrap(), f[1..].iter().map(|x| x.parse().unwrap()).collect())
        })
        .collect();
    (prepare, rows)
}

/// The regressor of the harness `exe` (joint and mixed entry points)
/// against the generated Rust on 200 states per robot, each entry within
/// `rel` of the row's largest entry (at least 1); returns the worst.
fn compare_regressor_with_rust(exe: &Path, rel: f64) -> f64 {
    use delta_runtime::Regressor;
    let mut worst = 0.0f64;
    for (name, p) in common::param_sets() {
        let states = consistent_states(&p, 29, 200, &Limits::default());
        let mut lines: Vec<RawLine> = Vec::new();
        for (n, s) in states.iter().enumerate() {
            lines.push((n % 3, 5, None, [s.th, s.thd, s.thdd].concat()));
            lines.push((n % 3, 6, None, [s.x, s.xd, s.xdd, s.th, s.thd, s.thdd].concat()));
        }
        let (prepare, rows) = run_values(exe, &p, &lines);
        assert_eq!(prepare, "prepare 0 0 0");
        let s = Simplified::<f64>::new(&p).unwrap();
        let f = Full::<f64>::new(&p).unwrap();
        let fp = PaperForm::<f64>::new(&p).unwrap();
        let models: [&dyn Regressor<f64>; 3] = [&s, &f, &fp];
        for (((model, form, _, _), (status, got)), n) in lines.iter().zip(&rows).zip(0..) {
            let st = &states[n / 2];
            let want = if *form == 5 {
                models[*model].regressor_joint(&st.joint())
            } else {
                models[*model].regressor_mixed(st)
            };
            let want = want.unwrap();
            assert_eq!(*status, 0, "{name}: model {model} form {form}");
            for (i, row) in want.chunks(17).enumerate() {
                let what = format!("{name}: model {model} form {form} row {i}");
                worst = worst.max(scaled_difference(&got[17 * i..17 * i + 17], row, rel, &what));
            }
        }
    }
    worst
}

/// Forward dynamics (with the Cartesian state it returns), the mass matrix
/// and the energies of the harness `exe` against the generated Rust on 300
/// states per robot: each within `rel` of its largest entry (at least 1).
/// Returns the worst difference.
fn compare_forward_with_rust(exe: &Path, rel: f64) -> f64 {
    let mut worst = 0.0f64;
    for (name, p) in common::param_sets() {
        let states = consistent_states(&p, 73, 300, &Limits::default());
        let mut rng = SplitMix64::new(7);
        let mut lines: Vec<RawLine> = Vec::new();
        for (n, s) in states.iter().enumerate() {
            let tau = [0; 3].map(|_| rng.uniform(-40.0, 40.0));
            let h = (n % 2 == 1).then(|| rng.in_ball(20.0));
            lines.push((n % 3, 3, h, [s.th, s.thd, tau].concat()));
            lines.push((n % 3, 4, None, [s.th, s.thd].concat()));
        }
        let (prepare, rows) = run_raw(exe, &p, &lines);
        assert_eq!(prepare, "prepare 0 0 0");
        let s = Simplified::<f64>::new(&p).unwrap();
        let f = Full::<f64>::new(&p).unwrap();
        let fp = PaperForm::<f64>::new(&p).unwrap();
        let models: [&dyn ForwardDynamics<f64>; 3] = [&s, &f, &fp];
        // The generated methods that return the Cartesian state too.
        macro_rules! forward {
            ($m:expr) => {
                |th: &[f64; 3], thd: &[f64; 3], tau: &[f64; 3], h: Option<[f64; 3]>| {
                    forward_row($m.forward_joint_ext_and_cartesian(th, thd, tau, h))
                }
            };
        }
        let full: [&ForwardRow<'_>; 3] = [&forward!(s), &forward!(f), &forward!(fp)];
        for ((model, form, h, v), (status, first, rest)) in lines.iter().zip(&rows) {
            let what = format!("{name}: model {model} form {form}");
            assert_eq!(*status, 0, "{what}");
            let th = [v[0], v[1], v[2]];
            let thd = [v[3], v[4], v[5]];
            let (got, want): (Vec<f64>, Vec<f64>) = if *form == 3 {
                let tau = [v[6], v[7], v[8]];
                let want = full[*model](&th, &thd, &tau, *h);
                ([first.as_slice(), rest.as_slice()].concat(), want.to_vec())
            } else {
                let a = models[*model].mass_joint(&th).unwrap();
                let e = models[*model].energy_joint(&th, &thd).unwrap();
                assert_eq!(rest[8], 0.0, "{what}: energy status");
                ([first.as_slice(), &rest[..8]].concat(), [a.as_slice(), e.as_slice()].concat())
            };
            for (k, chunk) in want.chunks(3).enumerate() {
                let got = &got[3 * k..(3 * k + chunk.len())];
                worst = worst.max(scaled_difference(got, chunk, rel, &format!("{what}: part {k}")));
            }
        }
    }
    worst
}

/// A model's forward dynamics as one row: `(th, thd, tau, force)` in.
type ForwardRow<'a> = dyn Fn(&[f64; 3], &[f64; 3], &[f64; 3], Option<[f64; 3]>) -> [f64; 12] + 'a;

/// Joint accelerations and the Cartesian state as one row.
fn forward_row(r: Result<([f64; 3], CartesianState<f64>), Error>) -> [f64; 12] {
    let (thdd, c) = r.unwrap();
    let mut v = [0.0; 12];
    for (k, part) in [thdd, c.x, c.xd, c.xdd].iter().enumerate() {
        v[3 * k..3 * k + 3].copy_from_slice(part);
    }
    v
}

fn rust_models(p: &Params) -> Vec<Box<dyn InverseDynamics<f64>>> {
    vec![
        Box::new(Simplified::<f64>::new(p).unwrap()),
        Box::new(Full::<f64>::new(p).unwrap()),
        Box::new(PaperForm::<f64>::new(p).unwrap()),
    ]
}

fn compare_with_rust(exe: &Path, rel: f64) -> f64 {
    let mut worst = 0.0f64;
    for (_, p) in common::param_sets() {
        let states = consistent_states(&p, 51, 400, &Limits::default());
        let mut rng = SplitMix64::new(3);
        let lines: Vec<_> =
            states.iter().enumerate().map(|(n, s)| (n % 3, (n % 2 == 1).then(|| rng.in_ball(20.0)), *s)).collect();
        let (prepare, rows) = run(exe, &p, &lines);
        assert_eq!(prepare, "prepare 0 0 0");
        let models = rust_models(&p);
        for ((model, h, s), (status, tau)) in lines.iter().zip(&rows) {
            assert_eq!(*status, 0);
            let want = models[*model].tau_mixed_ext(s, *h).unwrap();
            let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            for i in 0..3 {
                let e = (tau[i] - want[i]).abs() / scale;
                worst = worst.max(e);
                assert!(e <= rel, "model {model}: C {} vs Rust {} ({e:e})", tau[i], want[i]);
            }
        }
    }
    worst
}

#[test]
fn emitted_c_in_double_agrees_with_the_rust() {
    let exe = build_harness(Float::F64, Trig::Poly, &[]);
    let worst = compare_with_rust(&exe, 1e-12);
    println!("C double vs Rust: worst relative difference {worst:e}");
    let worst = compare_forward_with_rust(&exe, 1e-12);
    println!("C double forward dynamics, mass matrix, energies vs Rust: worst relative difference {worst:e}");
    let worst = compare_regressor_with_rust(&exe, 1e-12);
    println!("C double regressor vs Rust: worst relative difference {worst:e}");
}

#[test]
fn emitted_c_without_contraction_agrees_with_the_rust() {
    let exe = build_harness(Float::F64, Trig::Poly, &["-ffp-contract=off"]);
    compare_with_rust(&exe, 1e-12);
}

#[test]
fn emitted_c_with_folded_parameters_agrees_with_the_rust() {
    let p = Params::d3_1200();
    let exe = build_harness_with(&dir("folded"), Builder::all().params(p.fields()).fold_params(true), &[]);
    let states = consistent_states(&p, 61, 200, &Limits::default());
    let lines: Vec<_> = states.iter().enumerate().map(|(n, s)| (n % 3, None, *s)).collect();
    let (prepare, rows) = run(&exe, &p, &lines);
    assert_eq!(prepare, "prepare 0 0 0");
    let models = rust_models(&p);
    for ((model, _, s), (status, tau)) in lines.iter().zip(&rows) {
        assert_eq!(*status, 0);
        let want = models[*model].tau_mixed(s).unwrap();
        common::assert_close(tau, &want, 1e-12, 1e-12, &format!("folded model {model}"));
    }
}

#[test]
fn header_only_c_agrees_with_the_rust() {
    // All three headers in one translation unit, every function static
    // inline: no name may collide, and nothing may change but the linkage.
    let out = dir("inline");
    let exe = build_harness_with(&out, Builder::all().c_inline(true), &[]);
    assert!(!out.join("delta_f.c").exists(), "the header-only form writes no .c file");
    let worst = compare_with_rust(&exe, 1e-12);
    println!("header-only C vs Rust: worst relative difference {worst:e}");
    let (worst_tau, worst_state) = compare_forms_with_runtime(&exe, 1e-12);
    println!("header-only C joint and Cartesian vs runtime: {worst_tau:e}, {worst_state:e}");
    compare_forward_with_rust(&exe, 1e-12);
}

#[test]
fn emitted_c_in_float_stays_within_1e_4() {
    let exe = build_harness(Float::F32, Trig::Poly, &[]);
    let worst = compare_with_rust(&exe, 1e-4);
    println!("C float vs Rust f64: worst relative difference {worst:e}");
    let worst = compare_forward_with_rust(&exe, 1e-4);
    println!("C float forward dynamics, mass matrix, energies vs Rust f64: worst relative difference {worst:e}");
    let worst = compare_regressor_with_rust(&exe, 1e-4);
    println!("C float regressor vs Rust f64: worst relative difference {worst:e}");
    let exe = build_harness(Float::F32, Trig::Libm, &[]);
    let worst = compare_with_rust(&exe, 1e-4);
    println!("C float, the math library's trigonometry, vs Rust f64: worst relative difference {worst:e}");
}

#[test]
fn emitted_c_is_clean_under_sanitizers_and_returns_documented_statuses() {
    let exe = build_harness(Float::F64, Trig::Poly, GCC_SANITIZED);
    let p = Params::d3_1200();
    let good = consistent_states(&p, 8, 1, &Limits::default())[0];
    let mut nan = good;
    nan.xd[1] = f64::NAN;
    let mut inf = good;
    inf.th[2] = f64::INFINITY;
    let mut inconsistent = good;
    inconsistent.th[0] += 0.01;
    let mut lines = Vec::new();
    for model in 0..3 {
        lines.push((model, None, good));
        lines.push((model, None, nan));
        lines.push((model, None, inf));
        lines.push((model, None, inconsistent));
        lines.push((model, Some([f64::NAN, 0.0, 0.0]), good));
    }
    let (prepare, rows) = run(&exe, &p, &lines);
    assert_eq!(prepare, "prepare 0 0 0");
    let statuses: Vec<i32> = rows.iter().map(|r| r.0).collect();
    // DELTA_EINVAL for non-finite input, DELTA_EINCONSISTENT for the inconsistent state.
    assert_eq!(statuses, [0, 1, 1, 4, 1].repeat(3));

    // Singular: rods coplanar at th = 0, x = 0 when l2 = r + l1.
    let stretched = Params { l2: p.r() + p.l1, ..p };
    let zero = [0.0; 3];
    let flat = MixedState { x: zero, xd: zero, xdd: zero, th: zero, thd: zero, thdd: zero };
    let (prepare, rows) = run(&exe, &stretched, &[(0, None, flat), (1, None, flat), (2, Some([1.0; 3]), flat)]);
    assert_eq!(prepare, "prepare 0 0 0");
    assert_eq!(rows.iter().map(|r| r.0).collect::<Vec<_>>(), [2, 2, 2]);

    // Forward dynamics, the mass matrix and the energies: a non-finite
    // torque, angle or rate, a pose without forward kinematics, every elbow
    // on the Z axis (singular).
    let (th, thd, tau) = (good.th, good.thd, [-4.0, -5.0, -6.0]);
    let far = [2.3, 1.38, -0.07];
    let on_axis = [(-p.r() / p.l1).acos(); 3];
    let mut lines: Vec<RawLine> = Vec::new();
    for model in 0..3 {
        lines.push((model, 3, None, [th, thd, tau].concat()));
        lines.push((model, 3, None, [th, thd, [0.0, f64::NAN, 0.0]].concat()));
        lines.push((model, 3, Some([0.0, 0.0, f64::INFINITY]), [th, thd, tau].concat()));
        lines.push((model, 3, None, [far, thd, tau].concat()));
        lines.push((model, 3, None, [on_axis, thd, tau].concat()));
        lines.push((model, 4, None, [th, thd].concat()));
        lines.push((model, 4, None, [[f64::NEG_INFINITY, 0.0, 0.0], thd].concat()));
        lines.push((model, 4, None, [far, thd].concat()));
    }
    let (_, rows) = run_raw(&exe, &p, &lines);
    let statuses: Vec<i32> = rows.iter().map(|r| r.0).collect();
    assert_eq!(statuses, [0, 1, 1, 3, 2, 0, 1, 3].repeat(3));
    let energy: Vec<f64> = rows.iter().skip(5).step_by(8).flat_map(|r| [r.2[8]]).collect();
    assert_eq!(energy, [0.0; 3], "energy status at a good pose");

    // Invalid parameters: prepare refuses.
    for bad in [Params { l2: -1.0, ..p }, Params { r_e: 0.3, ..p }, Params { i1: f64::NAN, ..p }] {
        let (prepare, _) = run(&exe, &bad, &[]);
        assert_eq!(prepare, "prepare 1 1 1", "{bad:?}");
    }
}

#[test]
fn emitted_code_is_straight_line_without_allocation_or_unsafe() {
    let (_, rust) = Builder::all().rust_files().unwrap();
    let (_, c) = Builder::all().c_files().unwrap();
    for f in &rust {
        for line in f.text.lines().map(str::trim_start).filter(|l| !l.starts_with("//")) {
            for bad in ["for ", "while ", "loop {"] {
                assert!(!line.starts_with(bad), "{}: a loop: {line}", f.path);
            }
        }
        for bad in ["unsafe", "Vec<", "Box<", "panic!", "unwrap(", "static mut"] {
            assert!(!f.text.contains(bad), "{} contains `{bad}`", f.path);
        }
    }
    for f in &c {
        for bad in
            ["for (", "while (", "do {", "goto", "malloc", "free(", "printf", "static delta_real", "#include <stdio.h>"]
        {
            assert!(!f.text.contains(bad), "{} contains `{bad}`", f.path);
        }
        if f.path.ends_with(".c") {
            // One return point per function.
            let functions = f.text.matches("\n{").count();
            assert_eq!(f.text.matches("return ").count(), functions, "{}", f.path);
        }
    }
}

/// The joint and Cartesian entry points of the harness `exe` on 1,000 states
/// per robot, against the runtime's mixed form: the torques within `rel` of
/// the state's largest torque (at least 1 N m), the state returned within `rel`
/// of its group's largest entry (at least 1). Returns the worst of each.
fn compare_forms_with_runtime(exe: &Path, rel: f64) -> (f64, f64) {
    let (mut worst_tau, mut worst_state) = (0.0f64, 0.0f64);
    for (name, p) in common::param_sets() {
        let states = consistent_states(&p, 71, 1000, &Limits::default());
        let mut rng = SplitMix64::new(5);
        let lines: Vec<FormLine> = states
            .iter()
            .enumerate()
            .map(|(n, s)| (n % 3, 1 + n % 2, (n % 4 >= 2).then(|| rng.in_ball(20.0)), *s))
            .collect();
        let (prepare, rows) = run_forms(exe, &p, &lines);
        assert_eq!(prepare, "prepare 0 0 0");
        let s = delta_runtime::Simplified::<f64>::new(&p).unwrap();
        let f = delta_runtime::Full::<f64>::new(&p).unwrap();
        let fp = PaperForm::<f64>::new(&p).unwrap(); // M_fp has no hand-derived runtime: its mixed form
        let reference: [&dyn InverseDynamics<f64>; 3] = [&s, &f, &fp];
        for ((model, form, h, st), (status, tau, state)) in lines.iter().zip(&rows) {
            let what = format!("{name}: model {model} form {form}");
            assert_eq!(*status, 0, "{what}");
            let want = reference[*model].tau_mixed_ext(st, *h).unwrap();
            worst_tau = worst_tau.max(scaled_difference(tau, &want, rel, &what));
            let other = if *form == 1 { [st.x, st.xd, st.xdd] } else { [st.th, st.thd, st.thdd] };
            for (k, group) in other.iter().enumerate() {
                let got = &state[3 * k..3 * k + 3];
                worst_state = worst_state.max(scaled_difference(got, group, rel, &format!("{what}: state {k}")));
            }
        }
    }
    (worst_tau, worst_state)
}

/// The largest difference of `a` and `b` relative to their largest entry (at
/// least 1), asserted to be at most `rel`.
#[track_caller]
fn scaled_difference(a: &[f64], b: &[f64], rel: f64, what: &str) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let e = a.iter().zip(b).map(|(x, y)| (x - y).abs() / scale).fold(0.0, f64::max);
    assert!(e <= rel, "{what}: {a:?} vs {b:?} ({e:e} of {scale})");
    e
}

#[test]
fn emitted_c_joint_and_cartesian_entry_points_agree_with_the_runtime() {
    let exe = build_harness(Float::F64, Trig::Poly, GCC_SANITIZED);
    let (tau, state) = compare_forms_with_runtime(&exe, 1e-12);
    println!("C double joint and Cartesian vs runtime: torques {tau:e}, state {state:e}");
}

#[test]
fn emitted_c_joint_and_cartesian_entry_points_in_float_stay_within_1e_4() {
    let exe = build_harness(Float::F32, Trig::Poly, &[]);
    let (tau, state) = compare_forms_with_runtime(&exe, 1e-4);
    println!("C float joint and Cartesian vs runtime f64: torques {tau:e}, state {state:e}");
}

#[test]
fn emitted_c_gives_every_reference_vector_in_every_input_form() {
    reference_vectors_in_every_form(&build_harness(Float::F64, Trig::Poly, &[]), 1e-9);
}

/// The float build's guards see what the double build's see: every
/// unreachable reference pose is unreachable (3), not singular, in every
/// form, though float's singular thresholds are wider. So is every random
/// joint pose that the double build calls unreachable, among them the ones
/// whose elbows are nearly collinear (`gram_z` below float's singular
/// threshold: these were called singular while `gram_z` was tested first).
#[test]
fn the_float_build_calls_every_unreachable_pose_unreachable() {
    let float = build_harness(Float::F32, Trig::Poly, &[]);
    reference_vectors_in_every_form(&float, 1e-4);
    let double = build_harness(Float::F64, Trig::Poly, &[]);
    let p = Params::d3_1200();
    let mut rng = SplitMix64::new(32);
    let zero = [0.0; 3];
    let lines: Vec<FormLine> = (0..3000)
        .map(|k| {
            let th = common::folding_angles(&mut rng);
            (k % 3, 1, None, MixedState { x: zero, xd: zero, xdd: zero, th, thd: zero, thdd: zero })
        })
        .collect();
    let (_, want) = run_forms(&double, &p, &lines);
    let (_, got) = run_forms(&float, &p, &lines);
    let mut unreachable = 0;
    for (((model, _, _, s), w), g) in lines.iter().zip(&want).zip(&got) {
        if w.0 == 3 {
            unreachable += 1;
            assert_eq!(g.0, 3, "model {model}: the float build calls the unreachable pose {:?} {}", s.th, g.0);
        }
    }
    assert!(unreachable >= 200, "only {unreachable} of the poses are out of reach");
}

/// Every reference vector through the harness `exe` in all three forms:
/// the torques within a relative `tol`, the unreachable poses refused as such.
fn reference_vectors_in_every_form(exe: &Path, tol: f64) {
    let vectors = common::vectors::load();
    let zero = [0.0; 3];
    let mut checked = 0;
    // The harness reads one parameter set per run.
    let mut sets: Vec<Params> = Vec::new();
    for v in &vectors {
        if !sets.contains(&v.params) {
            sets.push(v.params);
        }
    }
    for p in &sets {
        let mut lines: Vec<FormLine> = Vec::new();
        let mut want: Vec<Result<[f64; 3], i32>> = Vec::new();
        for v in vectors.iter().filter(|v| v.params == *p) {
            checked += 1;
            match &v.reachable {
                Some(r) => {
                    for (m, tau) in [r.tau_s, r.tau_f, r.tau_fp].iter().enumerate() {
                        for form in 0..3 {
                            lines.push((m, form, r.h_ext, r.state));
                            want.push(Ok(*tau));
                        }
                    }
                }
                None => {
                    for m in 0..3 {
                        if let Some(x) = v.x {
                            lines.push((
                                m,
                                2,
                                None,
                                MixedState { x, xd: zero, xdd: zero, th: zero, thd: zero, thdd: zero },
                            ));
                            want.push(Err(3));
                        }
                        if let Some(th) = v.th {
                            lines.push((
                                m,
                                1,
                                None,
                                MixedState { x: zero, xd: zero, xdd: zero, th, thd: zero, thdd: zero },
                            ));
                            want.push(Err(3));
                        }
                    }
                }
            }
        }
        let (prepare, rows) = run_forms(exe, p, &lines);
        assert_eq!(prepare, "prepare 0 0 0");
        for (((m, form, _, _), w), (status, tau, _)) in lines.iter().zip(&want).zip(&rows) {
            match w {
                Ok(t) => {
                    assert_eq!(*status, 0, "model {m} form {form}");
                    common::assert_close(tau, t, tol, tol, &format!("reference vector, model {m} form {form}"));
                }
                Err(code) => assert_eq!(status, code, "unreachable reference pose, model {m} form {form}"),
            }
        }
    }
    assert!(checked >= 27, "only {checked} vectors");
}

#[test]
fn emitted_c_reports_unreachable_and_singular_poses_and_leaves_outputs_alone() {
    let exe = build_harness(Float::F64, Trig::Poly, GCC_SANITIZED);
    let p = Params::d3_1200();
    let zero = [0.0; 3];
    let at = |x: [f64; 3], th: [f64; 3]| MixedState { x, xd: zero, xdd: zero, th, thd: zero, thdd: zero };
    let mut lines = Vec::new();
    for model in 0..3 {
        // Cartesian: below the workspace (z = -2 m), above the base plane;
        // a non-finite input.
        lines.push((model, 2, None, at([0.0, 0.0, -2.0], zero)));
        lines.push((model, 2, None, at([0.0, 0.0, 0.2], zero)));
        lines.push((model, 2, None, at([f64::NAN, 0.0, -0.9], zero)));
        // Joint: angles whose three rod spheres do not meet; a non-finite input.
        lines.push((model, 1, None, at(zero, [2.3, 1.38, -0.07])));
        lines.push((model, 1, Some([f64::INFINITY, 0.0, 0.0]), at(zero, [0.4, 0.4, 0.4])));
    }
    let (prepare, rows) = run_forms(&exe, &p, &lines);
    assert_eq!(prepare, "prepare 0 0 0");
    let statuses: Vec<i32> = rows.iter().map(|r| r.0).collect();
    assert_eq!(statuses, [3, 3, 1, 3, 1].repeat(3), "DELTA_EUNREACHABLE, DELTA_EINVAL");
    for (status, tau, state) in &rows {
        assert!(tau.iter().chain(state).all(|v| *v == 0.0), "status {status}: outputs written on error");
    }
    // Singular, Cartesian: with l2 = r + l1 the platform at the origin has
    // every arm stretched horizontally, exactly on the workspace boundary.
    let stretched = Params { l2: p.r() + p.l1, ..p };
    let lines: Vec<FormLine> = (0..3).map(|m| (m, 2, None, at(zero, zero))).collect();
    let (prepare, rows) = run_forms(&exe, &stretched, &lines);
    assert_eq!(prepare, "prepare 0 0 0");
    assert_eq!(rows.iter().map(|r| r.0).collect::<Vec<_>>(), [2; 3], "DELTA_ESINGULAR");
    // Singular, joint: cos th_i = -r / l1 puts every elbow on the Z axis, so
    // the three rod spheres coincide (no unique platform position).
    let th = [(-p.r() / p.l1).acos(); 3];
    let mut lines: Vec<FormLine> = (0..3).map(|m| (m, 1, None, at(zero, th))).collect();
    // Elbows at radial distances rho, rho, -rho/2: their plane is vertical,
    // the two solutions level, and none is the lower one.
    let th = [0.1, 0.1, -0.05].map(|q: f64| ((q - p.r()) / p.l1).acos());
    lines.extend((0..3).map(|m| (m, 1, None, at(zero, th))));
    let (_, rows) = run_forms(&exe, &p, &lines);
    assert_eq!(rows.iter().map(|r| r.0).collect::<Vec<_>>(), [2; 6], "DELTA_ESINGULAR");
    // Rod 1 tangential, x - j'_1 = l2 e_t,1: M_fp's passive angles of arm 1
    // are undefined (singular in the mixed and joint forms, where M_s and
    // M_f are defined), and arm 1's pivot vanishes (singular for every
    // model in the Cartesian form).
    let (x, th) = common::tangential_rod_pose(&p);
    let lines: Vec<FormLine> = (0..3).flat_map(|m| (0..3).map(move |form| (m, form, None, at(x, th)))).collect();
    let (_, rows) = run_forms(&exe, &p, &lines);
    let statuses: Vec<i32> = rows.iter().map(|r| r.0).collect();
    assert_eq!(statuses, [0, 0, 2, 0, 0, 2, 2, 2, 2], "M_s, M_f, M_fp in the mixed, joint and Cartesian forms");
}

/// As for the Rust: each input of each C entry point, one at a time, NaN,
/// +inf or -inf, gives DELTA_EINVAL and leaves the outputs alone, although
/// only the outputs are tested (and the inputs no output reads).
#[test]
fn emitted_c_refuses_every_non_finite_input_of_every_entry_point() {
    let exe = build_harness(Float::F64, Trig::Poly, GCC_SANITIZED);
    let p = Params::d3_1200();
    let st = consistent_states(&p, 41, 1, &Limits::default())[0];
    let mut lines: Vec<FormLine> = Vec::new();
    for model in 0..3 {
        for form in 0..3 {
            // The positions of the form's inputs among the 18 of the mixed state.
            let own: Vec<usize> = match form {
                0 => (0..18).collect(),
                1 => (9..18).collect(),
                _ => (0..9).collect(),
            };
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for with_force in [false, true] {
                    let mut slots: Vec<Option<usize>> = own.iter().map(|&k| Some(k)).collect();
                    if with_force {
                        slots.extend([None, None, None]); // the force, below
                    }
                    for (n, slot) in slots.iter().enumerate() {
                        let mut v: Vec<f64> = [st.x, st.xd, st.xdd, st.th, st.thd, st.thdd].concat();
                        let mut h = with_force.then_some([1.0, -2.0, 3.0]);
                        match (slot, h.as_mut()) {
                            (Some(k), _) => v[*k] = bad,
                            (None, Some(h)) => h[n - own.len()] = bad,
                            (None, None) => unreachable!(),
                        }
                        let t = |j: usize| [v[j], v[j + 1], v[j + 2]];
                        let s = MixedState { x: t(0), xd: t(3), xdd: t(6), th: t(9), thd: t(12), thdd: t(15) };
                        lines.push((model, form, h, s));
                    }
                }
            }
        }
    }
    let (prepare, rows) = run_forms(&exe, &p, &lines);
    assert_eq!(prepare, "prepare 0 0 0");
    assert_eq!(rows.len(), 3 * 3 * (18 + 21 + 2 * (9 + 12)));
    for ((model, form, h, _), (status, tau, state)) in lines.iter().zip(&rows) {
        assert_eq!(*status, 1, "model {model} form {form} force {h:?}: DELTA_EINVAL");
        // The mixed form returns no state (the harness echoes its input there).
        let returned: &[f64] = if *form == 0 { &[] } else { state };
        assert!(tau.iter().chain(returned).all(|v| *v == 0.0), "model {model} form {form}: outputs written on error");
    }
    // Forward dynamics (th, thd, tau and the force), the mass matrix (th)
    // and the energies (th, thd).
    let tau = [-4.0, -5.0, -6.0];
    let mut lines: Vec<RawLine> = Vec::new();
    for model in 0..3 {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..12 {
                let mut v = [st.th, st.thd, tau].concat();
                let mut h = [1.0, -2.0, 3.0];
                match v.get_mut(k) {
                    Some(x) => *x = bad,
                    None => h[k - 9] = bad,
                }
                lines.push((model, 3, Some(h), v.clone()));
                if k < 6 {
                    lines.push((model, 4, None, v[..6].to_vec()));
                }
            }
        }
    }
    let (_, rows) = run_raw(&exe, &p, &lines);
    assert_eq!(rows.len(), 3 * 3 * (12 + 6));
    for ((model, form, _, v), (status, first, rest)) in lines.iter().zip(&rows) {
        let what = format!("model {model} form {form} input {v:?}");
        if *form == 3 {
            assert_eq!(*status, 1, "{what}: DELTA_EINVAL");
            assert!(first.iter().chain(rest).all(|x| *x == 0.0), "{what}: outputs written on error");
        } else {
            // The mass matrix reads th only; the energies th and thd.
            let th_bad = v[..3].iter().any(|x| !x.is_finite());
            assert_eq!(*status, if th_bad { 1 } else { 0 }, "{what}: mass matrix");
            assert_eq!(rest[8], 1.0, "{what}: energies DELTA_EINVAL");
        }
    }
}

/// The angles at which the C and Rust kernels are compared: a grid over the
/// polynomial range and past its ends (the libm path), and the ends.
fn kernel_angles(limit: f64) -> Vec<f64> {
    let mut v: Vec<f64> = (0..=4000).map(|i| 1.5 * limit * (f64::from(i) / 2000.0 - 1.0)).collect();
    v.extend([limit, -limit, 0.0, 1e-300, core::f64::consts::FRAC_PI_2, -core::f64::consts::PI]);
    v
}

/// Compiles `tests/c/<program>.c` with the strict flags against the common
/// header of `builder`'s C, feeds it `input` and returns the rows it prints,
/// each split into numbers.
fn run_filter(builder: Builder, name: &str, program: &str, input: &[f64]) -> Vec<Vec<f64>> {
    let out = dir(name);
    let (_, files) = builder.c_files().unwrap();
    write_all(&out, &files).unwrap();
    let exe = out.join(program);
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/c/{program}.c"));
    // With the table kernel, its table's definition.
    let table: Vec<PathBuf> = files.iter().filter(|f| f.path == "delta_trig.c").map(|f| out.join(&f.path)).collect();
    let o = Command::new("gcc")
        .args(GCC_STRICT)
        .arg("-I")
        .arg(&out)
        .arg(&src)
        .args(&table)
        .arg("-o")
        .arg(&exe)
        .arg("-lm")
        .output()
        .expect("gcc runs");
    assert!(o.status.success(), "gcc failed:\n{}", String::from_utf8_lossy(&o.stderr));
    let text: String = input.iter().map(|x| format!("{x:e}\n")).collect();
    let mut child = Command::new(&exe).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(text.as_bytes()).unwrap();
    let text = String::from_utf8(child.wait_with_output().unwrap().stdout).unwrap();
    let rows: Vec<Vec<f64>> = text.lines().map(|l| l.split(' ').map(|t| t.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), input.len(), "{program}: a row per input");
    rows
}

#[test]
fn emitted_c_sine_and_cosine_are_the_rust_kernel_bit_for_bit() {
    use delta_runtime::trig::{cells, sin_cos, F32, F64};
    for float in [Float::F64, Float::F32] {
        let builder = Builder::new(delta_codegen::Model::Simplified).float(float).trig(Trig::Poly);
        let limit = if float == Float::F64 { F64.limit } else { F32.limit };
        let angles = kernel_angles(limit);
        let rows = run_filter(builder, &format!("sincos-{float:?}"), "sincos", &angles);
        for (&x, row) in angles.iter().zip(&rows) {
            let (s, c) = (row[0], row[1]);
            let want = match float {
                Float::F64 => sin_cos(x, &F64, &cells::F64),
                Float::F32 => {
                    let (s, c) = sin_cos(x as f32, &F32, &cells::F32);
                    (f64::from(s), f64::from(c))
                }
            };
            assert_eq!((s.to_bits(), c.to_bits()), (want.0.to_bits(), want.1.to_bits()), "{float:?} at {x:e}");
        }
    }
}

#[test]
fn emitted_c_sign_is_the_rust_sign_at_zero_nan_and_the_infinities() {
    use delta_runtime::Real;
    // The direction of Coulomb friction: a C written without branches must
    // still give +0 at rest (either zero) and for NaN, and +-1 elsewhere,
    // down to the smallest subnormal.
    let values = [1.0, -1.0, 0.0, -0.0, 5e-324, -5e-324, 1e-40, -1e-40, 1e300, -1e300]
        .into_iter()
        .chain([f64::INFINITY, f64::NEG_INFINITY, f64::NAN])
        .collect::<Vec<f64>>();
    for float in [Float::F64, Float::F32] {
        let builder = Builder::new(delta_codegen::Model::Simplified).float(float);
        let rows = run_filter(builder, &format!("sign-{float:?}"), "sign", &values);
        for (&v, row) in values.iter().zip(&rows) {
            let want = match float {
                Float::F64 => v.sign(),
                Float::F32 => f64::from((v as f32).sign()),
            };
            assert_eq!(row[0].to_bits(), want.to_bits(), "{float:?} sign({v:e}) = {}, want {want}", row[0]);
        }
    }
}

#[test]
fn emitted_c_with_the_math_librarys_trigonometry_agrees_with_the_rust() {
    let out = dir("libm");
    let exe = build_harness_with(&out, Builder::all().trig(Trig::Libm), GCC_SANITIZED);
    let model = std::fs::read_to_string(out.join("delta_f.c")).unwrap();
    assert!(!model.contains("delta_sincos") && model.contains("sin("), "the libm build calls sin and cos");
    let worst = compare_with_rust(&exe, 1e-12);
    println!("C with libm trigonometry vs Rust (table kernel): worst relative difference {worst:e}");
    compare_forms_with_runtime(&exe, 1e-12);
    reference_vectors_in_every_form(&exe, 1e-9);
}
