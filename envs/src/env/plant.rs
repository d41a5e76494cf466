//! The car an environment drives: the roll-plane half car or the full car, behind one interface
//! of corner-indexed signals (corner order: half car `[l, r]`, full car `[fl, fr, rl, rr]`; the
//! left corners are the even indices), and the pinned description of either.
use serde::{Deserialize, Deserializer, Serialize};

use crate::error::{ConfigError, SimError};
use crate::metrics::RideSample;
use crate::physics::full_car::{FullCarConfig, FullCarModel, FullCarSimulator, FullInputs};
use crate::physics::{
    HalfCarModel, Inputs, PhysicsMode, Simulator, StepSettings, SuspensionConfig,
};
use crate::presets;
use crate::roads::Road;

/// ISO 2631-1:1997, comfort evaluation: the multiplying factor `k_ry` [m/rad] of rotational
/// (pitch) vibration on the seat surface of a seated person (beside `k_rx` = 0.63 for roll and
/// `k_rz` = 0.20 for yaw); the full car's reward weighs its We-weighted pitch by it.
pub const K_RY: f64 = 0.40;

/// What a pinned environment runs on: a half car's suspension or a full car, by contents.
/// Serialised as the car's own table (untagged), so a half car's pinned file reads as before;
/// read back as a full car when the table has a `front` or `rear` axle (as
/// [`presets::is_full_car`] tells a `.toml` file), so a bad field is the car's own error.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum PlantConfig {
    /// The roll-plane half car.
    Half(SuspensionConfig),
    /// The 7-DOF full car.
    Full(FullCarConfig),
}

impl<'de> Deserialize<'de> for PlantConfig {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let table = serde_json::Value::deserialize(d)?;
        let full = table.get("front").is_some() || table.get("rear").is_some();
        let car = if full {
            serde_json::from_value(table).map(Self::Full)
        } else {
            serde_json::from_value(table).map(Self::Half)
        };
        car.map_err(serde::de::Error::custom)
    }
}

/// Which car a plant or its configuration is: the one way to ask "is this the full car?".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CarKind {
    /// The roll-plane half car: corners `[l, r]`.
    HalfCar,
    /// The 7-DOF full car: corners `[fl, fr, rl, rr]`.
    FullCar,
}

impl CarKind {
    /// Its corners (struts): 2 or 4.
    pub fn corners(self) -> usize {
        match self {
            Self::HalfCar => 2,
            Self::FullCar => 4,
        }
    }
}

impl PlantConfig {
    /// Which car it is.
    pub fn kind(&self) -> CarKind {
        match self {
            Self::Half(_) => CarKind::HalfCar,
            Self::Full(_) => CarKind::FullCar,
        }
    }

    /// The preset `name` (or `.toml` file): a full car when [`presets::is_full_car`] says so.
    pub fn load(name: &str) -> Result<Self, ConfigError> {
        if presets::is_full_car(name) {
            presets::full_car(name).map(Self::Full)
        } else {
            presets::suspension(name).map(Self::Half)
        }
    }

    /// Its preset name.
    pub fn name(&self) -> &str {
        match self {
            Self::Half(s) => &s.name,
            Self::Full(f) => &f.name,
        }
    }

    /// The half car's suspension, if it is one.
    pub fn half_car(&self) -> Option<&SuspensionConfig> {
        match self {
            Self::Half(s) => Some(s),
            Self::Full(_) => None,
        }
    }
}

/// A car being stepped, with the inputs held over the next step.
#[derive(Clone, Debug)]
pub enum Plant {
    /// The half car.
    Half {
        /// Its simulator.
        sim: Box<Simulator>,
        /// The inputs of the next step.
        inputs: Inputs,
    },
    /// The full car.
    Full {
        /// Its simulator.
        sim: Box<FullCarSimulator>,
        /// The inputs of the next step.
        inputs: FullInputs,
        /// Actuator power of the last step `−Σ u_i ṡ_i` [W] (as the half car's).
        power: f64,
    },
}

