//! Validation and assembly of the links between the nodes: cylinders on their mounts (struts or
//! free pistons) with their chamber entries, and pipes with their valves; each adds its
//! volume to its nodes'.
use std::collections::HashMap;
use std::f64::consts::PI;

use super::build::index_of;
use super::network::{Cylinder, FreePiston, Mount, Pipe};
use super::{HydraulicConfig, ValveConfig};
use crate::error::{non_negative, ConfigError};
use crate::limits::{positive_at_most, within};

impl HydraulicConfig {
    /// The cylinders on their mounts and their chamber entries `(node, cylinder, dV/dd)`, each
    /// checked (and every free piston driving exactly one); adds each chamber at mid-stroke to
    /// its node's volume `v0`.
    pub(super) fn built_cylinders(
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
    pub(super) fn built_pipes(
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
