//! The emitted Rust (crate `delta-generated`) against the interpreter of
//! the same optimised graph, the hand-derived runtime, the oracle, and the
//! generator's own operation counts.

use crate::common::interpreted::Interpreted;
use crate::common::{assert_close, param_sets};
use delta_codegen::op::Op;
use delta_codegen::Builder;
use delta_codegen::Model;
use delta_generated::{Full, PaperForm, Simplified};
use delta_runtime::count::{measure, Counted};
use delta_runtime::sample::{consistent_states, Limits, SplitMix64};
use delta_runtime::{InverseDynamics, MixedState, Params, Real};

const STATES: usize = 1000;

fn generated<T: Real + 'static>(model: Model, p: &Params) -> Box<dyn InverseDynamics<T>> {
    match model {
        Model::Simplified => Box::new(Simplified::<T>::new(p).unwrap()),
        Model::Full => Box::new(Full::<T>::new(p).unwrap()),
        Model::PaperForm => Box::new(PaperForm::<T>::new(p).unwrap()),
    }
}

fn to<T: Real>(s: &MixedState<f64>) -> MixedState<T> {
    let c = |a: [f64; 3]| a.map(T::from_f64);
    MixedState { x: c(s.x), xd: c(s.xd), xdd: c(s.xdd), th: c(s.th), thd: c(s.thd), thdd: c(s.thdd) }
}

#[test]
fn emitted_rust_matches_interpreter_and_runtime_for_every_model() {
    for model in Model::ALL {
        for (name, p) in param_sets() {
            let gen = generated::<f64>(model, &p);
            let interp = Interpreted::new(model, &p).unwrap();
            let hand: Option<Box<dyn InverseDynamics<f64>>> = match model {
                Model::Simplified => Some(Box::new(delta_runtime::Simplified::new(&p).unwrap())),
                Model::Full => Some(Box::new(delta_runtime::Full::new(&p).unwrap())),
                Model::PaperForm => None,
            };
            let mut rng = SplitMix64::new(77);
            for (n, st) in consistent_states(&p, 31, STATES, &Limits::default()).iter().enumerate() {
                let h = (n % 2 == 0).then(|| rng.in_ball(30.0));
                let got = gen.tau_mixed_ext(st, h).unwrap();
                let want = interp.tau_mixed_ext(st, h).unwrap();
                assert_close(&got, &want, 1e-12, 1e-12, &format!("{model} {name} state {n} vs interpreter"));
                if let Some(hand) = &hand {
                    let want = hand.tau_mixed_ext(st, h).unwrap();
                    assert_close(&got, &want, 1e-12, 1e-11, &format!("{model} {name} state {n} vs runtime"));
                }
            }
        }
    }
}

#[test]
fn table_trigonometry_gives_the_torques_of_libm_within_1e_12() {
    use delta_generated::libm_trig::{full, paper_form, simplified};
    let libm = |model: Model, p: &Params| -> Box<dyn InverseDynamics<f64>> {
        match model {
            Model::Simplified => Box::new(simplified::Simplified::<f64>::new(p).unwrap()),
            Model::Full => Box::new(full::Full::<f64>::new(p).unwrap()),
            Model::PaperForm => Box::new(paper_form::PaperForm::<f64>::new(p).unwrap()),
        }
    };
    let mut worst = 0.0f64;
    for model in Model::ALL {
        for (name, p) in param_sets() {
            let (poly, libm) = (generated::<f64>(model, &p), libm(model, &p));
            for (n, st) in consistent_states(&p, 41, 300, &Limits::default()).iter().enumerate() {
                let pairs = [
                    (poly.tau_mixed(st).unwrap(), libm.tau_mixed(st).unwrap(), "mixed"),
                    (poly.tau_joint(&st.joint()).unwrap(), libm.tau_joint(&st.joint()).unwrap(), "joint"),
                ];
                for (got, want, form) in pairs {
                    assert_close(&got, &want, 1e-12, 1e-12, &format!("{model} {name} state {n} {form}"));
                    let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                    worst = got.iter().zip(&want).map(|(a, b)| (a - b).abs() / scale).fold(worst, f64::max);
                }
            }
        }
    }
    // The kernel is not libm: the torques differ in their last bits somewhere.
    assert!(worst > 0.0, "table-kernel and libm torques are identical: is the kernel called?");
    println!("table kernel vs libm trigonometry: worst relative torque difference {worst:e}");
}

