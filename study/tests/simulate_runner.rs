//! `simulate` runs every controller through the env's episode runner; uncontrolled, that must be
//! the plain simulator's run of the same scenario (`scenario::record`), step for step.
use hisrl_envs::physics::{HalfCarModel, PhysicsMode, Simulator, StepSettings};
use hisrl_envs::presets;
use hisrl_envs::scenario::{record, BumpScenario, Scenario, PAPER_BUMP};
use hisrl_study::factory::ControllerName;
use hisrl_study::simulate::{simulate, SimulateSpec};

#[test]
fn uncontrolled_through_the_env_is_the_plain_simulator_run() {
    for suspension in ["passive", "his-paper", "his-classic"] {
        let scenario = Scenario::Bump(BumpScenario::BumpRight, PAPER_BUMP);
        let traj = simulate(&SimulateSpec {
            suspension: Some(suspension.into()),
            physics: PhysicsMode::Nonlinear,
            scenario: scenario.clone(),
            controller: ControllerName::Uncontrolled,
        })
        .unwrap()
        .trajectory;
        let model = HalfCarModel::new(&presets::suspension(suspension).unwrap()).unwrap();
        let mut sim =
            Simulator::new(model, PhysicsMode::Nonlinear, StepSettings::default()).unwrap();
        let plain = record(
            &mut sim,
            &mut scenario.road().unwrap(),
            None,
            scenario.speed(),
            scenario.duration(),
        )
        .unwrap();
        assert_eq!(traj.rows.len(), plain.rows.len(), "{suspension}");
        assert_eq!(traj.rows, plain.rows, "{suspension}");
        // the env's episode also carries the reward's cost by term, which a bare simulator run
        // has not; every ride metric is the same
        let mut ride = traj.metrics.clone();
        assert!(ride.episode_cost.is_some(), "{suspension}");
        for cost in [
            &mut ride.episode_cost,
            &mut ride.cost_comfort,
            &mut ride.cost_roll,
            &mut ride.cost_roll_angle,
            &mut ride.cost_travel,
            &mut ride.cost_tyre,
            &mut ride.cost_force,
            &mut ride.cost_rate,
            &mut ride.cost_chatter,
            &mut ride.cost_early_end,
        ] {
            *cost = None;
        }
        assert_eq!(ride, plain.metrics, "{suspension}");
        assert_eq!(
            traj.circuit_contents, plain.circuit_contents,
            "{suspension}"
        );
    }
}

#[test]
fn a_policy_from_before_pinning_runs_on_today_s_env_of_its_id_with_a_note() {
    // the ppo-passive shipped until the footprint physics, which predates env pinning: it was
    // trained on Passive-Active-v0
    let policy = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/policy-before-pinning");
    let run = simulate(&SimulateSpec {
        suspension: None,
        physics: PhysicsMode::Nonlinear,
        scenario: Scenario::Bump(BumpScenario::BumpRight, PAPER_BUMP),
        controller: ControllerName::Policy(policy),
    })
    .unwrap();
    assert_eq!(run.plant.name(), "passive");
    assert!(
        run.notes[0].contains("predates env pinning"),
        "{:?}",
        run.notes
    );
}
