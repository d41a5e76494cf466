//! Time stepping of the half car over one control interval: the nonlinear model by classical
//! RK4 on sub-steps sized from the model's stiffness bound, by the linearly implicit
//! Rosenbrock-W method of [`super::rosenbrock`], or by the exponential integrator of
//! [`super::exponential`] (precharged networks, see [`Integrator`]; an interval it cannot take
//! goes to Rosenbrock-W, and one with a cavity on to RK4), or the linear model by its exact
//! discretisation (matrix exponential; inputs held, road heights linear over the interval).
//!
//! Sub-steps (nonlinear): classical RK4 with an embedded error estimate and a hard stability
//! cap. `ρ₀` bounds the Jacobian's spectral radius at the equilibrium volumes for any pressure
//! (liquid-only compliance, stops engaged); hydraulic stiffness grows as `1/V`, so no sub-step
//! exceeds `h_cap = min(max_substep, stability_budget · s / ρ₀)`, with `s` the smallest
//! node-volume ratio `V/V₀` reachable within the control step. Below the cap the step follows
//! the local error: with `k₅ = f(x_{n+1})` (reused as the next `k₁`, so free),
//! `e = h/6 |k₄ − k₅|` is the local error of the embedded third-order solution (O(h⁴)),
//! normalised per state by `tolerance · scale_i` (1 mm, 1 cm/s, the content that moves a
//! liquid-stiff node by 1 bar, 10 cm³/s). Steps with a norm above 1 are retried with
//! `h · clamp(0.9 e^(−1/3), 0.2, 2)`; accepted ones set the next step by PI control,
//! `h · clamp(0.9 e^(−0.7/3) e_prev^(0.4/3), 0.2, 2)` (no growth right after a rejection).
//! The exponents are bolder than the nominal 1/4 of an O(h⁴) estimate: measured ~8 % faster
//! at the same accuracy here. Everything depends on the state and the settings only, so runs
//! stay bit-reproducible.
use nalgebra::DMatrix;

use super::exponential::{self, Exponential};
use super::linear::LinearModel;
use super::model::{HalfCarModel, Inputs, RoadInput, Scratch, Signals};
use super::rosenbrock::RosenbrockW;
use crate::error::{positive, ConfigError, SimError};
use crate::roads::Road;

/// Which model the simulator integrates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhysicsMode {
    /// Full model: lift-off, stops, cavitation, pressure-dependent compliance, friction.
    Nonlinear,
    /// Linear model about equilibrium, stepped exactly.
    Linear,
}

/// Step-size settings of the simulator.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StepSettings {
    /// Control interval [s] (200 Hz by default).
    pub control_dt: f64,
    /// Largest RK4 sub-step, for accuracy [s] (Rosenbrock-W sub-steps are bounded by the
    /// control interval and their error only).
    pub max_substep: f64,
    /// RK4 stability budget `|λ|_max · h` (the RK4 region reaches 2.78 on the real and 2.83
    /// on the imaginary axis; 2.5 keeps a margin) [–].
    pub stability_budget: f64,
    /// RK4 local error tolerance, relative to the per-state scales [–] (chosen by the
    /// convergence test: bump peaks within 1 % of a fixed-step RK4 reference at 1e-5 s; at
    /// 30 mm²/s the 1-atm his-paper's cavity collapse on bump-right needs 2e-3: 1e-2 gave 3.0 %,
    /// 3e-3 0.8 %, 2e-3 0.2 % on its peak acceleration).
    pub tolerance: f64,
    /// Which integrator steps the nonlinear model.
    pub method: Integrator,
    /// Local error tolerance of the Rosenbrock-W sub-steps, relative to the per-state scales
    /// (node contents at their tangent compliance) [–]: 0.1 keeps every bump peak of the
    /// precharged presets within 0.5 % of the fine RK4 reference (0.3 gave 2.0 % on
    /// his-classic's lowest pressure, 1.0 gave 3.2 %).
    pub w_tolerance: f64,
    /// Local error tolerance of the exponential sub-steps, relative to the Rosenbrock-W scales
    /// with pipe flow at 20 cm³/s [–]; it bounds the exponential-Euler error `h φ₂ ΔN`, which
    /// over-estimates the ETD2RK step's own. Chosen by the convergence test: 0.2 keeps every
    /// bump peak of the precharged presets within 0.3 % of the fine RK4 reference; 0.3 gave
    /// 1.4 % on his-classic's lowest pressure on bump-both.
    pub exp_tolerance: f64,
    /// Control intervals a Rosenbrock-W Jacobian is kept before it is taken again (a rejected
    /// step takes it again at once) [–]: 16 measured ~8 % faster than 8 on his-classic and as
    /// accurate; a W-method keeps its order with any Jacobian.
    pub jacobian_refresh: usize,
}

