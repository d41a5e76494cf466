//! The emulator's accuracy on held-out episodes: its error against persistence ("no change")
//! over a range of horizons, the members' spread, the horizon H it supports, and their log.
use burn::tensor::Device;
use serde::{Deserialize, Serialize};

use super::EmulatorTrainer;
use crate::config::EnsembleCost;
use crate::emulator::model::{emulator_rollout_at, Windows};
use crate::logging::ScalarLog;
use crate::quaternion::QuaternionMlp;
use crate::TrainError;

/// The ensemble's held-out error after a number of steps (normalised observation units, mean
/// squared over the predicted entries).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HorizonError {
    /// Steps rolled, driven by the recorded actions.
    pub steps: usize,
    /// The ensemble mean's error.
    pub mse: f64,
    /// The members' own errors, averaged (each rolled alone; what the controller's cost sees
    /// with `ensemble_cost = "sample"`; equal to `mse` for one member).
    #[serde(default)]
    pub member_mse: f64,
    /// "No change" (`ô_{t+h} = o_t`).
    pub persistence_mse: f64,
    /// The members' disagreement: their variance about their mean (0 for one member).
    pub spread: f64,
}

/// The horizons the accuracy report rolls to for a controller horizon `horizon`: 1, 2, 5, 10,
/// 20, 40, 80, … up to `max(horizon, 40)`, with `horizon` itself among them.
pub fn report_horizons(horizon: usize) -> Vec<usize> {
    let last = horizon.max(40);
    let mut v: Vec<usize> = [1, 2, 5]
        .into_iter()
        .chain((0..).map(|k| 10 << k).take_while(|&h| h < last))
        .chain([horizon.max(1), last])
        .collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// The longest of `curve`'s horizons, at most `max`, up to which the error (`member`: the
/// members' own, else the ensemble mean's) stays below persistence's at every horizon (1 when
/// none does).
pub fn horizon_below_persistence(curve: &[HorizonError], max: usize, member: bool) -> usize {
    curve
        .iter()
        .take_while(|e| {
            let mse = if member { e.member_mse } else { e.mse };
            e.steps <= max && mse < e.persistence_mse
        })
        .last()
        .map_or(1, |e| e.steps)
}

/// Accuracy of the emulator on held-out episodes (normalised observation units).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EmulatorAccuracy {
    /// One-step mean squared error of the predicted next observation.
    pub one_step_mse: f64,
    /// The same for "no change" (`ô_{t+1} = o_t`): the skill baseline.
    pub one_step_persistence_mse: f64,
    /// Steps of the multi-step check.
    pub steps: usize,
    /// Mean squared error after `steps` steps driven by the recorded actions.
    pub multi_step_mse: f64,
    /// The same for "no change".
    pub multi_step_persistence_mse: f64,
    /// The error at each of [`report_horizons`]`(horizon)`.
    #[serde(default)]
    pub curve: Vec<HorizonError>,
    /// The controller's horizon H after this report (`emulator.auto_horizon` chooses it).
    #[serde(default)]
    pub horizon: usize,
}

