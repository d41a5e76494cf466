//! `hisrl bench`: throughput on this machine — one env (`--env`) in nonlinear and
//! linear physics, single thread; a `VecEnv` of 8 on 1 and on all threads; the frozen QNN
//! policy (16 → 64 → 64 → 4) per action against burn's batch-1 forward of the same network;
//! the full PPO loop (rollouts + updates) of the default training config.
//! `--env all` gives the one-env figures (with the integrator's sub-steps per control step) of
//! every registered env, and the full cars' simulator (one thread, a class-C road at 15 m/s,
//! 5 ms steps, no env yet). Wall-clock figures: for the benchmark report, never for tests.
use std::time::Instant;

use burn::tensor::{Device, Tensor, TensorData};
use clap::Args;
use hisrl::envs::controller::{Controller, PlantView};
use hisrl::envs::env::{env_ids, make, Env, HalfCarEnv, VecEnv};
use hisrl::envs::limits::{count, positive_at_most, MAX_THREADS};
use hisrl::envs::physics::full_car::{FullCarModel, FullCarSimulator, FullInputs};
use hisrl::envs::policy::QnnPolicy;
use hisrl::envs::presets;
use hisrl::envs::roads::{Iso8608Config, Iso8608Road};
use hisrl::envs::ConfigError;
use hisrl::train::config::TrainConfig;
use hisrl::train::ppo::{PpoTrainer, RunPaths};
use hisrl::train::quaternion::QuaternionMlpConfig;

use super::output::to_json;
use super::CliError;

/// Arguments of `hisrl bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Environment id (the PPO figure runs the default training recipe on it), or `all` for
    /// the one-env figures of every registered env.
    #[arg(long, default_value = "HisClassic-Active-v0")]
    env: String,
    /// Seconds of stepping per figure.
    #[arg(long, default_value_t = 2.0)]
    seconds: f64,
    /// Threads of the vector figure (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Print one flat JSON object of figures on stdout.
    #[arg(long)]
    json: bool,
}

/// One env's stepping figure: throughput and the integrator work behind it.
#[derive(Clone, Copy, Debug)]
struct Stepping {
    /// Control steps per second [1/s].
    steps_per_s: f64,
    /// Accepted integrator sub-steps per control step [–] (0 in linear physics).
    substeps: f64,
    /// Rejected (retried) sub-steps per control step [–].
    rejected: f64,
}

/// Steps `env` with a fixed action pattern for about `seconds`.
fn single(env: &mut HalfCarEnv, seconds: f64) -> Stepping {
    let n = env.action_space().dim();
    let mut obs = vec![0.0; env.observation_space().dim()];
    env.reset_into(Some(0), &mut obs);
    let action: Vec<f32> = (0..n).map(|i| 0.1 * (i as f32 + 1.0)).collect();
    let start = Instant::now();
    let (mut steps, mut substeps, mut rejected) = (0u64, 0u64, 0u64);
    while start.elapsed().as_secs_f64() < seconds {
        for _ in 0..200 {
            match env.step_into(&action, &mut obs) {
                Ok(t) => {
                    let (a, r) = env.plant().last_substeps();
                    substeps += a as u64;
                    rejected += r as u64;
                    if t.terminated || t.truncated {
                        env.reset_into(None, &mut obs);
                    }
                }
                Err(_) => {
                    env.reset_into(None, &mut obs);
                }
            }
        }
        steps += 200;
    }
    let elapsed = start.elapsed().as_secs_f64();
    Stepping {
        steps_per_s: steps as f64 / elapsed,
        substeps: substeps as f64 / steps as f64,
        rejected: rejected as f64 / steps as f64,
    }
}

/// Steps per second of `env`'s id under linear physics, for about `seconds` (`None`: a full
/// car, which has no linear mode).
fn linear_figure(env: &HalfCarEnv, seconds: f64) -> Result<Option<f64>, CliError> {
    if env.simulator().is_none() {
        return Ok(None);
    }
    let id = &env.config().id;
    let mut linear = make(id, &["physics=\"linear\"".into()])?;
    Ok(Some(single(&mut linear, seconds).steps_per_s))
}

