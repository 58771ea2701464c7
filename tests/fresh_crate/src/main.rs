mod dynamics {
    include!(concat!(env!("OUT_DIR"), "/full.rs"));
}
mod folded {
    include!(concat!(env!("OUT_DIR"), "/folded/full.rs"));
}
use delta_runtime::{CartesianState, JointState, MixedState, Params};

fn main() -> Result<(), delta_runtime::Error> {
    let model = dynamics::Full::<f64>::new(&Params::d3_1200())?; // validates, prepares once
    // From the path planner's Cartesian set-point:
    let set_point = CartesianState { x: [0.0, 0.0, -0.9], xd: [0.0; 3], xdd: [0.0; 3] };
    let (tau, joint) = model.tau_cartesian_and_joint(&set_point)?; // tau_cartesian without the joint state
    // From encoder readings (angles, and rates and accelerations from the drive):
    let encoders = JointState { th: joint.th, thd: [0.0; 3], thdd: [0.0; 3] };
    let same = model.tau_joint(&encoders)?;
    let mixed = MixedState { x: set_point.x, xd: [0.0; 3], xdd: [0.0; 3], th: joint.th, thd: [0.0; 3], thdd: [0.0; 3] };
    let paper = model.tau_mixed(&mixed)?;
    // The folded module: the same constructor, checked against what it was folded for.
    let constant = folded::Full::<f64>::new(&Params::d3_1200())?;
    let fast = constant.tau_cartesian(&set_point)?;
    println!("{tau:?} {same:?} {paper:?} {fast:?}"); // -4.40220 N m on each motor, docs/model.md's check value
    for t in tau.iter().chain(&same).chain(&paper).chain(&fast) {
        if (t + 4.40220).abs() > 1e-5 {
            eprintln!("fresh-controller: {t} is not docs/model.md's check torque -4.40220");
            std::process::exit(1);
        }
    }
    let other = Params { m_p: 0.5, ..Params::d3_1200() };
    if folded::Full::<f64>::new(&other).is_ok() {
        eprintln!("fresh-controller: the folded module accepted parameters it was not folded for");
        std::process::exit(1);
    }
    Ok(())
}