#[test]
fn emitted_rust_in_f32_stays_within_1e_4() {
    let mut worst = 0.0f64;
    for model in Model::ALL {
        let p = Params::d3_1200();
        let g64 = generated::<f64>(model, &p);
        let g32 = generated::<f32>(model, &p);
        for st in consistent_states(&p, 41, STATES, &Limits::default()) {
            let a = g64.tau_mixed(&st).unwrap();
            let b = g32.tau_mixed(&to::<f32>(&st)).unwrap();
            // Relative to the largest torque of the state: a torque near zero
            // has no meaningful relative error of its own.
            let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1.0);
            for i in 0..3 {
                let rel = (a[i] - f64::from(b[i])).abs() / scale;
                worst = worst.max(rel);
                assert!(rel <= 1e-4, "{model}: {} vs {} ({rel:e})", a[i], b[i]);
            }
        }
    }
    println!("worst f32 relative error: {worst:e}");
}

#[test]
fn counting_scalar_and_generator_count_the_same_operators() {
    let runtime: Vec<&str> = delta_runtime::count::OpCounts::default().fields().map(|f| f.0).to_vec();
    let generator: Vec<&str> = Op::ALL.iter().map(|op| op.column()).collect();
    let (mut a, mut b) = (runtime.clone(), generator.clone());
    a.sort();
    b.sort();
    assert_eq!(a, b, "the counting scalar's fields and the operator table's columns differ");
}

#[test]
fn counting_scalar_counts_what_the_generator_reports() {
    let programs = Builder::all().programs().unwrap();
    let p = Params::d3_1200();
    let st = to::<Counted>(&consistent_states(&p, 5, 1, &Limits::default())[0]);
    for prog in &programs {
        let g = generated::<Counted>(prog.model, &p);
        let (tau, counted) = measure(|| g.tau_mixed(&st));
        assert!(tau.is_ok());
        let want = prog.entries[0].program.eval_counts;
        for (column, n) in counted.fields() {
            let op = Op::from_column(column).unwrap_or_else(|| panic!("the generator has no column {column}"));
            assert_eq!(n, want[op], "{}: {column}", prog.model);
        }
        assert_eq!(counted.total(), want.total(), "{}", prog.model);
        let (_, with_force) = measure(|| g.tau_mixed_ext(&st, Some([Counted::from(1.0); 3])));
        assert_eq!(with_force.total(), prog.entries[1].program.eval_counts.total(), "{}", prog.model);
    }
}

#[test]
fn emitted_rust_reports_invalid_states_like_the_runtime() {
    use delta_runtime::Error;
    let p = Params::d3_1200();
    let st = consistent_states(&p, 9, 1, &Limits::default())[0];
    for model in Model::ALL {
        let g = generated::<f64>(model, &p);
        let mut bad = st;
        bad.th[0] += 0.01;
        let want = delta_runtime::kinematics::constraint_residuals(&p, bad.x, bad.th)[0];
        match g.tau_mixed(&bad) {
            Err(Error::Inconsistent { arm: 1, residual }) => {
                assert!(
                    want.abs() > 1e-4 && (residual - want).abs() <= 1e-12 * want.abs(),
                    "{model}: {residual} against {want}"
                )
            }
            other => panic!("{model}: expected arm 1 inconsistent, got {other:?}"),
        }
        bad = st;
        bad.thdd[1] = f64::INFINITY;
        assert_eq!(g.tau_mixed(&bad), Err(Error::InvalidInput), "{model}");
        assert_eq!(g.tau_mixed_ext(&st, Some([f64::NAN, 0.0, 0.0])), Err(Error::InvalidInput), "{model}");
        let stretched = Params { l2: p.r() + p.l1, ..p };
        let gs = generated::<f64>(model, &stretched);
        let zero = [0.0; 3];
        let flat = MixedState { x: zero, xd: zero, xdd: zero, th: zero, thd: zero, thdd: zero };
        assert_eq!(gs.tau_mixed(&flat), Err(Error::Singular), "{model}");
        assert_eq!(gs.tau_cartesian(&flat.cartesian()), Err(Error::Singular), "{model}");
    }
    let err = Full::<f64>::new(&Params { l1: -1.0, ..p }).err();
    assert!(matches!(err, Some(Error::Params(_))));
}
