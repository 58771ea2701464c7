//! Evaluates M_f on 1,000 consistent states 20,000 times over (or the
//! number of times the second argument gives), with the generated code, the
//! generated code with the math library's sine and cosine (`libm`, feature
//! `libm-trig`) or the hand-derived runtime: a fixed workload for counting
//! instructions, which, unlike times, repeat exactly on a busy machine.
//!
//! ```text
//! cargo build --release -p delta-generated --features libm-trig --example eval_loop
//! valgrind --tool=callgrind ./target/release/examples/eval_loop generated
//! valgrind --tool=callgrind ./target/release/examples/eval_loop libm
//! valgrind --tool=callgrind ./target/release/examples/eval_loop runtime
//! ```

use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::{Error, InverseDynamics, Params};
use std::hint::black_box;

fn main() -> Result<(), Error> {
    let args: Vec<String> = std::env::args().collect();
    let rounds = match args.get(2).map(|n| n.parse::<u32>()) {
        None => 20_000,
        Some(Ok(n)) => n,
        Some(Err(_)) => usage(),
    };
    let p = Params::d3_1200();
    let states = consistent_states(&p, 2022, 1000, &Limits::default());
    let acc = match args.get(1).map(String::as_str) {
        Some("generated") => run(&delta_generated::Full::<f64>::new(&p)?, &states, rounds)?,
        #[cfg(feature = "libm-trig")]
        Some("libm") => run(&delta_generated::libm_trig::full::Full::<f64>::new(&p)?, &states, rounds)?,
        Some("runtime") => run(&delta_runtime::Full::<f64>::new(&p)?, &states, rounds)?,
        _ => usage(),
    };
    println!("sums of tau1, tau2, tau3: {acc:?}");
    Ok(())
}

fn usage() -> ! {
    eprintln!("usage: eval_loop generated|libm|runtime [rounds] (libm with feature libm-trig)");
    std::process::exit(2);
}

/// The sums of the torques of `rounds` passes over `states`.
fn run(
    model: &impl InverseDynamics<f64>,
    states: &[delta_runtime::MixedState<f64>],
    rounds: u32,
) -> Result<[f64; 3], Error> {
    // Every torque and the status are consumed: summing tau[0] alone would let
    // the compiler drop the work that feeds only tau[1] and tau[2].
    let mut acc = [0.0; 3];
    for _ in 0..rounds {
        for s in states {
            let tau = black_box(model.tau_mixed(black_box(s)))?;
            for (a, t) in acc.iter_mut().zip(tau) {
                *a += t;
            }
        }
    }
    Ok(acc)
}
