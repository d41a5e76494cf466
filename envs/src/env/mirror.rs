//! The left–right mirror image of an environment's observation and action vectors: signed
//! permutations read off the observation layout, for policies that act the same on a car and its
//! mirror image (a symmetric state then gets a symmetric action: no roll moment at rest).
//!
//! Mirroring the car about its longitudinal vertical plane swaps left and right and negates
//! every roll-signed quantity: `y_i = s_i x_{π(i)}` with `π` swapping each left entry with the
//! right entry of the same group and quantity and `s_i = −1` for roll angles, rates and accelerations, the
//! lateral acceleration and its rate, and the left−right travel difference. Active forces swap
//! sides and keep their sign (both push the body up from the wheel).
use serde::{Deserialize, Serialize};

use super::config::ActionMode;
use super::observation_layout::ObservationLayout;
use crate::error::ConfigError;

/// A signed permutation `y_i = sign_i · x_{source_i}` that is its own inverse.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignedPermutation {
    /// The entry each output entry is read from.
    pub source: Vec<usize>,
    /// The sign it is read with (±1).
    pub sign: Vec<f32>,
}

impl SignedPermutation {
    /// Entries.
    pub fn len(&self) -> usize {
        self.source.len()
    }

    /// Whether it maps nothing.
    pub fn is_empty(&self) -> bool {
        self.source.is_empty()
    }

    /// `out_i = sign_i · x_{source_i}`.
    pub fn apply(&self, x: &[f32], out: &mut [f32]) {
        for ((o, &s), &sign) in out.iter_mut().zip(&self.source).zip(&self.sign) {
            *o = sign * x[s];
        }
    }

    /// Why it is not an involutive signed permutation of `n` entries (`None`: it is): lengths,
    /// sources in range, signs ±1, `π(π(i)) = i` and `s_i = s_{π(i)}`.
    pub fn defect(&self, n: usize) -> Option<String> {
        if self.source.len() != n || self.sign.len() != n {
            return Some(format!("source and sign must have {n} entries"));
        }
        for (i, (&s, &sign)) in self.source.iter().zip(&self.sign).enumerate() {
            if s >= n {
                return Some(format!("source[{i}] = {s} is out of range 0..{n}"));
            }
            if sign != 1.0 && sign != -1.0 {
                return Some(format!("sign[{i}] = {sign} (accepted: 1 or -1)"));
            }
            if self.source[s] != i || self.sign[s] != sign {
                return Some(format!(
                    "entry {i} is not its own mirror's mirror (source {s}, sign {sign})"
                ));
            }
        }
        None
    }

    /// Projects running statistics onto mirror-symmetric ones: `mean_i ← ½(mean_i + s_i
    /// mean_{π(i)})`, `var_i ← ½(var_i + var_{π(i)})`, so that normalising a mirrored
    /// observation gives exactly the mirrored normalised one.
    pub fn symmetrize(&self, mean: &mut [f64], var: &mut [f64]) {
        let (m0, v0) = (mean.to_vec(), var.to_vec());
        for (i, (&s, &sign)) in self.source.iter().zip(&self.sign).enumerate() {
            mean[i] = 0.5 * (m0[i] + f64::from(sign) * m0[s]);
            var[i] = 0.5 * (v0[i] + v0[s]);
        }
    }
}

/// The mirror image of an environment's observations and actions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mirror {
    /// On the observation vector.
    pub observation: SignedPermutation,
    /// On the action vector.
    pub action: SignedPermutation,
}

