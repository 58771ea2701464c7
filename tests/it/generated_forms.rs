//! The generated joint-space and Cartesian entry points (kinematics fused into
//! the straight-line code) against the hand-derived runtime's generic
//! kinematics, the reference vectors in all three input forms, and the state
//! they return on request.

use crate::common;

use crate::common::{assert_close, param_sets, tangential_rod_pose};
use delta_generated::{Full, PaperForm, Simplified};
use delta_runtime::sample::{consistent_states, Limits, SplitMix64};
use delta_runtime::{CartesianState, Error, InverseDynamics, JointState, Params};

fn generated(p: &Params) -> [Box<dyn InverseDynamics<f64>>; 3] {
    [
        Box::new(Simplified::<f64>::new(p).unwrap()),
        Box::new(Full::<f64>::new(p).unwrap()),
        Box::new(PaperForm::<f64>::new(p).unwrap()),
    ]
}

/// The same models generated with `--trig libm`.
fn generated_libm(p: &Params) -> [Box<dyn InverseDynamics<f64>>; 3] {
    use delta_generated::libm_trig::{full, paper_form, simplified};
    [
        Box::new(simplified::Simplified::<f64>::new(p).unwrap()),
        Box::new(full::Full::<f64>::new(p).unwrap()),
        Box::new(paper_form::PaperForm::<f64>::new(p).unwrap()),
    ]
}

/// Both trigonometry settings.
fn generated_both(p: &Params) -> [[Box<dyn InverseDynamics<f64>>; 3]; 2] {
    [generated(p), generated_libm(p)]
}

#[test]
fn joint_and_cartesian_entry_points_match_the_runtime() {
    for ((name, p), g) in param_sets().into_iter().flat_map(|(n, p)| generated_both(&p).map(move |g| ((n, p), g))) {
        let runtime_s = delta_runtime::Simplified::<f64>::new(&p).unwrap();
        let runtime_f = delta_runtime::Full::<f64>::new(&p).unwrap();
        let mut rng = SplitMix64::new(9);
        for (n, st) in consistent_states(&p, 29, 1000, &Limits::default()).iter().enumerate() {
            let h = (n % 2 == 1).then(|| rng.in_ball(20.0));
            // The runtime's joint and Cartesian paths go through its generic
            // kinematics; M_fp has no hand-derived model, so its mixed form
            // (already held to the oracle) is the reference.
            let want = [
                runtime_s.tau_joint_ext(&st.joint(), h).unwrap(),
                runtime_f.tau_joint_ext(&st.joint(), h).unwrap(),
                g[2].tau_mixed_ext(st, h).unwrap(),
            ];
            for (m, model) in g.iter().enumerate() {
                let joint = model.tau_joint_ext(&st.joint(), h).unwrap();
                let cart = model.tau_cartesian_ext(&st.cartesian(), h).unwrap();
                assert_close(&joint, &want[m], 1e-12, 1e-12, &format!("{name} model {m} joint"));
                assert_close(&cart, &want[m], 1e-12, 1e-12, &format!("{name} model {m} cartesian"));
            }
        }
    }
}

#[test]
fn every_reference_vector_in_every_input_form() {
    let vectors = common::vectors::load();
    let mut checked = 0;
    for (v, g) in vectors.iter().flat_map(|v| generated_both(&v.params).map(move |g| (v, g))) {
        match &v.reachable {
            Some(r) => {
                for (m, want) in [r.tau_s, r.tau_f, r.tau_fp].iter().enumerate() {
                    let s = &r.state;
                    let forms = [
                        g[m].tau_mixed_ext(s, r.h_ext).unwrap(),
                        g[m].tau_joint_ext(&s.joint(), r.h_ext).unwrap(),
                        g[m].tau_cartesian_ext(&s.cartesian(), r.h_ext).unwrap(),
                    ];
                    for (f, tau) in forms.iter().enumerate() {
                        assert_close(tau, want, 1e-9, 1e-9, &format!("vector {} model {m} form {f}", v.id));
                    }
                }
            }
            None => {
                for model in &g {
                    if let Some(x) = v.x {
                        let cs = CartesianState { x, xd: [0.0; 3], xdd: [0.0; 3] };
                        let got = model.tau_cartesian(&cs);
                        assert!(matches!(got, Err(Error::Unreachable { arm: Some(_) })), "vector {}: {got:?}", v.id);
                    }
                    if let Some(th) = v.th {
                        let js = JointState { th, thd: [0.0; 3], thdd: [0.0; 3] };
                        assert_eq!(model.tau_joint(&js), Err(Error::Unreachable { arm: None }), "vector {}", v.id);
                    }
                }
            }
        }
        checked += 1;
    }
    assert!(checked >= 2 * 27, "only {checked} vectors in both trigonometry settings");
}

