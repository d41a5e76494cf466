//! Domain randomisation of training episodes (`[randomize]`): the operating point (road class
//! and speed), the plant (payload, fluid temperature), the actuator lag and the sensor noise,
//! drawn per episode so that a policy meets on the training roads what the robustness grid
//! varies. Held-out episodes (validation and test road seeds) always run at the nominal point.
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::config::EnvConfig;
use crate::error::ConfigError;
use crate::physics::{FluidConfig, SuspensionConfig};
use crate::roads::Iso8608Class;

/// The refusal of a payload or oil-temperature range on a full car.
pub(crate) fn full_car_plant_randomization() -> ConfigError {
    ConfigError::Needs {
        field: "randomize.payload / randomize.fluid_temperature".into(),
        needs: "the half car (the full car randomises speed, classes and lag only)",
    }
}

/// Added sprung mass of two passengers on this roll plane [kg]: 68 kg and 7 kg of luggage each
/// (ISO 2416:1992 §3.1–3.2), 150 kg, half of it on this axle's plane (a judgement: the plane is
/// one axle of a 1.4–1.5 t car; 45–110 kg by the axle split).
pub const PAYLOAD_MASS: f64 = 75.0;

/// Added roll inertia of those passengers [kg·m²]: the axle share 0.5 × 2 × 68 kg at 0.37 m from
/// the centreline (`Σ m y²`; the seats' lateral offset is a judgement, 0.35–0.40 m; 5–15 kg·m²
/// over both ranges); the luggage sits on the centreline.
pub const PAYLOAD_ROLL_INERTIA: f64 = 9.3;

/// The ISO VG 15 mineral oil at 40 °C (`his-classic`'s fluid), the oil the temperature model is
/// for: `(kinematic viscosity [m²/s], density [kg/m³], bulk modulus [Pa])`.
pub const VG15_AT_40C: (f64, f64, f64) = (1.5e-5, 870.0, 1.5e9);

/// Kinematic viscosity of the VG 15 oil at 100 °C [m²/s]: 3.8 mm²/s, a judgement within the
/// 3.5–4.1 mm²/s of HM to HV oils of that grade.
const VG15_AT_100C: f64 = 3.8e-6;

/// Relative fall of the oil's bulk modulus per kelvin [1/K]: 0.55 %/K (a judgement within
/// 0.5–0.6 %/K; the Danfoss note 520L0463 says only that it falls with temperature).
const BULK_MODULUS_SLOPE: f64 = 5.5e-3;

/// Thermal expansion of the oil [1/K] (a judgement within the 6.5–8e-4 /K of mineral oils).
const THERMAL_EXPANSION: f64 = 7e-4;

/// Salt of the plant draws on the road seed: a stream of its own, so the road, manoeuvre,
/// initial state and sensor draws are unchanged by it.
const PLANT_SALT: u64 = 0xd0ae_12a1_0000_0001;

/// The VG 15 oil at `celsius` [°C]: viscosity on the ASTM D341 (Walther) line through 40 °C
/// (15 mm²/s, ISO 3448) and 100 °C, `log log (ν + 0.7) = A − B log T` with ν in mm²/s and T in
/// K; density by thermal expansion; bulk modulus falling linearly from 1.5 GPa at 40 °C.
/// Returns `(ν [m²/s], ρ [kg/m³], β [Pa])`.
///
/// ```
/// let (nu, _, k) = hisrl_envs::env::vg15_at(40.0);
/// assert!((nu - 1.5e-5).abs() < 1e-12 && (k - 1.5e9).abs() < 1.0);
/// ```
pub fn vg15_at(celsius: f64) -> (f64, f64, f64) {
    let walther = |nu: f64| (nu * 1e6 + 0.7).log10().log10();
    let (t40, t100) = (313.15_f64.log10(), 373.15_f64.log10());
    let slope = (walther(VG15_AT_40C.0) - walther(VG15_AT_100C)) / (t100 - t40);
    let w = walther(VG15_AT_40C.0) - slope * ((celsius + 273.15).log10() - t40);
    let nu = (10f64.powf(10f64.powf(w)) - 0.7) * 1e-6;
    let dt = celsius - 40.0;
    (
        nu,
        VG15_AT_40C.1 / (1.0 + THERMAL_EXPANSION * dt),
        VG15_AT_40C.2 * (1.0 - BULK_MODULUS_SLOPE * dt),
    )
}