/// The mirror of an environment with observation layout `layout`, actions of `mode` and half
/// tracks `half_tracks` [m] (left, right); `env` names it in the error. Each entry is read
/// from its layout's mirror partner with its sign, and each strut's force from its partner's
/// (left at the even corners). Semi-active valve openings have no mirror map (their valves'
/// sides are the layout's), and a car whose half tracks differ has no mirror image.
pub fn mirror_of(
    env: &str,
    layout: &ObservationLayout,
    mode: ActionMode,
    half_tracks: [f64; 2],
) -> Result<Mirror, ConfigError> {
    let refuse = |reason: String| ConfigError::NoMirror {
        env: env.into(),
        reason,
    };
    if half_tracks[0] != half_tracks[1] {
        return Err(refuse(format!(
            "its half tracks differ ({} m left, {} m right)",
            half_tracks[0], half_tracks[1]
        )));
    }
    let corners = layout.car().corners();
    let action = match mode {
        ActionMode::Active => SignedPermutation {
            source: (0..corners).map(|i| i ^ 1).collect(),
            sign: vec![1.0; corners],
        },
        ActionMode::SemiActive => {
            return Err(refuse(
                "semi-active valve openings have no left-right map (accepted: active forces)"
                    .into(),
            ))
        }
    };
    let entries = layout.entries();
    Ok(Mirror {
        observation: SignedPermutation {
            source: entries.iter().map(|e| e.mirror).collect(),
            sign: entries.iter().map(|e| e.mirror_sign).collect(),
        },
        action,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::{env_config, CarKind};

    fn layout_for(id: &str, set: &[&str]) -> (ObservationLayout, ActionMode) {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let cfg = env_config(id, &set).expect("env");
        (
            ObservationLayout::new(&cfg, CarKind::HalfCar),
            cfg.action.mode,
        )
    }

    fn mirror_for(id: &str, set: &[&str]) -> Mirror {
        let (layout, mode) = layout_for(id, set);
        mirror_of(id, &layout, mode, [1.0, 1.0]).expect("mirror")
    }

    #[test]
    fn the_sensor_observations_swap_sides_and_negate_roll() {
        let m = mirror_for("HisClassic-Active-v0", &["observation.lateral=true"]);
        // heave acc, roll acc, heave rate, roll rate, left ×4, right ×4, a_y, its rate, roll,
        // travel difference
        let source = [0, 1, 2, 3, 8, 9, 10, 11, 4, 5, 6, 7, 12, 13, 14, 15];
        let sign = [
            1., -1., 1., -1., 1., 1., 1., 1., 1., 1., 1., 1., -1., -1., -1., -1.,
        ];
        assert_eq!(m.observation.source, source);
        assert_eq!(m.observation.sign, sign);
        assert_eq!(m.action.source, [1, 0]);
        assert_eq!(m.observation.defect(16), None);
    }

    #[test]
    fn every_observation_layout_has_an_involutive_mirror() {
        for set in [
            &["observation.mode=full_state"][..],
            &["observation.mode=full_state", "observation.lateral=true"],
            &["observation.preview=[1.0, 2.0]"],
        ] {
            let m = mirror_for("HisClassic-Active-v0", set);
            let n = m.observation.len();
            assert_eq!(m.observation.defect(n), None, "{set:?}");
            // the full state's roll entries are negated, its sides swapped
            let x: Vec<f32> = (0..n).map(|i| i as f32 + 1.0).collect();
            let (mut y, mut z) = (vec![0.0; n], vec![0.0; n]);
            m.observation.apply(&x, &mut y);
            m.observation.apply(&y, &mut z);
            assert_eq!(x, z, "{set:?}");
        }
    }

    #[test]
    fn an_asymmetric_car_or_valve_actions_have_no_mirror() {
        let (layout, _) = layout_for("HisClassic-Active-v0", &[]);
        let e = mirror_of("X", &layout, ActionMode::Active, [1.0, 0.9]).unwrap_err();
        assert!(e.to_string().contains("half tracks"), "{e}");
        let e = mirror_of("X", &layout, ActionMode::SemiActive, [1.0, 1.0]).unwrap_err();
        assert!(e.to_string().contains("semi-active"), "{e}");
    }

    #[test]
    fn symmetrized_statistics_normalise_a_mirrored_vector_into_the_mirrored_one() {
        let m = mirror_for("HisClassic-Active-v0", &["observation.lateral=true"]);
        let n = m.observation.len();
        let mut mean: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.3).collect();
        let mut var: Vec<f64> = (0..n).map(|i| 1.0 + 0.2 * i as f64).collect();
        m.observation.symmetrize(&mut mean, &mut var);
        let norm = |x: &[f32]| -> Vec<f32> {
            x.iter()
                .enumerate()
                .map(|(i, v)| ((f64::from(*v) - mean[i]) / var[i].sqrt()) as f32)
                .collect()
        };
        let x: Vec<f32> = (0..n).map(|i| (i as f32 * 0.37).sin()).collect();
        let mut mx = vec![0.0; n];
        m.observation.apply(&x, &mut mx);
        let mut m_nx = vec![0.0; n];
        m.observation.apply(&norm(&x), &mut m_nx);
        // exact: the signs are ±1 and the symmetrised statistics agree bit for bit
        assert_eq!(norm(&mx), m_nx);
    }
}
