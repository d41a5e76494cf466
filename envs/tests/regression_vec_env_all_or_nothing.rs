//! `VecEnv::step` used to half-apply a rejected batch: when env j got a non-finite action, the
//! envs before it in its block had already stepped, so which envs advanced depended on the
//! thread count. A rejected batch now leaves every env and buffer as it was.
use hisrl_envs::env::{make, EnvError, SuspensionEnv, VecEnv};

const N: usize = 4;

fn vec_env(threads: usize, seconds: &str) -> VecEnv<SuspensionEnv> {
    let set = [format!("episode.seconds={seconds}")];
    let envs: Vec<SuspensionEnv> = (0..N)
        .map(|_| make("HisPaper-Active-v0", &set).unwrap())
        .collect();
    let mut v = VecEnv::new(envs, threads).unwrap();
    v.reset(11);
    v
}

fn actions(v: &VecEnv<SuspensionEnv>, k: usize) -> Vec<f32> {
    (0..v.len() * v.act_dim())
        .map(|i| ((k * 5 + i * 3) % 9) as f32 / 4.0 - 1.0)
        .collect()
}

/// Every buffer of the batch, as bits.
fn buffers(v: &VecEnv<SuspensionEnv>) -> (Vec<u32>, Vec<u64>, Vec<bool>, Vec<bool>) {
    (
        v.obs.iter().map(|x| x.to_bits()).collect(),
        v.rewards.iter().map(|x| x.to_bits()).collect(),
        v.terminated.clone(),
        v.truncated.clone(),
    )
}

#[test]
fn a_rejected_batch_steps_no_env_on_one_or_two_threads() {
    for threads in [1, 2] {
        let (mut tried, mut clean) = (vec_env(threads, "1.0"), vec_env(threads, "1.0"));
        for k in 0..5 {
            tried.step(&actions(&tried, k)).unwrap();
            clean.step(&actions(&clean, k)).unwrap();
        }
        let before = buffers(&tried);
        // the last env's action is bad: on either thread count an env before it shares its
        // block, and the other block runs on its own thread
        let mut bad = actions(&tried, 5);
        let a = tried.act_dim();
        bad[(N - 1) * a + 1] = f32::INFINITY;
        let e = tried.step(&bad).unwrap_err();
        assert_eq!(
            e,
            (
                N - 1,
                EnvError::InvalidAction {
                    index: 1,
                    value: f32::INFINITY
                }
            ),
            "{threads} threads"
        );
        assert!(
            buffers(&tried) == before,
            "{threads} threads: a buffer changed"
        );
        // and the envs themselves did not advance: the next steps are those of a batch that
        // never saw the rejected one
        for k in 5..8 {
            tried.step(&actions(&tried, k)).unwrap();
            clean.step(&actions(&clean, k)).unwrap();
            assert!(
                buffers(&tried) == buffers(&clean),
                "{threads} threads, step {k}"
            );
        }
    }
}

#[test]
fn an_env_due_for_its_autoreset_ignores_its_action_in_the_check() {
    // 0.05 s: the episode ends at the 10th step, the 11th resets it
    let mut v = vec_env(2, "0.05");
    for k in 0..10 {
        v.step(&actions(&v, k)).unwrap();
    }
    assert!(v.truncated.iter().all(|t| *t));
    let mut bad = actions(&v, 10);
    bad[0] = f32::NAN;
    v.step(&bad).unwrap();
    assert!(v.rewards.iter().all(|r| *r == 0.0), "every env reset");
}
