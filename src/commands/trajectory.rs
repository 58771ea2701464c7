//! `delta trajectory`: a preset's, a spec's or the excitation's samples
//! (`crate::lab::trajectory`, `crate::lab::excitation`) written as a
//! consistent mixed-form CSV.

use crate::cli::{Preset, TrajectoryArgs};
use crate::lab::samples::{margins, Samples};
use crate::lab::trajectory::{read_spec, sample, Spec};
use delta_runtime::Params;
use std::process::ExitCode;

/// The samples of `spec` at `rate` (else the spec's rate, else 2000 Hz), and the rate.
fn sampled(spec: &Spec, rate: Option<f64>, p: &Params) -> Result<(Samples, f64), String> {
    let rate = rate.or(spec.rate).unwrap_or(2000.0);
    Ok((sample(spec, rate, p)?, rate))
}

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &TrajectoryArgs) -> Result<ExitCode, String> {
    let inputs = [(args.spec.as_deref(), "--spec"), (args.robot.params.as_deref(), "--params")];
    crate::io::outputs::check_not_an_input(&args.out, &inputs)?;
    let params = args.robot.load()?;
    let (rows, rate) = match (args.preset.map(Preset::spec), &args.spec) {
        (Some(None), None) => {
            let rate = args.rate.unwrap_or(2000.0);
            (crate::lab::excitation::sample(rate, &params)?, rate)
        }
        (Some(Some(spec)), None) => sampled(&spec, args.rate, &params)?,
        // Every error of a spec names its file: the reader's (TOML, unknown
        // keys) already do, the planner's (limits, waypoints, reach) get it here.
        (None, Some(path)) => {
            sampled(&read_spec(path)?, args.rate, &params).map_err(|e| format!("{}: {e}", path.display()))?
        }
        _ => return Err("give one of --preset NAME or --spec FILE.toml".into()),
    };
    crate::io::logs::write_states(&args.out, &rows)?;
    let end = rows.last().map_or(0.0, |r| r.0);
    let (pivot, det) = rows
        .iter()
        .map(|(_, m)| margins(&params, m.x, m.th))
        .fold((f64::INFINITY, f64::INFINITY), |a, b| (a.0.min(b.0), a.1.min(b.1)));
    eprintln!(
        "delta: wrote {} samples at {rate} Hz over {end} s to {}; closest to a singular pose: arm {pivot:.3}, platform {det:.3}",
        rows.len(),
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
