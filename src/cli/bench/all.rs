//! `hisrl bench --env all`: the one-env figures of every registered env, then the full cars'
//! simulators, as a table or one JSON object.
use hisrl::envs::env::{env_ids, make};
use hisrl::envs::presets;

use super::stepping::{full_car, linear_figure, single};
use crate::cli::output::to_json;
use crate::cli::CliError;

/// `hisrl bench --env all`: the one-env figures of every registered env, then the full cars.
pub(super) fn every_env(seconds: f64, json: bool) -> Result<(), CliError> {
    let mut rows = Vec::new();
    for id in env_ids() {
        eprintln!("  {id}…");
        let mut env = make(id, &[])?;
        let integrator = env.plant().integrator();
        let nonlinear = single(&mut env, seconds);
        let linear = linear_figure(&env, seconds)?;
        rows.push(serde_json::json!({
            "env": id,
            "env_nonlinear_steps_per_s": nonlinear.steps_per_s,
            "env_nonlinear_integrator": integrator,
            "env_nonlinear_substeps_per_step": nonlinear.substeps,
            "env_nonlinear_rejected_per_step": nonlinear.rejected,
            "env_linear_steps_per_s": linear,
        }));
    }
    let mut cars = Vec::new();
    for name in presets::full_car_names() {
        eprintln!("  {name}…");
        let (fig, integrator) = full_car(name, seconds)?;
        cars.push(serde_json::json!({
            "full_car": name,
            "nonlinear_steps_per_s": fig.steps_per_s,
            "nonlinear_integrator": integrator,
            "nonlinear_substeps_per_step": fig.substeps,
            "nonlinear_rejected_per_step": fig.rejected,
        }));
    }
    if json {
        println!(
            "{}",
            to_json(
                &serde_json::json!({ "envs": rows, "full_cars": cars }),
                "bench"
            )?
        );
        return Ok(());
    }
    println!(
        "one env, one thread, on this machine (sub-steps: accepted + rejected per control step):"
    );
    println!(
        "  {:<24} {:>12} {:>13} {:>16} {:>12}",
        "env", "nonlinear/s", "integrator", "sub-steps", "linear/s"
    );
    for r in &rows {
        let f = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
        println!(
            "  {:<24} {:>12.0} {:>13} {:>9.1} + {:<4.1} {:>12.0}",
            r["env"].as_str().unwrap_or(""),
            f("env_nonlinear_steps_per_s"),
            r["env_nonlinear_integrator"].as_str().unwrap_or(""),
            f("env_nonlinear_substeps_per_step"),
            f("env_nonlinear_rejected_per_step"),
            f("env_linear_steps_per_s"),
        );
    }
    println!(
        "full cars, simulator alone (no env yet), one thread, class-C road at 15 m/s, 5 ms steps:"
    );
    println!(
        "  {:<24} {:>12} {:>13} {:>16}",
        "full car", "nonlinear/s", "integrator", "sub-steps"
    );
    for r in &cars {
        let f = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
        println!(
            "  {:<24} {:>12.0} {:>13} {:>9.1} + {:<4.1}",
            r["full_car"].as_str().unwrap_or(""),
            f("nonlinear_steps_per_s"),
            r["nonlinear_integrator"].as_str().unwrap_or(""),
            f("nonlinear_substeps_per_step"),
            f("nonlinear_rejected_per_step"),
        );
    }
    Ok(())
}