#[test]
fn the_joint_state_of_a_cartesian_call_round_trips_through_the_joint_entry_point() {
    for (name, p) in param_sets() {
        let f = Full::<f64>::new(&p).unwrap();
        for st in consistent_states(&p, 31, 300, &Limits::default()) {
            let (tau_c, joint) = f.tau_cartesian_and_joint(&st.cartesian()).unwrap();
            assert_close(
                &[joint.th, joint.thd, joint.thdd].concat(),
                &[st.th, st.thd, st.thdd].concat(),
                1e-9,
                1e-9,
                name,
            );
            let (tau_j, cart) = f.tau_joint_and_cartesian(&joint).unwrap();
            assert_close(&tau_j, &tau_c, 1e-12, 1e-12, &format!("{name}: tau"));
            assert_close(&cart.x, &st.x, 0.0, 1e-12, &format!("{name}: x"));
            assert_close(&[cart.xd, cart.xdd].concat(), &[st.xd, st.xdd].concat(), 1e-9, 1e-9, name);
        }
    }
}

#[test]
fn unreachable_singular_and_non_finite_poses_are_errors() {
    let p = Params::d3_1200();
    let zero = [0.0; 3];
    for model in generated(&p) {
        let cart = |x: [f64; 3]| CartesianState { x, xd: zero, xdd: zero };
        assert_eq!(model.tau_cartesian(&cart([0.0, 0.0, -2.0])), Err(Error::Unreachable { arm: Some(1) }));
        assert!(matches!(model.tau_cartesian(&cart([0.0, 0.0, 0.2])), Err(Error::Unreachable { arm: Some(_) })));
        assert_eq!(model.tau_cartesian(&cart([0.0, f64::NAN, -0.9])), Err(Error::InvalidInput));
        let joint = |th: [f64; 3]| JointState { th, thd: zero, thdd: zero };
        assert_eq!(model.tau_joint(&joint([2.3, 1.38, -0.07])), Err(Error::Unreachable { arm: None }));
        assert_eq!(model.tau_joint(&joint([0.4, f64::INFINITY, 0.4])), Err(Error::InvalidInput));
        // docs/model.md's check values, from all three entry points.
        let rest = cart([0.0, 0.0, -0.9]);
        let tau = model.tau_cartesian(&rest).unwrap();
        let th = delta_runtime::kinematics::inverse_kinematics(&p, rest.x).unwrap();
        assert_close(&model.tau_joint(&joint(th)).unwrap(), &tau, 1e-12, 1e-12, "joint vs cartesian at rest");
    }
    // On the workspace boundary (l2 = r + l1, platform at the origin: every
    // arm stretched horizontally) both entry points report the singularity.
    let stretched = Params { l2: p.r() + p.l1, ..p };
    for model in generated(&stretched) {
        assert_eq!(model.tau_cartesian(&CartesianState { x: zero, xd: zero, xdd: zero }), Err(Error::Singular));
    }
    // cos th_i = -r / l1 puts every elbow on the Z axis: the rod spheres coincide.
    let th = [(-p.r() / p.l1).acos(); 3];
    for model in generated(&p) {
        assert_eq!(model.tau_joint(&JointState { th, thd: zero, thdd: zero }), Err(Error::Singular));
    }
    // Elbows at radial distances rho, rho, -rho/2 (rho_i = r + l1 cos th_i):
    // their plane is vertical (n_z = 0), the two solutions are level and none
    // is the lower one. The hand-derived runtime agrees.
    let rho = 0.1;
    let th = [rho, rho, -rho / 2.0].map(|q: f64| ((q - p.r()) / p.l1).acos());
    let runtime = delta_runtime::Full::<f64>::new(&p).unwrap();
    let state = JointState { th, thd: zero, thdd: zero };
    assert_eq!(runtime.tau_joint(&state), Err(Error::Singular), "runtime");
    for model in generated(&p) {
        assert_eq!(model.tau_joint(&state), Err(Error::Singular));
    }
}

#[test]
fn inverse_kinematics_holds_through_the_middle_of_the_workspace() {
    // The tangent half-angle form is 0/0 on a surface through z = -0.871 m on
    // the Z axis of the D3-1200; the rotation form used here has no such
    // surface. Walk the axis and a line beside it across it.
    let p = Params::d3_1200();
    let f = Full::<f64>::new(&p).unwrap();
    for k in 0..=400 {
        let z = -0.80 - 0.15 * f64::from(k) / 400.0;
        for (x, y) in [(0.0, 0.0), (0.05, -0.03)] {
            let cs = CartesianState { x: [x, y, z], xd: [0.3, -0.2, 0.1], xdd: [1.0, 2.0, -3.0] };
            let (_, joint) = f.tau_cartesian_and_joint(&cs).unwrap();
            let th = delta_runtime::kinematics::inverse_kinematics(&p, cs.x).unwrap();
            assert_close(&joint.th, &th, 1e-13, 1e-13, &format!("z = {z}"));
            let want = delta_runtime::Full::<f64>::new(&p).unwrap().tau_cartesian(&cs).unwrap();
            assert_close(&f.tau_cartesian(&cs).unwrap(), &want, 1e-12, 1e-12, &format!("z = {z}"));
        }
    }
}

