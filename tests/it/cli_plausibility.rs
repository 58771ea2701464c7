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
fn a_small_angle_in_degrees_is_refused_outside_the_reachable_range() {
    // 5.0 and 3.3 are within a turn, but 5 rad is where no D3-1200 arm goes.
    let input = scratch("cli_plausibility", "small-degrees.csv");
    std::fs::write(&input, "th1,th2,th3,thd1,thd2,thd3,thdd1,thdd2,thdd3\n0.4,5.0,3.3,0,0,0,0,0,0\n").unwrap();
    let out = scratch("cli_plausibility", "small-degrees-tau.csv");
    let o = delta(
        &["torque", "--model", "s", "--form", "joint", "--input", input.to_str().unwrap(), "--out"]
            .iter()
            .copied()
            .chain([out.to_str().unwrap()])
            .collect::<Vec<_>>(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let want = format!(
        "{}: line 2: th2 = 5 rad is outside the range the arms reach (-2.79 to 3.15 rad): degrees? The angles are \
         in radians (--no-plausibility accepts them)",
        input.display()
    );
    assert!(stderr(&o).contains(&want), "{}", stderr(&o));
    assert!(!out.exists());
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

#[test]
fn a_mixed_row_whose_rates_disagree_is_inconsistent() {
    // docs/model.md's rest pose (typed to six digits, so --consistency-tol),
    // with the platform moving while the joints stand still.
    let header = "x,y,z,xd,yd,zd,xdd,ydd,zdd,th1,th2,th3,thd1,thd2,thd3,thdd1,thdd2,thdd3\n";
    let th = "0.405845,0.405845,0.405845";
    let input = scratch("cli_plausibility", "rates.csv");
    std::fs::write(
        &input,
        format!("{header}0,0,-0.9,0,0,0,0,0,0,{th},0,0,0,0,0,0\n0,0,-0.9,0.1,0,0,0,0,0,{th},0,0,0,0,0,0\n"),
    )
    .unwrap();
    let out = scratch("cli_plausibility", "rates-tau.csv");
    let args = ["torque", "--model", "f", "--consistency-tol", "1e-6", "--input", input.to_str().unwrap()];
    let o = delta(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains(
            "delta: row 2: inconsistent: arm 1: thd1 disagrees with the row's other half through the rate map by"
        ),
        "{err}"
    );
    assert!(err.contains("(relative; accepted: 1e-6); see --rate-tol and --project"), "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let statuses: Vec<&str> = text.lines().skip(1).map(|l| l.rsplit(',').next().unwrap()).collect();
    assert_eq!(statuses, ["ok", "inconsistent"]);
    // A wide enough tolerance accepts the row (the relative residual is at most 1).
    let o = delta(&[&args[..], &["--out", out.to_str().unwrap(), "--rate-tol", "10"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}
