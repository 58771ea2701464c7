//! Physical checks of the hand-derived runtime: docs/model.md's check values,
//! power balance, the three-fold symmetry, kinematic round trips, and the
//! consistency of the rate maps.

use crate::common::oracle::{self, Model};
use crate::common::{assert_close, param_sets};
use delta_runtime::kinematics::{
    arm_poses, constraint_residuals, forward_kinematics, inverse_kinematics, joint_to_mixed,
};
use delta_runtime::sample::{consistent_states, Limits, SplitMix64};
use delta_runtime::{CartesianState, Full, InverseDynamics, JointState, MixedState, Params, Simplified};

#[test]
fn static_torques_at_the_centre_match_model_check_values() {
    let p = Params::d3_1200();
    let rest = CartesianState { x: [0.0, 0.0, -0.9], xd: [0.0; 3], xdd: [0.0; 3] };
    let th = inverse_kinematics(&p, rest.x).unwrap();
    assert_close(&th, &[0.405845; 3], 0.0, 5e-7, "th");
    assert_close(&th.map(f64::to_degrees), &[23.2532; 3], 0.0, 5e-5, "th deg");
    let s = Simplified::<f64>::new(&p).unwrap().tau_cartesian(&rest).unwrap();
    let f = Full::<f64>::new(&p).unwrap().tau_cartesian(&rest).unwrap();
    assert_close(&s, &[-5.22870; 3], 0.0, 5e-6, "M_s static");
    assert_close(&f, &[-4.40220; 3], 0.0, 5e-6, "M_f static");
}

#[test]
fn static_torques_are_negative_near_the_axis() {
    let p = Params::d3_1200();
    let f = Full::<f64>::new(&p).unwrap();
    let mut rng = SplitMix64::new(5);
    for _ in 0..200 {
        let (r, phi) = (rng.uniform(0.0, 0.17), rng.uniform(0.0, std::f64::consts::TAU));
        let x = [r * phi.cos(), r * phi.sin(), rng.uniform(-1.1, -0.7)];
        let tau = f.tau_cartesian(&CartesianState { x, xd: [0.0; 3], xdd: [0.0; 3] }).unwrap();
        assert!(tau.iter().all(|&t| t < 0.0), "{x:?}: {tau:?}");
    }
}

/// A smooth joint trajectory and its first two derivatives.
fn joint_trajectory(t: f64) -> JointState<f64> {
    let w = [1.3, 2.1, 0.7];
    let ph = [0.0, 1.0, 2.0];
    let th = std::array::from_fn(|i| 0.5 + 0.3 * (w[i] * t + ph[i]).sin());
    let thd = std::array::from_fn(|i| 0.3 * w[i] * (w[i] * t + ph[i]).cos());
    let thdd = std::array::from_fn(|i| -0.3 * w[i] * w[i] * (w[i] * t + ph[i]).sin());
    JointState { th, thd, thdd }
}

#[test]
fn power_balance_holds_along_a_trajectory() {
    for (name, p) in param_sets() {
        let s = Simplified::<f64>::new(&p).unwrap();
        let f = Full::<f64>::new(&p).unwrap();
        let h = [3.0, -2.0, 10.0];
        for k in 0..100 {
            let st = joint_to_mixed(&p, &joint_trajectory(k as f64 * 0.05)).unwrap();
            for (model, tau) in
                [(Model::S, s.tau_mixed_ext(&st, Some(h)).unwrap()), (Model::F, f.tau_mixed_ext(&st, Some(h)).unwrap())]
            {
                // What the motors and the force put in, less what friction
                // takes out, is the rate of the Lagrangian's energy.
                let dissipated: f64 = (0..3).map(|i| oracle::friction(&p, i, st.thd[i]) * st.thd[i]).sum();
                let power: f64 = (0..3).map(|i| tau[i] * st.thd[i]).sum::<f64>()
                    + (0..3).map(|i| h[i] * st.xd[i]).sum::<f64>()
                    - dissipated;
                let de_dt = oracle::energy_rate(&p, model, &st);
                assert_close(&[power], &[de_dt], 1e-9, 1e-9, &format!("{name} {model:?} t={k}"));
            }
        }
    }
}

