//! Derived seeds: every random stream of a run is `derive(seed, STREAM)`, a splitmix64 mix of
//! the master seed and the stream's name, so run `s`'s streams share nothing with run `s + 1`'s
//! (adjacent seeds `seed + 1`, `seed + 2` would: run `s`'s critic would be run `s + 1`'s actor).
//!
//! The actor alone starts from the master seed itself, so the `untrained` baseline of a policy
//! file (its metadata seed) is exactly the actor the run started from.

/// splitmix64's finaliser (Steele et al. 2014): a bijection on `u64` with full avalanche.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of stream `stream` of the run seeded `seed`.
pub fn derive(seed: u64, stream: u64) -> u64 {
    mix(mix(seed) ^ stream)
}

/// PPO's action noise and minibatch order ("trainer").
pub const TRAINER: u64 = 0x0074_7261_696e_6572;
/// The training roads' episode draws ("roads").
pub const ROADS: u64 = 0x0072_6f61_6473;
/// The critic's initialisation ("critic").
pub const CRITIC: u64 = 0x6372_6974_6963;
/// The emulator network's initialisation ("emulator").
pub const EMULATOR: u64 = 0x656d_756c_6174_6f72;
/// The emulator trainer's exploration and minibatch order ("special").
pub const SPECIALIZED: u64 = 0x0073_7065_6369_616c;
/// PPO's spatial-smoothness perturbations ("spatial"), one stream per minibatch
/// ([`spatial_noise`]).
pub const SPATIAL: u64 = 0x0073_7061_7469_616c;

/// The seed of the spatial-smoothness perturbation of minibatch `minibatch` of epoch `epoch`
/// of update `update` (0-based) of the run seeded `seed`: a function of those four numbers
/// alone, so a resumed run draws the same noise as the uninterrupted one, on any thread count.
pub fn spatial_noise(seed: u64, update: u64, epoch: usize, minibatch: usize) -> u64 {
    let update = derive(derive(seed, SPATIAL), update);
    derive(derive(update, epoch as u64), minibatch as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adjacent_runs_share_no_stream() {
        // the old scheme's collision: critic(s) = seed s + 1 = actor(s + 1)
        for s in 0..1000u64 {
            let streams = [derive(s, CRITIC), derive(s, EMULATOR), derive(s, TRAINER)];
            for t in s.saturating_sub(3)..s + 4 {
                assert!(
                    !streams.contains(&t),
                    "run {s}'s stream equals master seed {t}"
                );
                if t != s {
                    assert!(!streams.contains(&derive(t, CRITIC)));
                    assert!(!streams.contains(&derive(t, EMULATOR)));
                }
            }
        }
    }

    #[test]
    fn streams_of_one_run_differ() {
        let s = 7;
        let all = [TRAINER, ROADS, CRITIC, EMULATOR, SPECIALIZED, SPATIAL].map(|k| derive(s, k));
        for (i, a) in all.iter().enumerate() {
            assert!(all[i + 1..].iter().all(|b| a != b));
        }
    }

    #[test]
    fn every_minibatch_has_its_own_spatial_noise_and_keeps_it() {
        let base = spatial_noise(7, 3, 1, 2);
        assert_eq!(base, spatial_noise(7, 3, 1, 2));
        let others = [
            spatial_noise(8, 3, 1, 2),
            spatial_noise(7, 4, 1, 2),
            spatial_noise(7, 3, 2, 2),
            spatial_noise(7, 3, 1, 3),
            // the indices do not commute
            spatial_noise(7, 3, 2, 1),
            spatial_noise(7, 1, 3, 2),
        ];
        assert!(others.iter().all(|o| *o != base), "{others:?}");
    }
}
