//! The emitted Structured Text, run by the test interpreter of its subset
//! (`tests/it/common/st.rs`): every entry point of every model against the
//! generated Rust on consistent states of three robots (1e-12 relative,
//! LREAL), the status codes of bad input, unreachable, singular and
//! inconsistent states, and a broken file refused by the parser or caught by
//! the numbers.

use crate::common;

use crate::common::param_sets;
use crate::common::st::{Program, Value};
use delta_codegen::Builder;
use delta_codegen::Model;
use delta_generated::{Full, PaperForm, Simplified};
use delta_runtime::sample::{consistent_states, Limits, SplitMix64};
use delta_runtime::{Error, ForwardDynamics, InverseDynamics, JointState, MixedState, Params, Regressor};

trait Generated: InverseDynamics<f64> + ForwardDynamics<f64> + Regressor<f64> {}
impl<T: InverseDynamics<f64> + ForwardDynamics<f64> + Regressor<f64>> Generated for T {}

fn rust(model: Model, p: &Params) -> Box<dyn Generated> {
    match model {
        Model::Simplified => Box::new(Simplified::<f64>::new(p).unwrap()),
        Model::Full => Box::new(Full::<f64>::new(p).unwrap()),
        Model::PaperForm => Box::new(PaperForm::<f64>::new(p).unwrap()),
    }
}

/// The common file and each model's file, as the generator writes them.
fn files() -> Vec<(String, String)> {
    Builder::all().st_files().unwrap().1.into_iter().map(|f| (f.path, f.text)).collect()
}

fn program(files: &[(String, String)], model: Model) -> Program {
    let text = |name: &str| files.iter().find(|f| f.0 == name).map(|f| f.1.as_str()).unwrap();
    Program::parse(&[text("delta_common.st"), text(&format!("delta_{}.st", model.short_name()))]).unwrap()
}

/// The model's coefficients from `delta_<m>_prepare`, and its status.
fn prepare(prog: &Program, model: Model, p: &Params) -> (i64, Value) {
    let m = model.short_name();
    let params = prog.make("delta_params", &p.fields()).unwrap();
    let k = prog.make(&format!("delta_{m}_coeffs"), &[]).unwrap();
    let (status, args) = prog.call(&format!("delta_{m}_prepare"), vec![params, k]).unwrap();
    (status_of(&status), args[1].clone())
}

fn status_of(v: &Value) -> i64 {
    match v {
        Value::Real(x) => *x as i64,
        other => panic!("status {other:?}"),
    }
}

fn arr(v: [f64; 3]) -> Value {
    Value::Array(v.to_vec())
}

/// Calls entry point `entry` with the input groups `inputs`, `n` results
/// and `states` state outputs (and `with_state` when there are any): the
/// status, the results and the state outputs.
fn call(
    prog: &Program,
    model: Model,
    k: &Value,
    entry: &str,
    inputs: &[[f64; 3]],
    n: usize,
    states: usize,
) -> (i64, Vec<f64>, Vec<Vec<f64>>) {
    let mut args: Vec<Value> = inputs.iter().map(|v| arr(*v)).collect();
    if states > 0 {
        args.push(Value::Bool(true));
    }
    args.push(k.clone());
    args.push(Value::Array(vec![0.0; n]));
    let (status, out) = prog.call(&format!("delta_{}_{entry}", model.short_name()), args).unwrap();
    let base = inputs.len() + usize::from(states > 0) + 1;
    let real = |v: &Value| match v {
        Value::Array(a) => a.clone(),
        other => panic!("{other:?}"),
    };
    (status_of(&status), real(&out[base]), out[base + 1..].iter().map(real).collect())
}

/// `|a - b|` relative to the largest of `b` (at least 1).
fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / scale).fold(0.0, f64::max)
}

#[test]
fn every_entry_point_agrees_with_the_generated_rust() {
    // 1,000 states on the robot with friction, 100 on the others.
    every_entry_point_within(&files(), 1e-12, 1e-9, &|set| if set == "alt1" { 1000 } else { 100 });
}

