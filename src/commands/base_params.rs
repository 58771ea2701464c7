//! `delta base-params`: the base parameters of a model
//! (`crate::lab::base_params`) as formulas and values.

use crate::cli::BaseParamsArgs;
use crate::lab::base_params::{free_columns, BaseParams};
use delta_runtime::regressor::{standard_values, COLUMNS, STANDARD};
use serde_json::{json, Value};
use std::process::ExitCode;

/// `delta base-params`.
pub fn run(args: &BaseParamsArgs) -> Result<ExitCode, String> {
    let params = args.robot.load()?;
    let model = crate::lab::simulation::generated(args.model.model(), &params)?;
    let base = BaseParams::derive(model.as_ref(), &params, &free_columns(args.friction))?;
    let theta = base.values(&standard_values(&params));
    if args.json {
        let rows: Vec<Value> = (0..base.len())
            .map(|j| json!({"formula": base.formula(j), "value": theta[j], "k": base.k[j].to_vec()}))
            .collect();
        let names = |v: &[usize]| v.iter().map(|&c| STANDARD[c].name).collect::<Vec<_>>();
        let out = json!({
            "model": args.model.name(),
            "standard": STANDARD.iter().map(|s| s.name).collect::<Vec<_>>(),
            "base": rows,
            "absent": names(&base.absent),
            "fixed": names(&base.fixed),
        });
        println!("{}", serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?);
        return Ok(ExitCode::SUCCESS);
    }
    println!("{} base parameters of {} (of {} standard parameters):", base.len(), args.model.model(), COLUMNS);
    for (j, value) in theta.iter().enumerate() {
        println!("  theta{:<3} = {:<44} = {value:.6e}", j + 1, base.formula(j));
    }
    if !base.absent.is_empty() {
        let names: Vec<&str> = base.absent.iter().map(|&c| STANDARD[c].name).collect();
        println!("not in the model: {}", names.join(", "));
    }
    if !base.fixed.is_empty() {
        let names: Vec<&str> = base.fixed.iter().map(|&c| STANDARD[c].name).collect();
        println!("fixed (not identified): {}", names.join(", "));
    }
    Ok(ExitCode::SUCCESS)
}
