//! The Rosenbrock-W driver: sub-steps of the linearly implicit ROS34PW2 method of
//! [`crate::physics::rosenbrock`] tiling one control interval, the Jacobian kept over several
//! intervals; an interval where a stage meets a cavity is redone by RK4.
use super::tiling::DyadicTiling;
use super::Simulator;
use crate::physics::model::{Inputs, RoadInput};
use crate::roads::Road;

impl Simulator {
    /// One control interval by Rosenbrock-W, or by RK4 where W meets a cavity.
    pub(super) fn step_implicit(
        &mut self,
        inputs: &Inputs,
        road: &mut dyn Road,
        speed: f64,
    ) -> RoadInput {
        match self.step_rosenbrock(inputs, road, speed) {
            Some(end) => end,
            None => {
                // a cavity: its collapse is a pressure jump the linearly implicit
                // step does not follow; this interval goes to RK4 from its start
                self.x.copy_from_slice(&self.backup);
                let w_substeps = self.substeps;
                let end = self.step_rk4(inputs, road, speed);
                self.substeps += w_substeps;
                end
            }
        }
    }

    /// One control interval of Rosenbrock-W sub-steps `h = dt / 2^k`: a step may double only
    /// where it starts on its own grid, so the sub-steps tile the interval exactly; a rejected
    /// step first retakes the Jacobian at its start, then halves (or more, by the error).
    /// `None` when a stage met a cavitated node (the caller redoes the interval by RK4).
    fn step_rosenbrock(
        &mut self,
        inputs: &Inputs,
        road: &mut dyn Road,
        speed: f64,
    ) -> Option<RoadInput> {
        let dt = self.settings.control_dt;
        let tol = self.settings.w_tolerance;
        let w = &mut self.rosenbrock;
        let max_level = w.max_level();
        let m = &self.model;
        if !w.has_jacobian() || w.jacobian_age >= self.settings.jacobian_refresh {
            let start = Self::road_input(road, self.position, speed);
            w.refresh_jacobian(m, &self.x, inputs, &start, &mut self.scratch);
        }
        let mut fresh = w.jacobian_age == 0;
        w.jacobian_age += 1;
        self.substeps = 0;
        self.rejected = 0;
        let mut tiling = DyadicTiling::new(max_level);
        let mut level = self.level;
        while !tiling.done() {
            let h = tiling.h(dt, level);
            let x0 = self.position + tiling.offset(speed, dt);
            let outcome = w.step(
                m,
                &self.x,
                &mut self.x_new,
                inputs,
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
            if outcome.solved && (err <= 1.0 || level == max_level) {
                std::mem::swap(&mut self.x, &mut self.x_new);
                self.substeps += 1;
                // the embedded error is O(h³): doubling multiplies it by ~8
                level = tiling.accept(level, err, 0.09, 0);
            } else {
                self.rejected += 1;
                if !fresh {
                    let r = Self::road_input(road, x0, speed);
                    w.refresh_jacobian(m, &self.x, inputs, &r, &mut self.scratch);
                    fresh = true;
                } else {
                    let mut factor = if !outcome.solved {
                        0.5
                    } else if err.is_finite() {
                        0.9 * err.powf(-1.0 / 3.0)
                    } else {
                        0.0
                    };
                    level += 1;
                    while factor < 0.5 && level < max_level {
                        factor *= 2.0;
                        level += 1;
                    }
                    level = level.min(max_level);
                }
            }
        }
        self.level = level;
        Some(Self::road_input(road, self.position + speed * dt, speed))
    }
}
