//! `hisrl envs`: the registered environment ids, or one described: spaces, observation layout
//! in quaternion groups, action meaning, reward terms.
use clap::Args;
use hisrl::envs::env::{env_config, env_ids, ActionMode, CarKind, Env, SuspensionEnv};

use super::output::to_json;
use super::CliError;

/// Arguments of `hisrl envs`.
#[derive(Debug, Args)]
pub struct EnvsArgs {
    /// Describe one environment instead of listing them.
    #[arg(long)]
    describe: Option<String>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

/// Runs `hisrl envs`.
pub fn run(args: EnvsArgs) -> Result<(), CliError> {
    let Some(id) = args.describe else {
        let list = env_ids()
            .iter()
            .map(|id| {
                let cfg = env_config(id, &[])?;
                Ok(serde_json::json!({ "id": id, "description": cfg.description }))
            })
            .collect::<Result<Vec<_>, CliError>>()?;
        if args.json {
            println!("{}", to_json(&serde_json::json!({ "envs": list }), "envs")?);
        } else {
            let width = list
                .iter()
                .map(|e| e["id"].as_str().map_or(0, str::len))
                .max()
                .unwrap_or(0);
            for e in &list {
                println!(
                    "{:<width$} {}",
                    e["id"].as_str().unwrap_or(""),
                    e["description"].as_str().unwrap_or("")
                );
            }
        }
        return Ok(());
    };
    let cfg = env_config(&id, &[])?;
    let env = SuspensionEnv::new(cfg.clone())?;
    let names = env.observation_names().to_vec();
    let actions: Vec<String> = match cfg.action.mode {
        ActionMode::Active => {
            let corners: &[&str] = match env.corners() {
                4 => &["front left", "front right", "rear left", "rear right"],
                _ => &["left", "right"],
            };
            corners
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    let up = if i == 0 {
                        " (+ pushes the body up)"
                    } else {
                        ""
                    };
                    format!("{c} strut force / {} N{up}", cfg.action.max_force)
                })
                .collect()
        }
        ActionMode::SemiActive => (0..env.action_space().dim())
            .map(|i| format!("valve {i} opening: -1 = minimum, +1 = fully open"))
            .collect(),
    };
    let w = &cfg.reward;
    // the full car's pitch joins the roll under w_roll, with ISO 2631-1's k_ry
    let pitch = if env.plant().kind() == CarKind::FullCar {
        format!(" + {} ({} pitch_acc_w)^2", w.w_roll, hisrl::envs::env::K_RY)
    } else {
        String::new()
    };
    let reward = format!(
        "r = -{} * ({} a_w^2 + {} ({} roll_acc_w)^2{pitch} + {} sum s_i^2 + {} sum (F_dyn/F_t0)^2 + {} sum (u/F_max)^2 + {} theta^2 + {} sum ((u_t - u_t-1)/F_max)^2){}",
        w.scale,
        w.w_acc,
        w.w_roll,
        w.k_rx,
        w.w_travel,
        w.w_tyre,
        w.w_force,
        w.w_roll_angle,
        w.w_rate,
        if w.charge_remaining {
            "; an early end charges, for every step left, its step's cost or w_travel * travel_limit^2, whichever is larger"
        } else {
            ""
        }
    );
    if args.json {
        let report = serde_json::json!({
            "id": id,
            "description": cfg.description,
            "observation_space": env.observation_space(),
            "action_space": env.action_space(),
            "observation": names,
            "quaternion_groups": names.chunks(4).collect::<Vec<_>>(),
            "action": actions,
            "reward": reward,
            "config": cfg,
        });
        println!("{}", to_json(&report, "env description")?);
        return Ok(());
    }
    println!("{id}: {}", cfg.description);
    println!(
        "suspension {} | physics {:?} | {} s episodes at {} s control steps",
        cfg.suspension, cfg.physics, cfg.episode.seconds, cfg.episode.control_dt
    );
    println!(
        "road {:?}: classes {:?}, speed {:?} m/s, coherence {:?}",
        cfg.road.kind, cfg.road.classes, cfg.road.speed, cfg.road.coherence
    );
    println!(
        "observation space: {} entries in [{}, {}], {} quaternion groups:",
        names.len(),
        env.observation_space().low[0],
        env.observation_space().high[0],
        names.len() / 4
    );
    for (g, group) in names.chunks(4).enumerate() {
        println!("  q{g}: {}", group.join(" | "));
    }
    println!("action space: [-1, 1]^{}", actions.len());
    for (i, a) in actions.iter().enumerate() {
        println!("  a{i}: {a}");
    }
    println!("reward: {reward}");
    let obs = names.len();
    let widths = [obs, 64, 64, 4];
    let qnn: usize = widths.windows(2).map(|w| w[0] * w[1] / 4 + w[1]).sum();
    let real: usize = widths.windows(2).map(|w| w[0] * w[1] + w[1]).sum();
    println!(
        "default QNN policy {obs} -> 64 -> 64 -> 4: {qnn} parameters (a real MLP of the same widths: {real}, {:.1}x more)",
        real as f64 / qnn as f64
    );
    println!("episode end: terminated when a travel exceeds {} m or on numerical failure; truncated at {} s", cfg.episode.travel_limit, cfg.episode.seconds);
    Ok(())
}
