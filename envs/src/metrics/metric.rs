//! [`Metric`], the closed set of metric names: one per field of [`Metrics`], named as its JSON
//! key and ordered by that name, so a map keyed by it serialises as one keyed by the name (and
//! is read by name too: `map["rms_acc_w"]`).
use std::borrow::Borrow;
use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::str::FromStr;

use serde::{Serialize, Serializer};

use super::Metrics;
use crate::ConfigError;

/// A field of [`Metrics`] that may be absent (`Option<f64>`) or not (`f64`).
trait MetricValue {
    fn value(self) -> Option<f64>;
}

impl MetricValue for f64 {
    fn value(self) -> Option<f64> {
        Some(self)
    }
}

impl MetricValue for Option<f64> {
    fn value(self) -> Option<f64> {
        self
    }
}

/// Declares [`Metric`] with one variant per field of [`Metrics`], its name that field's name.
macro_rules! metric_names {
    ($($variant:ident => $field:ident,)*) => {
        /// The name of one of the [`Metrics`]; it serialises, displays and parses as the
        /// metric's JSON key (`rms_acc_w`), and orders by it.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Metric {
            $(
                #[doc = concat!("[`Metrics::", stringify!($field), "`].")]
                $variant,
            )*
        }

        impl Metric {
            /// Every metric, in the field order of [`Metrics`].
            pub const ALL: [Metric; [$(Metric::$variant),*].len()] = [$(Metric::$variant),*];

            /// Its JSON key in reports (`rms_acc_w`).
            pub fn name(self) -> &'static str {
                match self {
                    $(Metric::$variant => stringify!($field),)*
                }
            }

            pub(super) fn value(self, m: &Metrics) -> Option<f64> {
                match self {
                    $(Metric::$variant => MetricValue::value(m.$field),)*
                }
            }
        }
    };
}

metric_names! {
    RmsAccW => rms_acc_w,
    RmsRollAccW => rms_roll_acc_w,
    RmsPitchAccW => rms_pitch_acc_w,
    VdvW => vdv_w,
    RmsTyreDyn => rms_tyre_dyn,
    PeakBody => peak_body,
    PeakWheelL => peak_wheel_l,
    PeakWheelR => peak_wheel_r,
    PeakAcc => peak_acc,
    RmsAcc => rms_acc,
    PeakRoll => peak_roll,
    RmsRoll => rms_roll,
    PeakPitch => peak_pitch,
    MaxTravel => max_travel,
    RmsTravelL => rms_travel_l,
    RmsTravelR => rms_travel_r,
    ContactLossFrac => contact_loss_frac,
    CavitationFrac => cavitation_frac,
    PeakPressure => peak_pressure,
    MinPressure => min_pressure,
    EnergyJ => energy_j,
    RmsForceHf => rms_force_hf,
    Smoothness => smoothness,
    SteadyRoll => steady_roll,
    PeakRollRate => peak_roll_rate,
    PeakLtr => peak_ltr,
    EpisodeCost => episode_cost,
    CostComfort => cost_comfort,
    CostRoll => cost_roll,
    CostRollAngle => cost_roll_angle,
    CostTravel => cost_travel,
    CostTyre => cost_tyre,
    CostForce => cost_force,
    CostRate => cost_rate,
    CostChatter => cost_chatter,
    CostEarlyEnd => cost_early_end,
}

impl Metric {
    /// Every name, comma separated (the accepted ones in a parse error).
    pub fn accepted() -> String {
        Metric::ALL.map(Metric::name).join(", ")
    }
}

impl Ord for Metric {
    fn cmp(&self, other: &Self) -> Ordering {
        self.name().cmp(other.name())
    }
}

impl PartialOrd for Metric {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

// `Borrow<str>` needs `Eq`, `Ord` and `Hash` to agree with the name's.
impl Hash for Metric {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.name().hash(state);
    }
}

impl Borrow<str> for Metric {
    fn borrow(&self) -> &str {
        self.name()
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Metric {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl FromStr for Metric {
    type Err = ConfigError;

    /// The metric of JSON key `s`; any other name is an error listing the accepted ones.
    fn from_str(s: &str) -> Result<Self, ConfigError> {
        Metric::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| ConfigError::UnknownName {
                field: "metric".into(),
                value: s.into(),
                accepted: Metric::accepted(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{MetricsAccumulator, RideSample};

    #[test]
    fn a_metric_name_with_a_typo_is_an_error_naming_the_accepted_ones() {
        let e = "rms_acc_ww".parse::<Metric>().unwrap_err().to_string();
        assert!(e.contains("`metric` = \"rms_acc_ww\" is unknown"), "{e}");
        for m in Metric::ALL {
            assert!(e.contains(m.name()), "{e} lacks {m}");
        }
        assert_eq!("rms_acc_w".parse::<Metric>().unwrap(), Metric::RmsAccW);
    }

    #[test]
    fn the_names_are_the_json_keys_of_the_metrics_in_their_order() {
        // the full car with pressures: every optional metric present
        let mut m = MetricsAccumulator::new(0.005, &[3000.0; 4], &RideSample::at_rest(4)).finish();
        m.peak_pressure = Some(1.0e5);
        m.min_pressure = Some(0.9e5);
        // and an env episode's cost terms
        for (i, c) in [
            &mut m.episode_cost,
            &mut m.cost_comfort,
            &mut m.cost_roll,
            &mut m.cost_roll_angle,
            &mut m.cost_travel,
            &mut m.cost_tyre,
            &mut m.cost_force,
            &mut m.cost_rate,
            &mut m.cost_chatter,
            &mut m.cost_early_end,
        ]
        .into_iter()
        .enumerate()
        {
            *c = Some(i as f64);
        }
        let json = serde_json::to_value(&m).unwrap();
        let mut keys: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        keys.sort_unstable();
        let mut names: Vec<&str> = Metric::ALL.map(Metric::name).to_vec();
        names.sort_unstable();
        assert_eq!(keys, names);
        for metric in Metric::ALL {
            assert_eq!(json[metric.name()].as_f64(), m.get(metric), "{metric}");
            assert_eq!(metric.name().parse::<Metric>().unwrap(), metric);
        }
        let mut sorted = Metric::ALL;
        sorted.sort();
        assert_eq!(sorted.map(Metric::name).to_vec(), names);
    }

    #[test]
    fn values_leave_out_what_json_writes_as_null() {
        let mut m = MetricsAccumulator::new(0.005, &[3000.0; 2], &RideSample::at_rest(2)).finish();
        m.vdv_w = f64::NAN;
        let values = m.values();
        assert!(!values.contains_key(&Metric::VdvW));
        assert!(!values.contains_key(&Metric::RmsPitchAccW));
        assert!(!values.contains_key(&Metric::PeakPressure));
        assert_eq!(values[&Metric::RmsAccW], 0.0);
        assert_eq!(
            serde_json::to_string(&values).unwrap(),
            serde_json::to_string(&{
                let v = serde_json::to_value(&m).unwrap();
                v.as_object()
                    .unwrap()
                    .iter()
                    .filter(|(_, x)| x.is_f64())
                    .map(|(k, x)| (k.clone(), x.as_f64().unwrap()))
                    .collect::<std::collections::BTreeMap<_, _>>()
            })
            .unwrap()
        );
    }
}
