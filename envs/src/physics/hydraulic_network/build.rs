//! Validation and assembly of a network from its preset: names, free pistons, node volumes,
//! closed circuits and the node laws at their equilibrium ([`HydraulicConfig::build`]).
use std::collections::HashMap;

use super::network::{FreePiston, HydraulicNetwork, Node, Pipe};
use super::HydraulicConfig;
use crate::error::ConfigError;
use crate::limits::{positive_at_most, within};
use crate::physics::fluid::NodeLaw;

pub(super) fn index_of(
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
