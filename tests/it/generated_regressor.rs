//! The generated regressor: `Y phi` is the torque (of the generated models,
//! and of the hand-derived runtime for M_s and M_f) on consistent states of
//! several robots, the joint and mixed entry points agree, and the base
//! parameters' regressor has full column rank and reproduces `Y phi`.

use crate::common::param_sets;
use delta_dynamics::cli::FrictionArg;
use delta_dynamics::lab::base_params::{free_columns, BaseParams};
use delta_generated::{Full, PaperForm, Simplified};
use delta_runtime::regressor::{predict, standard_values, Regressor, COLUMNS};
use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::{Error, InverseDynamics, Params};
use nalgebra::DMatrix;

trait Model: InverseDynamics<f64> + Regressor<f64> {}
impl<T: InverseDynamics<f64> + Regressor<f64>> Model for T {}

fn generated(p: &Params) -> [(&'static str, Box<dyn Model>); 3] {
    [
        ("M_s", Box::new(Simplified::<f64>::new(p).unwrap())),
        ("M_f", Box::new(Full::<f64>::new(p).unwrap())),
        ("M_fp", Box::new(PaperForm::<f64>::new(p).unwrap())),
    ]
}

/// `|a - b|` relative to the magnitude of the terms of `Y phi`.
fn rel_error(y: &[f64; 3 * COLUMNS], phi: &[f64; COLUMNS], tau: &[f64; 3]) -> f64 {
    let predicted = predict(y, phi);
    (0..3)
        .map(|i| {
            let terms: f64 = (0..COLUMNS).map(|k| (y[COLUMNS * i + k] * phi[k]).abs()).sum();
            (predicted[i] - tau[i]).abs() / terms.max(f64::MIN_POSITIVE)
        })
        .fold(0.0, f64::max)
}

#[test]
fn regressor_times_standard_parameters_is_the_torque() {
    for (set, p) in param_sets() {
        let phi = standard_values(&p);
        let states = consistent_states(&p, 77, 1000, &Limits::default());
        assert_eq!(states.len(), 1000);
        let runtime_s = delta_runtime::Simplified::<f64>::new(&p).unwrap();
        let runtime_f = delta_runtime::Full::<f64>::new(&p).unwrap();
        for (k, (name, m)) in generated(&p).into_iter().enumerate() {
            let (mut worst, mut worst_runtime, mut worst_forms) = (0.0f64, 0.0f64, 0.0f64);
            for st in &states {
                let y = m.regressor_mixed(st).unwrap();
                worst = worst.max(rel_error(&y, &phi, &m.tau_mixed(st).unwrap()));
                let oracle = match k {
                    0 => Some(runtime_s.tau_mixed(st).unwrap()),
                    1 => Some(runtime_f.tau_mixed(st).unwrap()),
                    _ => None,
                };
                if let Some(tau) = oracle {
                    worst_runtime = worst_runtime.max(rel_error(&y, &phi, &tau));
                }
                let yj = m.regressor_joint(&st.joint()).unwrap();
                let diff = (0..3 * COLUMNS).map(|c| (yj[c] - y[c]).abs() / y[c].abs().max(1.0)).fold(0.0, f64::max);
                worst_forms = worst_forms.max(diff);
            }
            assert!(worst <= 1e-12, "{set}, {name}: Y phi vs generated tau off by {worst:e}");
            assert!(worst_runtime <= 1e-11, "{set}, {name}: Y phi vs hand-derived tau off by {worst_runtime:e}");
            assert!(worst_forms <= 1e-9, "{set}, {name}: joint and mixed regressors differ by {worst_forms:e}");
        }
    }
}

#[test]
fn the_friction_columns_are_the_rates_and_their_signs() {
    let p = Params::d3_1200();
    let m = Full::<f64>::new(&p).unwrap();
    for st in consistent_states(&p, 5, 50, &Limits::default()) {
        let y = m.regressor_mixed(&st).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let (fv, fc) = (y[COLUMNS * i + 11 + j], y[COLUMNS * i + 14 + j]);
                let (want_fv, want_fc) = if i == j { (st.thd[i], st.thd[i].signum()) } else { (0.0, 0.0) };
                assert_eq!((fv, fc), (want_fv, want_fc), "row {i}, joint {j}");
            }
        }
    }
}