impl EmulatorTrainer {
    /// The ensemble's held-out error against persistence after 1, 2, 5, 10, 20, 40, … steps
    /// up to `max(horizon, 40)`, and its members' spread (`None` without held-out pieces of at
    /// least that length); with `auto_horizon` it also sets H from it.
    pub fn measure_accuracy(&mut self) -> Option<EmulatorAccuracy> {
        let scales = self.scales.clone()?;
        let device = Device::flex();
        let steps = self.es.horizon.max(40);
        let starts = self.holdout.starts(steps);
        let stride = (starts.len() / 2000).max(1);
        let picked: Vec<(usize, usize)> = starts.into_iter().step_by(stride).collect();
        if picked.is_empty() {
            return None;
        }
        let b = picked.len();
        let (window, actions) = self.holdout.windows(&picked, steps);
        let window: Vec<Vec<f32>> = window.iter().map(|o| self.normalised(o)).collect();
        let d = self.obs_dim;
        // over the entries the emulator predicts (the exogenous ones are recorded inputs)
        let predicted: Vec<bool> = self.exogenous.iter().map(|&m| m == 0.0).collect();
        let mse = |x: &[f32], y: &[f32]| {
            let (mut sum, mut count) = (0.0, 0usize);
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                if predicted[i % d] {
                    sum += f64::from(p - q).powi(2);
                    count += 1;
                }
            }
            sum / count.max(1) as f64
        };
        let windows = Windows {
            obs: &window,
            actions: &actions,
            batch: b,
        };
        let at = report_horizons(self.es.horizon);
        let roll = |members: &[QuaternionMlp]| {
            emulator_rollout_at(members, windows, &self.exogenous, &scales, &at, &device)
        };
        let mean = roll(&self.emulators);
        let each: Vec<Vec<Vec<f32>>> = if self.emulators.len() > 1 {
            self.emulators
                .iter()
                .map(|e| roll(std::slice::from_ref(e)))
                .collect()
        } else {
            Vec::new()
        };
        let curve: Vec<HorizonError> = at
            .iter()
            .enumerate()
            .map(|(i, &h)| {
                // the members' variance about their own mean trajectory at this horizon, and
                // their own errors
                let ensemble_mse = mse(&mean[i], &window[h]);
                let (spread, member_mse) = if each.is_empty() {
                    (0.0, ensemble_mse)
                } else {
                    let centre: Vec<f32> = (0..b * d)
                        .map(|k| each.iter().map(|m| m[i][k]).sum::<f32>() / each.len() as f32)
                        .collect();
                    let n = each.len() as f64;
                    (
                        each.iter().map(|m| mse(&m[i], &centre)).sum::<f64>() / n,
                        each.iter().map(|m| mse(&m[i], &window[h])).sum::<f64>() / n,
                    )
                };
                HorizonError {
                    steps: h,
                    mse: ensemble_mse,
                    member_mse,
                    persistence_mse: mse(&window[0], &window[h]),
                    spread,
                }
            })
            .collect();
        if self.es.auto_horizon {
            let member = self.es.ensemble_cost == EnsembleCost::Sample;
            self.horizon = horizon_below_persistence(&curve, self.es.horizon, member);
        }
        let one = curve[0];
        let last = curve[curve.len() - 1];
        Some(EmulatorAccuracy {
            one_step_mse: one.mse,
            one_step_persistence_mse: one.persistence_mse,
            steps,
            multi_step_mse: last.mse,
            multi_step_persistence_mse: last.persistence_mse,
            curve,
            horizon: self.horizon,
        })
    }

    /// Measures the accuracy ([`Self::measure_accuracy`]), logs it at `step` and keeps it; the
    /// round's line of text about it.
    pub(super) fn report_accuracy(
        &mut self,
        log: &mut ScalarLog,
        step: u64,
    ) -> Result<String, TrainError> {
        Ok(match self.measure_accuracy() {
            Some(acc) => {
                for e in &acc.curve {
                    for (tag, v) in [
                        ("mse", e.mse),
                        ("member_mse", e.member_mse),
                        ("persistence_mse", e.persistence_mse),
                        ("spread", e.spread),
                    ] {
                        log.scalar(&format!("emulator/{tag}_h{}", e.steps), v, step)?;
                    }
                }
                log.scalar("emulator/horizon", acc.horizon as f64, step)?;
                for (tag, v) in [
                    ("emulator/one_step_mse", acc.one_step_mse),
                    (
                        "emulator/one_step_persistence_mse",
                        acc.one_step_persistence_mse,
                    ),
                    ("emulator/multi_step_mse", acc.multi_step_mse),
                    (
                        "emulator/multi_step_persistence_mse",
                        acc.multi_step_persistence_mse,
                    ),
                ] {
                    log.scalar(tag, v, step)?;
                }
                let text = format!(
                    "held-out MSE one step {:.4} (no-change {:.4}), {} steps {:.4} (no-change {:.4}); H = {}",
                    acc.one_step_mse,
                    acc.one_step_persistence_mse,
                    acc.steps,
                    acc.multi_step_mse,
                    acc.multi_step_persistence_mse,
                    acc.horizon,
                );
                self.accuracy = acc;
                text
            }
            None => format!(
                "no held-out episode piece long enough to measure the emulator; H stays {}",
                self.horizon
            ),
        })
    }
}
