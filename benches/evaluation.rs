//! Evaluation speed over the same 1,000 consistent states of the D3-1200:
//! the mixed entry point in the hand-derived runtime (M_s, M_f), the
//! generated Rust (f64 and f32) and the emitted C (`-O2`, through FFI), for
//! M_s, M_f and M_fp, the generated Rust also with `--trig libm`; and the joint-space and Cartesian entry points, the
//! runtime's (generic kinematics) against the generated (kinematics fused). Criterion reports time per batch of 1,000 evaluations and the
//! throughput in evaluations per second.
//!
//! `cargo bench --bench evaluation --features c-bench`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::{MixedState, Params};
use std::hint::black_box;

#[path = "support/c_ffi.rs"]
mod c_ffi;
#[path = "support/given_trig.rs"]
mod given_trig;

use c_ffi::*;

const STATES: usize = 1000;

fn to_f32(s: &MixedState<f64>) -> MixedState<f32> {
    let c = |a: [f64; 3]| a.map(|v| v as f32);
    MixedState { x: c(s.x), xd: c(s.xd), xdd: c(s.xdd), th: c(s.th), thd: c(s.thd), thdd: c(s.thdd) }
}

/// Times `f` over `states`, consuming everything each call returns.
///
/// Every output of every call (all three torques and the status) goes through
/// `black_box`. Summing only `tau[0]` would let the compiler, once the
/// generated straight-line code is inlined, drop the work that feeds only
/// `tau[1]` and `tau[2]` (and two of the three sine-cosine pairs), and the
/// figure would flatter the code.
fn bench<S, O, F: FnMut(&S) -> O>(c: &mut Criterion, group: &str, name: &str, states: &[S], mut f: F) {
    let mut g = c.benchmark_group(group);
    g.throughput(Throughput::Elements(states.len() as u64));
    g.bench_function(name, |b| {
        b.iter(|| {
            for s in states {
                black_box(f(black_box(s)));
            }
        })
    });
    g.finish();
}

