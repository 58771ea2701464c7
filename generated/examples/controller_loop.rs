//! A torque loop as a controller would run it: prepare the generated full
//! model once, then, at every tick of a 4 kHz loop, turn the planned
//! Cartesian set-point into a mixed state and evaluate the feed-forward
//! torques. Errors (an unreachable set-point, a singular pose) are values:
//! the loop decides what to do, nothing panics.
//!
//! `cargo run -p delta-generated --example controller_loop`

use delta_generated::Full;
use delta_runtime::kinematics::cartesian_to_mixed;
use delta_runtime::{CartesianState, Error, Params};

/// A horizontal circle of radius 0.15 m at z = -0.95 m, one turn per second.
fn set_point(t: f64) -> CartesianState<f64> {
    let (r, w, z) = (0.15, std::f64::consts::TAU, -0.95);
    let (s, c) = (w * t).sin_cos();
    CartesianState {
        x: [r * c, r * s, z],
        xd: [-r * w * s, r * w * c, 0.0],
        xdd: [-r * w * w * c, -r * w * w * s, 0.0],
    }
}

fn main() -> Result<(), Error> {
    let params = Params::d3_1200();
    let model = Full::<f64>::new(&params)?; // validates and prepares once
    let dt = 1.0 / 4000.0;
    let mut peak = [0.0f64; 3];
    for tick in 0..4000 {
        let state = cartesian_to_mixed(&params, &set_point(tick as f64 * dt))?;
        let tau = model.tau_mixed(&state)?;
        for i in 0..3 {
            peak[i] = peak[i].max(tau[i].abs());
        }
    }
    println!("one turn at 4 kHz: peak |tau| = {:.3} {:.3} {:.3} N m", peak[0], peak[1], peak[2]);
    Ok(())
}