#[test]
fn every_entry_point_of_the_real_build_in_f32_arithmetic_stays_within_1e_4() {
    let files = Builder::all().float(delta_codegen::emit::Float::F32).st_files().unwrap().1;
    let files: Vec<(String, String)> = files.into_iter().map(|f| (f.path, f.text)).collect();
    assert!(files[1].1.contains("OF REAL") && !files[1].1.contains("LREAL"));
    every_entry_point_within(&files, 1e-4, 1e-4, &|_| 100);
}

/// Every entry point of every model on consistent states of the parameter
/// sets (`n(set)` of each), against the generated Rust in `f64`: the results
/// within `tol` and the other half of the state within `state_tol`,
/// relative to the largest of each (at least 1).
fn every_entry_point_within(files: &[(String, String)], tol: f64, state_tol: f64, n: &dyn Fn(&str) -> usize) {
    for model in Model::ALL {
        let prog = program(files, model);
        let mut worst = 0.0f64;
        for (set, p) in param_sets() {
            let (status, k) = prepare(&prog, model, &p);
            assert_eq!(status, 0, "{set}: prepare");
            let r = rust(model, &p);
            let mut rng = SplitMix64::new(17);
            for st in consistent_states(&p, 91, n(set), &Limits::default()) {
                let MixedState { x, xd, xdd, th, thd, thdd } = st;
                let h = rng.in_ball(20.0);
                let mut check = |what: &str, got: (i64, Vec<f64>, Vec<Vec<f64>>), want: &[f64], state: &[[f64; 3]]| {
                    assert_eq!(got.0, 0, "{set} {model} {what}");
                    let e = rel(&got.1, want);
                    assert!(e <= tol, "{set} {model} {what}: {:?} vs {want:?} ({e:e})", got.1);
                    for (g, w) in got.2.iter().zip(state) {
                        assert!(rel(g, w) <= state_tol, "{set} {model} {what}: state {g:?} vs {w:?}");
                    }
                    worst = worst.max(e);
                };
                let tau = r.tau_mixed(&st).unwrap();
                check("tau_mixed", call(&prog, model, &k, "tau_mixed", &[x, xd, xdd, th, thd, thdd], 3, 0), &tau, &[]);
                let tau = r.tau_mixed_ext(&st, Some(h)).unwrap();
                let got = call(&prog, model, &k, "tau_mixed_ext", &[x, xd, xdd, th, thd, thdd, h], 3, 0);
                check("tau_mixed_ext", got, &tau, &[]);
                let tau = r.tau_joint_ext(&st.joint(), Some(h)).unwrap();
                let got = call(&prog, model, &k, "tau_joint_ext", &[th, thd, thdd, h], 3, 3);
                check("tau_joint_ext", got, &tau, &[x, xd, xdd]);
                let tau = r.tau_cartesian(&st.cartesian()).unwrap();
                let got = call(&prog, model, &k, "tau_cartesian", &[x, xd, xdd], 3, 3);
                check("tau_cartesian", got, &tau, &[th, thd, thdd]);
                let torque = [0; 3].map(|_| rng.uniform(-40.0, 40.0));
                let acc = r.forward_joint_ext(&th, &thd, &torque, Some(h)).unwrap();
                let got = call(&prog, model, &k, "forward_joint_ext", &[th, thd, torque, h], 3, 3);
                assert!(rel(&got.1, &acc) <= tol, "{set} {model} forward: {:?} vs {acc:?}", got.1);
                let a = r.mass_joint(&th).unwrap();
                check("mass_joint", call(&prog, model, &k, "mass_joint", &[th], 9, 0), &a, &[]);
                let e = r.energy_joint(&th, &thd).unwrap();
                check("energy_joint", call(&prog, model, &k, "energy_joint", &[th, thd], 2, 0), &e, &[]);
                let y = r.regressor_mixed(&st).unwrap();
                let got = call(&prog, model, &k, "regressor_mixed", &[x, xd, xdd, th, thd, thdd], 51, 0);
                check("regressor_mixed", got, &y, &[]);
                let y = r.regressor_joint(&st.joint()).unwrap();
                check("regressor_joint", call(&prog, model, &k, "regressor_joint", &[th, thd, thdd], 51, 0), &y, &[]);
            }
        }
        println!("{model}: Structured Text vs Rust (tolerance {tol:e}), worst relative difference {worst:e}");
    }
}

