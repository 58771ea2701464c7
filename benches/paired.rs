//! The ratios the issues set as speed targets, timed in pairs: every entry
//! point of a ratio runs in the same round, one pass over the same 1,000
//! consistent states of the D3-1200 each, in an order that turns from round
//! to round; a ratio is taken within each round and the median over the
//! rounds is reported, with the 10th and 90th percentiles.
//!
//! Why not only criterion (`evaluation.rs`): criterion times one entry point
//! for seconds, then the next. On a shared machine whose speed drifts by a
//! quarter within minutes, two figures taken a minute apart give a ratio
//! that moves by as much as the difference being measured. Here both halves
//! of a ratio see the same machine within a millisecond.
//!
//! The C row is the emitted `delta_f_tau_mixed` called from a loop in C
//! (`benches/c/pass.c`, `-O2`, its own translation unit beside `delta_f.c`
//! as a controller project compiles it): one FFI call per pass of 1,000
//! evaluations, none per evaluation.
//!
//! `cargo bench --bench paired --features c-bench` (without `--bench`, as
//! `cargo test --benches` runs it, a few rounds check that it runs).

use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::{InverseDynamics, MixedState, Params};
use std::hint::black_box;
use std::time::Instant;

#[path = "support/c_ffi.rs"]
mod c_ffi;
#[path = "support/given_trig.rs"]
mod given_trig;

use c_ffi::{delta_bench_f_mixed_pass, delta_f_prepare, delta_f_tau_mixed, CModel};

const STATES: usize = 1000;

/// One timed entry point: a name and one pass over its states.
struct Row<'a> {
    name: &'static str,
    pass: Box<dyn FnMut() + 'a>,
}

/// A pass over `states` through `f`, every output through `black_box`
/// (all three torques and the status: see `bench` in evaluation.rs).
fn row<'a, S, O>(name: &'static str, states: &'a [S], f: impl Fn(&S) -> O + 'a) -> Row<'a> {
    Row {
        name,
        pass: Box::new(move || {
            for s in states {
                black_box(f(black_box(s)));
            }
        }),
    }
}

