//! The one-at-a-time perturbations of the grid: what each changes on an env config and its
//! car (payload, fluid temperature, actuator lag, sensor noise), its name and its source.
use hisrl_envs::env::{
    is_vg15_at_40c, vg15_at, CarKind, EnvConfig, ObservationMode, ObservationNoise, PlantConfig,
    PAYLOAD_MASS, PAYLOAD_ROLL_INERTIA,
};
use hisrl_envs::ConfigError;
use serde::Serialize;

/// First-order actuator lags [s]: `τ = 1/(2π f_c)` at 20 Hz (a fully active actuator, about
/// twice wheel hop) and at 8 Hz (slow-active, a little above the 5 Hz of Mercedes' ABC); both
/// bandwidths are judgements bracketed by ABC's 5 Hz.
pub const LAGS: [(f64, &str); 2] = [
    (1.0 / (2.0 * std::f64::consts::PI * 20.0), "lag 8 ms"),
    (1.0 / (2.0 * std::f64::consts::PI * 8.0), "lag 20 ms"),
];

/// One off-nominal change of the plant, the actuators or the sensors.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Perturbation {
    /// Added sprung mass [kg] and roll inertia [kg·m²] (on the env's suspension and on the
    /// passive car alike).
    Payload {
        /// [kg]
        added_mass: f64,
        /// [kg·m²]
        added_roll_inertia: f64,
    },
    /// The ISO VG 15 mineral oil at another temperature (applied only to a suspension that
    /// runs that oil at 40 °C; the passive car has no fluid).
    Fluid {
        /// [°C]
        temperature_c: f64,
        /// [m²/s]
        kinematic_viscosity: f64,
        /// [Pa]
        bulk_modulus: f64,
        /// [kg/m³]
        density: f64,
    },
    /// A first-order actuator lag (`action.lag`) [s].
    ActuatorLag {
        /// [s]
        tau: f64,
    },
    /// Accelerometer noise on the body accelerations (`observation.noise`).
    SensorNoise(ObservationNoise),
}

/// A perturbation with its name in reports and where its values come from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NamedPerturbation {
    /// Its name (a row of the one-at-a-time map).
    pub name: String,
    /// What changes.
    pub perturbation: Perturbation,
    /// Where the values come from.
    pub source: String,
}

/// The one-at-a-time perturbations of the grid, in map order.
pub fn default_perturbations() -> Vec<NamedPerturbation> {
    let fluid_source =
        "hisrl_envs::env::vg15_at — viscosity: ASTM D341 (Walther) line through ISO \
        VG 15 at 40 °C (15 mm²/s, ISO 3448) and 3.8 mm²/s at 100 °C (judgement, 3.5–4.1 for HM to \
        HV oils), giving 3.1e-4 m²/s at −20 °C and 5.5e-6 m²/s at +80 °C; bulk modulus: falls with \
        temperature (Danfoss 520L0463), 0.55 %/K a judgement; density: 7e-4 /K expansion \
        (judgement)";
    let mut p = vec![NamedPerturbation {
        name: "payload +2 passengers".into(),
        perturbation: Perturbation::Payload {
            added_mass: PAYLOAD_MASS,
            added_roll_inertia: PAYLOAD_ROLL_INERTIA,
        },
        source: "ISO 2416:1992: 68 kg per occupant + 7 kg luggage; half of 150 kg on this \
                 plane and occupants at 0.37 m from the centreline (judgements)"
            .into(),
    }];
    for t in [-20.0, 80.0] {
        let (nu, density, k) = vg15_at(t);
        p.push(NamedPerturbation {
            name: format!("fluid {t:+} °C"),
            perturbation: Perturbation::Fluid {
                temperature_c: t,
                kinematic_viscosity: nu,
                bulk_modulus: k,
                density,
            },
            source: fluid_source.into(),
        });
    }
    for (tau, name) in LAGS {
        p.push(NamedPerturbation {
            name: name.into(),
            perturbation: Perturbation::ActuatorLag { tau },
            source: "τ = 1/(2π f_c), f_c = 20 Hz and 8 Hz: judgements bracketed by the 5 Hz \
                     of Mercedes' ABC (Mercedes-Benz)"
                .into(),
        });
    }
    p.push(NamedPerturbation {
        name: "sensor noise".into(),
        perturbation: Perturbation::SensorNoise(ObservationNoise::default()),
        source: "Analog Devices ADXL313 data sheet Rev. C, Table 1 (X/Y): 150 µg/√Hz, ±50 mg \
                 zero-g offset taken as the offset's standard deviation; every sensor's band \
                 limit at its default (docs/env.md#sensor-bandwidths)"
            .into(),
    });
    p
}

