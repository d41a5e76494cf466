//! The built network: nodes with their pressure laws, pipes, cylinders on their mounts, free
//! pistons and the chamber entries of the area matrix, and what the cars ask of it.
use super::ValveConfig;
use crate::error::ConfigError;
use crate::physics::fluid::{FluidConfig, NodeLaw};

/// What a cylinder's piston and barrel are attached to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Mount {
    /// Barrel on the wheel hub, rod on the body: piston displacement `d = −s`.
    Strut(usize),
    /// Barrel on the body, free piston `i`: `d = w − (x_s + y_mount θ)`.
    FreePiston(usize),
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
    pub(super) fn check_free_pistons_balanced(&self) -> Result<(), ConfigError> {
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
