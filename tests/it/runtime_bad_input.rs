//! Every error of the runtime: invalid parameters, non-finite and
//! inconsistent inputs, unreachable and singular poses.

use delta_runtime::kinematics::{forward_kinematics, inverse_kinematics};
use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::{
    CartesianState, Error, Full, InverseDynamics, JointState, MixedState, ParamError, ParamProblem, Params, Simplified,
};

#[test]
fn invalid_parameters_are_rejected_at_construction() {
    let p = Params { l2: -1.0, ..Params::d3_1200() };
    let want = Error::Params(ParamError { param: delta_runtime::Param::L2, problem: ParamProblem::NotPositive });
    assert_eq!(Full::<f64>::new(&p).err(), Some(want));
    assert_eq!(Simplified::<f64>::new(&p).err(), Some(want));
    let p = Params { i1: f64::NAN, ..Params::d3_1200() };
    assert_eq!(
        Full::<f64>::new(&p).err().map(|e| e.to_string()),
        Some("invalid parameters: parameter I1 must be a finite number".into())
    );
}

#[test]
fn non_finite_inputs_are_invalid_input() {
    let p = Params::d3_1200();
    let f = Full::<f64>::new(&p).unwrap();
    let st = consistent_states(&p, 1, 1, &Limits::default())[0];
    let mut bad = st;
    bad.thdd[2] = f64::NAN;
    assert_eq!(f.tau_mixed(&bad), Err(Error::InvalidInput));
    assert_eq!(f.tau_mixed_ext(&st, Some([0.0, f64::INFINITY, 0.0])), Err(Error::InvalidInput));
    assert_eq!(f.tau_joint(&JointState { thd: [f64::NAN; 3], ..st.joint() }), Err(Error::InvalidInput));
    assert_eq!(
        f.tau_cartesian(&CartesianState { xdd: [f64::INFINITY; 3], ..st.cartesian() }),
        Err(Error::InvalidInput)
    );
}

#[test]
fn inconsistent_mixed_state_names_the_arm() {
    let p = Params::d3_1200();
    let f = Full::<f64>::new(&p).unwrap();
    let mut st = consistent_states(&p, 2, 1, &Limits::default())[0];
    st.th[1] += 0.01;
    let want = delta_runtime::kinematics::constraint_residuals(&p, st.x, st.th)[1];
    match f.tau_mixed(&st) {
        Err(Error::Inconsistent { arm: 2, residual }) => {
            assert!(want.abs() > 1e-4 && (residual - want).abs() <= 1e-12 * want.abs(), "{residual} against {want}")
        }
        other => panic!("expected arm 2 inconsistent, got {other:?}"),
    }
}

#[test]
fn unreachable_poses_name_the_arm_or_the_assembly() {
    let p = Params::d3_1200();
    let f = Full::<f64>::new(&p).unwrap();
    let cs = CartesianState { x: [0.0, 0.0, -1.5], xd: [0.0; 3], xdd: [0.0; 3] };
    assert!(matches!(f.tau_cartesian(&cs), Err(Error::Unreachable { arm: Some(_) })));
    assert_eq!(inverse_kinematics(&p, [0.0, 0.0, 0.1]), Err(Error::Unreachable { arm: Some(1) }));
    assert_eq!(forward_kinematics(&p, [2.3, 1.4, -0.1]), Err(Error::Unreachable { arm: None }));
}

#[test]
fn singular_poses_are_reported_not_nan() {
    // With l2 = r + l1 the pose th = 0, x = 0 puts every rod horizontal and
    // radial: the rods are coplanar (det D = 0) and each arm is stretched
    // (d_i . w_i = 0). All three entry points must say so.
    let base = Params::d3_1200();
    let p = Params { l2: base.r() + base.l1, ..base };
    let f = Full::<f64>::new(&p).unwrap();
    let s = Simplified::<f64>::new(&p).unwrap();
    let zero = [0.0; 3];
    let st = MixedState { x: zero, xd: zero, xdd: zero, th: zero, thd: zero, thdd: zero };
    assert_eq!(f.tau_mixed(&st), Err(Error::Singular));
    assert_eq!(s.tau_mixed(&st), Err(Error::Singular));
    assert_eq!(f.tau_joint(&st.joint()), Err(Error::Singular));
    assert_eq!(f.tau_cartesian(&st.cartesian()), Err(Error::Singular));
    assert_eq!(
        Error::Singular.to_string(),
        "singular configuration: the constraint Jacobian cannot be inverted, or (M_fp) a passive link is \
         perpendicular to its arm's plane"
    );
}