/// The integrator of the nonlinear model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Exponential for a hydraulic network precharged to at least 1 MPa at every node, RK4
    /// otherwise (see [`Integrator::resolve`]).
    Auto,
    /// Explicit RK4 with an embedded error estimate and the stability cap (the reference).
    Rk4,
    /// Linearly implicit ROS34PW2 with a finite-difference Jacobian (see [`super::rosenbrock`]).
    RosenbrockW,
    /// ETD2RK about the equilibrium linear model (see [`super::exponential`]); an interval it
    /// cannot take goes to Rosenbrock-W.
    Exponential,
}

impl Default for StepSettings {
    fn default() -> Self {
        Self {
            control_dt: 0.005,
            max_substep: 0.001,
            stability_budget: 2.5,
            tolerance: 2e-3,
            method: Integrator::Auto,
            w_tolerance: 0.1,
            exp_tolerance: 0.2,
            jacobian_refresh: 16,
        }
    }
}

impl StepSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        use crate::limits::{within, CONTROL_DT, CONTROL_DT_RANGE};
        within(
            "step.control_dt",
            self.control_dt,
            CONTROL_DT.0,
            CONTROL_DT.1,
            CONTROL_DT_RANGE,
        )?;
        positive("step.max_substep", self.max_substep)?;
        if !(self.stability_budget > 0.0 && self.stability_budget <= 2.78) {
            return Err(ConfigError::OutOfRange {
                field: "step.stability_budget".into(),
                value: self.stability_budget,
                accepted: "(0, 2.78]",
            });
        }
        positive("step.tolerance", self.tolerance)?;
        positive("step.w_tolerance", self.w_tolerance)?;
        positive("step.exp_tolerance", self.exp_tolerance)?;
        crate::limits::count(
            "step.jacobian_refresh",
            self.jacobian_refresh,
            1000,
            "1…1000 control intervals",
        )?;
        Ok(())
    }
}

/// Node pressure at equilibrium [Pa absolute] from which `auto` picks Rosenbrock-W.
const PRECHARGED: f64 = 1.0e6;

impl Integrator {
    /// The name as written in settings (`auto`, `rk4`, `rosenbrock-w`, `exponential`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Rk4 => "rk4",
            Self::RosenbrockW => "rosenbrock-w",
            Self::Exponential => "exponential",
        }
    }

    /// The integrator `auto` stands for on `model` (the others stand for themselves). Measured
    /// on one simulator, class-C roads at 15 m/s: the exponential steps `his-classic` ~5×
    /// faster than Rosenbrock-W (2.2 against 8.1 sub-steps per 5 ms) and `his-paper-precharged`
    /// ~2×, at bump peaks within 0.3 % of the fine reference. RK4 stays on the passive car (the
    /// exponential steps it ~4× faster, but every shipped passive figure would move; left for
    /// its own change) and on the 1-atm networks: their balancing pistons ring at 124 Hz on the
    /// entrained air's spring `K/p²`, which no fixed linear model follows, and their cavities
    /// hand intervals to the fallbacks. The exponential and Rosenbrock-W both run them at half
    /// RK4's speed and miss bump-right's peak acceleration by 48 % and 58 %.
    pub fn resolve(self, model: &HalfCarModel) -> Self {
        match self {
            Self::Auto => {
                let precharged =
                    (0..model.layout().n_nodes).all(|j| model.initial_pressure(j) >= PRECHARGED);
                if model.layout().n_nodes > 0 && precharged {
                    Self::Exponential
                } else {
                    Self::Rk4
                }
            }
            other => other,
        }
    }
}

/// Most RK4 sub-steps a preset's stiffness bound may need per control step (the shipped presets
/// need at most ~30; 20 000 of them are ~10 ms per step for the largest layout).
const MAX_SUBSTEPS_PER_STEP: f64 = 20_000.0;

