//! `hisrl bench`: throughput on this machine — one env (`--env`) in nonlinear and
//! linear physics, single thread; a `VecEnv` of 8 on 1 and on all threads; the frozen QNN
//! policy (16 → 64 → 64 → 4) per action against burn's batch-1 forward of the same network;
//! one env with the default training recipe's overrides, and the recipe's full PPO loop
//! (rollouts + updates) on it, with where its time goes per environment step (env stepping,
//! rollout inference, values, GAE, minibatch gathering, the loss's forward and backward,
//! the optimiser, logging, evaluation, checkpoints).
//! `--env all` gives the one-env figures (with the integrator's sub-steps per control step) of
//! every registered env, and the full cars' simulator (one thread, a class-C road at 15 m/s,
//! 5 ms steps, no env yet). Wall-clock figures: for the benchmark report, never for tests.
use clap::Args;
use hisrl::envs::env::make;
use hisrl::envs::limits::{count, positive_at_most, MAX_THREADS};
use hisrl::train::config::TrainConfig;

use super::output::to_json;
use super::CliError;
use stepping::{linear_figure, single, vector};
use training::{policy_figures, ppo_figure, recipe_on};

mod all;
mod stepping;
mod training;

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

/// Runs `hisrl bench`.
pub fn run(args: BenchArgs) -> Result<(), CliError> {
    positive_at_most("--seconds", args.seconds, 600.0, "(0, 600] s")?;
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    count("--threads", threads, MAX_THREADS, "1 to 256")?;
    eprintln!("benchmarking {} ({} s per figure)…", args.env, args.seconds);
    if args.env == "all" {
        return all::every_env(args.seconds, args.json);
    }
    let mut env = make(&args.env, &[])?;
    let integrator = env.plant().integrator();
    let nonlinear = single(&mut env, args.seconds);
    let linear = linear_figure(&env, args.seconds)?;
    let vec1 = vector(&args.env, 1, args.seconds)?;
    let vecn = vector(&args.env, threads, args.seconds)?;
    let (policy_ns, burn_ns) = policy_figures(args.seconds.min(1.0));
    let recipe = recipe_on(&env);
    // one env as the recipe runs it: its overrides (randomisation, manoeuvres, noise)
    let recipe_set = TrainConfig::load(None, &recipe)?.env.set;
    let mut recipe_env = make(&args.env, &recipe_set)?;
    let as_trained = single(&mut recipe_env, args.seconds);
    let ppo = ppo_figure(&recipe, args.seconds)?;
    let profile = ppo.per_step_us();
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
        "env_recipe_steps_per_s": as_trained.steps_per_s,
        "env_recipe_overrides": recipe_set,
        "ppo_env_steps_per_s": ppo.steps_per_s,
        "ppo_vs_one_env": ppo.steps_per_s / as_trained.steps_per_s,
        "ppo_env": args.env,
        "ppo_overrides": recipe,
        "ppo_us_per_step": profile
            .iter()
            .map(|(name, us)| (name.to_string(), serde_json::json!(us)))
            .collect::<serde_json::Map<_, _>>(),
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
            "  one env, the recipe's overrides {:>11.0} steps/s",
            as_trained.steps_per_s
        );
        println!(
            "  PPO, default config, end to end {:>11.0} env steps/s ({:.2}× one env with the recipe's overrides; {})",
            ppo.steps_per_s,
            ppo.steps_per_s / as_trained.steps_per_s,
            recipe.join(" ")
        );
        println!(
            "  where PPO's time goes, per env step ({:.0} steps in {:.1} s):",
            ppo.steps, ppo.wall
        );
        let total: f64 = profile.iter().map(|(_, us)| us).sum();
        for (name, us) in &profile {
            println!("    {name:<20} {us:>8.2} µs  {:>5.1} %", 100.0 * us / total);
        }
    }
    Ok(())
}