#[test]
fn folded_and_real_builds_parse_and_agree() {
    // Folded parameters (the D3-1200's), LREAL: the same torques; REAL,
    // folded or not, in f32 arithmetic: within 1e-4.
    let p = Params::d3_1200();
    let f32 = delta_codegen::emit::Float::F32;
    let folded = Builder::all().params(p.fields()).fold_params(true);
    let variants = [
        ("folded", folded.clone().st_files().unwrap().1, 1e-12),
        ("f32", Builder::all().float(f32).st_files().unwrap().1, 1e-4),
        ("folded-f32", folded.float(f32).st_files().unwrap().1, 1e-4),
    ];
    for (name, files, tol) in variants {
        let files: Vec<(String, String)> = files.into_iter().map(|f| (f.path, f.text)).collect();
        for model in Model::ALL {
            let prog = program(&files, model);
            let (status, k) = prepare(&prog, model, &p);
            assert_eq!(status, 0);
            if name.starts_with("folded") {
                // Another robot (a longer arm and a payload) is refused, not
                // computed with the folded one's values.
                let other = Params { l1: 0.5, m_p: 5.0, ..p };
                assert_eq!(prepare(&prog, model, &other).0, 1, "{name} {model} accepted another robot");
            }
            let r = rust(model, &p);
            for st in consistent_states(&p, 23, 50, &Limits::default()) {
                let MixedState { x, xd, xdd, th, thd, thdd } = st;
                let got = call(&prog, model, &k, "tau_mixed", &[x, xd, xdd, th, thd, thdd], 3, 0);
                assert_eq!(got.0, 0);
                let e = rel(&got.1, &r.tau_mixed(&st).unwrap());
                assert!(e <= tol, "{model}: {e:e}");
            }
        }
    }
}

/// The REAL build's guards, in f32 arithmetic, see what the double build's
/// see: every random joint pose that the generated Rust in f64 calls
/// unreachable is unreachable (3) here too, not singular, though float's
/// singular thresholds are wider (as in tests/it/emitted_c.rs for the C).
#[test]
fn the_real_build_calls_every_unreachable_joint_pose_unreachable() {
    let files = Builder::all().float(delta_codegen::emit::Float::F32).st_files().unwrap().1;
    let files: Vec<(String, String)> = files.into_iter().map(|f| (f.path, f.text)).collect();
    let p = Params::d3_1200();
    let mut rng = SplitMix64::new(32);
    let zero = [0.0; 3];
    let mut unreachable = 0;
    for model in Model::ALL {
        let prog = program(&files, model);
        let (_, k) = prepare(&prog, model, &p);
        let r = rust(model, &p);
        for _ in 0..400 {
            let th = common::folding_angles(&mut rng);
            let want = r.tau_joint(&JointState { th, thd: zero, thdd: zero });
            if matches!(want, Err(Error::Unreachable { .. })) {
                unreachable += 1;
                let got = call(&prog, model, &k, "tau_joint", &[th, zero, zero], 3, 3).0;
                assert_eq!(got, 3, "{model}: the REAL build calls the unreachable pose {th:?} {got}");
            }
        }
    }
    assert!(unreachable >= 50, "only {unreachable} of the poses are out of reach");
}

