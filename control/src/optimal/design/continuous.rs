//! The continuous plant-and-road model the design samples: the linear half car driven by the
//! ISO 8608 road's shaping filter (and, on envs with driver manoeuvres, a Gauss–Markov lateral
//! acceleration), each closed circuit's content leaking so the model is stable, with the
//! sensors' band limits as states.
use nalgebra::{DMatrix, DVector};

use hisrl_envs::env::{RoadKind, SuspensionEnv};
use hisrl_envs::physics::HalfCarModel;
use hisrl_envs::roads::{Iso8608Class, Iso8608Config, RoadShaping};
use hisrl_linalg::{sample, Sampled};

use super::sensors::{with_filters, SensorStates};

/// Leak of each circuit's content and decay of nothing else [1/s].
const CONTENT_LEAK: f64 = 2.0 * std::f64::consts::PI * 0.05;

/// Decay rate of the lateral-acceleration model [1/s]: `2π·0.2 Hz`, the 1–5 s over which a
/// driver's ramp, hold and reversal change `a_y` (a judgement, 0.1–0.5 Hz).
const LATERAL_RATE: f64 = 2.0 * std::f64::consts::PI * 0.2;

/// `ξ̇₀ = f ξ₀ + g u + gw w` over `ξ₀ = [δx; r; (a_y); (f_s)]` in physical units (`f_s`: the
/// sensors' filter states, [`super::sensors`]), and the scales the
/// design samples it in.
pub(super) struct Continuous {
    /// State matrix over `ξ₀`.
    pub(super) f: DMatrix<f64>,
    /// Input matrix over the two strut forces [per N].
    pub(super) g: DMatrix<f64>,
    /// Noise input over the road's unit white noises (then the lateral one).
    gw: DMatrix<f64>,
    /// Physical unit of each state of `ξ₀` in the pre-scaled coordinates: the plant's natural
    /// scales, 1 cm for the road states, 1 m/s² for `a_y`.
    pub(super) pre: DVector<f64>,
    /// Plant states.
    pub(super) n: usize,
    /// Generalised coordinates of the plant (its velocities follow them).
    pub(super) nq: usize,
    /// Road states.
    pub(super) nr: usize,
    /// Whether the lateral-acceleration state follows the road's.
    pub(super) lateral: bool,
    /// States of `ξ₀`.
    pub(super) m0: usize,
    /// The road model in physical coordinates.
    pub(super) road: RoadShaping,
    /// The sensors' filter states, last in `ξ₀` ([`super::sensors`]).
    pub(super) sensors: Option<SensorStates>,
}

impl Continuous {
    /// The model of `env`, whose plant is `model`.
    pub(super) fn of(env: &SuspensionEnv, model: &HalfCarModel) -> Self {
        let lin = model.linear_model();
        let lay = model.layout().clone();
        let (n, nq) = (lin.a.nrows(), lay.n_q);
        let road = road_model(env);
        let nr = road.a.nrows();
        let lateral = lateral_load(env, model.config().vehicle.gravity);
        let m0 = n + nr + usize::from(lateral.is_some());
        let mut f = DMatrix::<f64>::zeros(m0, m0);
        f.view_mut((0, 0), (n, n)).copy_from(&lin.a);
        let road_in =
            lin.b_road.columns(0, 2) * &road.height + lin.b_road.columns(2, 2) * &road.rate;
        f.view_mut((0, n), (n, nr)).copy_from(&road_in);
        for circuit in model.circuit_nodes() {
            let k = circuit.len() as f64;
            for &i in &circuit {
                for &j in &circuit {
                    f[(lay.content() + i, lay.content() + j)] -= CONTENT_LEAK / k;
                }
            }
        }
        f.view_mut((n, n), (nr, nr)).copy_from(&road.a);
        let mut g = DMatrix::<f64>::zeros(m0, 2);
        g.view_mut((0, 0), (n, 2)).copy_from(&lin.b_u);
        let nw = road.g.ncols();
        let mut gw = DMatrix::<f64>::zeros(m0, nw + usize::from(lateral.is_some()));
        gw.view_mut((n, 0), (nr, nw)).copy_from(&road.g);
        if let Some(sigma) = lateral {
            let l = n + nr;
            for r in 0..n {
                f[(r, l)] = lin.b_lat[r];
            }
            f[(l, l)] = -LATERAL_RATE;
            gw[(l, nw)] = sigma * (2.0 * LATERAL_RATE).sqrt();
        }
        let mut pre = model.error_scales();
        pre.extend(std::iter::repeat_n(1e-2, nr));
        pre.extend(lateral.map(|_| 1.0));
        let (f, g, pre, sensors) = with_filters(env, model, (f, g, pre), nq);
        let m0 = f.nrows();
        let gw = gw.resize_vertically(m0, 0.0);
        Self {
            f,
            g,
            gw,
            pre: DVector::from_vec(pre),
            n,
            nq,
            nr,
            lateral: lateral.is_some(),
            m0,
            road,
            sensors,
        }
    }

    /// The model in pre-scaled coordinates, sampled by zero-order hold over `dt` [s].
    pub(super) fn sample(&self, dt: f64) -> Sampled {
        let (f, g, gw, pre, m0) = (&self.f, &self.g, &self.gw, &self.pre, self.m0);
        let fs = DMatrix::from_fn(m0, m0, |r, c| f[(r, c)] * pre[c] / pre[r]);
        let gs = DMatrix::from_fn(m0, 2, |r, c| g[(r, c)] / pre[r]);
        let gws = DMatrix::from_fn(m0, gw.ncols(), |r, c| gw[(r, c)] / pre[r]);
        sample(&fs, &gs, &gws, dt)
    }
}

/// The rms lateral acceleration [m/s²] the design models when the env's episodes carry driver
/// manoeuvres, as a Gauss–Markov process `ȧ_y = −λ a_y + σ √(2λ) w`: the mean of the drawn
/// peak `g` range (or the steady `lateral_g`) times √(share of episodes that turn) — a
/// judgement of its size, not a model of a manoeuvre's shape. `None`: no lateral load.
fn lateral_load(env: &SuspensionEnv, g: f64) -> Option<f64> {
    let r = &env.config().road;
    let sigma = match r.kind {
        RoadKind::Cornering | RoadKind::Fishhook => g * r.lateral_g,
        RoadKind::Road if r.manoeuvre_probability > 0.0 => {
            g * 0.5 * (r.manoeuvre_g[0] + r.manoeuvre_g[1]) * r.manoeuvre_probability.sqrt()
        }
        _ => return None,
    };
    (sigma > 0.0).then_some(sigma)
}

/// The road the env's episodes drive on as a linear model: its first class, mean speed,
/// coherence and the tyres' footprints (bump and flat envs: class C at their speed). The state-feedback gain does not
/// depend on the road's intensity; the Kalman filters' gains and the predictions do (the road
/// noise against the sensors' and the model error).
fn road_model(env: &SuspensionEnv) -> RoadShaping {
    let r = &env.config().road;
    let class = match r.kind {
        RoadKind::Road => r.classes.first().copied().unwrap_or(Iso8608Class::C),
        _ => Iso8608Class::C,
    };
    let speed = 0.5 * (r.speed[0] + r.speed[1]);
    let [front, _] = env.plant().footprints();
    Iso8608Config {
        class,
        coherence: r.coherence,
        ..Iso8608Config::default()
    }
    .shaping(speed, front.length())
}