/// Whether `f` is the VG 15 oil at 40 °C (the only fluid with a temperature model).
pub fn is_vg15_at_40c(f: &FluidConfig) -> bool {
    (f.kinematic_viscosity, f.density, f.bulk_modulus) == VG15_AT_40C
}

/// What a training episode randomises; every range `[lo, hi]` is drawn uniformly, `None`
/// (or an empty class list) keeps the nominal value.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Randomization {
    /// Road classes drawn from (empty: `road.classes`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub classes: Vec<Iso8608Class>,
    /// Speed range [m/s] (`None`: `road.speed`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed: Option<[f64; 2]>,
    /// Added sprung mass [kg], with roll inertia in proportion to [`PAYLOAD_MASS`]'s
    /// [`PAYLOAD_ROLL_INERTIA`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub payload: Option<[f64; 2]>,
    /// Fluid temperature [°C] ([`vg15_at`]; only on a suspension running the VG 15 oil).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fluid_temperature: Option<[f64; 2]>,
    /// First-order actuator lag time constant [s] (replaces `action.lag` on training episodes;
    /// held-out ones run `action.lag`, none: instantaneous).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lag: Option<[f64; 2]>,
    /// Factor on `observation.noise` (its densities, offsets and resolution) [–]; no effect
    /// without it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_scale: Option<[f64; 2]>,
}

/// The draws of one training episode ([`EpisodeDraw::default`]: the nominal point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeDraw {
    /// Added sprung mass [kg].
    pub payload: f64,
    /// Fluid temperature [°C] (`None`: nominal).
    pub fluid_temperature: Option<f64>,
    /// Actuator lag [s] (`None`: `action.lag`).
    pub lag: Option<f64>,
    /// Factor on the sensor noise.
    pub noise_scale: f64,
}

impl Default for EpisodeDraw {
    /// The nominal point: no payload, the nominal fluid and lag, the sensor noise as set.
    fn default() -> Self {
        Self {
            payload: 0.0,
            fluid_temperature: None,
            lag: None,
            noise_scale: 1.0,
        }
    }
}

impl Randomization {
    /// Checks every range against the rest of `cfg`; the error names the field.
    pub fn validate(&self, cfg: &EnvConfig) -> Result<(), ConfigError> {
        let range = |field: &str, r: Option<[f64; 2]>, lo: f64, hi: f64, accepted: &'static str| {
            let Some([a, b]) = r else { return Ok(()) };
            for (i, v) in [a, b].into_iter().enumerate() {
                if !(v.is_finite() && (lo..=hi).contains(&v)) {
                    return Err(ConfigError::OutOfRange {
                        field: format!("randomize.{field}[{i}]"),
                        value: v,
                        accepted,
                    });
                }
            }
            if b < a {
                return Err(ConfigError::OutOfRange {
                    field: format!("randomize.{field}[1]"),
                    value: b,
                    accepted: "at least the range's first entry",
                });
            }
            Ok(())
        };
        range(
            "speed",
            self.speed,
            0.0,
            crate::limits::MAX_SPEED,
            "0 to 60 m/s",
        )?;
        range("payload", self.payload, 0.0, 500.0, "0 to 500 kg")?;
        range(
            "fluid_temperature",
            self.fluid_temperature,
            -40.0,
            120.0,
            "-40 to 120 °C",
        )?;
        range("lag", self.lag, 1e-4, 1.0, "1e-4 to 1 s")?;
        range("noise_scale", self.noise_scale, 0.0, 10.0, "0 to 10")?;
        if self.changes_plant() {
            if crate::presets::is_full_car(&cfg.suspension) {
                return Err(full_car_plant_randomization());
            }
            // the plant of every corner of the ranges builds (a payload can push a user
            // suspension past its limits): refused here, not at a reset
            let nominal = crate::presets::suspension(&cfg.suspension)?;
            for payload in self.payload.unwrap_or([0.0; 2]) {
                for t in self.fluid_temperature.map_or([None; 2], |r| r.map(Some)) {
                    let draw = EpisodeDraw {
                        payload,
                        fluid_temperature: t,
                        ..EpisodeDraw::default()
                    };
                    crate::physics::HalfCarModel::new(&draw.suspension(&nominal))?;
                }
            }
        }
        Ok(())
    }

    /// Whether it changes the suspension (payload or fluid), so the plant is rebuilt per
    /// episode (the half car only: [`full_car_plant_randomization`]).
    pub fn changes_plant(&self) -> bool {
        self.payload.is_some() || self.fluid_temperature.is_some()
    }

    /// The draws of the training episode of `road_seed`, from a stream of their own.
    pub fn draw(&self, road_seed: u64) -> EpisodeDraw {
        let mut rng = ChaCha8Rng::seed_from_u64(road_seed ^ PLANT_SALT);
        let mut uniform = |r: Option<[f64; 2]>| {
            let u: f64 = rng.random();
            r.map(|[a, b]| a + (b - a) * u)
        };
        EpisodeDraw {
            payload: uniform(self.payload).unwrap_or(0.0),
            fluid_temperature: uniform(self.fluid_temperature),
            lag: uniform(self.lag),
            noise_scale: uniform(self.noise_scale).unwrap_or(1.0),
        }
    }
}