fn rotate(v: [f64; 3]) -> [f64; 3] {
    let (c, s) = ((2.0 * std::f64::consts::PI / 3.0).cos(), (2.0 * std::f64::consts::PI / 3.0).sin());
    [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
}

fn cycle(v: [f64; 3]) -> [f64; 3] {
    [v[2], v[0], v[1]]
}

#[test]
fn rotating_by_120_degrees_permutes_the_torques() {
    let p = Params::d3_1200();
    let f = Full::<f64>::new(&p).unwrap();
    let s = Simplified::<f64>::new(&p).unwrap();
    for st in consistent_states(&p, 3, 200, &Limits::default()) {
        let rot = MixedState {
            x: rotate(st.x),
            xd: rotate(st.xd),
            xdd: rotate(st.xdd),
            th: cycle(st.th),
            thd: cycle(st.thd),
            thdd: cycle(st.thdd),
        };
        let want_f = cycle(f.tau_mixed(&st).unwrap());
        let want_s = cycle(s.tau_mixed(&st).unwrap());
        assert_close(&f.tau_mixed(&rot).unwrap(), &want_f, 1e-9, 1e-9, "M_f rotated");
        assert_close(&s.tau_mixed(&rot).unwrap(), &want_s, 1e-9, 1e-9, "M_s rotated");
    }
}

#[test]
fn kinematics_round_trips_across_the_workspace() {
    for (name, p) in param_sets() {
        for st in consistent_states(&p, 13, 500, &Limits::default()) {
            let th = inverse_kinematics(&p, st.x).unwrap();
            assert_close(&th, &st.th, 0.0, 1e-12, &format!("{name} IK(FK(th))"));
            let x = forward_kinematics(&p, th).unwrap();
            assert_close(&x, &st.x, 0.0, 1e-12, &format!("{name} FK(IK(x))"));
        }
    }
}

#[test]
fn rate_maps_keep_the_constraints_satisfied() {
    for (name, p) in param_sets() {
        for st in consistent_states(&p, 17, 300, &Limits::default()) {
            // Position level.
            let f = constraint_residuals(&p, st.x, st.th);
            assert_close(&f, &[0.0; 3], 0.0, 1e-12, &format!("{name} F"));
            // Phi qd = 0 and Fdd = 0, with Phi from the oracle's dual numbers and
            // Fdd = qd^T H qd + Phi qdd estimated by central differences of Phi qd.
            let phi = oracle::constraint_jacobian(&p, &st);
            let qd = [st.xd, st.thd].concat();
            let qdd = [st.xdd, st.thdd].concat();
            let fd: Vec<f64> = phi.iter().map(|row| row.iter().zip(&qd).map(|(a, b)| a * b).sum()).collect();
            assert_close(&fd, &[0.0; 3], 0.0, 1e-9, &format!("{name} Fd"));
            let eps = 1e-6;
            let at = |t: f64| {
                let s2 = MixedState {
                    x: std::array::from_fn(|k| st.x[k] + t * st.xd[k] + 0.5 * t * t * st.xdd[k]),
                    th: std::array::from_fn(|k| st.th[k] + t * st.thd[k] + 0.5 * t * t * st.thdd[k]),
                    ..st
                };
                let ph = oracle::constraint_jacobian(&p, &s2);
                let qdt: Vec<f64> = (0..6).map(|k| qd[k] + t * qdd[k]).collect();
                ph.map(|row| row.iter().zip(&qdt).map(|(a, b)| a * b).sum::<f64>())
            };
            let (plus, minus) = (at(eps), at(-eps));
            let fdd: Vec<f64> = (0..3).map(|i| (plus[i] - minus[i]) / (2.0 * eps)).collect();
            let scale = p.l2 * (qd.iter().map(|v| v * v).sum::<f64>() + qdd.iter().map(|v| v.abs()).sum::<f64>());
            assert_close(&fdd, &[0.0; 3], 0.0, 1e-6 * scale, &format!("{name} Fdd"));
            // The arm poses the dynamics are built on agree with the oracle's
            // Jacobian: dF_i/dx = 2 d_i, dF_i/dth_i = -2 l1 (d_i . w_i), and
            // d_i has length l2, w_i is a unit vector orthogonal to w'_i.
            for (i, a) in arm_poses(&p, st.x, st.th).iter().enumerate() {
                let d = [a.d.x, a.d.y, a.d.z];
                assert_close(&d.map(|v| 2.0 * v), &phi[i][0..3], 1e-12, 1e-12, &format!("{name} arm {i} d"));
                assert_close(&[-2.0 * p.l1 * a.d_dot_w()], &[phi[i][3 + i]], 1e-12, 1e-12, &format!("{name} arm {i}"));
                let (w, wp) = (a.w, a.wp);
                assert_close(&[a.d.norm2(), w.norm2(), w.dot(wp)], &[p.l2 * p.l2, 1.0, 0.0], 1e-12, 1e-12, name);
            }
        }
    }
}

#[test]
fn sampler_gives_up_instead_of_hanging_when_the_limits_miss_the_workspace() {
    use delta_runtime::sample::consistent_state;
    let p = Params::d3_1200();
    let mut rng = SplitMix64::new(1);
    // |d_i . w_i| <= l2 always, so a margin of 2 l2 can never be met.
    let limits = Limits { margin: 2.0, ..Limits::default() };
    assert!(consistent_state(&p, &mut rng, &limits).is_none());
    assert!(consistent_states(&p, 2, 5, &limits).is_empty());
    assert_eq!(consistent_states(&p, 2, 5, &Limits::default()).len(), 5);
}