/// Inputs beside the state in the discretisation: road heights (2), forces (2), road rates
/// (2), lateral acceleration (1).
const EXTERNAL_INPUTS: usize = 7;

/// The exact discretisation `x⁺ = E [δx; x_g; u; ẋ_g; a_y]` over one control interval (road
/// heights first-order hold, forces and lateral acceleration zero-order hold).
#[derive(Clone, Debug)]
struct DiscreteLinear {
    lin: LinearModel,
    /// `[Φ | Φ_road | Γ_u | Γ_rate | Γ_lat]`, n × (n + 7).
    e: Vec<f64>,
    n: usize,
    /// Pressure map `δp = P δx` per node, row-major (n_nodes × n), and `p₀`.
    p_map: Vec<f64>,
    p0: Vec<f64>,
}

impl DiscreteLinear {
    fn new(model: &HalfCarModel, dt: f64) -> Self {
        let lin = model.linear_model();
        let n = lin.a.nrows();
        let m = n + EXTERNAL_INPUTS;
        let mut f = DMatrix::<f64>::zeros(m, m);
        f.view_mut((0, 0), (n, n)).copy_from(&lin.a);
        f.view_mut((0, n), (n, 2))
            .copy_from(&lin.b_road.columns(0, 2));
        f.view_mut((0, n + 2), (n, 2)).copy_from(&lin.b_u);
        f.view_mut((0, n + 4), (n, 2))
            .copy_from(&lin.b_road.columns(2, 2));
        f.view_mut((0, n + 6), (n, 1)).copy_from(&lin.b_lat);
        f[(n, n + 4)] = 1.0;
        f[(n + 1, n + 5)] = 1.0;
        let ex = (f * dt).exp();
        let mut e = Vec::with_capacity(n * m);
        for r in 0..n {
            for c in 0..m {
                e.push(ex[(r, c)]);
            }
        }
        let nodes = lin.pressure.nrows();
        let p_map = (0..nodes * n)
            .map(|i| lin.pressure[(i / n, i % n)])
            .collect();
        let p0 = (0..nodes).map(|j| model.initial_pressure(j)).collect();
        Self {
            lin,
            e,
            n,
            p_map,
            p0,
        }
    }
}

/// Sub-steps `control_dt / 2^k` that tile a control interval exactly, in ticks of
/// `control_dt / 2^max_level`: a step may double only where it starts on its own grid.
#[derive(Clone, Copy, Debug)]
struct DyadicTiling {
    max_level: usize,
    ticks: usize,
}

impl DyadicTiling {
    fn new(max_level: usize) -> Self {
        Self {
            max_level,
            ticks: 0,
        }
    }

    /// Whether the interval is covered.
    fn done(&self) -> bool {
        self.ticks >= 1usize << self.max_level
    }

    /// The sub-step at `level` [s].
    fn h(&self, dt: f64, level: usize) -> f64 {
        dt / (1usize << level) as f64
    }

    /// Distance travelled from the interval start to the next sub-step [m].
    fn offset(&self, speed: f64, dt: f64) -> f64 {
        speed * dt * self.ticks as f64 / (1usize << self.max_level) as f64
    }

    /// Takes an accepted sub-step at `level` with error norm `err`; the next level: one
    /// coarser when `err < coarsen`, above `floor` and on the coarser grid, one finer when
    /// `err > 0.7`.
    fn accept(&mut self, level: usize, err: f64, coarsen: f64, floor: usize) -> usize {
        let span = 1usize << (self.max_level - level);
        self.ticks += span;
        if err < coarsen && level > floor && self.ticks.is_multiple_of(2 * span) {
            level - 1
        } else if err > 0.7 && level < self.max_level {
            level + 1
        } else {
            level
        }
    }
}