impl Plant {
    /// The plant of `config` stepping `control_dt` [s]; `physics` applies to the half car
    /// (the full car has one mode: nonlinear, [`FullCarSimulator`]).
    pub fn new(
        config: &PlantConfig,
        physics: PhysicsMode,
        control_dt: f64,
    ) -> Result<Self, ConfigError> {
        Ok(match config {
            PlantConfig::Half(s) => {
                let model = HalfCarModel::new(s)?;
                let n_valves = model.n_valves();
                let settings = StepSettings {
                    control_dt,
                    ..StepSettings::default()
                };
                Self::Half {
                    sim: Box::new(Simulator::new(model, physics, settings)?),
                    inputs: Inputs {
                        valve_opening: vec![1.0; n_valves],
                        ..Inputs::default()
                    },
                }
            }
            PlantConfig::Full(f) => {
                if physics != PhysicsMode::Nonlinear {
                    return Err(ConfigError::Needs {
                        field: "physics = \"linear\"".into(),
                        needs: "the half car (the full car is stepped nonlinear only)",
                    });
                }
                let model = FullCarModel::new(f)?;
                let n_valves = model.n_valves();
                Self::Full {
                    sim: Box::new(FullCarSimulator::new(model, control_dt)?),
                    inputs: FullInputs {
                        valve_opening: vec![1.0; n_valves],
                        ..FullInputs::default()
                    },
                    power: 0.0,
                }
            }
        })
    }

    /// Corners: 2 (half car) or 4 (full car).
    pub fn corners(&self) -> usize {
        self.kind().corners()
    }

    /// Which car it is.
    pub fn kind(&self) -> CarKind {
        match self {
            Self::Half { .. } => CarKind::HalfCar,
            Self::Full { .. } => CarKind::FullCar,
        }
    }

    /// The half car's simulator, if it is one (oracles and model-based designs read it).
    pub fn half_car(&self) -> Option<&Simulator> {
        match self {
            Self::Half { sim, .. } => Some(sim.as_ref()),
            Self::Full { .. } => None,
        }
    }

    /// The full car's simulator, if it is one.
    pub fn full_car(&self) -> Option<&FullCarSimulator> {
        match self {
            Self::Half { .. } => None,
            Self::Full { sim, .. } => Some(sim.as_ref()),
        }
    }

    /// Mechanical coordinates `n_q` (the velocities follow them in the state).
    pub fn n_q(&self) -> usize {
        match self {
            Self::Half { sim, .. } => sim.model().layout().n_q,
            Self::Full { sim, .. } => sim.model().layout().n_q,
        }
    }

    /// Drivable valves.
    pub fn n_valves(&self) -> usize {
        match self {
            Self::Half { sim, .. } => sim.model().n_valves(),
            Self::Full { sim, .. } => sim.model().n_valves(),
        }
    }

    /// Smallest opening of each drivable valve [–].
    pub fn valve_min_openings(&self) -> Vec<f64> {
        match self {
            Self::Half { sim, .. } => sim.model().valve_min_openings(),
            Self::Full { sim, .. } => sim.model().valve_min_openings(),
        }
    }

    /// Chamber nodes of the strut cylinders, `[lower, upper]` per corner, if every strut
    /// carries one.
    pub fn strut_chamber_nodes(&self) -> Option<Vec<usize>> {
        match self {
            Self::Half { sim, .. } => sim.model().strut_chamber_nodes().map(|n| n.to_vec()),
            Self::Full { sim, .. } => sim.model().strut_chamber_nodes(),
        }
    }

    /// Equilibrium pressure of node `j` [Pa absolute].
    pub fn initial_pressure(&self, j: usize) -> f64 {
        match self {
            Self::Half { sim, .. } => sim.model().initial_pressure(j),
            Self::Full { sim, .. } => sim.model().initial_pressure(j),
        }
    }

    /// Static tyre loads [N], per corner.
    pub fn static_tyre_loads(&self) -> Vec<f64> {
        match self {
            Self::Half { sim, .. } => sim.model().config().vehicle.static_tyre_loads().to_vec(),
            Self::Full { sim, .. } => sim.model().static_tyre_loads().to_vec(),
        }
    }

