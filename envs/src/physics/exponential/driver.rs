//! What the exponential integrator needs of a car ([`ExponentialModel`], the half car's here,
//! the full car's beside its simulator) and the driver of one control interval's dyadic
//! sub-steps under its error control ([`drive`]).
use super::{Exponential, MAX_LEVEL, ROAD_SPAN};
use crate::physics::coupling::Scratch;
use crate::physics::model::{HalfCarModel, Inputs, RoadInput};
use crate::physics::simulator::tiling::DyadicTiling;

/// What the integrator needs of a car model: its right-hand side and its road input as the
/// vector `r` that `B_road` multiplies (the half car's `[x_gl, x_gr, ẋ_gl, ẋ_gr]`, the full
/// car's four heights then four rates).
pub(crate) trait ExponentialModel {
    /// The held inputs of a step.
    type Inputs;
    /// The road at the contacts at one instant.
    type Road: Copy;
    /// Whether the road terms are summed as one dot product per row over all six nodes (fast,
    /// for wide roads) rather than node by node, left to right (the half car, whose runs stay
    /// bit-identical to before the full car).
    const STACKED_ROAD: bool;
    /// Writes `r` into `out` (`B_road`'s column count long).
    fn road_vector(road: &Self::Road, out: &mut [f64]);
    /// `dx = f(x, inputs, road)`.
    fn rhs(
        &self,
        x: &[f64],
        inputs: &Self::Inputs,
        road: &Self::Road,
        dx: &mut [f64],
        sc: &mut Scratch,
    );
}

impl ExponentialModel for HalfCarModel {
    type Inputs = Inputs;
    type Road = RoadInput;
    const STACKED_ROAD: bool = false;
    fn road_vector(r: &RoadInput, out: &mut [f64]) {
        out.copy_from_slice(&[r.height[0], r.height[1], r.rate[0], r.rate[1]]);
    }
    fn rhs(&self, x: &[f64], inputs: &Inputs, road: &RoadInput, dx: &mut [f64], sc: &mut Scratch) {
        self.derivative(x, inputs, road, dx, sc);
    }
}

/// One control interval `dt` [s] of exponential sub-steps `h = dt / 2^k` on dyadic tiles,
/// from step level `*level` (kept for the next interval), with the road `sample(x)` at
/// position `x` [m] and the car at `position` [m] moving at `speed` [m/s]. Counts accepted
/// and rejected sub-steps into `taken`. `None` when a sub-step met a cavity or was rejected
/// at the deepest level (the caller redoes the interval another way); else the road at the
/// interval's end, with `x` advanced.
#[allow(clippy::too_many_arguments)]
pub(crate) fn drive<M: ExponentialModel>(
    e: &mut Exponential,
    model: &M,
    (x, x_new): (&mut Vec<f64>, &mut Vec<f64>),
    inputs: &M::Inputs,
    sample: &mut dyn FnMut(f64) -> M::Road,
    (position, speed, dt): (f64, f64, f64),
    level: &mut usize,
    tolerance: f64,
    sc: &mut Scratch,
    taken: &mut (usize, usize),
) -> Option<M::Road> {
    *taken = (0, 0);
    let mut tiling = DyadicTiling::new(MAX_LEVEL);
    // no sub-step spans more road than its interpolant follows
    let floor = (0..MAX_LEVEL)
        .find(|&k| speed * dt / (1usize << k) as f64 <= ROAD_SPAN)
        .unwrap_or(MAX_LEVEL);
    let mut k = (*level).max(floor);
    let mut start = sample(position);
    while !tiling.done() {
        let h = tiling.h(dt, k);
        let x0 = position + tiling.offset(speed, dt);
        let (outcome, end) = e.step(
            model,
            x,
            x_new,
            inputs,
            &start,
            &mut |theta| sample(x0 + theta * h * speed),
            k,
            h,
            tolerance,
            sc,
        );
        if outcome.cavitated {
            return None;
        }
        let err = outcome.error;
        if err <= 1.0 {
            std::mem::swap(x, x_new);
            start = end;
            taken.0 += 1;
            // the estimate is O(h²): doubling multiplies it by ~4
            k = tiling.accept(k, err, 0.17, floor);
        } else {
            taken.1 += 1;
            if k == MAX_LEVEL || !err.is_finite() {
                *level = MAX_LEVEL;
                return None;
            }
            k += 1;
        }
    }
    *level = k;
    Some(start)
}
