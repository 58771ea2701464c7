//! `delta simulate`: the generated forward dynamics integrated in time, from
//! recorded torques or as the tracking experiment.

use crate::cli::{InputForm, SimulateArgs};
use crate::io::columns::check_follows;
use crate::io::logs::{read_torques, write_states_with};
use crate::io::progress::Progress;
use crate::io::trajectory_csv;
use crate::lab::simulation::{generated, interpolate, simulate, Dynamics, Phase, Run};
use crate::lab::tracking::{track, Gains, Reference};
use delta_runtime::kinematics::{cartesian_to_mixed, joint_to_mixed};
use delta_runtime::{CartesianState, JointState, Params};
use std::path::Path;
use std::process::ExitCode;

/// The most RK4 steps `--substeps` may ask for between two samples.
pub const MAX_SUBSTEPS: usize = 1000;

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &SimulateArgs) -> Result<ExitCode, String> {
    // Beyond a thousand RK4 steps per sample interval the step is far
    // below what the dynamics need, and a long log would run for hours.
    if !(1..=MAX_SUBSTEPS).contains(&args.substeps) {
        return Err(format!("--substeps must be at least 1 and at most {MAX_SUBSTEPS}, not {}", args.substeps));
    }
    if let Some(out) = &args.out {
        let inputs = [
            (args.input.as_deref(), "--input"),
            (args.track.as_deref(), "--track"),
            (args.robot.params.as_deref(), "--params"),
            (args.plant_params.as_deref(), "--plant-params"),
        ];
        crate::io::outputs::check_not_an_input(out, &inputs)?;
    }
    let params = args.robot.load()?;
    let friction =
        Friction { viscous: per_joint(&args.viscous, "--viscous")?, coulomb: per_joint(&args.coulomb, "--coulomb")? };
    match &args.track {
        Some(reference) => run_tracking(args, &params, &friction, reference),
        None => run_torques(args, &params, &friction),
    }
}

/// The plant's joint friction as the command line gives it: each term, when
/// given, replaces the plant parameters' own.
struct Friction {
    viscous: Option<[f64; 3]>,
    coulomb: Option<[f64; 3]>,
}

impl Friction {
    /// `p` with the given terms in place of its own.
    fn on(&self, p: &Params) -> Params {
        p.with_friction(self.viscous.unwrap_or(p.fv()), self.coulomb.unwrap_or(p.fc()))
    }
}

/// One value for every joint, or three comma-separated, finite and not
/// negative; `None` when the option is absent.
fn per_joint(v: &Option<Vec<f64>>, flag: &str) -> Result<Option<[f64; 3]>, String> {
    let Some(v) = v.as_deref() else { return Ok(None) };
    let v: [f64; 3] = match v {
        [g] => [*g; 3],
        [a, b, c] => [*a, *b, *c],
        _ => return Err(format!("{flag} takes one value or three, not {}", v.len())),
    };
    if v.iter().any(|g| !(g.is_finite() && *g >= 0.0)) {
        return Err(format!("{flag} must be finite and not negative: {v:?}"));
    }
    Ok(Some(v))
}

/// Torques from a file, applied open loop.
fn run_torques(args: &SimulateArgs, params: &Params, friction: &Friction) -> Result<ExitCode, String> {
    // The tracking flags require --track (declared to clap, which refuses
    // them here).
    // clap makes sure of both: --input unless --track, and --out with it.
    let input = args.input.as_deref().ok_or("give --input TORQUES.csv (or --track TRAJECTORY.csv)")?;
    let out = args.out.as_deref().ok_or("give --out STATES.csv")?;
    let log = read_torques(input)?;
    crate::io::plausible::time_steps(&input.display(), &log.times);
    let checks = args.plausibility.checks(params);
    let initial = match (args.initial.as_deref(), log.first_state) {
        (Some(v), _) => {
            let initial = initial_phase(v)?;
            checks.angles(&"--initial", &initial.th)?;
            initial
        }
        (None, Some(first)) => {
            checks.angles(&format_args!("{}: line 2", input.display()), &first.th)?;
            eprintln!("delta: the initial state is the first row's th1..3, thd1..3 (--initial sets another)");
            first
        }
        (None, None) => {
            return Err(format!(
                "give --initial th1,th2,th3,thd1,thd2,thd3 ({} has no th1..3, thd1..3 columns to start from)",
                input.display()
            ))
        }
    };
    let (times, torques) = (log.times, log.torques);
    let plant = generated(args.model.model(), &friction.on(params))?;
    // An initial state without a platform pose is an argument error: nothing is written.
    plant
        .forward_joint(&initial.th, &initial.thd, &torques[0])
        .map_err(|e| format!("--initial: the initial state cannot be simulated: {e}"))?;
    let progress =
        Progress::over("simulating", times.first().copied().unwrap_or(0.0), times.last().copied().unwrap_or(0.0));
    let mut drive = |t: f64, _: &Phase| {
        progress.at(t);
        Ok(interpolate(&times, &torques, t, args.interpolate))
    };
    let run = simulate(plant.as_ref(), initial, &times, args.substeps, &mut drive)?;
    finish(&run, params, out)
}

