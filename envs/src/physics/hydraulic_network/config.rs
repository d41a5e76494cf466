//! A hydraulic network as a preset writes it: nodes with optional gas accumulators, cylinders,
//! free pistons, pipes and their valves, each with its units and defaults.
use serde::{Deserialize, Serialize};

use crate::physics::fluid::FluidConfig;

/// A hydraulic network as written in a preset.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HydraulicConfig {
    /// The fluid.
    pub fluid: FluidConfig,
    /// Lumped fluid volumes.
    pub nodes: Vec<NodeConfig>,
    /// Double-acting cylinders (rod on the upper side), on a strut or a free piston.
    pub cylinders: Vec<CylinderConfig>,
    /// Free pistons (the paper's volume-balancing cylinders).
    pub free_pistons: Vec<FreePistonConfig>,
    /// Pipes between nodes, optionally with a valve.
    pub pipes: Vec<PipeConfig>,
}

/// A lumped fluid volume: cylinder chambers attached to it, its dead volume, half of each
/// connected pipe, and optionally a gas accumulator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeConfig {
    /// Unique name (CSV column `p_<name>`).
    pub name: String,
    /// Dead volume of ports and fittings [m³].
    #[serde(default)]
    pub dead_volume: f64,
    /// Pressure at static equilibrium [Pa absolute].
    pub initial_pressure: f64,
    /// Optional gas accumulator on the node.
    #[serde(default)]
    pub accumulator: Option<AccumulatorConfig>,
}

/// A gas-charged accumulator: polytropic gas `p V^n = const`, membrane stop at the shell
/// volume (below the precharge the gas keeps the whole shell).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccumulatorConfig {
    /// Shell (maximum gas) volume [m³].
    pub volume: f64,
    /// Gas precharge pressure [Pa absolute].
    pub precharge: f64,
    /// Polytropic index `n` of the gas [–], in [1, 1.67]: 1.4 (adiabatic nitrogen, the
    /// suspension literature's choice for motions faster than heat exchange, e.g. Shock and
    /// Vibration 2021, 5526106, Table 1), 1 for slow (isothermal) processes.
    #[serde(default = "default_polytropic_index")]
    pub polytropic_index: f64,
}

fn default_polytropic_index() -> f64 {
    1.4
}

/// A double-acting cylinder: lower chamber full bore, upper chamber annulus (rod side).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderConfig {
    /// Unique name.
    pub name: String,
    /// The strut it sits on (`strut_l`, `strut_r` on the half car; `strut_fl`, `strut_fr`,
    /// `strut_rl`, `strut_rr` on the full car), or the name of a free piston.
    pub mount: String,
    /// Bore diameter [m].
    pub bore: f64,
    /// Rod diameter [m] (upper chamber).
    pub rod: f64,
    /// Total stroke [m]; the piston starts mid-stroke.
    pub stroke: f64,
    /// Node of the lower (full-bore) chamber.
    pub lower: String,
    /// Node of the upper (annulus) chamber.
    pub upper: String,
    /// Viscous seal friction [N·s/m].
    #[serde(default)]
    pub viscous_friction: f64,
    /// Coulomb seal friction [N], smoothed as the ramp `F_c clamp(v / v_eps, −1, 1)`.
    #[serde(default)]
    pub coulomb_friction: f64,
    /// Smoothing velocity `v_eps` of the Coulomb friction [m/s].
    #[serde(default = "default_friction_velocity")]
    pub friction_velocity: f64,
}

fn default_friction_velocity() -> f64 {
    0.01
}

/// A free piston: its own mass and end stops; the barrel is fixed to the body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreePistonConfig {
    /// Unique name (a cylinder's `mount`).
    pub name: String,
    /// Piston mass [kg].
    pub mass: f64,
    /// Lateral position of the barrel on the body, + right [m].
    pub mount_y: f64,
    /// Travel from mid-stroke at which the end stop engages, ± [m].
    pub travel_limit: f64,
    /// End-stop stiffness [N/m].
    pub stop_stiffness: f64,
}

/// A pipe between two nodes: laminar resistance `R = 128 μ L / (π D⁴)` (eq 11), optional
/// inertance `ρ L / A` (the flow is then a state), optional turbulent (Blasius) correction and
/// optional valve in series.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipeConfig {
    /// Upstream node (positive flow leaves it).
    pub from: String,
    /// Downstream node.
    pub to: String,
    /// Length [m].
    pub length: f64,
    /// Inner diameter [m].
    pub diameter: f64,
    /// Fluid inertance on (flow is a state) or off (flow is algebraic).
    #[serde(default = "yes")]
    pub inertance: bool,
    /// Blasius turbulent correction above Re 2000, blended in up to Re 4000 (needs inertance).
    #[serde(default)]
    pub turbulent: bool,
    /// Optional valve in series.
    #[serde(default)]
    pub valve: Option<ValveConfig>,
}

fn yes() -> bool {
    true
}

/// A damper valve: a bleed `Δp = r Q + c Q|Q|` (laminar leak + sharp-edged orifice,
/// `c = ρ / (2 C_d² A²)`) at full opening, `r/o` and `c/o²` at opening `o`; optionally a
/// spring-loaded blow-off disc that opens once the bleed's pressure drop reaches
/// `p_bo`, beyond which `|Δp| = p_bo + r_bo x + c_bo x²` in the excess flow `x = |Q| − Q_bo`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValveConfig {
    /// Linear (laminar bleed) coefficient `r` at full opening [Pa·s/m³].
    #[serde(default)]
    pub linear: f64,
    /// Quadratic (orifice) coefficient `c` at full opening [Pa·s²/m⁶].
    #[serde(default)]
    pub quadratic: f64,
    /// Blow-off (cracking) pressure drop `p_bo` [Pa]; absent = bleed only.
    #[serde(default)]
    pub blowoff_pressure: Option<f64>,
    /// Linear coefficient `r_bo` of the opened blow-off valve [Pa·s/m³].
    #[serde(default)]
    pub blowoff_linear: f64,
    /// Quadratic (orifice) coefficient `c_bo` of the opened blow-off valve [Pa·s²/m⁶].
    #[serde(default)]
    pub blowoff_quadratic: f64,
    /// Smallest opening the actuator reaches [–], in (0, 1].
    #[serde(default = "default_min_opening")]
    pub min_opening: f64,
}

fn default_min_opening() -> f64 {
    0.05
}
