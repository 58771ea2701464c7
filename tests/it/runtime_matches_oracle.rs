//! The hand-derived runtime agrees with the hyper-dual oracle, which
//! differentiates the Lagrangians exactly as docs/model.md writes them.

use crate::common::oracle::{self, Model};
use crate::common::{assert_close, param_sets};
use delta_runtime::sample::{consistent_states, Limits, SplitMix64};
use delta_runtime::{Full, InverseDynamics, Simplified};

const STATES: usize = 1000;

fn check(model: Model) {
    for (name, p) in param_sets() {
        let s_model = Simplified::<f64>::new(&p).unwrap();
        let f_model = Full::<f64>::new(&p).unwrap();
        let mut rng = SplitMix64::new(99);
        for (n, st) in consistent_states(&p, 7, STATES, &Limits::default()).iter().enumerate() {
            // Every other state carries an external force of up to 50 N.
            let h = (n % 2 == 1).then(|| rng.in_ball(50.0));
            let got = match model {
                Model::S => s_model.tau_mixed_ext(st, h).unwrap(),
                Model::F => f_model.tau_mixed_ext(st, h).unwrap(),
                Model::Fp => unreachable!(),
            };
            let want = oracle::tau(&p, model, st, h);
            assert_close(&got, &want, 1e-9, 1e-9, &format!("{model:?} {name} state {n}"));
        }
    }
}

#[test]
fn simplified_model_matches_oracle_on_random_states() {
    check(Model::S);
}

#[test]
fn full_model_matches_oracle_on_random_states() {
    check(Model::F);
}

#[test]
fn joint_and_cartesian_entry_points_match_mixed() {
    for (name, p) in param_sets() {
        let f = Full::<f64>::new(&p).unwrap();
        for (n, st) in consistent_states(&p, 11, 200, &Limits::default()).iter().enumerate() {
            let mixed = f.tau_mixed(st).unwrap();
            let joint = f.tau_joint(&st.joint()).unwrap();
            let cart = f.tau_cartesian(&st.cartesian()).unwrap();
            assert_close(&joint, &mixed, 1e-8, 1e-8, &format!("{name} joint {n}"));
            assert_close(&cart, &mixed, 1e-8, 1e-8, &format!("{name} cartesian {n}"));
        }
    }
}
