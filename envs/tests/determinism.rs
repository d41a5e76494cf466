//! Same seed ⇒ identical bits (across runs and across 1 vs 2 threads in `VecEnv`); another
//! seed differs; observations stay in bounds.
use hisrl_envs::env::{make, HalfCarEnv, VecEnv};

fn run_vec(threads: usize, seed: u64) -> (Vec<u32>, Vec<u64>) {
    let envs: Vec<HalfCarEnv> = (0..4)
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
    let envs: Vec<HalfCarEnv> = (0..2)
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