#[test]
fn the_float_build_of_the_joint_and_cartesian_forms_stays_within_1e_4() {
    let p = Params::d3_1200();
    let (f64m, f32m) = (Full::<f64>::new(&p).unwrap(), Full::<f32>::new(&p).unwrap());
    let c = |a: [f64; 3]| a.map(|v| v as f32);
    let mut worst = 0.0f64;
    for st in consistent_states(&p, 37, 1000, &Limits::default()) {
        let want = f64m.tau_cartesian(&st.cartesian()).unwrap();
        let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let cart = CartesianState { x: c(st.x), xd: c(st.xd), xdd: c(st.xdd) };
        let joint = JointState { th: c(st.th), thd: c(st.thd), thdd: c(st.thdd) };
        for got in [f32m.tau_cartesian(&cart).unwrap(), f32m.tau_joint(&joint).unwrap()] {
            for i in 0..3 {
                worst = worst.max((f64::from(got[i]) - want[i]).abs() / scale);
            }
        }
    }
    println!("f32 joint and Cartesian entry points: worst relative error {worst:e}");
    assert!(worst <= 1e-4, "{worst:e}");
}

/// The generated code tests its outputs, not its inputs, for finiteness:
/// NaN and infinity must propagate from every input to a guarded output (or
/// the input is tested directly). Each input of each entry point, one at a
/// time, set to NaN, +inf and -inf, with and without the external force.
#[test]
fn every_non_finite_input_of_every_entry_point_is_refused() {
    let p = Params::d3_1200();
    let st = consistent_states(&p, 41, 1, &Limits::default())[0];
    let bad_values = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let mut refused = 0;
    for (m, model) in generated(&p).iter().enumerate() {
        for with_force in [false, true] {
            let force = with_force.then_some([1.0, -2.0, 3.0]);
            for bad in bad_values {
                for k in 0..18 + 3 {
                    let mut v: Vec<f64> = [st.x, st.xd, st.xdd, st.th, st.thd, st.thdd].concat();
                    v.extend(force.unwrap_or([0.0; 3]));
                    if k >= 18 && !with_force {
                        continue;
                    }
                    v[k] = bad;
                    let t = |j: usize| [v[j], v[j + 1], v[j + 2]];
                    let h = force.map(|_| t(18));
                    let mixed =
                        delta_runtime::MixedState { x: t(0), xd: t(3), xdd: t(6), th: t(9), thd: t(12), thdd: t(15) };
                    let what = format!("model {m}, input {k} = {bad}, force {with_force}");
                    assert_eq!(model.tau_mixed_ext(&mixed, h), Err(Error::InvalidInput), "mixed, {what}");
                    refused += 1;
                    if !(9..18).contains(&k) {
                        assert_eq!(
                            model.tau_cartesian_ext(&mixed.cartesian(), h),
                            Err(Error::InvalidInput),
                            "Cartesian, {what}"
                        );
                        refused += 1;
                    }
                    if !(0..9).contains(&k) {
                        assert_eq!(model.tau_joint_ext(&mixed.joint(), h), Err(Error::InvalidInput), "joint, {what}");
                        refused += 1;
                    }
                }
            }
        }
    }
    assert_eq!(refused, 3 * 3 * (18 + 21 + 2 * (9 + 12)));
}

#[test]
fn a_passive_link_perpendicular_to_its_arm_is_singular_for_the_paper_form() {
    let p = Params::d3_1200();
    let zero = [0.0; 3];
    let (x, th) = tangential_rod_pose(&p);
    let mixed = delta_runtime::MixedState { x, xd: zero, xdd: zero, th, thd: zero, thdd: zero };
    let joint = JointState { th, thd: zero, thdd: zero };
    let [s, f, fp] = generated(&p);
    // M_s and M_f have no passive angles: inverse dynamics is defined there
    // (it divides by det Phi_x only), and the two forms agree.
    for (name, m) in [("M_s", &s), ("M_f", &f)] {
        let a = m.tau_mixed(&mixed).unwrap_or_else(|e| panic!("{name} mixed: {e}"));
        let b = m.tau_joint(&joint).unwrap_or_else(|e| panic!("{name} joint: {e}"));
        assert_close(&a, &b, 1e-6, 1e-6, name);
    }
    // M_fp's kinetic term divides by D_1: the pose is singular, not an input
    // that is not a number.
    assert_eq!(fp.tau_mixed(&mixed), Err(Error::Singular), "M_fp mixed");
    assert_eq!(fp.tau_joint(&joint), Err(Error::Singular), "M_fp joint");
    let at_rest = CartesianState { x, xd: zero, xdd: zero };
    for (name, m) in [("M_s", &s), ("M_f", &f), ("M_fp", &fp)] {
        assert_eq!(m.tau_cartesian(&at_rest), Err(Error::Singular), "{name} Cartesian (arm 1's pivot vanishes)");
    }
}
