//! The linear model's driver: its exact discretisation over one control interval (matrix
//! exponential; inputs held, road heights linear over the interval) and its signals.
use nalgebra::DMatrix;

use super::Simulator;
use crate::physics::linear::LinearModel;
use crate::physics::model::{HalfCarModel, Inputs, RoadInput};
use crate::roads::Road;

/// Inputs beside the state in the discretisation: road heights (2), forces (2), road rates
/// (2), lateral acceleration (1).
const EXTERNAL_INPUTS: usize = 7;

/// The exact discretisation `x⁺ = E [δx; x_g; u; ẋ_g; a_y]` over one control interval (road
/// heights first-order hold, forces and lateral acceleration zero-order hold).
#[derive(Clone, Debug)]
pub(super) struct DiscreteLinear {
    lin: LinearModel,
    /// `[Φ | Φ_road | Γ_u | Γ_rate | Γ_lat]`, n × (n + 7).
    e: Vec<f64>,
    n: usize,
    /// Pressure map `δp = P δx` per node, row-major (n_nodes × n), and `p₀`.
    p_map: Vec<f64>,
    p0: Vec<f64>,
}

impl DiscreteLinear {
    pub(super) fn new(model: &HalfCarModel, dt: f64) -> Self {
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

impl Simulator {
    pub(super) fn step_linear(
        &mut self,
        inputs: &Inputs,
        road: &mut dyn Road,
        speed: f64,
    ) -> RoadInput {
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

    /// The signals at the current state from the linear model (accelerations, strut travels,
    /// tyre loads, node pressures).
    pub(super) fn refresh_linear_signals(&mut self, inputs: &Inputs, road: &RoadInput) {
        let lin = self
            .linear
            .as_ref()
            .expect("linear mode has its discretisation");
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
        s.acc_heave = acc(nq);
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
}