#[test]
fn base_parameters_have_full_rank_and_reproduce_the_torques() {
    for (set, p) in param_sets() {
        let phi = standard_values(&p);
        let states = consistent_states(&p, 123, 400, &Limits::default());
        for (name, m) in generated(&p) {
            let base = BaseParams::derive(m.as_ref(), &p, &free_columns(FrictionArg::Both)).unwrap();
            let theta = base.values(&phi);
            let mut rows: Vec<Vec<f64>> = Vec::new();
            for st in &states {
                let y = m.regressor_mixed(st).unwrap();
                let yb = base.reduce(&y);
                let full = predict(&y, &phi);
                for i in 0..3 {
                    let reduced: f64 = yb[i].iter().zip(&theta).map(|(a, b)| a * b).sum();
                    let scale = full[i].abs().max(1.0);
                    assert!(
                        (reduced - full[i]).abs() <= 1e-10 * scale,
                        "{set}, {name}: Y_b theta {reduced} vs {}",
                        full[i]
                    );
                }
                rows.extend(yb);
            }
            let mut w = DMatrix::from_fn(rows.len(), base.len(), |r, c| rows[r][c]);
            for mut c in w.column_iter_mut() {
                let n = c.norm();
                c /= n;
            }
            let sv = w.singular_values();
            assert!(sv.min() > 1e-6 * sv.max(), "{set}, {name}: the base regressor is rank deficient: {sv}");
        }
    }
}

#[test]
fn base_parameters_are_the_known_combinations() {
    // M_s: the platform mass with the payload, m1 and m2 (docs/model.md section 3);
    // M_f: four inertial combinations (the translational mass, the first and
    // second moments of the arm about the motor axis, and the rod's coupling),
    // every one with the passive link's parameters in it.
    let p = Params::d3_1200();
    let expect: [(&str, Box<dyn Model>, &[&str]); 2] = [
        ("M_s", Box::new(Simplified::<f64>::new(&p).unwrap()), &["m0 + m_p", "m1", "m2", "fv1", "fv2", "fv3"]),
        (
            "M_f",
            Box::new(Full::<f64>::new(&p).unwrap()),
            &[
                "m0 + m_p + (3/l2^2) m2 a2^2 + (3/l2^2) I2",
                "m1 a1 + l1 m2 - (l1/l2^2) m2 a2^2 - (l1/l2^2) I2",
                "m1 a1^2 + I1 + I3 kr^2 + l1^2 m2 - (l1^2/l2^2) m2 a2^2 - (l1^2/l2^2) I2",
                "m2 a2 - (1/l2) m2 a2^2 - (1/l2) I2",
                "fv1",
                "fv2",
                "fv3",
            ],
        ),
    ];
    for (name, m, want) in expect {
        let base = BaseParams::derive(m.as_ref(), &p, &free_columns(FrictionArg::Viscous)).unwrap();
        let got: Vec<String> = (0..base.len()).map(|j| base.formula(j)).collect();
        assert_eq!(got, want, "{name}");
    }
}

#[test]
fn bad_states_are_refused_as_by_inverse_dynamics() {
    let p = Params::d3_1200();
    let m = Full::<f64>::new(&p).unwrap();
    let st = consistent_states(&p, 9, 1, &Limits::default())[0];
    let mut bad = st;
    bad.x[2] += 0.01;
    assert!(matches!(m.regressor_mixed(&bad), Err(Error::Inconsistent { .. })));
    bad = st;
    bad.thd[1] = f64::NAN;
    assert_eq!(m.regressor_mixed(&bad).unwrap_err(), Error::InvalidInput);
    assert_eq!(m.regressor_joint(&bad.joint()).unwrap_err(), Error::InvalidInput);
    // Far joint states: the regressor fails exactly where the torques do.
    let mut refused = 0;
    let on_axis = [(-p.r() / p.l1).acos(); 3];
    for th in [[2.3, 1.38, -0.07], on_axis, [0.4, 0.4, 0.4]] {
        let far = delta_runtime::JointState { th, ..st.joint() };
        let (y, tau) = (m.regressor_joint(&far), m.tau_joint(&far));
        assert_eq!(y.err(), tau.err(), "{th:?}");
        refused += usize::from(tau.is_err());
    }
    assert!(refused >= 2, "the far states should include unreachable or singular ones");
}
