//! Evaluates M_f on 1,000 consistent states 20,000 times over, with the
//! generated code or the hand-derived runtime: a fixed workload for counting
//! instructions, which, unlike times, repeat exactly on a busy machine.
//!
//! ```text
//! cargo build --release -p delta-generated --example eval_loop
//! valgrind --tool=callgrind ./target/release/examples/eval_loop generated
//! valgrind --tool=callgrind ./target/release/examples/eval_loop runtime
//! ```

use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::{Error, InverseDynamics, Params};
use std::hint::black_box;

fn main() -> Result<(), Error> {
    let generated = match std::env::args().nth(1).as_deref() {
        Some("generated") => true,
        Some("runtime") => false,
        _ => {
            eprintln!("usage: eval_loop generated|runtime");
            std::process::exit(2);
        }
    };
    let p = Params::d3_1200();
    let states = consistent_states(&p, 2022, 1000, &Limits::default());
    let g = delta_generated::Full::<f64>::new(&p)?;
    let r = delta_runtime::Full::<f64>::new(&p)?;
    // Every torque and the status are consumed: summing tau[0] alone would let
    // the compiler drop the work that feeds only tau[1] and tau[2].
    let mut acc = [0.0; 3];
    for _ in 0..20_000 {
        for s in &states {
            let tau = black_box(if generated { g.tau_mixed(black_box(s)) } else { r.tau_mixed(black_box(s)) })?;
            for (a, t) in acc.iter_mut().zip(tau) {
                *a += t;
            }
        }
    }
    println!("sums of tau1, tau2, tau3: {acc:?}");
    Ok(())
}
