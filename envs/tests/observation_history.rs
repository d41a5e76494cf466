//! `observation.history`: on every registered env, each appended frame is bit for bit the
//! current frame of the same env without history `k · stride` steps back (the episode's first
//! before it starts), the history changes neither the current frame nor the car, the names say
//! each frame's lag, the mirror maps each frame onto itself, and a bad history is refused by
//! name.
use hisrl_envs::env::{env_config, env_ids, Env, SuspensionEnv};
use hisrl_envs::error::ConfigError;

const HISTORY: usize = 2;
const STRIDE: usize = 3;

/// The env `id` without and with the history (`None`: the id does not build with it).
fn twins(id: &str) -> Option<(SuspensionEnv, SuspensionEnv)> {
    let set = [
        format!("observation.history={HISTORY}"),
        format!("observation.history_stride={STRIDE}"),
    ];
    let plain = SuspensionEnv::new(env_config(id, &[]).ok()?).ok()?;
    let stacked = SuspensionEnv::new(env_config(id, &set).ok()?).ok()?;
    Some((plain, stacked))
}

#[test]
fn every_past_frame_is_the_frame_of_its_lag_and_the_car_is_unchanged() {
    let mut checked = 0;
    for id in env_ids() {
        let (mut plain, mut stacked) = twins(id).unwrap_or_else(|| panic!("{id} builds"));
        let n = plain.observation_space().dim();
        assert_eq!(stacked.observation_space().dim(), (1 + HISTORY) * n, "{id}");
        for episode in 0..2u64 {
            let (first, _) = plain.reset(Some(7 + episode));
            let (obs, _) = stacked.reset(Some(7 + episode));
            let mut frames = vec![first];
            assert_eq!(obs, frames[0].repeat(1 + HISTORY), "{id}: the first frame");
            let actions = plain.action_space().dim();
            for t in 0..12 {
                // a force that moves the car, alternating in sign
                let a = vec![if t % 2 == 0 { 0.5 } else { -0.3 }; actions];
                let p = plain.step(&a).unwrap();
                let s = stacked.step(&a).unwrap();
                assert_eq!(p.reward.to_bits(), s.reward.to_bits(), "{id} step {t}");
                frames.push(p.obs);
                let now = frames.len() - 1;
                for k in 0..=HISTORY {
                    let back = now.saturating_sub(k * STRIDE);
                    assert_eq!(
                        &s.obs[k * n..(k + 1) * n],
                        frames[back].as_slice(),
                        "{id}: frame {k} at step {t}"
                    );
                }
                if p.terminated || p.truncated {
                    break;
                }
            }
        }
        checked += 1;
    }
    assert_eq!(checked, env_ids().len());
}

#[test]
fn each_frame_is_named_by_its_lag_and_mirrored_onto_itself() {
    let (plain, stacked) = twins("HisClassic-Realistic-v0").unwrap();
    let n = plain.observation_names().len();
    let names = stacked.observation_names();
    assert_eq!(&names[..n], plain.observation_names());
    assert_eq!(names[n], names[0].replacen(": ", " (t-3): ", 1));
    assert_eq!(names[2 * n], "body (t-6): heave acc /10 [m/s2]");
    let (m0, m) = (plain.mirror().unwrap(), stacked.mirror().unwrap());
    for k in 0..=HISTORY {
        for i in 0..n {
            let j = k * n + i;
            assert_eq!(m.observation.source[j], k * n + m0.observation.source[i]);
            assert_eq!(m.observation.sign[j], m0.observation.sign[i]);
        }
    }
}

#[test]
fn a_history_out_of_range_is_refused_by_name() {
    for (set, field) in [
        ("observation.history=17", "observation.history"),
        ("observation.history_stride=0", "observation.history_stride"),
        (
            "observation.history_stride=101",
            "observation.history_stride",
        ),
    ] {
        let err = env_config("HisClassic-Realistic-v0", &[set.to_string()])
            .and_then(SuspensionEnv::new)
            .err()
            .unwrap_or_else(|| panic!("{set} accepted"));
        assert!(
            matches!(&err, ConfigError::OutOfRange { field: f, .. } if f == field),
            "{set}: {err}"
        );
    }
}