impl EpisodeDraw {
    /// `nominal` with this draw's payload and fluid temperature.
    pub fn suspension(&self, nominal: &SuspensionConfig) -> SuspensionConfig {
        let mut s = nominal.clone();
        s.vehicle.body_mass += self.payload;
        s.vehicle.roll_inertia += self.payload * PAYLOAD_ROLL_INERTIA / PAYLOAD_MASS;
        if let (Some(t), Some(h)) = (self.fluid_temperature, s.hydraulics.as_mut()) {
            if is_vg15_at_40c(&h.fluid) {
                let (nu, rho, beta) = vg15_at(t);
                h.fluid.kinematic_viscosity = nu;
                h.fluid.density = rho;
                h.fluid.bulk_modulus = beta;
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vg15_model_meets_its_anchor_points_and_the_grid_range() {
        // the two anchors of the Walther line, to rounding
        assert!((vg15_at(40.0).0 / 1.5e-5 - 1.0).abs() < 1e-9);
        assert!((vg15_at(100.0).0 / VG15_AT_100C - 1.0).abs() < 1e-9);
        // the ranges the sources bracket (docs/evaluation.md#robustness-grid): 2.3–4.3e-4 m²/s
        // at −20 °C and 5.1–5.8e-6 m²/s at +80 °C; 2.0 and 1.2 GPa
        let (cold, _, k_cold) = vg15_at(-20.0);
        let (hot, _, k_hot) = vg15_at(80.0);
        assert!((2.3e-4..4.3e-4).contains(&cold), "{cold}");
        assert!((5.1e-6..5.8e-6).contains(&hot), "{hot}");
        assert!((k_cold / 2.0e9 - 1.0).abs() < 0.01 && (k_hot / 1.2e9 - 1.0).abs() < 0.03);
    }

    #[test]
    fn draws_are_seeded_and_within_their_ranges() {
        let r = Randomization {
            payload: Some([0.0, 75.0]),
            lag: Some([0.005, 0.02]),
            ..Randomization::default()
        };
        let a = r.draw(7 | (1 << 63));
        assert_eq!(a, r.draw(7 | (1 << 63)));
        assert_ne!(a, r.draw(8 | (1 << 63)));
        assert!((0.0..=75.0).contains(&a.payload));
        assert!(a.lag.is_some_and(|l| (0.005..=0.02).contains(&l)));
        assert_eq!(a.fluid_temperature, None);
        assert_eq!(a.noise_scale, 1.0);
    }
}