/// Steps one half car through time.
#[derive(Clone, Debug)]
pub struct Simulator {
    model: HalfCarModel,
    mode: PhysicsMode,
    settings: StepSettings,
    x: Vec<f64>,
    x_eq: Vec<f64>,
    t: f64,
    position: f64,
    substeps: usize,
    rejected: usize,
    h_last: f64,
    err_prev: f64,
    stiffness: f64,
    error_scale: Vec<f64>,
    k: [Vec<f64>; 5],
    tmp: Vec<f64>,
    x_new: Vec<f64>,
    backup: Vec<f64>,
    dx: Vec<f64>,
    scratch: Scratch,
    signals: Signals,
    linear: Option<DiscreteLinear>,
    rosenbrock: RosenbrockW,
    /// The exponential integrator, when `method` is [`Integrator::Exponential`].
    exponential: Option<Box<Exponential>>,
    /// Step level the next exponential sub-step starts from.
    exp_level: usize,
    /// The integrator `settings.method` resolved for this model.
    method: Integrator,
    /// Step level `k` (`h = control_dt / 2^k`) the next Rosenbrock-W sub-step starts from.
    level: usize,
}

impl Simulator {
    /// A simulator at static equilibrium, position 0.
    pub fn new(
        model: HalfCarModel,
        mode: PhysicsMode,
        settings: StepSettings,
    ) -> Result<Self, ConfigError> {
        settings.validate()?;
        let n = model.layout().len();
        let stiffness = model.stiffness_bound();
        // a preset whose stiffness needs more sub-steps than this per control step would run
        // for hours: refused up front (the shipped ones need at most ~30)
        let substeps = settings.control_dt * stiffness / settings.stability_budget;
        if mode == PhysicsMode::Nonlinear && (substeps.is_nan() || substeps > MAX_SUBSTEPS_PER_STEP)
        {
            return Err(ConfigError::OutOfRange {
                field: "suspension stiffness: RK4 sub-steps per control step".into(),
                value: substeps,
                accepted: "at most 20 000 (stiffer fluid, smaller volumes or heavier stops \
                           than any passenger-car suspension)",
            });
        }
        let linear =
            (mode == PhysicsMode::Linear).then(|| DiscreteLinear::new(&model, settings.control_dt));
        let x_eq = model.equilibrium();
        let error_scale = model.error_scales();
        let w_scale = model.tangent_error_scales();
        let method = settings.method.resolve(&model);
        let exponential = (mode == PhysicsMode::Nonlinear && method == Integrator::Exponential)
            .then(|| {
                // pipe flow at 20 cm³/s rather than 10: the flows carry the valves' quadratic
                // loss, the largest remainder, and 10 cm³/s took 1.4× the sub-steps on
                // his-classic for bump peaks no closer to the reference (measured 0.76 % against
                // 0.27 % on its lowest pressure; 40 cm³/s gave 2.0 %)
                let mut scale = w_scale.clone();
                let lay = model.layout();
                scale[lay.flow()..].iter_mut().for_each(|s| *s *= 2.0);
                Box::new(Exponential::new(&model.linear_model(), &scale))
            });
        let mut sim = Self {
            scratch: model.scratch(),
            x: x_eq.clone(),
            x_eq,
            model,
            mode,
            settings,
            t: 0.0,
            position: 0.0,
            substeps: 0,
            rejected: 0,
            h_last: f64::INFINITY,
            err_prev: 1.0,
            stiffness,
            error_scale,
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
            x_new: vec![0.0; n],
            backup: vec![0.0; n],
            dx: vec![0.0; n],
            signals: Signals::default(),
            linear,
            rosenbrock: RosenbrockW::new(n, &w_scale),
            exponential,
            exp_level: 0,
            method,
            level: 0,
        };
        sim.reset();
        Ok(sim)
    }

    /// Back to static equilibrium at time 0, position 0.
    pub fn reset(&mut self) {
        self.x.copy_from_slice(&self.x_eq);
        self.h_last = f64::INFINITY;
        self.err_prev = 1.0;
        self.rosenbrock.invalidate();
        self.level = 0;
        self.exp_level = 0;
        self.t = 0.0;
        self.position = 0.0;
        let road = RoadInput::default();
        let inputs = Inputs::default();
        self.refresh_signals(&inputs, &road);
    }

    /// The model being stepped.
    pub fn model(&self) -> &HalfCarModel {
        &self.model
    }

    /// Physics mode.
    pub fn mode(&self) -> PhysicsMode {
        self.mode
    }

    /// Step settings.
    pub fn settings(&self) -> &StepSettings {
        &self.settings
    }

