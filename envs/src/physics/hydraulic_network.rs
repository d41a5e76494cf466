//! The generic hydraulic network: lumped fluid nodes (fluid content as state), laminar pipes
//! with inertance (eq 11 of the paper), valves with a drivable opening, gas accumulators, free
//! (balancing) pistons, and cylinders tied to the mechanics by one signed area matrix `G`.
//!
//! Geometry: node volume `V = V₀ + G q` (q the mechanical coordinates); the forces on the
//! mechanics are `F = Gᵀ (p − p_atm) − F_static`, so piston work and fluid energy balance by
//! construction. Every HIS layout is a [`HydraulicConfig`] (see `envs/presets/`).
use std::collections::HashMap;
use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::fluid::{FluidConfig, NodeLaw};
use crate::error::{non_negative, ConfigError};
use crate::limits::{positive_at_most, within};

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

/// What a cylinder's piston and barrel are attached to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Mount {
    /// Barrel on the wheel hub, rod on the body: piston displacement `d = −s`.
    Strut(usize),
    /// Barrel on the body, free piston `i`: `d = w − (x_s + y_mount θ)`.
    FreePiston(usize),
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

/// One node of the built network.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub name: String,
    pub law: NodeLaw,
    /// Geometric volume at equilibrium [m³].
    pub v0: f64,
    /// Accumulator shell volume [m³] (0 if none).
    pub v_acc: f64,
    /// Content at equilibrium [m³].
    pub content0: f64,
    /// Pressure at equilibrium [Pa].
    pub p0: f64,
    /// Index of the closed circuit (connected component) it belongs to.
    pub circuit: usize,
}

/// One pipe of the built network.
#[derive(Clone, Debug)]
pub(crate) struct Pipe {
    pub from: usize,
    pub to: usize,
    /// Laminar resistance [Pa·s/m³].
    pub resistance: f64,
    /// Inertance [kg/m⁴], `None` when the flow is algebraic.
    pub inertance: Option<f64>,
    /// `Re = re_per_flow · |Q|` when the turbulent correction is on.
    pub re_per_flow: Option<f64>,
    /// Index into the valve inputs, with the valve.
    pub valve: Option<(usize, ValveConfig)>,
}

/// One cylinder (its piston coordinate) of the built network.
#[derive(Clone, Debug)]
pub(crate) struct Cylinder {
    pub mount: Mount,
    pub viscous: f64,
    pub coulomb: f64,
    pub friction_velocity: f64,
}

/// One free piston of the built network.
#[derive(Clone, Debug)]
pub(crate) struct FreePiston {
    pub name: String,
    pub mass: f64,
    pub mount_y: f64,
    pub travel_limit: f64,
    pub stop_stiffness: f64,
}

/// A validated network ready for simulation.
#[derive(Clone, Debug)]
pub(crate) struct HydraulicNetwork {
    pub fluid: FluidConfig,
    pub nodes: Vec<Node>,
    pub pipes: Vec<Pipe>,
    pub cylinders: Vec<Cylinder>,
    pub pistons: Vec<FreePiston>,
    /// Chamber entries `(node, cylinder, dV/dd)` [m²]: lower `+A₁`, upper `−A₂`.
    pub chambers: Vec<(usize, usize, f64)>,
    /// Number of valves (semi-active inputs).
    pub n_valves: usize,
    /// Number of closed circuits.
    pub n_circuits: usize,
}

fn index_of(
    names: &HashMap<String, usize>,
    field: String,
    name: &str,
) -> Result<usize, ConfigError> {
    names.get(name).copied().ok_or_else(|| {
        let mut accepted: Vec<&str> = names.keys().map(String::as_str).collect();
        accepted.sort_unstable();
        ConfigError::UnknownName {
            field,
            value: name.to_string(),
            accepted: accepted.join(", "),
        }
    })
}

fn unique_names<'a>(
    field: &str,
    names: impl Iterator<Item = &'a String>,
) -> Result<HashMap<String, usize>, ConfigError> {
    let mut map = HashMap::new();
    for (i, n) in names.enumerate() {
        if map.insert(n.clone(), i).is_some() {
            return Err(ConfigError::Duplicate {
                field: field.into(),
                value: n.clone(),
            });
        }
    }
    Ok(map)
}

