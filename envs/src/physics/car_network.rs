//! What the half and the full car's models share: the hydraulic network (if any), its
//! coupling to the mechanical coordinates, and where it sits in the state
//! `x = [q | q̇ | L | Q]` (node contents `L` [m³], inertial pipe flows `Q` [m³/s]); both models
//! dereference to it, so its accessors read the same on either car.
use super::coupling::{Coupling, Scratch};
use super::hydraulic_network::HydraulicNetwork;
use super::model::StateLayout;
use crate::error::SimError;

/// A car's hydraulic network placed in its state vector.
#[derive(Clone, Debug)]
pub struct CarNetwork {
    pub(crate) network: Option<HydraulicNetwork>,
    pub(crate) coupling: Coupling,
    pub(crate) layout: StateLayout,
    /// Struts (corners) the network's strut cylinders may mount on: 2 or 4.
    corners: usize,
}

impl CarNetwork {
    /// The state layout of `n_q` mechanical coordinates and `network`, coupled by `coupling`
    /// (none without a network: [`Coupling`] with no cylinders), on a car of `corners`
    /// struts.
    pub(crate) fn new(
        network: Option<HydraulicNetwork>,
        coupling: Option<Coupling>,
        n_q: usize,
        corners: usize,
    ) -> Self {
        let layout = StateLayout {
            n_q,
            n_nodes: network.as_ref().map_or(0, |n| n.nodes.len()),
            n_flows: network.as_ref().map_or(0, |n| {
                n.pipes.iter().filter(|p| p.inertance.is_some()).count()
            }),
        };
        let coupling = coupling.unwrap_or_else(|| Coupling {
            cylinders: Vec::new(),
            area_matrix: Vec::new(),
            static_force: vec![0.0; n_q],
        });
        Self {
            network,
            coupling,
            layout,
            corners,
        }
    }

    /// Where each quantity sits in the state vector.
    pub fn layout(&self) -> &StateLayout {
        &self.layout
    }

    /// Node names in state order (empty without hydraulics).
    pub fn node_names(&self) -> Vec<&str> {
        self.network.as_ref().map_or(Vec::new(), |n| {
            n.nodes.iter().map(|n| n.name.as_str()).collect()
        })
    }

    /// Number of drivable valves.
    pub fn n_valves(&self) -> usize {
        self.network.as_ref().map_or(0, |n| n.n_valves)
    }

    /// Number of closed fluid circuits (0 without hydraulics).
    pub fn n_circuits(&self) -> usize {
        self.network.as_ref().map_or(0, |n| n.n_circuits)
    }

    /// Chamber nodes of the strut cylinders, `[lower, upper]` per corner in corner order, if
    /// every strut carries a cylinder.
    pub fn strut_chamber_nodes(&self) -> Option<Vec<usize>> {
        self.network.as_ref()?.strut_chamber_nodes(self.corners)
    }

    /// Initial (equilibrium) pressure of node `j` [Pa absolute] (0 without hydraulics).
    pub fn initial_pressure(&self, j: usize) -> f64 {
        self.network.as_ref().map_or(0.0, |n| n.nodes[j].p0)
    }

    /// Smallest opening of each drivable valve, in valve order [–].
    pub fn valve_min_openings(&self) -> Vec<f64> {
        self.network
            .as_ref()
            .map_or(Vec::new(), |n| n.valve_min_openings())
    }

    /// Node indices of each closed circuit (empty without hydraulics).
    pub fn circuit_nodes(&self) -> Vec<Vec<usize>> {
        self.network
            .as_ref()
            .map_or(Vec::new(), |n| n.circuit_nodes())
    }

    /// The state at static equilibrium: zero displacements and flows, initial contents.
    pub fn equilibrium(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.layout.len()];
        if let Some(net) = &self.network {
            let off = self.layout.content();
            for (j, n) in net.nodes.iter().enumerate() {
                x[off + j] = n.content0;
            }
        }
        x
    }

    /// Total fluid content of each closed circuit at state `x` [m³].
    pub fn circuit_contents(&self, x: &[f64]) -> Vec<f64> {
        let Some(net) = &self.network else {
            return Vec::new();
        };
        let mut c = vec![0.0; net.n_circuits];
        for (j, n) in net.nodes.iter().enumerate() {
            c[n.circuit] += x[self.layout.content() + j];
        }
        c
    }

    /// Per-state scales with each node's content scale at its liquid compliance (the half
    /// car's RK4 error norm and its LQR, H2 and envelope design scaling): 1 mm (or mrad),
    /// 1 cm/s, the content that moves a liquid-stiff node by 1 bar, 10 cm³/s of pipe flow.
    pub fn error_scales(&self) -> Vec<f64> {
        let lay = &self.layout;
        let mut s = vec![1e-3; lay.n_q];
        s.extend(std::iter::repeat_n(1e-2, lay.n_q));
        if let Some(net) = &self.network {
            s.extend(net.nodes.iter().map(|n| 1e5 * n.law.compliance));
        }
        s.extend(std::iter::repeat_n(1e-5, lay.n_flows));
        s
    }

    /// [`Self::error_scales`] with each node's content scale at the larger of its
    /// liquid and its tangent compliance at `p₀` (gas and air included): the content that
    /// moves the node by 1 bar where it sits, so an accumulator's gas volume is not held to
    /// the liquid's 1-bar content. The error norm of the Rosenbrock-W and exponential
    /// integrators (both cars), the full car's finite differences and its LQR scaling.
    pub fn tangent_error_scales(&self) -> Vec<f64> {
        let mut s = self.error_scales();
        if let Some(net) = &self.network {
            let off = self.layout.content();
            for (j, n) in net.nodes.iter().enumerate() {
                s[off + j] = 1e5 * n.law.compliance.max(n.law.tangent_compliance(n.p0));
            }
        }
        s
    }

    /// Checks a step's valve openings: none (fully open) or one per drivable valve, each
    /// finite.
    pub(crate) fn check_valve_opening(&self, opening: &[f64]) -> Result<(), SimError> {
        let nv = self.n_valves();
        if !opening.is_empty() && opening.len() != nv {
            return Err(SimError::WrongLength {
                field: "valve_opening",
                got: opening.len(),
                expected: nv,
            });
        }
        match opening.iter().find(|o| !o.is_finite()) {
            Some(&bad) => Err(SimError::NonFiniteInput {
                field: "valve_opening",
                value: bad,
            }),
            None => Ok(()),
        }
    }

    /// Scratch buffers for one right-hand-side evaluation.
    pub(crate) fn scratch(&self) -> Scratch {
        self.coupling
            .scratch(self.network.as_ref(), self.layout.n_q)
    }
}