#[test]
fn statuses_are_the_c_codes() {
    let files = files();
    let p = Params::d3_1200();
    for model in Model::ALL {
        let prog = program(&files, model);
        let (_, k) = prepare(&prog, model, &p);
        let st = consistent_states(&p, 5, 1, &Limits::default())[0];
        let MixedState { x, xd, xdd, th, thd, thdd } = st;
        let status =
            |entry: &str, inputs: &[[f64; 3]], states: usize| call(&prog, model, &k, entry, inputs, 3, states).0;
        let mut nan = xd;
        nan[1] = f64::NAN;
        assert_eq!(status("tau_mixed", &[x, nan, xdd, th, thd, thdd], 0), 1, "{model}: NaN");
        assert_eq!(status("tau_cartesian", &[[0.0, 0.0, -2.0], xd, xdd], 3), 3, "{model}: unreachable");
        assert_eq!(status("tau_joint", &[[2.3, 1.38, -0.07], thd, thdd], 3), 3, "{model}: no FK solution");
        let on_axis = [(-p.r() / p.l1).acos(); 3];
        assert_eq!(status("tau_joint", &[on_axis, thd, thdd], 3), 2, "{model}: singular");
        let mut off = x;
        off[2] += 0.01;
        assert_eq!(status("tau_mixed", &[off, xd, xdd, th, thd, thdd], 0), 4, "{model}: inconsistent");
        let mut inf = thd;
        inf[0] = f64::INFINITY;
        assert_eq!(status("tau_joint", &[th, inf, thdd], 3), 1, "{model}: infinite rate");
        // Invalid parameters.
        let params = prog.make("delta_params", &Params { l2: -1.0, ..p }.fields()).unwrap();
        let kz = prog.make(&format!("delta_{}_coeffs", model.short_name()), &[]).unwrap();
        let (s, _) = prog.call(&format!("delta_{}_prepare", model.short_name()), vec![params, kz]).unwrap();
        assert_eq!(status_of(&s), 1, "{model}: invalid parameters");
    }
}

#[test]
fn a_broken_file_fails_the_parser_or_the_numbers() {
    let files = files();
    let model_file = files.iter().find(|f| f.0 == "delta_f.st").unwrap().1.clone();
    let common = files.iter().find(|f| f.0 == "delta_common.st").unwrap().1.clone();
    // A statement without its terminator, and an END_IF left out.
    let first = model_file.find(";\n").unwrap();
    let no_semicolon = format!("{}{}", &model_file[..first], &model_file[first + 1..]);
    assert!(Program::parse(&[&common, &no_semicolon]).is_err());
    let no_end_if = model_file.replacen("END_IF;\n", "\n", 1);
    assert!(Program::parse(&[&common, &no_end_if]).is_err());
    // A coefficient's factor changed: it parses, and the torques are wrong.
    let wrong = model_file.replacen(" * LREAL#0.5", " * LREAL#0.49", 1);
    assert_ne!(wrong, model_file);
    let prog = Program::parse(&[&common, &wrong]).unwrap();
    let p = Params::d3_1200();
    let (_, k) = prepare(&prog, Model::Full, &p);
    let r = Full::<f64>::new(&p).unwrap();
    let differs = consistent_states(&p, 3, 20, &Limits::default()).iter().any(|st| {
        let MixedState { x, xd, xdd, th, thd, thdd } = *st;
        let got = call(&prog, Model::Full, &k, "tau_mixed", &[x, xd, xdd, th, thd, thdd], 3, 0);
        got.0 != 0 || rel(&got.1, &r.tau_mixed(st).unwrap()) > 1e-12
    });
    assert!(differs, "the altered file should compute other torques");
}

/// The common file and M_s's, with `change` made to one of them: the
/// change must happen, the result parse leniently (as TwinCAT and CODESYS
/// read it) and be refused in strict mode with a message that holds `says`.
fn refused_in_strict_mode(file: &str, change: &dyn Fn(&str) -> String, says: &str) {
    let files = files();
    let text = |name: &str| files.iter().find(|f| f.0 == name).unwrap().1.clone();
    let (mut common, mut model) = (text("delta_common.st"), text("delta_s.st"));
    assert!(Program::parse(&[&common, &model]).is_ok(), "the emitted files are strict IEC");
    let target = if file == "delta_common.st" { &mut common } else { &mut model };
    let changed = change(target);
    assert_ne!(&changed, target, "nothing changed");
    *target = changed;
    Program::parse_lenient(&[&common, &model]).unwrap_or_else(|e| panic!("the lenient reading refuses it: {e}"));
    let e = Program::parse(&[&common, &model]).expect_err("strict mode accepted it");
    assert!(e.contains(says), "{e}");
}