impl HydraulicConfig {
    /// Validates and builds the network on the car's struts: `struts` names each mount a
    /// cylinder may name (`strut_l`, …) with its strut's travel limit [m], in corner order.
    pub(crate) fn build(&self, struts: &[(&str, f64)]) -> Result<HydraulicNetwork, ConfigError> {
        let fluid = &self.fluid;
        fluid.validate()?;
        if self.nodes.is_empty() {
            return Err(ConfigError::Network(
                "a hydraulic network needs nodes".into(),
            ));
        }
        let node_idx = unique_names("hydraulics.nodes.name", self.nodes.iter().map(|n| &n.name))?;
        let piston_idx = unique_names(
            "hydraulics.free_pistons.name",
            self.free_pistons.iter().map(|p| &p.name),
        )?;
        unique_names(
            "hydraulics.cylinders.name",
            self.cylinders.iter().map(|c| &c.name),
        )?;
        let pistons = self.built_pistons()?;
        // node geometric volumes: dead volume + chambers at mid-stroke + half of each pipe
        let mut v0 = self.dead_volumes()?;
        let (cylinders, chambers) =
            self.built_cylinders(struts, &node_idx, &piston_idx, &pistons, &mut v0)?;
        let (pipes, n_valves) = self.built_pipes(&node_idx, &mut v0)?;
        let (circuit_of, n_circuits) = self.circuits(&pipes)?;
        let nodes = self.built_nodes(&v0, &circuit_of)?;
        let network = HydraulicNetwork {
            fluid: fluid.clone(),
            nodes,
            pipes,
            cylinders,
            pistons,
            chambers,
            n_valves,
            n_circuits,
        };
        network.check_free_pistons_balanced()?;
        Ok(network)
    }

    /// The free pistons, each checked.
    fn built_pistons(&self) -> Result<Vec<FreePiston>, ConfigError> {
        let mut pistons = Vec::new();
        for (i, p) in self.free_pistons.iter().enumerate() {
            let f = |s: &str| format!("hydraulics.free_pistons[{i}].{s}");
            positive_at_most(f("mass"), p.mass, 100.0, "(0, 100] kg")?;
            positive_at_most(f("travel_limit"), p.travel_limit, 0.5, "(0, 0.5] m")?;
            within(
                f("stop_stiffness"),
                p.stop_stiffness,
                0.0,
                1e8,
                "[0, 1e8] N/m",
            )?;
            if !p.mount_y.is_finite() {
                return Err(ConfigError::OutOfRange {
                    field: f("mount_y"),
                    value: p.mount_y,
                    accepted: "a finite lateral position",
                });
            }
            pistons.push(FreePiston {
                name: p.name.clone(),
                mass: p.mass,
                mount_y: p.mount_y,
                travel_limit: p.travel_limit,
                stop_stiffness: p.stop_stiffness,
            });
        }
        Ok(pistons)
    }

    /// Checks every node; their dead volumes [m³], to which chambers and pipes add.
    fn dead_volumes(&self) -> Result<Vec<f64>, ConfigError> {
        let fluid = &self.fluid;
        let mut v0: Vec<f64> = Vec::with_capacity(self.nodes.len());
        for (i, n) in self.nodes.iter().enumerate() {
            within(
                format!("hydraulics.nodes[{i}].dead_volume"),
                n.dead_volume,
                0.0,
                0.01,
                "[0, 0.01] m^3",
            )?;
            positive_at_most(
                format!("hydraulics.nodes[{i}].initial_pressure"),
                n.initial_pressure,
                5e7,
                "(0, 50] MPa",
            )?;
            if n.initial_pressure < fluid.air_release_pressure {
                return Err(ConfigError::OutOfRange {
                    field: format!("hydraulics.nodes[{i}].initial_pressure"),
                    value: n.initial_pressure,
                    accepted: "at or above hydraulics.fluid.air_release_pressure",
                });
            }
            if let Some(a) = &n.accumulator {
                positive_at_most(
                    format!("hydraulics.nodes[{i}].accumulator.volume"),
                    a.volume,
                    0.01,
                    "(0, 0.01] m^3",
                )?;
                positive_at_most(
                    format!("hydraulics.nodes[{i}].accumulator.precharge"),
                    a.precharge,
                    5e7,
                    "(0, 50] MPa",
                )?;
                if !(1.0..=1.67).contains(&a.polytropic_index) {
                    return Err(ConfigError::OutOfRange {
                        field: format!("hydraulics.nodes[{i}].accumulator.polytropic_index"),
                        value: a.polytropic_index,
                        accepted: "[1, 1.67] (1 isothermal, 1.4 adiabatic nitrogen)",
                    });
                }
            }
            v0.push(n.dead_volume);
        }
        Ok(v0)
    }

