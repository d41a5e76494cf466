//! The RK4 driver: classical RK4 sub-steps over one control interval, with an embedded error
//! estimate and a hard stability cap (the reference integrator).
//!
//! `ρ₀` bounds the Jacobian's spectral radius at the equilibrium volumes for any pressure
//! (liquid-only compliance, stops engaged); hydraulic stiffness grows as `1/V`, so no sub-step
//! exceeds `h_cap = min(max_substep, stability_budget · s / ρ₀)`, with `s` the smallest
//! node-volume ratio `V/V₀` reachable within the control step. Below the cap the step follows
//! the local error: with `k₅ = f(x_{n+1})` (reused as the next `k₁`, so free),
//! `e = h/6 |k₄ − k₅|` is the local error of the embedded third-order solution (O(h⁴)),
//! normalised per state by `tolerance · scale_i` (1 mm, 1 cm/s, the content that moves a
//! liquid-stiff node by 1 bar, 10 cm³/s). Steps with a norm above 1 are retried with
//! `h · clamp(0.9 e^(−1/3), 0.2, 2)`; accepted ones set the next step by PI control,
//! `h · clamp(0.9 e^(−0.7/3) e_prev^(0.4/3), 0.2, 2)` (no growth right after a rejection).
//! The exponents are bolder than the nominal 1/4 of an O(h⁴) estimate: measured ~8 % faster
//! at the same accuracy here.
use super::Simulator;
use crate::physics::model::{Inputs, RoadInput};
use crate::roads::Road;

impl Simulator {
    /// One control interval of RK4 sub-steps (error-controlled below the stability cap).
    pub(super) fn step_rk4(
        &mut self,
        inputs: &Inputs,
        road: &mut dyn Road,
        speed: f64,
    ) -> RoadInput {
        let n = self.x.len();
        let dt = self.settings.control_dt;
        let ratio = self
            .model
            .min_volume_ratio(&self.x, dt, &mut self.scratch)
            .max(0.05);
        let cap = self
            .settings
            .max_substep
            .min(self.settings.stability_budget * ratio / self.stiffness);
        let h_min = 1e-3 * cap;
        let tol = self.settings.tolerance;
        let mut h = self.h_last.min(cap);
        let mut t = 0.0;
        let mut just_rejected = false;
        self.substeps = 0;
        self.rejected = 0;
        let mut r0 = Self::road_input(road, self.position, speed);
        let m = &self.model;
        let [k1, k2, k3, k4, k5] = &mut self.k;
        m.derivative(&self.x, inputs, &r0, k1, &mut self.scratch);
        while t < dt {
            // land exactly on the interval end; never leave a sliver behind
            let h_try = if t + 1.01 * h >= dt { dt - t } else { h };
            let x0 = self.position + t * speed;
            let rm = Self::road_input(road, x0 + 0.5 * h_try * speed, speed);
            let r1 = Self::road_input(road, x0 + h_try * speed, speed);
            for i in 0..n {
                self.tmp[i] = self.x[i] + 0.5 * h_try * k1[i];
            }
            m.derivative(&self.tmp, inputs, &rm, k2, &mut self.scratch);
            for i in 0..n {
                self.tmp[i] = self.x[i] + 0.5 * h_try * k2[i];
            }
            m.derivative(&self.tmp, inputs, &rm, k3, &mut self.scratch);
            for i in 0..n {
                self.tmp[i] = self.x[i] + h_try * k3[i];
            }
            m.derivative(&self.tmp, inputs, &r1, k4, &mut self.scratch);
            for i in 0..n {
                self.x_new[i] = self.x[i] + h_try / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
            m.derivative(&self.x_new, inputs, &r1, k5, &mut self.scratch);
            let mut err: f64 = 0.0;
            for i in 0..n {
                err = err.max((h_try / 6.0 * (k4[i] - k5[i])).abs() / self.error_scale[i]);
            }
            err /= tol;
            let accepted = err <= 1.0 || h_try <= h_min || !err.is_finite();
            // PI control on accepted steps (Gustafsson): damps the accept/reject cycling
            let e = err.max(1e-10);
            let grow = if accepted {
                0.9 * e.powf(-0.7 / 3.0) * self.err_prev.powf(0.4 / 3.0)
            } else {
                0.9 * e.powf(-1.0 / 3.0)
            };
            // no growth right after a rejection; a step cut short at the interval end keeps
            // the step size it was cut from
            let next =
                (h_try * grow.clamp(0.2, if just_rejected { 1.0 } else { 2.0 })).clamp(h_min, cap);
            if accepted {
                std::mem::swap(&mut self.x, &mut self.x_new);
                std::mem::swap(k1, k5);
                t += h_try;
                r0 = r1;
                self.substeps += 1;
                self.err_prev = e.min(1.0);
                h = if h_try < h { h.max(next) } else { next };
            } else {
                self.rejected += 1;
                h = next;
            }
            just_rejected = !accepted;
        }
        self.h_last = h;
        r0
    }
}