#[test]
fn strict_mode_refuses_an_end_if_without_its_semicolon() {
    refused_in_strict_mode("delta_s.st", &|t| t.replacen("END_IF;\n", "END_IF\n", 1), "END_IF without its ';'");
}

#[test]
fn strict_mode_refuses_an_end_struct_without_its_semicolon() {
    refused_in_strict_mode(
        "delta_common.st",
        &|t| t.replacen("END_STRUCT;\n", "END_STRUCT\n", 1),
        "END_STRUCT without its ';'",
    );
}

#[test]
fn strict_mode_refuses_a_function_that_reads_a_global() {
    refused_in_strict_mode(
        "delta_s.st",
        &|t| t.replacen("INT#1 (* DELTA_EINVAL *)", "DELTA_EINVAL", 1),
        "reads the global DELTA_EINVAL",
    );
}

#[test]
fn strict_mode_refuses_an_anonymous_array_passed_between_functions() {
    refused_in_strict_mode(
        "delta_s.st",
        &|t| t.replacen("    th : delta_vec3;", "    th : ARRAY[0..2] OF LREAL;", 1),
        "anonymous ARRAY",
    );
}

#[test]
fn strict_mode_refuses_an_untyped_literal() {
    refused_in_strict_mode("delta_s.st", &|t| t.replacen("LREAL#0.5", "0.5", 1), "untyped literal 0.5");
}

#[test]
fn strict_mode_refuses_a_line_longer_than_200_characters() {
    // The parameter rules, one per line, joined into one.
    refused_in_strict_mode("delta_common.st", &|t| t.replace("\n        AND ", " AND "), "more than 200");
}

/// A caller's function as a PLC program writes one: the state outputs left
/// out of one call and bound with `=>` in another.
const CALLER: &str = "FUNCTION caller : LREAL
VAR_INPUT
    th : delta_vec3;
    with_state : BOOL;
END_VAR
VAR_IN_OUT
    k : delta_s_coeffs;
END_VAR
VAR
    zero, tau, x : delta_vec3;
    status : INT;
END_VAR
IF with_state THEN
    status := delta_s_tau_joint(th := th, thd := zero, thdd := zero, with_state := TRUE, k := k, tau := tau,
        x_out => x);
    caller := x[2];
ELSE
    status := delta_s_tau_joint(th := th, thd := zero, thdd := zero, with_state := FALSE, k := k, tau := tau);
    caller := tau[0];
END_IF;
END_FUNCTION
";

#[test]
fn a_call_may_leave_the_state_outputs_out() {
    let files = files();
    let text = |name: &str| files.iter().find(|f| f.0 == name).unwrap().1.as_str();
    let prog = Program::parse(&[text("delta_common.st"), text("delta_s.st"), CALLER]).unwrap();
    let p = Params::d3_1200();
    let (_, k) = prepare(&prog, Model::Simplified, &p);
    let th = [0.3, 0.5, 0.7];
    let r = rust(Model::Simplified, &p);
    let zero = [0.0; 3];
    let want = r.tau_joint(&JointState { th, thd: zero, thdd: zero }).unwrap();
    let x = delta_runtime::kinematics::forward_kinematics(&p, th).unwrap();
    for (with_state, expected) in [(false, want[0]), (true, x[2])] {
        let (got, _) = prog.call("caller", vec![arr(th), Value::Bool(with_state), k.clone()]).unwrap();
        let Value::Real(got) = got else { panic!("{got:?}") };
        assert!((got - expected).abs() <= 1e-12 * expected.abs().max(1.0), "with_state {with_state}: {got} {expected}");
    }
}
