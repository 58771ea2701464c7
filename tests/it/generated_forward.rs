//! The generated forward dynamics, mass matrix and energies against inverse
//! dynamics: forward after inverse is the identity, the mass matrix is the
//! difference of torques at unit joint accelerations (the hand-derived
//! runtime's for M_s and M_f), symmetric and positive definite, and the
//! energies agree with the mass matrix and the static torques.

use crate::common::{assert_close, param_sets};
use delta_generated::{Full, PaperForm, Simplified};
use delta_runtime::sample::{consistent_states, Limits, SplitMix64};
use delta_runtime::{Error, ForwardDynamics, InverseDynamics, JointState, Params};
use nalgebra::{Matrix3, Vector3};

/// A generated model through both of its traits.
trait Model: InverseDynamics<f64> + ForwardDynamics<f64> {}
impl<T: InverseDynamics<f64> + ForwardDynamics<f64>> Model for T {}

fn generated(p: &Params) -> [(&'static str, Box<dyn Model>); 3] {
    [
        ("M_s", Box::new(Simplified::<f64>::new(p).unwrap())),
        ("M_f", Box::new(Full::<f64>::new(p).unwrap())),
        ("M_fp", Box::new(PaperForm::<f64>::new(p).unwrap())),
    ]
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[test]
fn forward_after_inverse_is_the_identity() {
    for (set, p) in param_sets() {
        let mut rng = SplitMix64::new(3);
        let states = consistent_states(&p, 41, 1000, &Limits::default());
        assert_eq!(states.len(), 1000);
        for (name, m) in generated(&p) {
            let mut worst = 0.0f64;
            for (n, st) in states.iter().enumerate() {
                let h = (n % 2 == 1).then(|| rng.in_ball(20.0));
                let tau = m.tau_joint_ext(&st.joint(), h).unwrap();
                let thdd = m.forward_joint_ext(&st.th, &st.thd, &tau, h).unwrap();
                let err = norm(&[0, 1, 2].map(|i| thdd[i] - st.thdd[i])) / norm(&st.thdd).max(1.0);
                worst = worst.max(err);
            }
            assert!(worst <= 1e-10, "{set}, {name}: forward(inverse) off by {worst:e} relative");
        }
    }
}

#[test]
fn mass_matrix_is_the_torque_difference_symmetric_and_positive_definite() {
    for (set, p) in param_sets() {
        let runtime_s = delta_runtime::Simplified::<f64>::new(&p).unwrap();
        let runtime_f = delta_runtime::Full::<f64>::new(&p).unwrap();
        for (k, (name, m)) in generated(&p).into_iter().enumerate() {
            // The oracle: the hand-derived runtime for M_s and M_f, the
            // generated inverse dynamics for M_fp (held to the hyper-dual
            // oracle elsewhere). The torques are affine in thdd, so the
            // difference at a unit acceleration is the column, to rounding.
            let oracle: &dyn InverseDynamics<f64> = match k {
                0 => &runtime_s,
                1 => &runtime_f,
                _ => m.as_ref(),
            };
            for st in consistent_states(&p, 43, 300, &Limits::default()) {
                let a = m.mass_joint(&st.th).unwrap();
                let at = |thdd: [f64; 3]| oracle.tau_joint(&JointState { thdd, ..st.joint() }).unwrap();
                let base = at([0.0; 3]);
                let scale = norm(&a);
                for j in 0..3 {
                    let mut e = [0.0; 3];
                    e[j] = 1.0;
                    let col = at(e);
                    let want: Vec<f64> = (0..3).map(|i| col[i] - base[i]).collect();
                    let got: Vec<f64> = (0..3).map(|i| a[3 * i + j]).collect();
                    assert_close(&got, &want, 0.0, 1e-9 * scale, &format!("{set}, {name}: column {j}"));
                }
                let a = Matrix3::from_row_slice(&a);
                assert_eq!(a, a.transpose(), "{set}, {name}: symmetric");
                let min = a.symmetric_eigen().eigenvalues.min();
                assert!(min > 1e-6 * scale, "{set}, {name}: smallest eigenvalue {min:e}");
            }
        }
    }
}

#[test]
fn energies_agree_with_the_mass_matrix_and_the_static_torques() {
    for (set, p) in param_sets() {
        for (name, m) in generated(&p) {
            for st in consistent_states(&p, 47, 200, &Limits::default()) {
                // T = 1/2 thd^T A thd: T is quadratic in the rates, and A
                // comes from differentiating the equations of motion.
                let [t, v] = m.energy_joint(&st.th, &st.thd).unwrap();
                let a = Matrix3::from_row_slice(&m.mass_joint(&st.th).unwrap());
                let w = Vector3::from(st.thd);
                let want = 0.5 * w.dot(&(a * w));
                assert!((t - want).abs() <= 1e-10 * want.abs().max(1e-3), "{set}, {name}: T {t} vs {want}");
                // At rest the torques hold the robot: tau = dV/dth, here by
                // central differences of V (error ~ h^2).
                let rest = m.tau_joint(&JointState { th: st.th, thd: [0.0; 3], thdd: [0.0; 3] }).unwrap();
                let h = 1e-5;
                for j in 0..3 {
                    let shifted = |d: f64| {
                        let mut th = st.th;
                        th[j] += d;
                        m.energy_joint(&th, &[0.0; 3]).unwrap()[1]
                    };
                    let dv = (shifted(h) - shifted(-h)) / (2.0 * h);
                    let tol = 1e-6 * (1.0 + rest[j].abs());
                    assert!((dv - rest[j]).abs() <= tol, "{set}, {name}: dV/dth{j} {dv} vs static torque {}", rest[j]);
                }
                assert!(v.is_finite() && t >= 0.0);
            }
        }
    }
}

#[test]
fn forward_returns_the_cartesian_state_of_inverse_dynamics() {
    let p = Params::d3_1200();
    let full = Full::<f64>::new(&p).unwrap();
    for st in consistent_states(&p, 53, 200, &Limits::default()) {
        let tau = full.tau_joint(&st.joint()).unwrap();
        let (thdd, cart) = full.forward_joint_and_cartesian(&st.th, &st.thd, &tau).unwrap();
        assert_close(&thdd, &st.thdd, 1e-10, 1e-10, "thdd");
        for (got, want, what) in [(cart.x, st.x, "x"), (cart.xd, st.xd, "xd"), (cart.xdd, st.xdd, "xdd")] {
            assert_close(&got, &want, 1e-9, 1e-9, what);
        }
    }
}

#[test]
fn bad_inputs_and_poses_are_errors() {
    let p = Params::d3_1200();
    let th = delta_runtime::kinematics::inverse_kinematics(&p, [0.05, -0.1, -0.9]).unwrap();
    let (thd, tau, h) = ([0.3, -0.2, 0.1], [-4.0, -5.0, -6.0], [1.0, 2.0, 3.0]);
    for (name, m) in generated(&p) {
        assert!(m.forward_joint(&th, &thd, &tau).is_ok());
        // Every input, one at a time, NaN and both infinities.
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..12 {
                let mut v = [th, thd, tau, h];
                v[k / 3][k % 3] = bad;
                let got = m.forward_joint_ext(&v[0], &v[1], &v[2], Some(v[3]));
                assert_eq!(got, Err(Error::InvalidInput), "{name}: input {k} = {bad}");
                if k < 3 {
                    assert_eq!(m.mass_joint(&v[0]), Err(Error::InvalidInput), "{name}: mass, th{k} = {bad}");
                }
                if k < 6 {
                    assert_eq!(m.energy_joint(&v[0], &v[1]), Err(Error::InvalidInput), "{name}: energy {k}");
                }
            }
        }
        let far = [2.3, 1.38, -0.07];
        assert_eq!(m.forward_joint(&far, &thd, &tau), Err(Error::Unreachable { arm: None }), "{name}");
        assert_eq!(m.mass_joint(&far), Err(Error::Unreachable { arm: None }), "{name}");
        assert_eq!(m.energy_joint(&far, &thd), Err(Error::Unreachable { arm: None }), "{name}");
        // Every elbow on the Z axis: the rod spheres coincide.
        let on_axis = [(-p.r() / p.l1).acos(); 3];
        assert_eq!(m.forward_joint(&on_axis, &thd, &tau), Err(Error::Singular), "{name}");
        assert_eq!(m.mass_joint(&on_axis), Err(Error::Singular), "{name}");
    }
}
