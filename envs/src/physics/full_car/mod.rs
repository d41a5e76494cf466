//! The full car: a 7-DOF body-and-wheels model (heave, pitch, roll, four wheel heaves) on the
//! half car's struts, tyres and hydraulic network, with anti-roll bars, lateral and
//! longitudinal load through the centre of gravity, a two-track road the rear wheels meet
//! `L / v` after the front ones, its linear model and modes, its stepper (the exponential
//! integrator with a network, RK4 without), its test scenarios and what a run of one reports.
pub use config::{AxleConfig, FullCarConfig, FullVehicleConfig, CORNERS};
pub use impedance::full_car_impedance_response;
pub use linear::{FullLinearModel, PatternStiffness, PATTERNS};
pub use model::{CornerRoad, FullCarModel, FullInputs, FullSignals, N_MECH};
pub use ride::{FullCarRun, RideFigures, RunSummary};
pub use scenario::{FullCarScenario, RunError};
pub use simulator::FullCarSimulator;

mod config;
mod impedance;
mod linear;
mod model;
mod ride;
mod scenario;
mod simulator;