    /// The cylinders on their mounts and their chamber entries `(node, cylinder, dV/dd)`, each
    /// checked (and every free piston driving exactly one); adds each chamber at mid-stroke to
    /// its node's volume `v0`.
    fn built_cylinders(
        &self,
        struts: &[(&str, f64)],
        node_idx: &HashMap<String, usize>,
        piston_idx: &HashMap<String, usize>,
        pistons: &[FreePiston],
        v0: &mut [f64],
    ) -> Result<CylindersAndChambers, ConfigError> {
        let mut cylinders = Vec::new();
        let mut chambers = Vec::new();
        for (i, c) in self.cylinders.iter().enumerate() {
            let f = |s: &str| format!("hydraulics.cylinders[{i}].{s}");
            positive_at_most(f("bore"), c.bore, 0.2, "(0, 0.2] m")?;
            non_negative(f("rod"), c.rod)?;
            positive_at_most(f("stroke"), c.stroke, 1.0, "(0, 1] m")?;
            within(
                f("viscous_friction"),
                c.viscous_friction,
                0.0,
                1e5,
                "[0, 1e5] N s/m",
            )?;
            within(
                f("coulomb_friction"),
                c.coulomb_friction,
                0.0,
                1e4,
                "[0, 1e4] N",
            )?;
            positive_at_most(
                f("friction_velocity"),
                c.friction_velocity,
                1.0,
                "(0, 1] m/s",
            )?;
            if c.rod >= c.bore {
                return Err(ConfigError::OutOfRange {
                    field: f("rod"),
                    value: c.rod,
                    accepted: "smaller than the bore",
                });
            }
            let name = c.mount.as_str();
            let mount = match struts.iter().position(|&(s, _)| s == name) {
                Some(corner) => Mount::Strut(corner),
                None => match piston_idx.get(name) {
                    Some(&p) => Mount::FreePiston(p),
                    None => {
                        let mut pistons: Vec<&str> =
                            piston_idx.keys().map(String::as_str).collect();
                        pistons.sort_unstable();
                        let acc: Vec<&str> =
                            struts.iter().map(|&(s, _)| s).chain(pistons).collect();
                        return Err(ConfigError::UnknownName {
                            field: f("mount"),
                            value: name.into(),
                            accepted: acc.join(", "),
                        });
                    }
                },
            };
            let travel = match mount {
                Mount::Strut(corner) => struts[corner].1,
                Mount::FreePiston(p) => pistons[p].travel_limit,
            };
            if travel >= 0.5 * c.stroke {
                return Err(ConfigError::OutOfRange {
                    field: f("stroke"),
                    value: c.stroke,
                    accepted: "more than twice the travel limit of its mount",
                });
            }
            let a1 = 0.25 * PI * c.bore * c.bore;
            let a2 = 0.25 * PI * (c.bore * c.bore - c.rod * c.rod);
            let lower = index_of(node_idx, f("lower"), &c.lower)?;
            let upper = index_of(node_idx, f("upper"), &c.upper)?;
            if lower == upper {
                return Err(ConfigError::Network(format!(
                    "cylinder {:?} has both chambers on node {:?}",
                    c.name, c.lower
                )));
            }
            let half = 0.5 * c.stroke;
            v0[lower] += a1 * half;
            v0[upper] += a2 * half;
            chambers.push((lower, i, a1));
            chambers.push((upper, i, -a2));
            cylinders.push(Cylinder {
                mount,
                viscous: c.viscous_friction,
                coulomb: c.coulomb_friction,
                friction_velocity: c.friction_velocity,
            });
        }
        for (p, piston) in pistons.iter().enumerate() {
            let n = cylinders
                .iter()
                .filter(|c| c.mount == Mount::FreePiston(p))
                .count();
            if n != 1 {
                return Err(ConfigError::Network(format!(
                    "free piston {:?} must drive exactly one cylinder, found {n}",
                    piston.name
                )));
            }
        }
        Ok((cylinders, chambers))
    }

