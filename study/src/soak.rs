//! The soak: every environment (or the ones named) stepped for a bounded number of steps over
//! ISO classes A–H, speeds 0–40 m/s and random manoeuvres, with random, extreme (±1,
//! alternating), constant-saturated and out-of-range actions; panics, non-finite values and
//! episode ends by reason, per env.
use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

use hisrl_envs::env::{make, Env, Info, SuspensionEnv};
use hisrl_envs::limits::count;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::StudyError;

/// The overrides that widen every env to the soak's conditions.
pub const WIDE: [&str; 5] = [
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
pub struct EnvReport {
    /// Steps taken.
    pub steps: usize,
    /// Episodes started.
    pub episodes: usize,
    /// Steps that panicked.
    pub panics: usize,
    /// Steps with a non-finite observation, reward or info.
    pub non_finite: usize,
    /// Episodes truncated.
    pub truncated: usize,
    /// Terminations by reason.
    pub terminated: BTreeMap<String, usize>,
    /// Steps the env refused.
    pub step_errors: usize,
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

/// `steps` control steps of env `id` under the soak's conditions, from `seed`.
fn soak_env(id: &str, steps: usize, seed: u64) -> Result<EnvReport, StudyError> {
    let set: Vec<String> = WIDE.iter().map(|s| s.to_string()).collect();
    let fresh = || make(id, &set);
    let mut env: SuspensionEnv = fresh()?;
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

/// A soak's result.
#[derive(Debug, Serialize)]
pub struct SoakReport {
    /// Steps per env.
    pub steps_per_env: usize,
    /// The seed.
    pub seed: u64,
    /// The overrides every env ran under.
    pub overrides: [&'static str; 5],
    /// Per env id.
    pub envs: BTreeMap<String, EnvReport>,
    /// Panics plus non-finite steps, over all envs.
    pub failures: usize,
}

/// Soaks each of `ids` for `steps` steps, one thread per env (each owns its env and RNG, drawn
/// from `seed` and the id, so the report does not depend on the thread count or the other ids).
pub fn soak(ids: &[String], steps: usize, seed: u64) -> Result<SoakReport, StudyError> {
    count("--steps", steps, 1_000_000_000, "1 to 10^9")?;
    let wide: Vec<String> = WIDE.iter().map(|s| s.to_string()).collect();
    for id in ids {
        // an unknown id or an env the soak's overrides do not fit is an error up front
        make(id, &wide)?;
    }
    let results: Vec<Result<EnvReport, StudyError>> = std::thread::scope(|s| {
        let handles: Vec<_> = ids
            .iter()
            .map(|id| s.spawn(move || soak_env(id, steps, seed ^ fnv1a(id))))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect()
    });
    let mut envs = BTreeMap::new();
    for (id, r) in ids.iter().zip(results) {
        envs.insert(id.clone(), r?);
    }
    let failures = envs.values().map(|r| r.panics + r.non_finite).sum();
    Ok(SoakReport {
        steps_per_env: steps,
        seed,
        overrides: WIDE,
        envs,
        failures,
    })
}