/// How a target combines the rows' times.
enum Ratio {
    /// `time(a) / time(b)`.
    Plain { a: &'static str, b: &'static str },
    /// The trigonometry's share of `table` over its share of `libm`, each
    /// share `(time - time(given)) / time`.
    Share { table: &'static str, libm: &'static str, given: &'static str },
}

/// A speed target of an issue: the ratio, its bound (`None` for a ratio
/// reported beside the targets without one), and where it is set.
struct Target {
    what: &'static str,
    ratio: Ratio,
    at_most: Option<f64>,
}

/// A target on `time(a) / time(b)`.
const fn plain(what: &'static str, a: &'static str, b: &'static str, at_most: Option<f64>) -> Target {
    Target { what, ratio: Ratio::Plain { a, b }, at_most }
}

const MIXED: &str = "M_f mixed, generated Rust";

const TARGETS: &[Target] = &[
    plain("issue 11: generated Rust M_f / runtime M_f", MIXED, "M_f mixed, runtime", Some(0.7)),
    plain(
        "issue 11: emitted C M_f (C loop) / generated Rust M_f",
        "M_f mixed, emitted C (C loop, -O2)",
        MIXED,
        Some(1.0),
    ),
    plain(
        "(no target) emitted C M_f (C loop) / generated Rust M_f, a call per evaluation",
        "M_f mixed, emitted C (C loop, -O2)",
        "M_f mixed, generated Rust, a call per evaluation",
        None,
    ),
    Target {
        what: "issue 11: trigonometry share, table / libm",
        ratio: Ratio::Share {
            table: MIXED,
            libm: "M_f mixed, generated Rust, libm trig",
            given: "M_f mixed, generated Rust, trigonometry given",
        },
        at_most: Some(0.5),
    },
    plain("issue 10: M_f joint / M_f mixed (generated Rust)", "M_f joint, generated Rust", MIXED, Some(1.6)),
    plain("issue 10: M_f Cartesian / M_f mixed (generated Rust)", "M_f cartesian, generated Rust", MIXED, Some(1.6)),
    plain("issue 10: M_f joint, generated / runtime", "M_f joint, generated Rust", "M_f joint, runtime", Some(0.6)),
    plain(
        "issue 10: M_f Cartesian, generated / runtime",
        "M_f cartesian, generated Rust",
        "M_f cartesian, runtime",
        Some(0.6),
    ),
];

/// The `q` quantile (0 to 1) of `v`, by the nearest rank.
fn quantile(v: &[f64], q: f64) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// The generated M_f mixed entry point behind a call that the compiler may
/// not inline: the Rust as the C's separate translation unit is called.
#[inline(never)]
fn not_inlined(m: &delta_generated::Full<f64>, s: &MixedState<f64>) -> Result<[f64; 3], delta_runtime::Error> {
    m.tau_mixed(s)
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` does not.
    let measuring = std::env::args().any(|a| a == "--bench");
    let (warm_up, rounds) = if measuring { (50, 2001) } else { (1, 3) };

    let p = Params::d3_1200();
    let states = consistent_states(&p, 2022, STATES, &Limits::default());
    let joints: Vec<_> = states.iter().map(|s| s.joint()).collect();
    let carts: Vec<_> = states.iter().map(|s| s.cartesian()).collect();
    let given: Vec<_> = states.iter().map(given_trig::state).collect();
    let flat: Vec<[f64; 18]> =
        states.iter().map(|s| [s.x, s.xd, s.xdd, s.th, s.thd, s.thdd].concat().try_into().unwrap()).collect();

    let rf = delta_runtime::Full::<f64>::new(&p).unwrap();
    let gf = delta_generated::Full::<f64>::new(&p).unwrap();
    let lf = delta_generated::libm_trig::full::Full::<f64>::new(&p).unwrap();
    let gf_given = delta_generated::Full::<given_trig::GivenTrig>::new(&p).unwrap();
    let cf = CModel::new(&p, delta_f_prepare, delta_f_tau_mixed);
    for (s, g) in states.iter().zip(&given) {
        given_trig::assert_same_torques(gf.tau_mixed(s).unwrap(), gf_given.tau_mixed(g).unwrap());
    }
    let c_pass = |failed: &mut i32| {
        // SAFETY: `flat` holds STATES live rows of 18 doubles and the
        // coefficients were prepared by delta_f_prepare.
        unsafe { delta_bench_f_mixed_pass(cf.coeffs(), flat.as_ptr(), STATES as i32, failed) }
    };
    let mut failed = 0;
    let sum = c_pass(&mut failed);
    let rust_sum: f64 = states.iter().map(|s| gf.tau_mixed(s).unwrap().iter().sum::<f64>()).sum();
    assert!(
        (sum - rust_sum).abs() <= 1e-9 * rust_sum.abs(),
        "the C loop's torques {sum} are not the Rust's {rust_sum}"
    );

    let mut rows = vec![
        row("M_f mixed, runtime", &states, |s| rf.tau_mixed(s)),
        row(MIXED, &states, |s| gf.tau_mixed(s)),
        row("M_f mixed, generated Rust, a call per evaluation", &states, |s| not_inlined(&gf, s)),
        row("M_f mixed, generated Rust, libm trig", &states, |s| lf.tau_mixed(s)),
        row("M_f mixed, generated Rust, trigonometry given", &given, |s| gf_given.tau_mixed(s)),
        Row {
            name: "M_f mixed, emitted C (C loop, -O2)",
            pass: Box::new(|| {
                black_box(c_pass(&mut failed));
            }),
        },
        row("M_f joint, generated Rust", &joints, |s| gf.tau_joint(s)),
        row("M_f joint, runtime", &joints, |s| rf.tau_joint(s)),
        row("M_f cartesian, generated Rust", &carts, |s| gf.tau_cartesian(s)),
        row("M_f cartesian, runtime", &carts, |s| rf.tau_cartesian(s)),
    ];

    let names: Vec<&str> = rows.iter().map(|r| r.name).collect();
    // ns per evaluation, per row and round.
    let mut times = vec![Vec::with_capacity(rounds); rows.len()];
    for round in 0..warm_up + rounds {
        for j in 0..rows.len() {
            let i = (j + round) % rows.len();
            // One untimed pass first: the timed one finds the caches and the
            // branch predictor as the previous row left them for its own code.
            (rows[i].pass)();
            let t0 = Instant::now();
            (rows[i].pass)();
            let ns = t0.elapsed().as_secs_f64() * 1e9 / STATES as f64;
            if round >= warm_up {
                times[i].push(ns);
            }
        }
    }
    drop(rows);
    assert_eq!(failed, 0, "the C loop failed on consistent states");

    let of = |name: &str| &times[names.iter().position(|n| *n == name).unwrap_or_else(|| panic!("no row {name}"))];
    println!("Paired rounds: D3-1200, {STATES} states, {rounds} rounds, each entry point once per round (Rust f64)");
    if !measuring {
        println!(
            "(a check that the benchmark runs, in the build and rounds of `cargo test`: the figures mean nothing)"
        );
    }
    println!();
    println!("| entry point | median | 10% | 90% |");
    println!("|---|---|---|---|");
    for &n in &names {
        let t = of(n);
        println!("| {n} | {:.1} ns | {:.1} ns | {:.1} ns |", quantile(t, 0.5), quantile(t, 0.1), quantile(t, 0.9));
    }
    println!();
    println!("| target | median ratio | 10% | 90% | bound | met (median) |");
    println!("|---|---|---|---|---|---|");
    for t in TARGETS {
        let per_round: Vec<f64> = match t.ratio {
            Ratio::Plain { a, b } => of(a).iter().zip(of(b)).map(|(a, b)| a / b).collect(),
            Ratio::Share { table, libm, given } => (0..rounds)
                .map(|r| {
                    let g = of(given)[r];
                    let share = |t: f64| (t - g) / t;
                    share(of(table)[r]) / share(of(libm)[r])
                })
                .collect(),
        };
        let m = quantile(&per_round, 0.5);
        println!(
            "| {} | {m:.3} | {:.3} | {:.3} | {} | {} |",
            t.what,
            quantile(&per_round, 0.1),
            quantile(&per_round, 0.9),
            t.at_most.map_or("-".to_string(), |b| b.to_string()),
            match t.at_most {
                None => "-",
                Some(b) if m <= b => "yes",
                Some(_) => "no",
            }
        );
    }
}