    /// The pipes (with their valves) and the number of valves, each checked; adds half of each
    /// pipe's volume to each end node's `v0`.
    fn built_pipes(
        &self,
        node_idx: &HashMap<String, usize>,
        v0: &mut [f64],
    ) -> Result<(Vec<Pipe>, usize), ConfigError> {
        let fluid = &self.fluid;
        let mu = fluid.dynamic_viscosity();
        let mut pipes = Vec::new();
        let mut n_valves = 0;
        for (i, p) in self.pipes.iter().enumerate() {
            let f = |s: &str| format!("hydraulics.pipes[{i}].{s}");
            positive_at_most(f("length"), p.length, 20.0, "(0, 20] m")?;
            positive_at_most(f("diameter"), p.diameter, 0.1, "(0, 0.1] m")?;
            let from = index_of(node_idx, f("from"), &p.from)?;
            let to = index_of(node_idx, f("to"), &p.to)?;
            if from == to {
                return Err(ConfigError::Network(format!(
                    "pipe {i} connects node {:?} to itself",
                    p.from
                )));
            }
            let area = 0.25 * PI * p.diameter * p.diameter;
            let resistance = 128.0 * mu * p.length / (PI * p.diameter.powi(4));
            let valve = match &p.valve {
                Some(v) => {
                    check_valve(i, v, p.inertance)?;
                    n_valves += 1;
                    Some((n_valves - 1, v.clone()))
                }
                None => None,
            };
            if !p.inertance {
                let linear = resistance + valve.as_ref().map_or(0.0, |(_, v)| v.linear);
                if linear <= 0.0 {
                    return Err(ConfigError::Network(format!(
                        "pipe {i} without inertance needs a linear resistance > 0 \
                         (viscosity or valve.linear)"
                    )));
                }
                if p.turbulent {
                    return Err(ConfigError::Network(format!(
                        "pipe {i}: the turbulent correction needs inertance = true"
                    )));
                }
            }
            let half = 0.5 * area * p.length;
            v0[from] += half;
            v0[to] += half;
            pipes.push(Pipe {
                from,
                to,
                resistance,
                inertance: p.inertance.then(|| fluid.density * p.length / area),
                re_per_flow: (p.turbulent && fluid.kinematic_viscosity > 0.0)
                    .then(|| 4.0 / (PI * p.diameter * fluid.kinematic_viscosity)),
                valve,
            });
        }
        Ok((pipes, n_valves))
    }

    /// The closed circuit of each node (connected components over the pipes, numbered in node
    /// order) and their number; pipes must join equal initial pressures.
    fn circuits(&self, pipes: &[Pipe]) -> Result<(Vec<usize>, usize), ConfigError> {
        let mut circuit: Vec<usize> = (0..self.nodes.len()).collect();
        fn root(c: &mut [usize], mut i: usize) -> usize {
            while c[i] != i {
                c[i] = c[c[i]];
                i = c[i];
            }
            i
        }
        for (i, p) in pipes.iter().enumerate() {
            let (pa, pb) = (
                self.nodes[p.from].initial_pressure,
                self.nodes[p.to].initial_pressure,
            );
            if (pa - pb).abs() > 1e-9 * pa.max(pb) {
                return Err(ConfigError::Network(format!(
                    "pipe {i} joins nodes {:?} ({pa} Pa) and {:?} ({pb} Pa): nodes joined by a \
                     pipe must share the initial pressure",
                    self.nodes[p.from].name, self.nodes[p.to].name
                )));
            }
            let (a, b) = (root(&mut circuit, p.from), root(&mut circuit, p.to));
            circuit[a] = b;
        }
        let mut ids: HashMap<usize, usize> = HashMap::new();
        let mut circuit_of = Vec::with_capacity(self.nodes.len());
        for i in 0..self.nodes.len() {
            let r = root(&mut circuit, i);
            let next = ids.len();
            circuit_of.push(*ids.entry(r).or_insert(next));
        }
        Ok((circuit_of, ids.len()))
    }

    /// The built nodes at their volumes `v0` and circuits.
    fn built_nodes(&self, v0: &[f64], circuit_of: &[usize]) -> Result<Vec<Node>, ConfigError> {
        let fluid = &self.fluid;
        let mut nodes = Vec::new();
        for (i, n) in self.nodes.iter().enumerate() {
            if v0[i] <= 0.0 {
                return Err(ConfigError::Network(format!(
                    "node {:?} has no volume: attach a chamber, a pipe or a dead_volume",
                    n.name
                )));
            }
            let (v_acc, pre, index) = n.accumulator.as_ref().map_or((0.0, 0.0, 1.0), |a| {
                (a.volume, a.precharge, a.polytropic_index)
            });
            let law = NodeLaw::new(fluid, v0[i], v_acc, pre, index);
            let content0 = v0[i] + v_acc - law.free_volume(n.initial_pressure);
            nodes.push(Node {
                name: n.name.clone(),
                law,
                v0: v0[i],
                v_acc,
                content0,
                p0: n.initial_pressure,
                circuit: circuit_of[i],
            });
        }
        Ok(nodes)
    }
}

