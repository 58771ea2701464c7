//! The plausibility checks, with their exact messages: joint angles in
//! degrees are refused by every command that reads them (or warned about
//! with --no-plausibility), and a log whose time steps suggest another unit
//! than seconds is warned about.

use crate::common::cli::{delta, scratch};

const DEGREES: &str = "th1,th2,th3,thd1,thd2,thd3,thdd1,thdd2,thdd3\n65.6,40.2,25.6,0,0,0,0,0,0\n";

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn angles_in_degrees_are_refused_naming_the_unit() {
    let input = scratch("cli_plausibility", "degrees.csv");
    std::fs::write(&input, DEGREES).unwrap();
    let out = scratch("cli_plausibility", "degrees-tau.csv");
    let args = ["torque", "--model", "f", "--form", "joint", "--input", input.to_str().unwrap()];
    let o = delta(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(2));
    let want = format!(
        "{}: line 2: th1 = 65.6 rad is beyond one turn (2 pi = 6.283): degrees? The angles are in radians \
         (--no-plausibility accepts them)",
        input.display()
    );
    assert!(stderr(&o).contains(&want), "{}", stderr(&o));
    assert!(!out.exists());
    // The override: a warning, and the rows are computed.
    let o = delta(&[&args[..], &["--out", out.to_str().unwrap(), "--no-plausibility"]].concat());
    assert_ne!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("delta: warning: {want}")), "{}", stderr(&o));
    assert!(out.exists());

    // identify reads the same columns, and so does simulate's --initial.
    let o = delta(&["identify", "--form", "joint", "--input", input.to_str().unwrap(), "--params", "x", "--out", "y"]);
    assert_eq!(o.status.code(), Some(2));
    let o = delta(&["simulate", "--input", input.to_str().unwrap(), "--initial", "65.6,40.2,25.6,0,0,0", "--out", "z"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn simulate_refuses_an_initial_state_in_degrees() {
    let input = scratch("cli_plausibility", "hold.csv");
    std::fs::write(&input, "t,tau1,tau2,tau3\n0,0,0,0\n0.001,0,0,0\n").unwrap();
    let out = scratch("cli_plausibility", "hold-states.csv");
    let args = ["simulate", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()];
    let o = delta(&[&args[..], &["--initial", "23.3,23.3,23.3,0,0,0"]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "--initial: th1 = 23.3 rad is beyond one turn (2 pi = 6.283): degrees? The angles are in radians \
             (--no-plausibility accepts them)"
        ),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
}

#[test]
fn a_log_in_milliseconds_is_warned_about() {
    // docs/model.md's rest pose held for 50 samples at 500 Hz, t in ms.
    let th = 0.405_845_f64;
    let mut text = String::from("t,th1,th2,th3\n");
    for k in 0..50 {
        text += &format!("{},{th},{th},{th}\n", 2 * k);
    }
    let input = scratch("cli_plausibility", "ms.csv");
    std::fs::write(&input, text).unwrap();
    let out = scratch("cli_plausibility", "ms-smoothed.csv");
    let o = delta(&["smooth", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let want = format!(
        "delta: warning: {}: the median time step is 2 s, above 1 s: is t in milliseconds? t is in seconds",
        input.display()
    );
    assert!(stderr(&o).contains(&want), "{}", stderr(&o));
}