    /// The integrator stepping the nonlinear model (`auto` resolved).
    pub fn integrator(&self) -> Integrator {
        self.method
    }

    /// Sub-steps accepted in the last control interval (nonlinear mode).
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    /// Sub-steps rejected (retried smaller) in the last control interval.
    pub fn rejected_substeps(&self) -> usize {
        self.rejected
    }

    /// The Jacobian spectral-radius bound at equilibrium volumes that sizes sub-steps [1/s].
    pub fn stiffness_bound(&self) -> f64 {
        self.stiffness
    }

    /// Simulation time [s].
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Longitudinal position along the road [m].
    pub fn position(&self) -> f64 {
        self.position
    }

    /// The full state vector (layout in [`HalfCarModel::layout`]).
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// Replaces the state (e.g. an initial displacement); the length must match.
    pub fn set_state(&mut self, x: &[f64]) -> Result<(), SimError> {
        if x.len() != self.x.len() {
            return Err(SimError::WrongLength {
                field: "state",
                got: x.len(),
                expected: self.x.len(),
            });
        }
        if let Some(&bad) = x.iter().find(|v| !v.is_finite()) {
            return Err(SimError::NonFiniteInput {
                field: "state",
                value: bad,
            });
        }
        self.x.copy_from_slice(x);
        self.rosenbrock.invalidate();
        Ok(())
    }

    /// Signals at the current state (after the last step).
    pub fn signals(&self) -> &Signals {
        &self.signals
    }

    fn check_inputs(&self, inputs: &Inputs) -> Result<(), SimError> {
        for &f in &inputs.force {
            if !f.is_finite() {
                return Err(SimError::NonFiniteInput {
                    field: "force",
                    value: f,
                });
            }
        }
        if !inputs.lateral_acc.is_finite() {
            return Err(SimError::NonFiniteInput {
                field: "lateral_acc",
                value: inputs.lateral_acc,
            });
        }
        let nv = self.model.n_valves();
        if !inputs.valve_opening.is_empty() && inputs.valve_opening.len() != nv {
            return Err(SimError::WrongLength {
                field: "valve_opening",
                got: inputs.valve_opening.len(),
                expected: nv,
            });
        }
        for &o in &inputs.valve_opening {
            if !o.is_finite() {
                return Err(SimError::NonFiniteInput {
                    field: "valve_opening",
                    value: o,
                });
            }
        }
        if self.mode == PhysicsMode::Linear && inputs.valve_opening.iter().any(|&o| o != 1.0) {
            return Err(SimError::ValvesInLinearMode);
        }
        Ok(())
    }

    fn road_input(road: &mut dyn Road, x: f64, speed: f64) -> RoadInput {
        let s = road.sample(x);
        RoadInput {
            height: s.height,
            rate: [s.slope[0] * speed, s.slope[1] * speed],
        }
    }

