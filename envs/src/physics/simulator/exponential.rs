//! The exponential driver: ETD2RK sub-steps about the equilibrium linear model
//! ([`crate::physics::exponential`]) tiling one control interval; an interval it cannot take
//! is redone by Rosenbrock-W (and on by RK4 where that meets a cavity).
use super::tiling::DyadicTiling;
use super::Simulator;
use crate::physics::exponential;
use crate::physics::model::{Inputs, RoadInput};
use crate::roads::Road;

impl Simulator {
    /// One control interval by the exponential integrator, or by Rosenbrock-W (then RK4) when
    /// it cannot take it; the sub-step counts include the abandoned attempt's.
    pub(super) fn step_exponential_or_fallback(
        &mut self,
        inputs: &Inputs,
        road: &mut dyn Road,
        speed: f64,
    ) -> RoadInput {
        match self.step_exponential(inputs, road, speed) {
            Some(end) => end,
            None => {
                self.x.copy_from_slice(&self.backup);
                let (e_substeps, e_rejected) = (self.substeps, self.rejected);
                let end = self.step_implicit(inputs, road, speed);
                self.substeps += e_substeps;
                self.rejected += e_rejected;
                end
            }
        }
    }

    /// One control interval of exponential sub-steps `h = dt / 2^k` (levels as in
    /// [`Self::step_rosenbrock`]); `None` when a sub-step met a cavity or was rejected at the
    /// deepest level (the caller redoes the interval by Rosenbrock-W).
    fn step_exponential(
        &mut self,
        inputs: &Inputs,
        road: &mut dyn Road,
        speed: f64,
    ) -> Option<RoadInput> {
        let dt = self.settings.control_dt;
        let tol = self.settings.exp_tolerance;
        let e = self
            .exponential
            .as_deref_mut()
            .expect("exponential method has its integrator");
        let max_level = exponential::MAX_LEVEL;
        self.substeps = 0;
        self.rejected = 0;
        let mut tiling = DyadicTiling::new(max_level);
        // no sub-step spans more road than its interpolant follows
        let floor = (0..max_level)
            .find(|&k| speed * dt / (1usize << k) as f64 <= exponential::ROAD_SPAN)
            .unwrap_or(max_level);
        let mut level = self.exp_level.max(floor);
        let mut start = Self::road_input(road, self.position, speed);
        while !tiling.done() {
            let h = tiling.h(dt, level);
            let x0 = self.position + tiling.offset(speed, dt);
            let (outcome, end) = e.step(
                &self.model,
                &self.x,
                &mut self.x_new,
                inputs,
                &start,
                &mut |theta| Self::road_input(road, x0 + theta * h * speed, speed),
                level,
                h,
                tol,
                &mut self.scratch,
            );
            if outcome.cavitated {
                return None;
            }
            let err = outcome.error;
            if err <= 1.0 {
                std::mem::swap(&mut self.x, &mut self.x_new);
                start = end;
                self.substeps += 1;
                // the estimate is O(h²): doubling multiplies it by ~4
                level = tiling.accept(level, err, 0.17, floor);
            } else {
                self.rejected += 1;
                if level == max_level || !err.is_finite() {
                    self.exp_level = max_level;
                    return None;
                }
                level += 1;
            }
        }
        self.exp_level = level;
        Some(start)
    }
}