fn evaluation(c: &mut Criterion) {
    let p = Params::d3_1200();
    let states = consistent_states(&p, 2022, STATES, &Limits::default());
    let states32: Vec<MixedState<f32>> = states.iter().map(to_f32).collect();

    let rs = delta_runtime::Simplified::<f64>::new(&p).unwrap();
    let rf = delta_runtime::Full::<f64>::new(&p).unwrap();
    let gs = delta_generated::Simplified::<f64>::new(&p).unwrap();
    let gf = delta_generated::Full::<f64>::new(&p).unwrap();
    let gfp = delta_generated::PaperForm::<f64>::new(&p).unwrap();
    // The same code with the math library's sine and cosine (`--trig libm`).
    let ls = delta_generated::libm_trig::simplified::Simplified::<f64>::new(&p).unwrap();
    let lf = delta_generated::libm_trig::full::Full::<f64>::new(&p).unwrap();
    let lfp = delta_generated::libm_trig::paper_form::PaperForm::<f64>::new(&p).unwrap();
    let gs32 = delta_generated::Simplified::<f32>::new(&p).unwrap();
    let gf32 = delta_generated::Full::<f32>::new(&p).unwrap();
    let gfp32 = delta_generated::PaperForm::<f32>::new(&p).unwrap();
    let cs = CModel::new(&p, delta_s_prepare, delta_s_tau_mixed);
    let cf = CModel::new(&p, delta_f_prepare, delta_f_tau_mixed);
    let cfp = CModel::new(&p, delta_fp_prepare, delta_fp_tau_mixed);

    use delta_runtime::InverseDynamics;
    bench(c, "M_s", "runtime f64", &states, |s| rs.tau_mixed(s));
    bench(c, "M_s", "generated Rust f64", &states, |s| gs.tau_mixed(s));
    bench(c, "M_s", "generated Rust f64, libm trig", &states, |s| ls.tau_mixed(s));
    bench(c, "M_s", "emitted C double", &states, |s| cs.eval(s));
    bench(c, "M_f", "runtime f64", &states, |s| rf.tau_mixed(s));
    bench(c, "M_f", "generated Rust f64", &states, |s| gf.tau_mixed(s));
    bench(c, "M_f", "generated Rust f64, libm trig", &states, |s| lf.tau_mixed(s));
    // The same code with the sines and cosines given: all the work but the
    // trigonometry, whose share is the time this saves.
    let given: Vec<_> = states.iter().map(given_trig::state).collect();
    let gf_given = delta_generated::Full::<given_trig::GivenTrig>::new(&p).unwrap();
    for (s, g) in states.iter().zip(&given) {
        given_trig::assert_same_torques(gf.tau_mixed(s).unwrap(), gf_given.tau_mixed(g).unwrap());
    }
    bench(c, "M_f", "generated Rust f64, trigonometry given", &given, |s| gf_given.tau_mixed(s));
    bench(c, "M_f", "emitted C double", &states, |s| cf.eval(s));
    bench(c, "M_fp", "generated Rust f64", &states, |s| gfp.tau_mixed(s));
    bench(c, "M_fp", "generated Rust f64, libm trig", &states, |s| lfp.tau_mixed(s));
    bench(c, "M_fp", "emitted C double", &states, |s| cfp.eval(s));

    // The joint-space and Cartesian entry points: the runtime through its
    // generic kinematics, the generated code with the kinematics fused in.
    let joints: Vec<_> = states.iter().map(|s| s.joint()).collect();
    let carts: Vec<_> = states.iter().map(|s| s.cartesian()).collect();
    bench(c, "M_s joint", "runtime f64", &joints, |s| rs.tau_joint(s));
    bench(c, "M_s joint", "generated Rust f64", &joints, |s| gs.tau_joint(s));
    bench(c, "M_s cartesian", "runtime f64", &carts, |s| rs.tau_cartesian(s));
    bench(c, "M_s cartesian", "generated Rust f64", &carts, |s| gs.tau_cartesian(s));
    bench(c, "M_f joint", "runtime f64", &joints, |s| rf.tau_joint(s));
    bench(c, "M_f joint", "generated Rust f64", &joints, |s| gf.tau_joint(s));
    bench(c, "M_f cartesian", "runtime f64", &carts, |s| rf.tau_cartesian(s));
    bench(c, "M_f cartesian", "generated Rust f64", &carts, |s| gf.tau_cartesian(s));
    bench(c, "M_fp joint", "generated Rust f64", &joints, |s| gfp.tau_joint(s));
    bench(c, "M_fp cartesian", "generated Rust f64", &carts, |s| gfp.tau_cartesian(s));

    // Forward dynamics in joint space: the generated straight-line code
    // against what a user of an inverse-dynamics library does by hand (four
    // calls of the runtime's joint entry point for b and the columns of A,
    // then a Cholesky solve).
    let torques: Vec<([f64; 3], [f64; 3], [f64; 3])> =
        joints.iter().map(|j| (j.th, j.thd, gf.tau_joint(j).unwrap())).collect();
    let by_hand = |m: &dyn InverseDynamics<f64>, (th, thd, tau): &([f64; 3], [f64; 3], [f64; 3])| {
        let at = |thd: [f64; 3], thdd: [f64; 3]| m.tau_joint(&delta_runtime::JointState { th: *th, thd, thdd });
        let b = at(*thd, [0.0; 3])?;
        let g = at([0.0; 3], [0.0; 3])?;
        let mut a = nalgebra::Matrix3::zeros();
        for j in 0..3 {
            let mut e = [0.0; 3];
            e[j] = 1.0;
            let col = at([0.0; 3], e)?;
            for i in 0..3 {
                a[(i, j)] = col[i] - g[i];
            }
        }
        let rhs = nalgebra::Vector3::from([0, 1, 2].map(|i| tau[i] - b[i]));
        let x = a.cholesky().ok_or(delta_runtime::Error::Singular)?.solve(&rhs);
        Ok::<[f64; 3], delta_runtime::Error>([x[0], x[1], x[2]])
    };
    bench(c, "M_s forward", "runtime f64, 4 inverse calls + Cholesky", &torques, |t| by_hand(&rs, t));
    bench(c, "M_s forward", "generated Rust f64", &torques, |(th, thd, tau)| gs.forward_joint(th, thd, tau));
    bench(c, "M_f forward", "runtime f64, 4 inverse calls + Cholesky", &torques, |t| by_hand(&rf, t));
    bench(c, "M_f forward", "generated Rust f64", &torques, |(th, thd, tau)| gf.forward_joint(th, thd, tau));
    bench(c, "M_fp forward", "generated Rust f64", &torques, |(th, thd, tau)| gfp.forward_joint(th, thd, tau));

    // The regressor in the standard parameters (identification), both forms.
    bench(c, "M_s regressor", "generated Rust f64, mixed", &states, |s| gs.regressor_mixed(s));
    bench(c, "M_s regressor", "generated Rust f64, joint", &joints, |s| gs.regressor_joint(s));
    bench(c, "M_f regressor", "generated Rust f64, mixed", &states, |s| gf.regressor_mixed(s));
    bench(c, "M_f regressor", "generated Rust f64, joint", &joints, |s| gf.regressor_joint(s));
    bench(c, "M_fp regressor", "generated Rust f64, mixed", &states, |s| gfp.regressor_mixed(s));
    bench(c, "M_fp regressor", "generated Rust f64, joint", &joints, |s| gfp.regressor_joint(s));

    // The floor every model pays: the three sine and cosine pairs, by libm
    // and by the table kernel the generated code calls.
    bench(c, "floor", "3 sin + 3 cos", &states, |s| [0, 1, 2].map(|i| (s.th[i].sin(), s.th[i].cos())));
    bench(c, "floor", "3 sin_cos_poly", &states, |s| [0, 1, 2].map(|i| delta_runtime::Real::sin_cos_poly(s.th[i])));
    // As the generated code calls it: two angles in one call, then the third.
    bench(c, "floor", "sin_cos_poly_pair + sin_cos_poly", &states, |s| {
        (<f64 as delta_runtime::Real>::sin_cos_poly_pair(s.th[0], s.th[1]), delta_runtime::Real::sin_cos_poly(s.th[2]))
    });

    bench(c, "M_s", "generated Rust f32", &states32, |s| gs32.tau_mixed(s));
    bench(c, "M_f", "generated Rust f32", &states32, |s| gf32.tau_mixed(s));
    bench(c, "M_fp", "generated Rust f32", &states32, |s| gfp32.tau_mixed(s));
}

criterion_group!(benches, evaluation);
criterion_main!(benches);