/// Steps the full car `name` on a class-C road (seed 0) at 15 m/s in 5 ms control steps, with
/// strut forces in the same fixed pattern as the env figures, for about `seconds`.
fn full_car(name: &str, seconds: f64) -> Result<(Stepping, &'static str), CliError> {
    let model = FullCarModel::new(&presets::full_car(name)?)?;
    let mut sim = FullCarSimulator::new(model, 0.005)?;
    let integrator = sim.integrator();
    let mut road = Iso8608Road::new(Iso8608Config::default())?;
    let inputs = FullInputs {
        force: [100.0, 200.0, 300.0, 400.0],
        ..FullInputs::default()
    };
    let start = Instant::now();
    let (mut steps, mut substeps, mut rejected) = (0u64, 0u64, 0u64);
    while start.elapsed().as_secs_f64() < seconds {
        for _ in 0..200 {
            sim.step(&inputs, &mut road, 15.0)?;
            let (a, r) = sim.last_substeps();
            substeps += a as u64;
            rejected += r as u64;
        }
        steps += 200;
    }
    let elapsed = start.elapsed().as_secs_f64();
    Ok((
        Stepping {
            steps_per_s: steps as f64 / elapsed,
            substeps: substeps as f64 / steps as f64,
            rejected: rejected as f64 / steps as f64,
        },
        integrator,
    ))
}

