//! The generated graphs (evaluated by the interpreter) agree with the
//! hyper-dual oracle for all three models, with the hand-derived runtime for
//! M_s and M_f, and with the Pinocchio reference vectors.

use crate::common;

use crate::common::interpreted::{Interpreted, Stage};
use crate::common::oracle::{self, Model as OracleModel};
use crate::common::{assert_close, param_sets};
use delta_codegen::Model;
use delta_runtime::sample::{consistent_states, Limits, SplitMix64};
use delta_runtime::{Error, Full, InverseDynamics, Simplified};

const STATES: usize = 1000;

fn oracle_model(m: Model) -> OracleModel {
    match m {
        Model::Simplified => OracleModel::S,
        Model::Full => OracleModel::F,
        Model::PaperForm => OracleModel::Fp,
    }
}

fn check_against_oracle(model: Model) {
    for stage in [Stage::Derived, Stage::Optimized] {
        check_stage_against_oracle(model, stage);
    }
}

fn check_stage_against_oracle(model: Model, stage: Stage) {
    for (name, p) in param_sets() {
        let generated = Interpreted::at_stage(model, &p, stage).unwrap();
        let hand: Option<Box<dyn InverseDynamics<f64>>> = match model {
            Model::Simplified => Some(Box::new(Simplified::new(&p).unwrap())),
            Model::Full => Some(Box::new(Full::new(&p).unwrap())),
            Model::PaperForm => None,
        };
        let mut rng = SplitMix64::new(4242);
        for (n, st) in consistent_states(&p, 21, STATES, &Limits::default()).iter().enumerate() {
            let h = (n % 3 == 0).then(|| rng.in_ball(40.0));
            let got = generated.tau_mixed_ext(st, h).unwrap();
            let want = oracle::tau(&p, oracle_model(model), st, h);
            assert_close(&got, &want, 1e-9, 1e-9, &format!("{model} ({stage:?}) {name} state {n} vs oracle"));
            if let Some(hand) = &hand {
                let want = hand.tau_mixed_ext(st, h).unwrap();
                assert_close(&got, &want, 1e-9, 1e-9, &format!("{model} ({stage:?}) {name} state {n} vs runtime"));
            }
        }
    }
}

#[test]
fn generated_simplified_model_matches_oracle_and_runtime() {
    check_against_oracle(Model::Simplified);
}

#[test]
fn generated_full_model_matches_oracle_and_runtime() {
    check_against_oracle(Model::Full);
}

#[test]
fn generated_paper_form_matches_oracle() {
    check_against_oracle(Model::PaperForm);
}

#[test]
fn generated_models_match_every_reference_vector() {
    let vectors = common::vectors::load();
    for model in Model::ALL {
        let mut checked = 0;
        let mut cache: Vec<(String, Interpreted)> = Vec::new();
        for v in &vectors {
            let key = format!("{:?}", v.params);
            if !cache.iter().any(|(k, _)| *k == key) {
                cache.push((key.clone(), Interpreted::new(model, &v.params).unwrap()));
            }
            let g = &cache.iter().find(|(k, _)| *k == key).unwrap().1;
            let Some(r) = &v.reachable else {
                if let Some(x) = v.x {
                    let cs = delta_runtime::CartesianState { x, xd: [0.0; 3], xdd: [0.0; 3] };
                    assert!(matches!(g.tau_cartesian(&cs), Err(Error::Unreachable { .. })), "vector {}", v.id);
                }
                if let Some(th) = v.th {
                    let js = delta_runtime::JointState { th, thd: [0.0; 3], thdd: [0.0; 3] };
                    assert_eq!(g.tau_joint(&js), Err(Error::Unreachable { arm: None }), "vector {}", v.id);
                }
                continue;
            };
            let want = match model {
                Model::Simplified => r.tau_s,
                Model::Full => r.tau_f,
                Model::PaperForm => r.tau_fp,
            };
            let got = g.tau_mixed_ext(&r.state, r.h_ext).unwrap();
            assert_close(&got, &want, 1e-9, 1e-9, &format!("{model} vector {} ({})", v.id, v.kind));
            checked += 1;
        }
        assert!(checked >= 20);
    }
}

#[test]
fn generated_models_report_invalid_states_as_the_runtime_does() {
    let p = delta_runtime::Params::d3_1200();
    let g = Interpreted::new(Model::Full, &p).unwrap();
    let f = Full::<f64>::new(&p).unwrap();
    let st = consistent_states(&p, 3, 1, &Limits::default())[0];
    let mut bad = st;
    bad.th[2] += 0.02;
    assert_eq!(g.tau_mixed(&bad), f.tau_mixed(&bad));
    assert!(matches!(g.tau_mixed(&bad), Err(Error::Inconsistent { arm: 3, .. })));
    bad = st;
    bad.xd[0] = f64::NAN;
    assert_eq!(g.tau_mixed(&bad), Err(Error::InvalidInput));
    let stretched = delta_runtime::Params { l2: p.r() + p.l1, ..p };
    let g = Interpreted::new(Model::PaperForm, &stretched).unwrap();
    let zero = [0.0; 3];
    let flat = delta_runtime::MixedState { x: zero, xd: zero, xdd: zero, th: zero, thd: zero, thdd: zero };
    assert_eq!(g.tau_mixed(&flat), Err(Error::Singular));
    let bad_params = delta_runtime::Params { m2: 0.0, ..p };
    let err = Interpreted::new(Model::Full, &bad_params).err().unwrap_or_default();
    assert!(err.contains("parameter m2 must be greater than zero"), "{err}");
}
