//! The generic hydraulic network: lumped fluid nodes (fluid content as state), laminar pipes
//! with inertance (eq 11 of the paper), valves with a drivable opening, gas accumulators, free
//! (balancing) pistons, and cylinders tied to the mechanics by one signed area matrix `G`.
//!
//! Geometry: node volume `V = V₀ + G q` (q the mechanical coordinates); the forces on the
//! mechanics are `F = Gᵀ (p − p_atm) − F_static`, so piston work and fluid energy balance by
//! construction. Every HIS layout is a [`HydraulicConfig`] (see `envs/presets/`).
//!
//! [`config`] holds the preset's tables, [`network`] the built network and what it answers,
//! [`build`] the validation and assembly of nodes, free pistons and circuits, [`links`] that of
//! the cylinders and pipes (with their valves) between the nodes.
pub use config::{
    AccumulatorConfig, CylinderConfig, FreePistonConfig, HydraulicConfig, NodeConfig, PipeConfig,
    ValveConfig,
};
pub(crate) use network::{FreePiston, HydraulicNetwork, Mount};

mod build;
mod config;
mod links;
mod network;
