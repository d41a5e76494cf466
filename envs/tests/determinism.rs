//! Same seed ⇒ identical bits (across runs and across 1 vs 2 threads in `VecEnv`); another
//! seed differs; observations stay in bounds.
use hisrl_envs::env::{make, SuspensionEnv, VecEnv};

fn run_vec(threads: usize, seed: u64) -> (Vec<u32>, Vec<u64>) {
    let envs: Vec<SuspensionEnv> = (0..4)
        .map(|_| make("HisPaper-Active-v0", &["episode.seconds=0.5".to_string()]).unwrap())
        .collect();
    let mut v = VecEnv::new(envs, threads).unwrap();
    v.reset(seed);
    let (mut obs, mut rew) = (Vec::new(), Vec::new());
    for k in 0..250 {
        let actions: Vec<f32> = (0..v.len() * v.act_dim())
            .map(|i| ((k * 7 + i * 3) % 11) as f32 / 5.0 - 1.0)
            .collect();
        v.step(&actions).unwrap();
        obs.extend(v.obs.iter().map(|x| x.to_bits()));
        rew.extend(v.rewards.iter().map(|x| x.to_bits()));
        let space = v.observation_space().clone();
        for row in v.obs.chunks(v.obs_dim()) {
            assert!(space.contains(row));
        }
    }
    (obs, rew)
}

#[test]
fn vec_env_is_bit_identical_across_thread_counts_and_runs() {
    let one = run_vec(1, 3);
    assert_eq!(one, run_vec(2, 3));
    assert_eq!(one, run_vec(2, 3));
    assert_ne!(one.1, run_vec(1, 4).1, "another seed, other rewards");
}

#[test]
fn vec_env_autoresets_on_the_step_after_an_episode_ends() {
    use hisrl_envs::env::Env;
    let set = ["episode.seconds=0.05".to_string()];
    let envs: Vec<SuspensionEnv> = (0..2)
        .map(|_| make("Passive-Active-v0", &set).unwrap())
        .collect();
    let mut v = VecEnv::new(envs, 2).unwrap();
    v.reset(0);
    // env 1 of the vector is seeded 0 + 1: a single env of that seed, stepped alongside
    let mut single = make("Passive-Active-v0", &set).unwrap();
    let d = v.obs_dim();
    let mut obs = vec![0.0; d];
    single.reset_into(Some(1), &mut obs);
    assert_eq!(&v.obs[d..], &obs[..], "the first observation");
    let push = [0.3, -0.2, 0.5, -0.4];
    for k in 0..10 {
        v.step(&push).unwrap();
        let t = single.step_into(&push[2..], &mut obs).unwrap();
        assert_eq!(v.truncated[1], k == 9, "10 steps of 5 ms end the episode");
        assert_eq!(v.rewards[1].to_bits(), t.reward.to_bits(), "step {k}");
        // on the done step too, the observation is the episode's own (its final one)
        assert_eq!(&v.obs[d..], &obs[..], "step {k}");
    }
    assert!(v.infos[1].episode.is_some());
    // the step after: the action is ignored, reward 0, the next episode's first observation
    v.step(&[1.0, 1.0, 1.0, 1.0]).unwrap();
    assert_eq!(v.rewards, vec![0.0, 0.0], "the reset step returns reward 0");
    assert!(!v.truncated[0] && !v.terminated[0]);
    single.reset_into(None, &mut obs);
    assert_eq!(
        &v.obs[d..],
        &obs[..],
        "the reset step's observation is the new episode's"
    );
}

#[test]
fn a_masked_reset_resets_only_the_masked_envs_and_can_continue_their_streams() {
    use hisrl_envs::env::{Env, EnvError};
    let set = ["episode.seconds=0.05".to_string()];
    let envs: Vec<SuspensionEnv> = (0..3)
        .map(|_| make("Passive-Active-v0", &set).unwrap())
        .collect();
    let mut v = VecEnv::new(envs, 2).unwrap();
    v.reset(5);
    let d = v.obs_dim();
    let push = [0.3, -0.2, 0.5, -0.4, 0.1, 0.2];
    v.step(&push).unwrap();
    let before = v.obs.clone();
    v.reset_masked(None, Some(&[false, true, false])).unwrap();
    assert_eq!(
        &v.obs[..d],
        &before[..d],
        "env 0 is left as the step left it"
    );
    assert_eq!(&v.obs[2 * d..], &before[2 * d..], "env 2 likewise");
    // env 1 (seeded 6) continues its stream: a single env reset twice that way agrees
    let mut single = make("Passive-Active-v0", &set).unwrap();
    let mut obs = vec![0.0; d];
    single.reset_into(Some(6), &mut obs);
    single.reset_into(None, &mut obs);
    assert_eq!(&v.obs[d..2 * d], &obs[..]);
    // a seeded masked reset gives env i the seed seed + i
    v.reset_masked(Some(100), Some(&[false, false, true]))
        .unwrap();
    single.reset_into(Some(102), &mut obs);
    assert_eq!(&v.obs[2 * d..], &obs[..]);
    assert_eq!(
        v.reset_masked(None, Some(&[true])),
        Err(EnvError::MaskLength {
            got: 1,
            expected: 3
        })
    );
}
