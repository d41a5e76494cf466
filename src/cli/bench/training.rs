//! The learning figures: the frozen QNN policy per action against burn's batch-1 forward, and
//! the default training config's full PPO loop.
use std::time::Instant;

use burn::tensor::{Device, Tensor, TensorData};
use hisrl::envs::controller::{Controller, PlantView};
use hisrl::envs::env::{CarKind, SuspensionEnv};
use hisrl::envs::policy::QnnPolicy;
use hisrl::train::config::TrainConfig;
use hisrl::train::ppo::{PhaseTimes, PpoTrainer, RunPaths};
use hisrl::train::quaternion::QuaternionMlpConfig;

use crate::cli::CliError;

/// Nanoseconds per action of the frozen policy and of burn's batch-1 forward (16 → 64 → 64 → 4).
pub(super) fn policy_figures(seconds: f64) -> (f64, f64) {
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
pub(super) fn recipe_on(env: &SuspensionEnv) -> Vec<String> {
    let mut set = vec![format!("env.id={}", env.config().id)];
    if env.plant().kind() == CarKind::FullCar {
        // the default recipe's plant randomisation and noise are the half car's
        set.push("env.set=[]".into());
    }
    if env.mirror().is_err() {
        set.push("network.mirror=false".into());
    }
    set
}

/// The default training config's full PPO loop (rollouts, values, GAE, updates) with
/// overrides `set`, over about `seconds` of updates: its environment steps per second, and
/// where the time went per phase [s] over those updates; logs and checkpoints go to a
/// temporary directory.
pub(super) fn ppo_figure(set: &[String], seconds: f64) -> Result<PpoFigure, CliError> {
    let cfg = TrainConfig::load(None, set)?;
    let dir = std::env::temp_dir().join(format!("hisrl-bench-ppo-{}", std::process::id()));
    let paths = RunPaths {
        log_dir: dir.join("runs"),
        checkpoint_dir: dir.join("checkpoints"),
    };
    let mut trainer = PpoTrainer::new(cfg.clone(), paths, None)?;
    // one warm-up update, then as many as fit the time at the 20 000 steps/s goal
    trainer.run(Some(1))?;
    let warm = trainer.phase_times();
    let batch = cfg.ppo().map_or(1, |p| p.batch_size(cfg.env.num_envs)) as f64;
    let updates = ((seconds * 20_000.0 / batch).ceil() as u64).max(2);
    let start = Instant::now();
    trainer.run(Some(1 + updates))?;
    let wall = start.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    Ok(PpoFigure {
        steps_per_s: updates as f64 * batch / wall,
        steps: updates as f64 * batch,
        wall,
        times: trainer.phase_times().since(&warm),
    })
}

/// The PPO loop's figures.
pub(super) struct PpoFigure {
    /// Environment steps per second, end to end.
    pub steps_per_s: f64,
    /// Environment steps timed.
    pub steps: f64,
    /// Their wall time [s].
    pub wall: f64,
    /// Its phases' seconds over those steps.
    pub times: PhaseTimes,
}

impl PpoFigure {
    /// Each phase's microseconds per environment step, in loop order, and the rest of the
    /// wall time (the loop's own bookkeeping) last.
    pub(super) fn per_step_us(&self) -> Vec<(&'static str, f64)> {
        let us = |s: f64| s * 1e6 / self.steps;
        let mut rows: Vec<_> = self
            .times
            .named()
            .into_iter()
            .map(|(name, s)| (name, us(s)))
            .collect();
        rows.push(("other", us(self.wall - self.times.total())));
        rows
    }
}
