//! Helpers shared by the cross-crate tests: the hyper-dual oracle, the
//! reference vectors, parameter sets and comparisons.
#![allow(dead_code)]

pub mod cli;
pub mod golden;
pub mod interpreted;
pub mod oracle;
pub mod st;
pub mod vectors;

use delta_runtime::Params;

/// The flags the emitted C is compiled with in the tests: C99, every
/// warning the project promises to be free of, as errors.
pub const GCC_STRICT: &[&str] =
    &["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wdouble-promotion", "-Wconversion", "-Werror", "-O2"];

/// AddressSanitizer and UndefinedBehaviorSanitizer, stopping at the first report.
pub const GCC_SANITIZED: &[&str] = &["-fsanitize=address,undefined", "-fno-sanitize-recover=all"];

/// The D3-1200 and the generator's two other validation robots (payload,
/// rotor, gear, off-centre passive mass, joint friction, other geometry):
/// one definition, `delta_codegen::pipeline::OTHER_ROBOTS`.
pub fn param_sets() -> Vec<(&'static str, Params)> {
    let [alt1, alt2] = delta_codegen::pipeline::OTHER_ROBOTS;
    vec![("d3-1200", Params::d3_1200()), ("alt1", alt1), ("alt2", alt2)]
}

/// Asserts `a` and `b` agree within `rel` relative to the larger magnitude, or
/// `abs` absolutely (for values near zero).
#[track_caller]
pub fn assert_close(a: &[f64], b: &[f64], rel: f64, abs: f64, what: &str) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        let tol = abs.max(rel * x.abs().max(y.abs()));
        assert!((x - y).abs() <= tol, "{what}[{k}]: {x} vs {y} (difference {:e}, tolerance {tol:e})", (x - y).abs());
    }
}

/// A pose of robot `p` whose rod 1 is tangential, `x - j'_1 = l2 e_t,1`,
/// as `(x, th)`: M_fp's out-of-plane angle of that passive link is 90
/// degrees (`D_1 = l2^2 - Y_1^2 = 0`, its in-plane angle undefined), and
/// arm 1's pivot `d_1 . w_1` vanishes with it (arm 1 is on its
/// inverse-kinematics boundary). Arms 2 and 3 take their angles from
/// inverse kinematics.
pub fn tangential_rod_pose(p: &Params) -> ([f64; 3], [f64; 3]) {
    let th1: f64 = 1.0;
    let x = [p.r() + p.l1 * th1.cos(), p.l2, -p.l1 * th1.sin()];
    let th = delta_runtime::kinematics::inverse_kinematics(p, x).expect("arms 2 and 3 reach the pose");
    (x, [th1, th[1], th[2]])
}

/// Joint angles drawn from -1.5 to 3.3 rad: every arm folded up or down, so
/// that some 8% of the poses are out of reach of the D3-1200 (the float
/// builds' tests of unreachable poses).
pub fn folding_angles(rng: &mut delta_runtime::sample::SplitMix64) -> [f64; 3] {
    [0; 3].map(|_| rng.uniform(-1.5, 3.3))
}
