//! The two gradient phases of a round: the emulator ensemble's fit on every training
//! transition, then the controller's training through the frozen emulator (eq 21, over H
//! steps).
use burn::tensor::Device;
use rand::seq::SliceRandom;
use rand::Rng;

use super::EmulatorTrainer;
use crate::config::EnsembleCost;
use crate::emulator::model::{emulator_loss_and_grad, ControllerObjective, Windows};
use crate::logging::ScalarLog;
use crate::TrainError;

impl EmulatorTrainer {
    /// Refits every emulator member on all training transitions (`emulator_epochs` passes, each
    /// member in its own order); the members' mean loss of the last pass.
    pub fn fit_emulator(&mut self, log: &mut ScalarLog) -> Result<f32, TrainError> {
        let Some(scales) = self.scales.clone() else {
            return Ok(f32::NAN);
        };
        let device = Device::flex().autodiff();
        let horizon = self.es.fit_horizon;
        let mut starts = self.data.starts(horizon);
        let members = self.emulators.len();
        let mut last = 0.0;
        for _ in 0..self.es.emulator_epochs {
            let mut epoch = 0.0;
            for m in 0..members {
                starts.shuffle(&mut self.rng);
                let (mut sum, mut n) = (0.0, 0);
                for chunk in starts.chunks(self.es.minibatch_size) {
                    let (o, u) = self.data.windows(chunk, horizon);
                    let o: Vec<Vec<f32>> = o.iter().map(|oh| self.normalised(oh)).collect();
                    let windows = Windows {
                        obs: &o,
                        actions: &u,
                        batch: chunk.len(),
                    };
                    let (loss, grads) = emulator_loss_and_grad(
                        &self.emulators[m],
                        windows,
                        &self.exogenous,
                        &scales,
                        &device,
                    );
                    (self.emulators[m], _) = self.emulator_adams[m].step(
                        self.emulators[m].clone(),
                        &grads,
                        self.es.emulator_lr,
                        self.es.max_grad_norm,
                    );
                    sum += loss;
                    n += 1;
                }
                epoch += sum / n.max(1) as f32;
                self.grad_step += n as u64;
            }
            last = epoch / members as f32;
            log.scalar("emulator/train_loss", f64::from(last), self.grad_step)?;
        }
        Ok(last)
    }

    /// `controller_steps` gradient steps of the controller through the frozen emulator; mean
    /// objective of the last 10 %.
    pub fn train_controller(&mut self, log: &mut ScalarLog) -> Result<f32, TrainError> {
        let Some(scales) = self.scales.clone() else {
            return Ok(f32::NAN);
        };
        let device = Device::flex().autodiff();
        let h = self.horizon;
        let starts = self.data.starts(h);
        if starts.is_empty() {
            return Ok(f32::NAN);
        }
        let members = self.emulators.len();
        let tail = (self.es.controller_steps / 10).max(1);
        let mut recent = 0.0;
        for step in 0..self.es.controller_steps {
            let rolled = match self.es.ensemble_cost {
                EnsembleCost::Sample if members > 1 => {
                    let m = self.rng.random_range(0..members);
                    &self.emulators[m..m + 1]
                }
                _ => &self.emulators[..],
            };
            let obj = ControllerObjective {
                emulators: rolled,
                scales: &scales,
                weights: &self.es.cost_weights,
                change_weights: &self.es.change_weights,
                dt: self.dt,
                action_penalty: self.es.action_penalty,
                rate_penalty: self.es.rate_penalty,
                horizon: h,
                act_dim: self.act_dim,
                exogenous: &self.exogenous,
            };
            let picked: Vec<(usize, usize)> = (0..self.es.minibatch_size)
                .map(|_| starts[self.rng.random_range(0..starts.len())])
                .collect();
            let (o, _) = self.data.windows(&picked, h);
            let o: Vec<Vec<f32>> = o.iter().map(|ok| self.normalised(ok)).collect();
            let (j, grads) =
                obj.loss_and_grad(&self.controller, &o, self.es.minibatch_size, &device);
            (self.controller, _) = self.controller_adam.step(
                self.controller.clone(),
                &grads,
                self.es.controller_lr,
                self.es.max_grad_norm,
            );
            self.grad_step += 1;
            if step % 20 == 0 {
                log.scalar("controller/objective", f64::from(j), self.grad_step)?;
            }
            if step + tail >= self.es.controller_steps {
                recent += j / tail as f32;
            }
        }
        Ok(recent)
    }
}
