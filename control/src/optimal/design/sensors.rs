//! The sensors' band limits in the design model: each filtered sensor signal's first-order
//! low-pass as a state of the continuous model, so the Kalman filter reads the filter's output
//! as the env's observation does (`observation.noise.*_bandwidth`, `env/sensor_filters.rs` in
//! the envs crate).
//!
//! ```text
//! τ ḟ = c ξ₀ + d u − f,   τ = 1/(2π f_c)
//! ```
//! with `c ξ₀ + d u` the signal: the heave and roll accelerations (their rows of the
//! continuous model), the roll rate, each strut's travel and travel rate, and each strut
//! chamber's pressure [Pa]. Sampled with the plant by zero-order hold, the filter is exact on
//! the linear model.
use nalgebra::DMatrix;

use hisrl_envs::env::{ObservationMode, SuspensionEnv};
use hisrl_envs::physics::HalfCarModel;

/// A sensor signal of the half car that the design filters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SensedSignal {
    /// Body heave acceleration [m/s²].
    HeaveAcc,
    /// Roll acceleration [rad/s²].
    RollAcc,
    /// Roll rate [rad/s].
    RollRate,
    /// Strut travel [m] of the corner.
    Travel(usize),
    /// Strut travel rate [m/s] of the corner.
    TravelRate(usize),
    /// Pressure [Pa] of the strut chamber, `2 · corner + (0 lower, 1 upper)`.
    Pressure(usize),
}

/// Where the filtered signals' states sit in the design state.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SensorStates {
    /// The first filter state's index in `ξ₀`.
    pub first: usize,
    /// The filtered signals, in state order.
    pub signals: Vec<SensedSignal>,
}

impl SensorStates {
    /// The state of `signal`'s filter, `None` when that sensor is unfiltered.
    pub fn state(&self, signal: SensedSignal) -> Option<usize> {
        self.signals
            .iter()
            .position(|s| *s == signal)
            .map(|i| self.first + i)
    }
}

/// The filtered signals of `env` with each filter's time constant [s] (empty without
/// `observation.noise` or in full-state mode, where the env filters nothing).
fn filtered(env: &SuspensionEnv, model: &HalfCarModel) -> Vec<(SensedSignal, f64)> {
    let cfg = env.config();
    let Some(n) = cfg
        .observation
        .noise
        .as_ref()
        .filter(|_| cfg.observation.mode == ObservationMode::Sensors)
    else {
        return Vec::new();
    };
    let tau = |hz: f64| (hz > 0.0).then(|| 1.0 / (2.0 * std::f64::consts::PI * hz));
    let mut out = Vec::new();
    let mut add = |s: SensedSignal, t: Option<f64>| {
        if let Some(t) = t {
            out.push((s, t));
        }
    };
    add(SensedSignal::HeaveAcc, tau(n.accel_bandwidth));
    add(SensedSignal::RollAcc, tau(n.accel_bandwidth));
    add(SensedSignal::RollRate, tau(n.gyro_bandwidth));
    for i in 0..2 {
        add(SensedSignal::Travel(i), tau(n.travel_bandwidth));
        add(SensedSignal::TravelRate(i), tau(n.travel_bandwidth));
        if model.strut_chamber_nodes().is_some() {
            for k in 0..2 {
                add(SensedSignal::Pressure(2 * i + k), tau(n.pressure_bandwidth));
            }
        }
    }
    out
}

/// `(f, g, pre)` over `ξ₀` grown by the filter states of `env`'s filtered sensors, and where
/// they sit (`None`: no sensor is filtered, the model unchanged). `nq` is the plant's
/// generalised coordinates; each filter state's pre-scale is its input's size at unit
/// pre-scaled states.
pub(super) fn with_filters(
    env: &SuspensionEnv,
    model: &HalfCarModel,
    (f, g, pre): (DMatrix<f64>, DMatrix<f64>, Vec<f64>),
    nq: usize,
) -> (DMatrix<f64>, DMatrix<f64>, Vec<f64>, Option<SensorStates>) {
    let signals = filtered(env, model);
    if signals.is_empty() {
        return (f, g, pre, None);
    }
    let (m0, nf) = (f.nrows(), signals.len());
    let lin = model.linear_model();
    let nodes = model.strut_chamber_nodes();
    // each signal as (row over ξ₀, row over u)
    let input = |s: SensedSignal| -> (Vec<f64>, [f64; 2]) {
        let mut row = vec![0.0; m0];
        let mut direct = [0.0; 2];
        match s {
            SensedSignal::HeaveAcc | SensedSignal::RollAcc => {
                let r = nq + usize::from(s == SensedSignal::RollAcc);
                row.copy_from_slice(f.row(r).transpose().as_slice());
                direct = [g[(r, 0)], g[(r, 1)]];
            }
            SensedSignal::RollRate => row[nq + 1] = 1.0,
            SensedSignal::Travel(i) | SensedSignal::TravelRate(i) => {
                let offset = if matches!(s, SensedSignal::Travel(_)) {
                    0
                } else {
                    nq
                };
                for (k, j) in model.strut_jacobian()[i].iter().enumerate() {
                    row[offset + k] = *j;
                }
            }
            SensedSignal::Pressure(c) => {
                let node = nodes.map_or(0, |n| n[c]);
                for k in 0..lin.a.nrows() {
                    row[k] = lin.pressure[(node, k)];
                }
            }
        }
        (row, direct)
    };
    let mm = m0 + nf;
    let mut f2 = DMatrix::<f64>::zeros(mm, mm);
    let mut g2 = DMatrix::<f64>::zeros(mm, 2);
    f2.view_mut((0, 0), (m0, m0)).copy_from(&f);
    g2.view_mut((0, 0), (m0, 2)).copy_from(&g);
    let mut pre2 = pre.clone();
    for (i, (s, tau)) in signals.iter().enumerate() {
        let (row, direct) = input(*s);
        let k = m0 + i;
        for (c, v) in row.iter().enumerate() {
            f2[(k, c)] = v / tau;
        }
        f2[(k, k)] = -1.0 / tau;
        g2[(k, 0)] = direct[0] / tau;
        g2[(k, 1)] = direct[1] / tau;
        let size: f64 = row.iter().zip(&pre).map(|(v, p)| (v * p).abs()).sum();
        pre2.push(if size > 0.0 { size } else { 1.0 });
    }
    let states = SensorStates {
        first: m0,
        signals: signals.into_iter().map(|(s, _)| s).collect(),
    };
    (f2, g2, pre2, Some(states))
}
