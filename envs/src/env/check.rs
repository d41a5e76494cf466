//! `check_env`: the Gymnasium checker's checks in Rust — spaces well formed, observations of
//! the right shape inside the space, reset determinism for equal seeds and change for
//! different seeds, step determinism, finite rewards, flags that make sense, bad actions
//! refused with the state untouched.
use super::Env;

/// A failed check.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("check `{check}` failed: {detail}")]
pub struct CheckError {
    /// Which check.
    pub check: &'static str,
    /// What was seen.
    pub detail: String,
}

fn fail(check: &'static str, detail: impl Into<String>) -> CheckError {
    CheckError {
        check,
        detail: detail.into(),
    }
}

/// Observations and rewards of `steps` steps with a fixed action sequence from `seed`.
fn rollout<E: Env>(
    env: &mut E,
    seed: u64,
    steps: usize,
) -> Result<Vec<(Vec<f32>, f64)>, CheckError> {
    let (obs, _) = env.reset(Some(seed));
    let mut out = vec![(obs, 0.0)];
    let n = env.action_space().dim();
    for k in 0..steps {
        let action: Vec<f32> = (0..n).map(|i| (0.37 * (k + i) as f32).sin()).collect();
        let s = env
            .step(&action)
            .map_err(|e| fail("step", format!("step {k}: {e}")))?;
        out.push((s.obs, s.reward));
        if s.terminated || s.truncated {
            break;
        }
    }
    Ok(out)
}

/// Runs every check on `env`.
pub fn check_env<E: Env>(env: &mut E) -> Result<(), CheckError> {
    let (os, asp) = (env.observation_space().clone(), env.action_space().clone());
    if !os.is_well_formed() || os.dim() == 0 {
        return Err(fail("observation space", format!("{os:?}")));
    }
    if !asp.is_well_formed()
        || asp.dim() == 0
        || asp.low.iter().any(|&l| l != -1.0)
        || asp.high.iter().any(|&h| h != 1.0)
    {
        return Err(fail(
            "action space",
            format!("must be [-1, 1]^n, got {asp:?}"),
        ));
    }
    let (obs, _) = env.reset(Some(7));
    if obs.len() != os.dim() || !os.contains(&obs) {
        return Err(fail("reset observation", format!("{obs:?} not in {os:?}")));
    }
    let (again, _) = env.reset(Some(7));
    if obs
        .iter()
        .zip(&again)
        .any(|(a, b)| a.to_bits() != b.to_bits())
    {
        return Err(fail(
            "reset determinism",
            "equal seeds gave different observations",
        ));
    }
    let a = rollout(env, 11, 60)?;
    let b = rollout(env, 11, 60)?;
    let c = rollout(env, 12, 60)?;
    for (k, ((oa, ra), (ob, rb))) in a.iter().zip(&b).enumerate() {
        if ra.to_bits() != rb.to_bits()
            || oa.iter().zip(ob).any(|(x, y)| x.to_bits() != y.to_bits())
        {
            return Err(fail("step determinism", format!("diverged at step {k}")));
        }
        if !ra.is_finite() {
            return Err(fail("finite rewards", format!("reward {ra} at step {k}")));
        }
        if !os.contains(oa) {
            return Err(fail("observation in space", format!("step {k}: {oa:?}")));
        }
    }
    if a.len() == c.len() && a.iter().zip(&c).all(|(x, y)| x == y) {
        return Err(fail(
            "seeding",
            "seeds 11 and 12 gave identical trajectories",
        ));
    }
    // truncation is not after one step, and bad actions leave the state untouched
    env.reset(Some(5));
    let n = asp.dim();
    let first = env
        .step(&vec![0.0; n])
        .map_err(|e| fail("step", e.to_string()))?;
    if first.truncated || first.terminated {
        return Err(fail("flags", "episode ended after one step"));
    }
    let mut bad = vec![0.0; n];
    bad[0] = f32::NAN;
    if env.step(&bad).is_ok() {
        return Err(fail("bad action", "a NaN action was accepted"));
    }
    if env.step(&vec![0.0; n + 1]).is_ok() {
        return Err(fail("bad action", "a wrong-length action was accepted"));
    }
    let after = env
        .step(&vec![0.0; n])
        .map_err(|e| fail("step", e.to_string()))?;
    env.reset(Some(5));
    env.step(&vec![0.0; n])
        .map_err(|e| fail("step", e.to_string()))?;
    let clean = env
        .step(&vec![0.0; n])
        .map_err(|e| fail("step", e.to_string()))?;
    if after.obs != clean.obs || after.reward.to_bits() != clean.reward.to_bits() {
        return Err(fail("bad action", "a refused action changed the state"));
    }
    Ok(())
}