    /// Advances one control interval at constant `speed` [m/s] with `inputs` held; on a
    /// numerical failure the state stays at the last good step.
    pub fn step(
        &mut self,
        inputs: &Inputs,
        road: &mut dyn Road,
        speed: f64,
    ) -> Result<&Signals, SimError> {
        self.check_inputs(inputs)?;
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(SimError::NonFiniteInput {
                field: "speed",
                value: speed,
            });
        }
        self.backup.copy_from_slice(&self.x);
        let dt = self.settings.control_dt;
        let end_road = match self.mode {
            PhysicsMode::Nonlinear => match self.method {
                Integrator::Rk4 | Integrator::Auto => self.step_nonlinear(inputs, road, speed),
                Integrator::RosenbrockW => self.step_implicit(inputs, road, speed),
                Integrator::Exponential => match self.step_exponential(inputs, road, speed) {
                    Some(end) => end,
                    None => {
                        self.x.copy_from_slice(&self.backup);
                        let (e_substeps, e_rejected) = (self.substeps, self.rejected);
                        let end = self.step_implicit(inputs, road, speed);
                        self.substeps += e_substeps;
                        self.rejected += e_rejected;
                        end
                    }
                },
            },
            PhysicsMode::Linear => self.step_linear(inputs, road, speed),
        };
        if self.x.iter().any(|v| !v.is_finite()) {
            self.x.copy_from_slice(&self.backup);
            return Err(SimError::NumericalFailure { t: self.t });
        }
        self.t += dt;
        self.position += speed * dt;
        self.refresh_signals(inputs, &end_road);
        Ok(&self.signals)
    }

    /// One control interval by Rosenbrock-W, or by RK4 where W meets a cavity.
    fn step_implicit(&mut self, inputs: &Inputs, road: &mut dyn Road, speed: f64) -> RoadInput {
        match self.step_rosenbrock(inputs, road, speed) {
            Some(end) => end,
            None => {
                // a cavity: its collapse is a pressure jump the linearly implicit
                // step does not follow; this interval goes to RK4 from its start
                self.x.copy_from_slice(&self.backup);
                let w_substeps = self.substeps;
                let end = self.step_nonlinear(inputs, road, speed);
                self.substeps += w_substeps;
                end
            }
        }
    }

    /// One control interval of exponential sub-steps `h = dt / 2^k` (levels as in
    /// [`Self::step_rosenbrock`]); `None` when a sub-step met a cavity or was rejected at the
    /// deepest level (the caller redoes the interval by Rosenbrock-W).
    fn step_exponential(
        &mut self,
        inputs: &Inputs,
        road: &mut dyn Road,
        speed: f64,
    ) -> Option<RoadInput> {
        let dt = self.settings.control_dt;
        let tol = self.settings.exp_tolerance;
        let e = self
            .exponential
            .as_deref_mut()
            .expect("exponential method has its integrator");
        let max_level = exponential::MAX_LEVEL;
        self.substeps = 0;
        self.rejected = 0;
        let mut tiling = DyadicTiling::new(max_level);
        // no sub-step spans more road than its interpolant follows
        let floor = (0..max_level)
            .find(|&k| speed * dt / (1usize << k) as f64 <= exponential::ROAD_SPAN)
            .unwrap_or(max_level);
        let mut level = self.exp_level.max(floor);
        let mut start = Self::road_input(road, self.position, speed);
        while !tiling.done() {
            let h = tiling.h(dt, level);
            let x0 = self.position + tiling.offset(speed, dt);
            let (outcome, end) = e.step(
                &self.model,
                &self.x,
                &mut self.x_new,
                inputs,
                &start,
                &mut |theta| Self::road_input(road, x0 + theta * h * speed, speed),
                level,
                h,
                tol,
                &mut self.scratch,
            );
            if outcome.cavitated {
                return None;
            }
            let err = outcome.error;
            if err <= 1.0 {
                std::mem::swap(&mut self.x, &mut self.x_new);
                start = end;
                self.substeps += 1;
                // the estimate is O(h²): doubling multiplies it by ~4
                level = tiling.accept(level, err, 0.17, floor);
            } else {
                self.rejected += 1;
                if level == max_level || !err.is_finite() {
                    self.exp_level = max_level;
                    return None;
                }
                level += 1;
            }
        }
        self.exp_level = level;
        Some(start)
    }

    fn step_nonlinear(&mut self, inputs: &Inputs, road: &mut dyn Road, speed: f64) -> RoadInput {
        let n = self.x.len();
        let dt = self.settings.control_dt;
        let ratio = self
            .model
            .min_volume_ratio(&self.x, dt, &mut self.scratch)
            .max(0.05);
        let cap = self
            .settings
            .max_substep
            .min(self.settings.stability_budget * ratio / self.stiffness);
        let h_min = 1e-3 * cap;
        let tol = self.settings.tolerance;
        let mut h = self.h_last.min(cap);
        let mut t = 0.0;
        let mut just_rejected = false;
        self.substeps = 0;
        self.rejected = 0;
        let mut r0 = Self::road_input(road, self.position, speed);
        let m = &self.model;
        let [k1, k2, k3, k4, k5] = &mut self.k;
        m.derivative(&self.x, inputs, &r0, k1, &mut self.scratch);
        while t < dt {
            // land exactly on the interval end; never leave a sliver behind
            let h_try = if t + 1.01 * h >= dt { dt - t } else { h };
            let x0 = self.position + t * speed;
            let rm = Self::road_input(road, x0 + 0.5 * h_try * speed, speed);
            let r1 = Self::road_input(road, x0 + h_try * speed, speed);
            for i in 0..n {
                self.tmp[i] = self.x[i] + 0.5 * h_try * k1[i];
            }
            m.derivative(&self.tmp, inputs, &rm, k2, &mut self.scratch);
            for i in 0..n {
                self.tmp[i] = self.x[i] + 0.5 * h_try * k2[i];
            }
            m.derivative(&self.tmp, inputs, &rm, k3, &mut self.scratch);
            for i in 0..n {
                self.tmp[i] = self.x[i] + h_try * k3[i];
            }
            m.derivative(&self.tmp, inputs, &r1, k4, &mut self.scratch);
            for i in 0..n {
                self.x_new[i] = self.x[i] + h_try / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
            m.derivative(&self.x_new, inputs, &r1, k5, &mut self.scratch);
            let mut err: f64 = 0.0;
            for i in 0..n {
                err = err.max((h_try / 6.0 * (k4[i] - k5[i])).abs() / self.error_scale[i]);
            }
            err /= tol;
            let accepted = err <= 1.0 || h_try <= h_min || !err.is_finite();
            // PI control on accepted steps (Gustafsson): damps the accept/reject cycling
            let e = err.max(1e-10);
            let grow = if accepted {
                0.9 * e.powf(-0.7 / 3.0) * self.err_prev.powf(0.4 / 3.0)
            } else {
                0.9 * e.powf(-1.0 / 3.0)
            };
            // no growth right after a rejection; a step cut short at the interval end keeps
            // the step size it was cut from
            let next =
                (h_try * grow.clamp(0.2, if just_rejected { 1.0 } else { 2.0 })).clamp(h_min, cap);
            if accepted {
                std::mem::swap(&mut self.x, &mut self.x_new);
                std::mem::swap(k1, k5);
                t += h_try;
                r0 = r1;
                self.substeps += 1;
                self.err_prev = e.min(1.0);
                h = if h_try < h { h.max(next) } else { next };
            } else {
                self.rejected += 1;
                h = next;
            }
            just_rejected = !accepted;
        }
        self.h_last = h;
        r0
    }

    /// One control interval of Rosenbrock-W sub-steps `h = dt / 2^k`: a step may double only
    /// where it starts on its own grid, so the sub-steps tile the interval exactly; a rejected
    /// step first retakes the Jacobian at its start, then halves (or more, by the error).
    /// `None` when a stage met a cavitated node (the caller redoes the interval by RK4).
    fn step_rosenbrock(
        &mut self,
        inputs: &Inputs,
        road: &mut dyn Road,
        speed: f64,
    ) -> Option<RoadInput> {
        let dt = self.settings.control_dt;
        let tol = self.settings.w_tolerance;
        let w = &mut self.rosenbrock;
        let max_level = w.max_level();
        let m = &self.model;
        if !w.has_jacobian() || w.jacobian_age >= self.settings.jacobian_refresh {
            let start = Self::road_input(road, self.position, speed);
            w.refresh_jacobian(m, &self.x, inputs, &start, &mut self.scratch);
        }
        let mut fresh = w.jacobian_age == 0;
        w.jacobian_age += 1;
        self.substeps = 0;
        self.rejected = 0;
        let mut tiling = DyadicTiling::new(max_level);
        let mut level = self.level;
        while !tiling.done() {
            let h = tiling.h(dt, level);
            let x0 = self.position + tiling.offset(speed, dt);
            let outcome = w.step(
                m,
                &self.x,
                &mut self.x_new,
                inputs,
                &mut |theta| Self::road_input(road, x0 + theta * h * speed, speed),
                level,
                h,
                tol,
                &mut self.scratch,
            );
            if outcome.cavitated {
                return None;
            }
            let err = outcome.error;
            if outcome.solved && (err <= 1.0 || level == max_level) {
                std::mem::swap(&mut self.x, &mut self.x_new);
                self.substeps += 1;
                // the embedded error is O(h³): doubling multiplies it by ~8
                level = tiling.accept(level, err, 0.09, 0);
            } else {
                self.rejected += 1;
                if !fresh {
                    let r = Self::road_input(road, x0, speed);
                    w.refresh_jacobian(m, &self.x, inputs, &r, &mut self.scratch);
                    fresh = true;
                } else {
                    let mut factor = if !outcome.solved {
                        0.5
                    } else if err.is_finite() {
                        0.9 * err.powf(-1.0 / 3.0)
                    } else {
                        0.0
                    };
                    level += 1;
                    while factor < 0.5 && level < max_level {
                        factor *= 2.0;
                        level += 1;
                    }
                    level = level.min(max_level);
                }
            }
        }
        self.level = level;
        Some(Self::road_input(road, self.position + speed * dt, speed))
    }

    fn step_linear(&mut self, inputs: &Inputs, road: &mut dyn Road, speed: f64) -> RoadInput {
        let dt = self.settings.control_dt;
        let lin = self
            .linear
            .as_ref()
            .expect("linear mode has its discretisation");
        let z0 = road.sample(self.position).height;
        let z1 = road.sample(self.position + speed * dt).height;
        let rate = [(z1[0] - z0[0]) / dt, (z1[1] - z0[1]) / dt];
        let n = lin.n;
        let ext = [
            z0[0],
            z0[1],
            inputs.force[0],
            inputs.force[1],
            rate[0],
            rate[1],
            inputs.lateral_acc,
        ];
        for i in 0..n {
            self.tmp[i] = self.x[i] - self.x_eq[i];
        }
        let m = n + EXTERNAL_INPUTS;
        for r in 0..n {
            let row = &lin.e[r * m..(r + 1) * m];
            let mut acc = 0.0;
            for c in 0..n {
                acc += row[c] * self.tmp[c];
            }
            for c in 0..EXTERNAL_INPUTS {
                acc += row[n + c] * ext[c];
            }
            self.dx[r] = acc;
        }
        for i in 0..n {
            self.x[i] = self.x_eq[i] + self.dx[i];
        }
        RoadInput { height: z1, rate }
    }

    fn refresh_signals(&mut self, inputs: &Inputs, road: &RoadInput) {
        match (&self.linear, self.mode) {
            (Some(lin), PhysicsMode::Linear) => {
                let n = lin.n;
                let nq = self.model.layout().n_q;
                for i in 0..n {
                    self.tmp[i] = self.x[i] - self.x_eq[i];
                }
                let r = [road.height[0], road.height[1], road.rate[0], road.rate[1]];
                let acc = |row: usize| {
                    let mut a = 0.0;
                    for c in 0..n {
                        a += lin.lin.a[(row, c)] * self.tmp[c];
                    }
                    for c in 0..2 {
                        a += lin.lin.b_u[(row, c)] * inputs.force[c];
                    }
                    for c in 0..4 {
                        a += lin.lin.b_road[(row, c)] * r[c];
                    }
                    a + lin.lin.b_lat[row] * inputs.lateral_acc
                };
                let s = &mut self.signals;
                s.acc_body = acc(nq);
                s.acc_roll = acc(nq + 1);
                let model = &self.model;
                let x = &self.x;
                (s.travel, s.travel_rate) = model.struts(&x[..nq], &x[nq..2 * nq]);
                for i in 0..2 {
                    let tyre = &model.vehicle.tyre;
                    s.tyre_load[i] = model.static_tyre[i]
                        + tyre.stiffness * (road.height[i] - x[2 + i])
                        + tyre.damping * (road.rate[i] - x[nq + 2 + i]);
                }
                s.road = road.height;
                s.force = inputs.force;
                s.lateral_acc = inputs.lateral_acc;
                s.roll_rate = x[nq + 1];
                s.actuator_power =
                    -(inputs.force[0] * s.travel_rate[0] + inputs.force[1] * s.travel_rate[1]);
                s.pressure.clear();
                s.cavitated_nodes = 0;
                let floor = model
                    .network
                    .as_ref()
                    .map_or(0.0, |n| n.fluid.air_release_pressure);
                for (jn, p0) in lin.p0.iter().enumerate() {
                    let row = &lin.p_map[jn * n..(jn + 1) * n];
                    let dp: f64 = row.iter().zip(&self.tmp).map(|(a, b)| a * b).sum();
                    let p = p0 + dp;
                    if p < floor {
                        s.cavitated_nodes += 1;
                    }
                    s.pressure.push(p);
                }
            }
            _ => {
                self.model.signals(
                    &self.x,
                    inputs,
                    road,
                    &mut self.dx,
                    &mut self.scratch,
                    &mut self.signals,
                );
            }
        }
    }
}
