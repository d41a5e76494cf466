//! The LQ optimum of the env's own reward (`h2`, `docs/evaluation.md#the-score`): on the linear
//! passive car no other linear design (travel-matched, or its penalties swept) costs less
//! beyond the paired CI, its predicted cost is the simulated one within 10 %, and a design with
//! a deliberately wrong weight costs more beyond the CI, so the check can fail.
use hisrl_control::{Penalties, H2};
use hisrl_envs::env::{make, SuspensionEnv};
use hisrl_envs::metrics::Metric;
use hisrl_study::factory::{build, reward_design, ControllerName};
use hisrl_study::held_out::{run_roads, HeldOutRoads};
use hisrl_study::stats::paired_change;

/// Test roads: 40 of 10 s, where 12 left the travel's sample 6 % off its stationary value.
const ROADS: usize = 40;

fn linear_passive_car() -> SuspensionEnv {
    make("Passive-Active-v0", &["physics=linear".to_string()]).unwrap()
}

/// The episode costs of `h2` designed for `penalties` on the test roads.
fn costs(env: &mut SuspensionEnv, penalties: Penalties) -> Vec<f64> {
    let (design, _) = reward_design(env, &ControllerName::H2).unwrap();
    let gain = design.gain(&penalties).unwrap();
    let mut h2 = H2::from_design(env, &design, gain, penalties).unwrap();
    let specs = HeldOutRoads::test(ROADS).unwrap().specs(env.config());
    run_roads(env, &mut h2, &specs, false)
        .unwrap()
        .column(Metric::EpisodeCost)
}

#[test]
fn the_rewards_lq_optimum_costs_least_of_the_linear_designs_and_as_predicted() {
    let mut env = linear_passive_car();
    let roads = HeldOutRoads::test(ROADS).unwrap();
    let seed = roads.bootstrap_seed();
    let reward = Penalties::of_reward(&env.config().reward);
    let optimum = costs(&mut env, reward);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;

    // predicted: the design's stationary step cost over the episode's steps
    let (design, penalties) = reward_design(&env, &ControllerName::H2).unwrap();
    let gain = design.gain(&penalties).unwrap();
    let h2 = H2::from_design(&env, &design, gain, penalties).unwrap();
    let cfg = env.config();
    let steps = (cfg.episode.seconds / cfg.episode.control_dt).round();
    let predicted = h2.predict(&design).unwrap().step_cost * steps * cfg.reward.scale;
    let simulated = mean(&optimum);
    // 10 %: 40 roads of 10 s are a finite sample, and the reward weighs the body at 1 kHz
    // where the design's filters run at the control rate (measured 4.3 %)
    assert!(
        (predicted / simulated - 1.0).abs() < 0.10,
        "predicted {predicted} vs simulated {simulated}"
    );

    // the travel-matched design and the penalties swept ×¼ and ×4: none lower beyond the CI
    let specs = roads.specs(env.config());
    let mut matched = build(&ControllerName::H2Matched, &env, None).unwrap();
    let mut others = vec![(
        "h2-matched".to_string(),
        run_roads(&mut env, matched.as_mut(), &specs, false)
            .unwrap()
            .column(Metric::EpisodeCost),
    )];
    for f in [0.25, 4.0] {
        for (what, p) in [
            (
                "travel",
                Penalties {
                    travel: reward.travel * f,
                    ..reward
                },
            ),
            (
                "tyre",
                Penalties {
                    tyre: reward.tyre * f,
                    ..reward
                },
            ),
            (
                "force",
                Penalties {
                    force: reward.force * f,
                    ..reward
                },
            ),
        ] {
            others.push((format!("{what} ×{f}"), costs(&mut env, p)));
        }
    }
    for (name, c) in &others {
        let change = paired_change(c, &optimum, seed).unwrap();
        assert!(
            change.ci95[1] > 0.0,
            "{name} costs less than the optimum: {change:?}"
        );
    }

    // a wrong weight (travel ×30, as if the reward's were 30 000) is caught: it costs more
    let wrong = costs(
        &mut env,
        Penalties {
            travel: 30.0 * reward.travel,
            ..reward
        },
    );
    let change = paired_change(&wrong, &optimum, seed).unwrap();
    assert!(
        change.ci95[0] > 0.0,
        "a wrong weight went unnoticed: {change:?}"
    );
}