/// `hisrl bench --env all`: the one-env figures of every registered env, then the full cars.
fn every_env(seconds: f64, json: bool) -> Result<(), CliError> {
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

fn vector(id: &str, threads: usize, seconds: f64) -> Result<f64, CliError> {
    let envs = (0..8)
        .map(|_| make(id, &[]))
        .collect::<Result<Vec<_>, _>>()?;
    let mut v = VecEnv::new(envs, threads)?;
    v.reset(0);
    // the same action pattern as the single-env figure
    let actions: Vec<f32> = (0..v.len() * v.act_dim())
        .map(|i| 0.1 * ((i % v.act_dim()) as f32 + 1.0))
        .collect();
    let start = Instant::now();
    let mut steps = 0u64;
    while start.elapsed().as_secs_f64() < seconds {
        for _ in 0..50 {
            v.step(&actions).map_err(|(_, e)| {
                CliError::Config(ConfigError::Override {
                    entry: "bench".into(),
                    reason: e.to_string(),
                })
            })?;
        }
        steps += 50 * v.len() as u64;
    }
    Ok(steps as f64 / start.elapsed().as_secs_f64())
}

/// Nanoseconds per action of the frozen policy and of burn's batch-1 forward (16 → 64 → 64 → 4).
fn policy_figures(seconds: f64) -> (f64, f64) {
    let cpu = Device::flex();
    let mlp = QuaternionMlpConfig::new(16, vec![64, 64], 4).init(&cpu);
    let mut frozen = QnnPolicy::from_file(mlp.to_policy_file("bench", "0", 4), "bench");
    let obs: Vec<f32> = (0..16).map(|i| (i as f32 * 0.37).sin()).collect();
    let mut action = [0.0f32; 4];
    let plant = PlantView {
        state: &[],
        road: hisrl::envs::corners::PerCorner::default(),
    };
    let time = |f: &mut dyn FnMut()| {
        let start = Instant::now();
        let mut n = 0u64;
        while start.elapsed().as_secs_f64() < seconds {
            for _ in 0..100 {
                f();
            }
            n += 100;
        }
        start.elapsed().as_secs_f64() * 1e9 / n as f64
    };
    let frozen_ns = time(&mut || frozen.act(std::hint::black_box(&obs), &plant, &mut action));
    let burn_ns = time(&mut || {
        let x = Tensor::<2>::from_data(TensorData::new(obs.clone(), [1, 16]), &cpu);
        std::hint::black_box(mlp.forward(x).into_data());
    });
    (frozen_ns, burn_ns)
}

/// The overrides that put the default training recipe on env `id`: an env without a
/// left–right mirror of its actions (semi-active valves) trains without the mirror-symmetric
/// actor.
fn recipe_on(env: &HalfCarEnv) -> Vec<String> {
    let mut set = vec![format!("env.id={}", env.config().id)];
    if env.simulator().is_none() {
        // the default recipe's plant randomisation and noise are the half car's
        set.push("env.set=[]".into());
    }
    if env.mirror().is_err() {
        set.push("network.mirror=false".into());
    }
    set
}

/// Environment steps per second of the default training config's full PPO loop (rollouts,
/// values, GAE, updates) with overrides `set`, over about `seconds` of updates; logs and
/// checkpoints go to a temporary directory.
fn ppo_figure(set: &[String], seconds: f64) -> Result<f64, CliError> {
    let cfg = TrainConfig::load(None, set)?;
    let dir = std::env::temp_dir().join(format!("hisrl-bench-ppo-{}", std::process::id()));
    let paths = RunPaths {
        log_dir: dir.join("runs"),
        checkpoint_dir: dir.join("checkpoints"),
    };
    let mut trainer = PpoTrainer::new(cfg.clone(), paths, None)?;
    // one warm-up update, then as many as fit the time at the 20 000 steps/s goal
    trainer.run(Some(1))?;
    let batch = cfg.ppo().map_or(1, |p| p.batch_size(cfg.env.num_envs)) as f64;
    let updates = ((seconds * 20_000.0 / batch).ceil() as u64).max(2);
    let start = Instant::now();
    trainer.run(Some(1 + updates))?;
    let sps = updates as f64 * batch / start.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    Ok(sps)
}

/// Runs `hisrl bench`.
pub fn run(args: BenchArgs) -> Result<(), CliError> {
    positive_at_most("--seconds", args.seconds, 600.0, "(0, 600] s")?;
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    count("--threads", threads, MAX_THREADS, "1 to 256")?;
    eprintln!("benchmarking {} ({} s per figure)…", args.env, args.seconds);
    if args.env == "all" {
        return every_env(args.seconds, args.json);
    }
    let mut env = make(&args.env, &[])?;
    let integrator = env.plant().integrator();
    let nonlinear = single(&mut env, args.seconds);
    let linear = linear_figure(&env, args.seconds)?;
    let vec1 = vector(&args.env, 1, args.seconds)?;
    let vecn = vector(&args.env, threads, args.seconds)?;
    let (policy_ns, burn_ns) = policy_figures(args.seconds.min(1.0));
    let recipe = recipe_on(&env);
    let ppo = ppo_figure(&recipe, args.seconds)?;
    let report = serde_json::json!({
        "env": args.env,
        "env_nonlinear_steps_per_s": nonlinear.steps_per_s,
        "env_nonlinear_integrator": integrator,
        "env_nonlinear_substeps_per_step": nonlinear.substeps,
        "env_nonlinear_rejected_per_step": nonlinear.rejected,
        "env_linear_steps_per_s": linear,
        "vec_env_steps_per_s": vecn,
        "vec_env_threads": threads,
        "vec_env_1_thread_steps_per_s": vec1,
        "vec_env_speedup": vecn / vec1,
        "policy_ns_per_action": policy_ns,
        "burn_forward_ns_per_action": burn_ns,
        "ppo_env_steps_per_s": ppo,
        "ppo_env": args.env,
        "ppo_overrides": recipe,
    });
    if args.json {
        println!("{}", to_json(&report, "bench")?);
    } else {
        println!("{} on this machine:", args.env);
        println!(
            "  one env, nonlinear physics     {:>12.0} steps/s ({integrator}, {:.1} sub-steps + {:.1} rejected per step)",
            nonlinear.steps_per_s, nonlinear.substeps, nonlinear.rejected
        );
        match linear {
            Some(linear) => println!("  one env, linear physics        {linear:>12.0} steps/s"),
            None => {
                println!("  one env, linear physics                   – (the full car has none)")
            }
        }
        println!("  VecEnv of 8, 1 thread          {vec1:>12.0} steps/s");
        println!(
            "  VecEnv of 8, {threads} threads        {vecn:>12.0} steps/s ({:.2}×)",
            vecn / vec1
        );
        println!("  frozen QNN 16-64-64-4          {policy_ns:>12.0} ns/action");
        println!(
            "  burn batch-1 forward, same net {burn_ns:>12.0} ns/action ({:.0}× slower)",
            burn_ns / policy_ns
        );
        println!(
            "  PPO, default config, end to end {ppo:>11.0} env steps/s ({})",
            recipe.join(" ")
        );
    }
    Ok(())
}
