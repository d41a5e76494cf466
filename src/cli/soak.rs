//! `hisrl soak`: every environment (or the ones named) stepped for a bounded number of steps
//! over ISO classes A–H, speeds 0–40 m/s and random manoeuvres, with random, extreme
//! (±1, alternating), constant-saturated and out-of-range actions. It counts panics, non-finite
//! values and episode ends by reason; any panic or non-finite value is exit code 1.
use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

use clap::Args;
use hisrl::envs::env::{env_ids, make, Env, HalfCarEnv, Info};
use hisrl::envs::limits::count;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::output::to_json;
use super::CliError;

/// Arguments of `hisrl soak`.
#[derive(Debug, Args)]
pub struct SoakArgs {
    /// Control steps per environment (1 to 10^9).
    #[arg(long, default_value_t = 100_000)]
    steps: usize,
    /// Environment id (repeatable; default: every registered id).
    #[arg(long)]
    env: Vec<String>,
    /// Seed of the episodes and actions.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print the report as one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

/// The overrides that widen every env to the soak's conditions.
const WIDE: [&str; 5] = [
    "road.classes=['A','B','C','D','E','F','G','H']",
    "road.speed=[0.0, 40.0]",
    "road.manoeuvre_probability=0.5",
    "road.manoeuvre_g=[0.1, 1.0]",
    "episode.seconds=5.0",
];

/// How an episode's actions are chosen (cycled over episodes).
#[derive(Clone, Copy, Debug, PartialEq)]
enum ActionPattern {
    /// Uniform in [−1, 1].
    Random,
    /// +1 and −1 on alternate steps, on every actuator: the harshest chatter.
    Alternating,
    /// +1 on the left, −1 on the right, held: a saturated roll moment.
    Saturated,
    /// Uniform in [−5, 5]: out of range, clipped by the env.
    OutOfRange,
}

const PATTERNS: [ActionPattern; 4] = [
    ActionPattern::Random,
    ActionPattern::Alternating,
    ActionPattern::Saturated,
    ActionPattern::OutOfRange,
];

/// What one environment's soak saw.
#[derive(Debug, Default, Serialize)]
struct EnvReport {
    steps: usize,
    episodes: usize,
    panics: usize,
    non_finite: usize,
    truncated: usize,
    /// Terminations by reason.
    terminated: BTreeMap<String, usize>,
    step_errors: usize,
}

/// Whether an observation, reward and info hold only finite numbers.
fn all_finite(obs: &[f32], reward: f64, info: &Info) -> bool {
    obs.iter().all(|v| v.is_finite())
        && reward.is_finite()
        && [info.acc_w, info.roll_acc_w]
            .iter()
            .chain(&info.travel)
            .chain(&info.tyre_load)
            .chain(&info.corner_pressure)
            .chain(&info.force)
            .all(|v| v.is_finite())
}

fn soak_env(id: &str, steps: usize, seed: u64) -> Result<EnvReport, CliError> {
    let set: Vec<String> = WIDE.iter().map(|s| s.to_string()).collect();
    let fresh = || make(id, &set);
    let mut env: HalfCarEnv = fresh()?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut report = EnvReport::default();
    let mut obs = vec![0.0f32; env.observation_space().dim()];
    let mut action = vec![0.0f32; env.action_space().dim()];
    let mut episode_step = 0usize;
    let mut pattern = PATTERNS[0];
    let mut need_reset = true;
    while report.steps < steps {
        if need_reset {
            env.reset_into(Some(rng.random()), &mut obs);
            pattern = PATTERNS[report.episodes % PATTERNS.len()];
            report.episodes += 1;
            episode_step = 0;
        }
        for (i, a) in action.iter_mut().enumerate() {
            *a = match pattern {
                ActionPattern::Random => rng.random_range(-1.0..=1.0),
                ActionPattern::Alternating => {
                    if episode_step.is_multiple_of(2) {
                        1.0
                    } else {
                        -1.0
                    }
                }
                ActionPattern::Saturated => {
                    if i % 2 == 0 {
                        1.0
                    } else {
                        -1.0
                    }
                }
                ActionPattern::OutOfRange => rng.random_range(-5.0..=5.0),
            };
        }
        let outcome = catch_unwind(AssertUnwindSafe(|| env.step_into(&action, &mut obs)));
        report.steps += 1;
        episode_step += 1;
        match outcome {
            Err(_) => {
                report.panics += 1;
                env = fresh()?;
                need_reset = true;
            }
            Ok(Err(_)) => {
                report.step_errors += 1;
                need_reset = true;
            }
            Ok(Ok(t)) => {
                if !all_finite(&obs, t.reward, &t.info) {
                    report.non_finite += 1;
                }
                if t.terminated {
                    let reason = t.info.reason.unwrap_or("unstated");
                    *report.terminated.entry(reason.to_string()).or_default() += 1;
                }
                report.truncated += usize::from(t.truncated);
                need_reset = t.terminated || t.truncated;
            }
        }
    }
    Ok(report)
}

/// FNV-1a of an env id: its stream of the soak, whichever envs run beside it.
fn fnv1a(id: &str) -> u64 {
    id.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Runs `hisrl soak`.
pub fn run(args: SoakArgs) -> Result<(), CliError> {
    count("--steps", args.steps, 1_000_000_000, "1 to 10^9")?;
    let ids: Vec<String> = if args.env.is_empty() {
        env_ids().iter().map(|s| s.to_string()).collect()
    } else {
        args.env.clone()
    };
    for id in &ids {
        // an unknown id or an env the soak's overrides do not fit is an error up front
        make(id, &WIDE.iter().map(|s| s.to_string()).collect::<Vec<_>>())?;
    }
    eprintln!(
        "soaking {} env(s), {} steps each (classes A–H, 0–40 m/s, manoeuvres, random/extreme actions)…",
        ids.len(),
        args.steps
    );
    let start = std::time::Instant::now();
    // one thread per environment: each owns its env and RNG, so the report does not depend on
    // the thread count
    let results: Vec<Result<EnvReport, CliError>> = std::thread::scope(|s| {
        let handles: Vec<_> = ids
            .iter()
            .map(|id| {
                let seed = args.seed ^ fnv1a(id);
                s.spawn(move || soak_env(id, args.steps, seed))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect()
    });
    let mut reports = BTreeMap::new();
    for (id, r) in ids.iter().zip(results) {
        reports.insert(id.clone(), r?);
    }
    let seconds = start.elapsed().as_secs_f64();
    let failures: usize = reports.values().map(|r| r.panics + r.non_finite).sum();
    if args.json {
        let value = serde_json::json!({
            "steps_per_env": args.steps,
            "seed": args.seed,
            "seconds": seconds,
            "overrides": WIDE,
            "envs": reports,
            "failures": failures,
        });
        println!("{}", to_json(&value, "soak report")?);
    } else {
        println!(
            "{:24} {:>10} {:>8} {:>7} {:>10} {:>10}  terminations by reason",
            "env", "steps", "episodes", "panics", "non-finite", "truncated"
        );
        for (id, r) in &reports {
            let reasons: Vec<String> = r
                .terminated
                .iter()
                .map(|(k, v)| format!("{k}: {v}"))
                .collect();
            println!(
                "{id:24} {:>10} {:>8} {:>7} {:>10} {:>10}  {}",
                r.steps,
                r.episodes,
                r.panics,
                r.non_finite,
                r.truncated,
                if reasons.is_empty() {
                    "none".to_string()
                } else {
                    reasons.join(", ")
                }
            );
        }
        println!("{seconds:.1} s; {failures} panics or non-finite values");
    }
    if failures > 0 {
        return Err(CliError::SoakFailed { failures });
    }
    Ok(())
}
