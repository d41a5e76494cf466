//! The actuator between an action and the plant's inputs: active forces through
//! `action.latency_steps`, a first-order `action.lag` and `action.rate_limit`, held over the
//! control step; semi-active valve openings `o = o_min + (a + 1)/2 (1 − o_min)` through the lag.
use super::config::{ActionConfig, ActionMode};
use super::plant::Plant;

/// Sets the plant's inputs of the next step from `action` (finite, of the action space's
/// length; entries clipped to `[-1, 1]`): `lag` [s] is this episode's, `command` the last
/// command per strut [N] (updated), `min_opening` each valve's smallest opening [–].
pub(super) fn apply(
    cfg: &ActionConfig,
    control_dt: f64,
    lag: Option<f64>,
    plant: &mut Plant,
    command: &mut [f64; 4],
    min_opening: &[f64],
    action: &[f32],
) {
    let a = |i: usize| f64::from(action[i].clamp(-1.0, 1.0));
    let dt = control_dt;
    // the share of the way to its target an actuator moves in one step
    let follow = lag.map_or(1.0, |tau| 1.0 - (-dt / tau).exp());
    let latency = cfg.latency_steps > 0;
    match cfg.mode {
        ActionMode::Active => {
            let max_step = cfg.rate_limit.map(|r| r * dt);
            let forces = plant.force_mut();
            for (i, force) in forces.iter_mut().enumerate() {
                let new_command = a(i) * cfg.max_force;
                let target = if latency { command[i] } else { new_command };
                command[i] = new_command;
                let f = *force;
                // exactly the target without a lag or rate limit
                let moved = match lag {
                    Some(_) => f + (target - f) * follow,
                    None => target,
                };
                *force = match max_step {
                    Some(m) => f + (moved - f).clamp(-m, m),
                    None => moved,
                };
            }
        }
        ActionMode::SemiActive => {
            for (i, o) in plant.valve_opening_mut().iter_mut().enumerate() {
                let lo = min_opening[i];
                let target = lo + 0.5 * (a(i) + 1.0) * (1.0 - lo);
                *o = match lag {
                    Some(_) => *o + (target - *o) * follow,
                    None => target,
                };
            }
        }
    }
}