    /// Half tracks `[left, right]` [m] (the full car's front axle: each axle's struts sit
    /// symmetrically by construction).
    pub fn half_tracks(&self) -> [f64; 2] {
        match self {
            Self::Half { sim, .. } => {
                let v = &sim.model().config().vehicle;
                [v.half_track_left, v.half_track_right]
            }
            Self::Full { sim, .. } => {
                let half = 0.5 * sim.model().vehicle().track_front;
                [half, half]
            }
        }
    }

    /// Displacement scales of the body coordinates `[heave, roll, pitch?]` for an initial
    /// displacement of σ metres at the body's corners: 1, 1/half track (the full car's front)
    /// and (full car) 2/wheelbase.
    pub fn body_scales(&self) -> Vec<f64> {
        match self {
            Self::Half { sim, .. } => {
                vec![1.0, 1.0 / sim.model().config().vehicle.half_track_left]
            }
            Self::Full { sim, .. } => {
                let v = sim.model().vehicle();
                vec![1.0, 2.0 / v.track_front, 2.0 / v.wheelbase()]
            }
        }
    }

    /// The integrator stepping the nonlinear model (`rk4`, `rosenbrock-w`, `exponential`).
    pub fn integrator(&self) -> &'static str {
        match self {
            Self::Half { sim, .. } => sim.integrator().name(),
            Self::Full { sim, .. } => sim.integrator(),
        }
    }

    /// Sub-steps accepted and rejected in the last control step.
    pub fn last_substeps(&self) -> (usize, usize) {
        match self {
            Self::Half { sim, .. } => (sim.substeps(), sim.rejected_substeps()),
            Self::Full { sim, .. } => sim.last_substeps(),
        }
    }

    /// Back to static equilibrium at time 0, position 0.
    pub fn reset(&mut self) {
        match self {
            Self::Half { sim, .. } => sim.reset(),
            Self::Full { sim, power, .. } => {
                sim.reset();
                *power = 0.0;
            }
        }
    }

    /// The state vector.
    pub fn state(&self) -> &[f64] {
        match self {
            Self::Half { sim, .. } => sim.state(),
            Self::Full { sim, .. } => sim.state(),
        }
    }

    /// Fluid content per closed circuit now [m³] (empty without hydraulics).
    pub fn circuit_contents(&self) -> Vec<f64> {
        match self {
            Self::Half { sim, .. } => sim.model().circuit_contents(sim.state()),
            Self::Full { sim, .. } => sim.model().circuit_contents(sim.state()),
        }
    }

    /// Replaces the state (finite, of the state's length).
    pub fn set_state(&mut self, x: &[f64]) -> Result<(), SimError> {
        match self {
            Self::Half { sim, .. } => sim.set_state(x),
            Self::Full { sim, .. } => sim.set_state(x),
        }
    }

    /// Simulation time [s].
    pub fn time(&self) -> f64 {
        match self {
            Self::Half { sim, .. } => sim.time(),
            Self::Full { sim, .. } => sim.time(),
        }
    }

    /// Distance travelled (the full car's front axle) [m].
    pub fn position(&self) -> f64 {
        match self {
            Self::Half { sim, .. } => sim.position(),
            Self::Full { sim, .. } => sim.position(),
        }
    }

    /// The active forces of the next step [N], per corner.
    pub fn force_mut(&mut self) -> &mut [f64] {
        match self {
            Self::Half { inputs, .. } => &mut inputs.force,
            Self::Full { inputs, .. } => &mut inputs.force,
        }
    }

    /// The active forces held over the next step [N], per corner (the last step's, until
    /// changed).
    pub fn acting_force(&self) -> &[f64] {
        match self {
            Self::Half { inputs, .. } => &inputs.force,
            Self::Full { inputs, .. } => &inputs.force,
        }
    }

    /// The valve openings of the next step [–].
    pub fn valve_opening_mut(&mut self) -> &mut [f64] {
        match self {
            Self::Half { inputs, .. } => &mut inputs.valve_opening,
            Self::Full { inputs, .. } => &mut inputs.valve_opening,
        }
    }

    /// Sets the lateral acceleration of the next step [m/s²].
    pub fn set_lateral_acc(&mut self, a_y: f64) {
        match self {
            Self::Half { inputs, .. } => inputs.lateral_acc = a_y,
            Self::Full { inputs, .. } => inputs.lateral_acc = a_y,
        }
    }

    /// Zero forces, open valves, no lateral acceleration.
    pub fn clear_inputs(&mut self) {
        self.force_mut().iter_mut().for_each(|f| *f = 0.0);
        self.valve_opening_mut().iter_mut().for_each(|o| *o = 1.0);
        self.set_lateral_acc(0.0);
    }

    /// Advances one control step over `road` at `speed` [m/s] with the held inputs.
    pub fn step(&mut self, road: &mut dyn Road, speed: f64) -> Result<(), SimError> {
        match self {
            Self::Half { sim, inputs } => sim.step(inputs, road, speed).map(|_| ()),
            Self::Full { sim, inputs, power } => {
                let s = sim.step(inputs, road, speed)?;
                *power = -(0..4)
                    .map(|i| inputs.force[i] * s.travel_rate[i])
                    .sum::<f64>();
                Ok(())
            }
        }
    }

    /// Strut travels [m].
    pub fn travel(&self) -> &[f64] {
        match self {
            Self::Half { sim, .. } => &sim.signals().travel,
            Self::Full { sim, .. } => &sim.signals().travel,
        }
    }

    /// Strut travel rates [m/s].
    pub fn travel_rate(&self) -> &[f64] {
        match self {
            Self::Half { sim, .. } => &sim.signals().travel_rate,
            Self::Full { sim, .. } => &sim.signals().travel_rate,
        }
    }

    /// Tyre loads [N].
    pub fn tyre_load(&self) -> &[f64] {
        match self {
            Self::Half { sim, .. } => &sim.signals().tyre_load,
            Self::Full { sim, .. } => &sim.signals().tyre_load,
        }
    }

    /// Active forces applied in the last step [N].
    pub fn force(&self) -> &[f64] {
        match self {
            Self::Half { sim, .. } => &sim.signals().force,
            Self::Full { sim, .. } => &sim.signals().force,
        }
    }

    /// Node pressures [Pa absolute].
    pub fn pressure(&self) -> &[f64] {
        match self {
            Self::Half { sim, .. } => &sim.signals().pressure,
            Self::Full { sim, .. } => &sim.signals().pressure,
        }
    }

    /// Nodes holding a cavity.
    pub fn cavitated_nodes(&self) -> usize {
        match self {
            Self::Half { sim, .. } => sim.signals().cavitated_nodes,
            Self::Full { sim, .. } => sim.signals().cavitated_nodes,
        }
    }

    /// Body accelerations `[heave [m/s²], roll [rad/s²], pitch [rad/s²]]` (pitch 0 on the
    /// half car).
    pub fn body_acc(&self) -> [f64; 3] {
        match self {
            Self::Half { sim, .. } => {
                let s = sim.signals();
                [s.acc_body, s.acc_roll, 0.0]
            }
            Self::Full { sim, .. } => {
                let s = sim.signals();
                [s.acc_heave, s.acc_roll, s.acc_pitch]
            }
        }
    }

    /// This step's signals as the metrics read them.
    pub fn sample(&self) -> RideSample<'_> {
        match self {
            Self::Half { sim, .. } => RideSample::half_car(sim.state(), sim.signals()),
            Self::Full { sim, power, .. } => {
                let (x, s) = (sim.state(), sim.signals());
                let nq = sim.model().layout().n_q;
                RideSample {
                    heave: x[0],
                    roll: x[1],
                    pitch: x[2],
                    acc_heave: s.acc_heave,
                    acc_roll: s.acc_roll,
                    acc_pitch: Some(s.acc_pitch),
                    roll_rate: x[nq + 1],
                    wheel: &x[3..7],
                    travel: &s.travel,
                    tyre_load: &s.tyre_load,
                    force: &s.force,
                    pressure: &s.pressure,
                    cavitated_nodes: s.cavitated_nodes,
                    actuator_power: *power,
                }
            }
        }
    }
}