/// Picks perturbations of [`default_perturbations`] by name (comma separated; `payload`,
/// `fluid-cold`, `fluid-hot`, `lag-8ms`, `lag-20ms`, `noise`; `all`; `none`).
pub fn perturbations_named(list: &str) -> Result<Vec<NamedPerturbation>, ConfigError> {
    const KEYS: [&str; 6] = [
        "payload",
        "fluid-cold",
        "fluid-hot",
        "lag-8ms",
        "lag-20ms",
        "noise",
    ];
    let all = default_perturbations();
    let mut out = Vec::new();
    for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        match name {
            "all" => return Ok(all),
            "none" => {}
            _ => match KEYS.iter().position(|k| *k == name) {
                Some(i) if !out.contains(&all[i]) => out.push(all[i].clone()),
                Some(_) => {}
                None => {
                    return Err(ConfigError::UnknownName {
                        field: "--perturbations".into(),
                        value: name.into(),
                        accepted: format!("{}, all or none", KEYS.join(", ")),
                    })
                }
            },
        }
    }
    Ok(out)
}

impl Perturbation {
    /// Applies it to an env config and its car; returns the fields it changed
    /// (`field: old → new`), empty when it changes nothing here. On the full car the payload is
    /// both axles' planes' (twice the half car's mass and roll inertia, at the centre of
    /// gravity: the pitch inertia and the front/rear split of the load unchanged, a judgement
    /// for occupants seated near it), and there is no sensor noise to replace.
    pub fn apply(&self, cfg: &mut EnvConfig, plant: &mut PlantConfig) -> Vec<String> {
        let mut changed = Vec::new();
        let mut set = |field: &str, slot: &mut f64, value: f64| {
            if *slot != value {
                changed.push(format!("{field}: {} → {}", short(*slot), short(value)));
                *slot = value;
            }
        };
        let full_car = plant.kind() == CarKind::FullCar;
        match self {
            Self::Payload {
                added_mass,
                added_roll_inertia,
            } => {
                let (mass, inertia) = match plant {
                    PlantConfig::Half(s) => (&mut s.vehicle.body_mass, &mut s.vehicle.roll_inertia),
                    PlantConfig::Full(f) => (&mut f.vehicle.body_mass, &mut f.vehicle.roll_inertia),
                };
                let planes = if full_car { 2.0 } else { 1.0 };
                let (m, i) = (
                    *mass + planes * added_mass,
                    *inertia + planes * added_roll_inertia,
                );
                set("vehicle.body_mass", mass, m);
                set("vehicle.roll_inertia", inertia, i);
            }
            Self::Fluid {
                kinematic_viscosity,
                bulk_modulus,
                density,
                ..
            } => {
                let hydraulics = match plant {
                    PlantConfig::Half(s) => s.hydraulics.as_mut(),
                    PlantConfig::Full(f) => f.hydraulics.as_mut(),
                };
                if let Some(f) = hydraulics.map(|h| &mut h.fluid) {
                    if is_vg15_at_40c(f) {
                        set(
                            "hydraulics.fluid.kinematic_viscosity",
                            &mut f.kinematic_viscosity,
                            *kinematic_viscosity,
                        );
                        set(
                            "hydraulics.fluid.bulk_modulus",
                            &mut f.bulk_modulus,
                            *bulk_modulus,
                        );
                        set("hydraulics.fluid.density", &mut f.density, *density);
                    }
                }
            }
            Self::ActuatorLag { tau } => {
                if cfg.action.lag != Some(*tau) {
                    let old = cfg.action.lag.map_or("none".into(), short);
                    changed.push(format!("action.lag: {old} → {} s", short(*tau)));
                    cfg.action.lag = Some(*tau);
                }
            }
            Self::SensorNoise(n) => {
                if cfg.observation.mode == ObservationMode::Sensors && !full_car {
                    changed.push(format!(
                        "observation.noise: accel_density {}, accel_bias {}",
                        n.accel_density, n.accel_bias
                    ));
                    // the accelerometers replaced, the env's other sensors kept
                    let mut noise = cfg.observation.noise.clone().unwrap_or_default();
                    noise.accel_density = n.accel_density;
                    noise.accel_bias = n.accel_bias;
                    cfg.observation.noise = Some(noise);
                }
            }
        }
        changed
    }

    /// Why it changes nothing on `plant` / `cfg`, for the notes.
    pub(super) fn why_not(&self, plant: &PlantConfig, cfg: &EnvConfig) -> String {
        let hydraulics = match plant {
            PlantConfig::Half(s) => s.hydraulics.is_some(),
            PlantConfig::Full(f) => f.hydraulics.is_some(),
        };
        match self {
            Self::Fluid { .. } if !hydraulics => {
                format!("the {} suspension has no HIS fluid", plant.name())
            }
            Self::Fluid { .. } => format!(
                "the temperature values are for the ISO VG 15 mineral oil of his-classic; the \
                 {} fluid is another (its temperature data are not sourced)",
                plant.name()
            ),
            Self::SensorNoise(_) if plant.kind() == CarKind::FullCar => {
                format!(
                    "{} runs the full car, which has no sensor-noise model yet",
                    cfg.id
                )
            }
            Self::SensorNoise(_) => format!(
                "{} observes {:?}, which has no accelerometer entries",
                cfg.id, cfg.observation.mode
            ),
            _ => "it is already so".into(),
        }
    }
}

/// `v` to four significant digits, for the `changed` lines (the JSON keeps every digit in
/// `perturbations`).
fn short(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        format!("{v:.3e}")
    } else {
        let digits = (3 - v.abs().log10().floor().max(-3.0) as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}
