//! The episode's cost by the reward's terms (`episode_cost`, `cost_*` metrics): they add up to
//! minus the return, the chatter term is the `rms_force_hf` metric priced at `w_chatter`, and a
//! zero weight costs nothing.
use hisrl_envs::env::{make, Env, SuspensionEnv};
use hisrl_envs::metrics::Metrics;

/// The metrics of one episode from `seed` under a pattern that chatters (a 50 Hz square wave
/// on a slow sine), with `set` on `HisClassic-Active-v0`.
fn episode(set: &[&str], seed: u64) -> (Metrics, f64, SuspensionEnv) {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let mut env = make("HisClassic-Active-v0", &set).unwrap();
    env.reset(Some(seed));
    for k in 0.. {
        let square = if (k / 2) % 2 == 0 { 0.2 } else { -0.2 };
        let a = [square + 0.1 * (k as f32 * 0.03).sin(), -square];
        let s = env.step(&a).unwrap();
        if let Some(summary) = s.info.episode {
            return (summary.metrics, summary.episode_return, env);
        }
    }
    unreachable!()
}

#[test]
fn the_terms_add_up_to_minus_the_return() {
    let (m, ret, _) = episode(
        &["reward.w_chatter=30", "reward.w_rate=0.2", "reward.scale=2"],
        3,
    );
    let terms = [
        m.cost_comfort,
        m.cost_roll,
        m.cost_roll_angle,
        m.cost_travel,
        m.cost_tyre,
        m.cost_force,
        m.cost_rate,
        m.cost_chatter,
        m.cost_early_end,
    ]
    .map(Option::unwrap);
    let sum: f64 = terms.iter().sum();
    assert_eq!(m.episode_cost, Some(-ret));
    // 1e-9: the same products summed in another order, over 2 000 steps
    assert!((sum + ret).abs() < 1e-9 * ret.abs(), "{sum} vs {}", -ret);
    assert!(terms.iter().all(|t| *t >= 0.0), "{terms:?}");
    assert!(m.cost_rate.unwrap() > 0.0 && m.cost_chatter.unwrap() > 0.0);
}

#[test]
fn the_chatter_term_is_the_force_above_20_hz_priced_at_its_weight() {
    let (w, scale) = (30.0, 2.0);
    let (m, _, env) = episode(&["reward.w_chatter=30", "reward.scale=2"], 4);
    let (fmax, n) = (env.config().action.max_force, m_steps(&env));
    // Σ_steps Σ_struts F_hf² = rms² · struts · steps
    let want = scale * w * m.rms_force_hf.powi(2) * 2.0 * n / fmax.powi(2);
    let got = m.cost_chatter.unwrap();
    assert!((got / want - 1.0).abs() < 1e-9, "{got} vs {want}");
    assert!(
        m.rms_force_hf > 100.0,
        "the pattern chatters: {}",
        m.rms_force_hf
    );
    // unpriced, it costs nothing and the rest is unchanged
    let (free, _, _) = episode(&["reward.scale=2"], 4);
    assert_eq!(free.cost_chatter, Some(0.0));
    assert_eq!(free.cost_comfort, m.cost_comfort);
    assert_eq!(free.rms_force_hf, m.rms_force_hf);
}

/// Steps of the env's episodes.
fn m_steps(env: &SuspensionEnv) -> f64 {
    let e = &env.config().episode;
    (e.seconds / e.control_dt).round()
}

#[test]
fn a_negative_chatter_weight_is_refused_by_name() {
    let e = make("HisClassic-Active-v0", &["reward.w_chatter=-1".to_string()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("reward.w_chatter"), "{e}");
}
