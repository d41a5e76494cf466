//! `simulate` runs every controller through the env's episode runner; uncontrolled, that must be
//! the plain simulator's run of the same scenario (`scenario::record`), step for step.
use hisrl_envs::physics::{HalfCarModel, PhysicsMode, Simulator, StepSettings};
use hisrl_envs::presets;
use hisrl_envs::scenario::{record, BumpScenario, Scenario, PAPER_BUMP};
use hisrl_study::controllers::ControllerName;
use hisrl_study::simulate::{simulate, SimulateSpec};

#[test]
fn uncontrolled_through_the_env_is_the_plain_simulator_run() {
    for suspension in ["passive", "his-paper", "his-classic"] {
        let scenario = Scenario::Bump(BumpScenario::BumpRight, PAPER_BUMP);
        let (traj, _) = simulate(&SimulateSpec {
            suspension: Some(suspension.into()),
            physics: PhysicsMode::Nonlinear,
            scenario: scenario.clone(),
            controller: ControllerName::Uncontrolled,
        })
        .unwrap();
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
        assert_eq!(traj.metrics, plain.metrics, "{suspension}");
        assert_eq!(
            traj.circuit_contents, plain.circuit_contents,
            "{suspension}"
        );
    }
}
