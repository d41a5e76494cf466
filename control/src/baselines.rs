//! Classical baselines. Active mode: forces `u_i` on the body at each strut, as a fraction of
//! `max_force`. Semi-active mode: all valves closed (minimum opening) when the law asks for
//! damping, open otherwise (on–off), since valves can only dissipate.
//!
//! - `uncontrolled`: the env's suspension alone: zero force (active), valves fully open
//!   (semi-active) — on an HIS env the uncontrolled HIS, not the passive car;
//! - `skyhook`: `u_i = −c_sky ż_i`, a damper to the sky on each body corner;
//!   `c_sky` = 3 000 N·s/m, twice the passive damper of Table 1, a common starting point;
//! - `groundhook`: `u_i = c_gnd ẋ_ui`, a damper between wheel and ground (reaction on the
//!   body), `c_gnd` = 1 500 N·s/m, the passive damper.
//!
//! On the full car both act at each of the four struts, the corner's velocity
//! `ż_i = ż + y_i θ̇ + x_i φ̇` read from the body's rates (the same gains: the full car's
//! dampers, 1 400 / 1 600 N·s/m, are the half car's within 7 %).
use super::{Controller, CornerVelocities, PlantView};
use hisrl_envs::env::{ActionMode, SuspensionEnv};

/// The env's suspension alone (`uncontrolled`).
#[derive(Clone, Debug, Default)]
pub struct Uncontrolled {
    value: f32,
}

impl Uncontrolled {
    /// Zero force for active environments, fully open valves for semi-active ones.
    pub fn new(env: &SuspensionEnv) -> Self {
        Self {
            value: match env.config().action.mode {
                ActionMode::Active => 0.0,
                ActionMode::SemiActive => 1.0,
            },
        }
    }
}

impl Controller for Uncontrolled {
    fn name(&self) -> String {
        "uncontrolled".into()
    }
    fn reset(&mut self) {}
    fn act(&mut self, _obs: &[f32], _plant: &PlantView, action: &mut [f32]) {
        action.fill(self.value);
    }
}

/// Which velocity a hook law damps.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Hook {
    Sky,
    Ground,
}

#[derive(Clone, Debug)]
struct HookLaw {
    hook: Hook,
    gain: f64,
    max_force: f64,
    mode: ActionMode,
    velocities: CornerVelocities,
}

impl HookLaw {
    fn act(&self, obs: &[f32], action: &mut [f32]) {
        let (body, wheel) = self.velocities.read(obs);
        match self.mode {
            ActionMode::Active => {
                for i in 0..body.len() {
                    let u = match self.hook {
                        Hook::Sky => -self.gain * body[i],
                        Hook::Ground => self.gain * wheel[i],
                    };
                    action[i] = (u / self.max_force).clamp(-1.0, 1.0) as f32;
                }
            }
            ActionMode::SemiActive => {
                // damping force on the body is −c (ż − ẋ_u): wanted when it opposes the hooked
                // velocity
                let demand: f64 = (0..body.len())
                    .map(|i| {
                        let rel = body[i] - wheel[i];
                        match self.hook {
                            Hook::Sky => body[i] * rel,
                            Hook::Ground => -wheel[i] * rel,
                        }
                    })
                    .sum();
                action.fill(if demand > 0.0 { -1.0 } else { 1.0 });
            }
        }
    }
}

/// Skyhook damping of the body corners.
#[derive(Clone, Debug)]
pub struct Skyhook(HookLaw);

impl Skyhook {
    /// Skyhook for `env` with gain `c_sky` [N·s/m] (default 3 000), at every strut.
    pub fn new(env: &SuspensionEnv, c_sky: f64) -> Self {
        Self(HookLaw {
            hook: Hook::Sky,
            gain: c_sky,
            max_force: env.config().action.max_force,
            mode: env.config().action.mode,
            velocities: CornerVelocities::new(env),
        })
    }
}

impl Controller for Skyhook {
    fn name(&self) -> String {
        "skyhook".into()
    }
    fn reset(&mut self) {}
    fn act(&mut self, obs: &[f32], _plant: &PlantView, action: &mut [f32]) {
        self.0.act(obs, action);
    }
}

/// Groundhook damping of the wheels.
#[derive(Clone, Debug)]
pub struct Groundhook(HookLaw);

impl Groundhook {
    /// Groundhook for `env` with gain `c_gnd` [N·s/m] (default 1 500), at every strut.
    pub fn new(env: &SuspensionEnv, c_gnd: f64) -> Self {
        Self(HookLaw {
            hook: Hook::Ground,
            gain: c_gnd,
            max_force: env.config().action.max_force,
            mode: env.config().action.mode,
            velocities: CornerVelocities::new(env),
        })
    }
}

impl Controller for Groundhook {
    fn name(&self) -> String {
        "groundhook".into()
    }
    fn reset(&mut self) {}
    fn act(&mut self, obs: &[f32], _plant: &PlantView, action: &mut [f32]) {
        self.0.act(obs, action);
    }
}