/// The tracking experiment.
fn run_tracking(args: &SimulateArgs, params: &Params, friction: &Friction, path: &Path) -> Result<ExitCode, String> {
    if args.input.is_some() || args.initial.is_some() {
        return Err("--track starts from the reference's first state: leave out --input and --initial".into());
    }
    let feedforward = args.feedforward.ok_or("--track needs --feedforward s|f|fp|none")?;
    let gain = |v: &Option<Vec<f64>>, flag: &str| {
        per_joint(v, flag)?.ok_or(format!("--track needs {flag} (one value, or three comma-separated)"))
    };
    let gains = Gains { kp: gain(&args.kp, "--kp")?, kd: gain(&args.kd, "--kd")? };
    let plant_params = match &args.plant_params {
        Some(p) => crate::params_file::load(Some(p))?,
        None => *params,
    };
    let plant_params = friction.on(&plant_params);
    let reference = read_reference(path, args.input_form, params)?;
    crate::io::plausible::time_steps(&path.display(), &reference.times);
    let checks = args.plausibility.checks(params);
    for (n, s) in reference.states.iter().enumerate() {
        checks.angles(&format_args!("{}: line {}", path.display(), n + 2), &s.th)?;
    }
    let plant = generated(args.model.model(), &plant_params)?;
    let ff: Option<Box<dyn Dynamics>> = feedforward.model().map(|m| generated(m.model(), params)).transpose()?;
    let span = (reference.times.first().copied().unwrap_or(0.0), reference.times.last().copied().unwrap_or(0.0));
    let progress = Progress::over("tracking", span.0, span.1);
    let result = track(plant.as_ref(), ff.as_deref(), &reference, gains, args.substeps, &|t| progress.at(t))?;
    let code = match &args.out {
        Some(out) => finish(&result.run, &plant_params, out)?,
        None => report_stop(&result.run),
    };
    let Some(stats) = result.error else { return Err("the plant stopped before the first sample".into()) };
    if args.json {
        let mut j = stats.json();
        j["feedforward"] = feedforward.name().into();
        j["plant"] = args.model.name().into();
        j["complete"] = result.run.stop.is_none().into();
        println!("{j}");
    } else {
        println!(
            "tracking error th_ref - th (rad): plant {}, feedforward {}, kp {:?} N m/rad, kd {:?} N m s/rad",
            args.model.name(),
            feedforward.name(),
            gains.kp,
            gains.kd
        );
        print!("{}", stats.table("rad"));
    }
    Ok(code)
}

/// Writes the run's samples and reports an early stop (exit 3; the rows
/// computed so far are kept).
fn finish(run: &Run, params: &Params, out: &Path) -> Result<ExitCode, String> {
    let mut rows = Vec::with_capacity(run.samples.len());
    for s in &run.samples {
        let js = JointState { th: s.phase.th, thd: s.phase.thd, thdd: s.thdd };
        // The platform through the runtime's kinematics, independent of the
        // generated forward dynamics that produced the joint state.
        let m = joint_to_mixed(params, &js).map_err(|e| format!("t = {}: no platform state: {e}", s.t))?;
        rows.push((s.t, m, s.tau.iter().map(|&v| crate::io::numbers::cell(v)).collect()));
    }
    // The torques the plant received at each sample, so that the file is a
    // complete log: `delta identify` and `delta compare` read it as it is.
    write_states_with(out, &rows, &["tau1".into(), "tau2".into(), "tau3".into()])?;
    Ok(report_stop(run))
}

/// Reports an early stop, and gives the exit code: 3 after one, else 0.
fn report_stop(run: &Run) -> ExitCode {
    let Some(stop) = &run.stop else { return ExitCode::SUCCESS };
    eprintln!(
        "delta: simulation stopped at t = {} s: {}; {} rows computed before it are kept",
        stop.t,
        stop.reason,
        run.samples.len()
    );
    ExitCode::from(3)
}

/// `th1,th2,th3,thd1,thd2,thd3`, finite.
fn initial_phase(v: &[f64]) -> Result<Phase, String> {
    if v.len() != 6 {
        return Err(format!("--initial takes six values th1,th2,th3,thd1,thd2,thd3, not {}", v.len()));
    }
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(format!("--initial: value {} ({}) is not a finite number", k + 1, v[k]));
    }
    Ok(Phase { th: [v[0], v[1], v[2]], thd: [v[3], v[4], v[5]] })
}

/// The reference of the tracking experiment: a trajectory file with `t` and
/// the columns of `form`, each row turned into a joint state (the joint half
/// of a mixed row; inverse kinematics and the rate maps for a Cartesian one).
fn read_reference(path: &Path, form: InputForm, params: &Params) -> Result<Reference, String> {
    let file = path.display();
    let rows = trajectory_csv::read(path, form)?;
    if rows.len() < 2 {
        return Err(format!("{file}: {} data rows; a simulation needs at least two", rows.len()));
    }
    let (mut times, mut states) = (Vec::new(), Vec::new());
    for (n, r) in rows.iter().enumerate() {
        let row = n + 2; // the header is line 1
        let t = r.t.ok_or(format!("{file}: the reference needs a 't' column"))?;
        if let Some(k) = r.values.iter().position(|v| !v.is_finite()) {
            return Err(format!("{file}: line {row}: value {} is not a finite number", k + 1));
        }
        check_follows(&file, row, t, times.last().copied())?;
        if !t.is_finite() {
            return Err(format!("{file}: line {row}: t is not a finite number"));
        }
        let v = |k: usize| [r.values[k], r.values[k + 1], r.values[k + 2]];
        let js = match form {
            InputForm::Joint => JointState { th: v(0), thd: v(3), thdd: v(6) },
            InputForm::Mixed => JointState { th: v(9), thd: v(12), thdd: v(15) },
            InputForm::Cartesian => {
                let cs = CartesianState { x: v(0), xd: v(3), xdd: v(6) };
                cartesian_to_mixed(params, &cs).map_err(|e| format!("{file}: line {row}: {e}"))?.joint()
            }
        };
        times.push(t);
        states.push(js);
    }
    Ok(Reference { times, states })
}