/// Checks the valve of pipe `i` (`inertance`: the pipe's flow has inertance).
fn check_valve(i: usize, v: &ValveConfig, inertance: bool) -> Result<(), ConfigError> {
    let f = |s: &str| format!("hydraulics.pipes[{i}].{s}");
    within(f("valve.linear"), v.linear, 0.0, 1e13, "[0, 1e13] Pa s/m^3")?;
    within(
        f("valve.quadratic"),
        v.quadratic,
        0.0,
        1e16,
        "[0, 1e16] Pa s^2/m^6",
    )?;
    if !(v.min_opening > 0.0 && v.min_opening <= 1.0) {
        return Err(ConfigError::OutOfRange {
            field: f("valve.min_opening"),
            value: v.min_opening,
            accepted: "(0, 1]",
        });
    }
    within(
        f("valve.blowoff_linear"),
        v.blowoff_linear,
        0.0,
        1e13,
        "[0, 1e13] Pa s/m^3",
    )?;
    within(
        f("valve.blowoff_quadratic"),
        v.blowoff_quadratic,
        0.0,
        1e16,
        "[0, 1e16] Pa s^2/m^6",
    )?;
    if let Some(p_bo) = v.blowoff_pressure {
        positive_at_most(f("valve.blowoff_pressure"), p_bo, 5e7, "(0, 50] MPa")?;
        if v.linear + v.quadratic <= 0.0 {
            return Err(ConfigError::Network(format!(
                "pipe {i}: a blow-off valve needs a bleed (valve.linear or \
                     valve.quadratic > 0) to reach its cracking pressure"
            )));
        }
        if !inertance {
            return Err(ConfigError::Network(format!(
                "pipe {i}: a blow-off valve needs inertance = true"
            )));
        }
    }
    Ok(())
}

/// The built cylinders and their chamber entries `(node, cylinder, dV/dd)`.
type CylindersAndChambers = (Vec<Cylinder>, Vec<(usize, usize, f64)>);

impl HydraulicNetwork {
    /// Chamber nodes of the strut cylinders, two per strut in strut order `[lower, upper]`,
    /// if each of the `struts` struts carries a cylinder.
    pub fn strut_chamber_nodes(&self, struts: usize) -> Option<Vec<usize>> {
        let mut nodes = vec![None; 2 * struts];
        for (c, cyl) in self.cylinders.iter().enumerate() {
            if let Mount::Strut(corner) = cyl.mount {
                for &(node, cc, area) in &self.chambers {
                    if cc == c {
                        nodes[2 * corner + usize::from(area < 0.0)] = Some(node);
                    }
                }
            }
        }
        nodes.into_iter().collect()
    }

    /// Node indices of each closed circuit.
    pub fn circuit_nodes(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); self.n_circuits];
        for (j, n) in self.nodes.iter().enumerate() {
            out[n.circuit].push(j);
        }
        out
    }

    /// Smallest opening of each drivable valve, in valve order [–].
    pub fn valve_min_openings(&self) -> Vec<f64> {
        let mut out = vec![1.0; self.n_valves];
        for p in &self.pipes {
            if let Some((i, v)) = &p.valve {
                out[*i] = v.min_opening;
            }
        }
        out
    }

    /// Static net force on each cylinder's piston [N] at the initial pressures:
    /// `Σ dV/dd (p₀ − p_atm)`.
    pub fn static_cylinder_forces(&self) -> Vec<f64> {
        let pa = self.fluid.atmospheric_pressure;
        let mut f = vec![0.0; self.cylinders.len()];
        for &(node, cyl, area) in &self.chambers {
            f[cyl] += area * (self.nodes[node].p0 - pa);
        }
        f
    }

    /// A free piston has no spring to carry a static load: its chambers' initial pressures
    /// must balance (`p_lower,g A₁ = p_upper,g A₂`).
    fn check_free_pistons_balanced(&self) -> Result<(), ConfigError> {
        let forces = self.static_cylinder_forces();
        for (c, cyl) in self.cylinders.iter().enumerate() {
            if let Mount::FreePiston(p) = cyl.mount {
                if forces[c].abs() > 0.1 {
                    return Err(ConfigError::Network(format!(
                        "free piston {:?} is not balanced at the initial pressures (net {:.3} N): \
                         set its upper-chamber gauge pressure to A1/A2 times the lower one",
                        self.pistons[p].name, forces[c]
                    )));
                }
            }
        }
        Ok(())
    }
}
