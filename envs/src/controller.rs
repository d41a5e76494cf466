//! The controller contract: observation (and, for oracles, the true plant) in, action out. Every
//! controller implements it: the learned policies here (`policy`), the baselines and optimal
//! references in hisrl-control.
use crate::corners::PerCorner;

/// What a controller may read besides the observation: the true plant (oracles only).
#[derive(Clone, Copy, Debug)]
pub struct PlantView<'a> {
    /// The plant's state vector ([`crate::env::Plant::state`]: the half car's or the full
    /// car's layout).
    pub state: &'a [f64],
    /// Road heights under the wheels [m], per corner (half car `[l, r]`, full car
    /// `[fl, fr, rl, rr]`); empty when not given (learned controllers do not read it; an
    /// oracle then takes the road as level).
    pub road: PerCorner<f64>,
}

/// A controller: observation (and, for oracles, the plant) in, action in `[-1, 1]^n` out.
pub trait Controller: Send {
    /// Name in reports (`uncontrolled`, `skyhook`, …).
    fn name(&self) -> String;
    /// Clears internal state at the start of an episode.
    fn reset(&mut self);
    /// Writes the action for observation `obs`.
    fn act(&mut self, obs: &[f32], plant: &PlantView, action: &mut [f32]);
    /// Whether it reads the true state (reports label oracles).
    fn is_oracle(&self) -> bool {
        false
    }
}
