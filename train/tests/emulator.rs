//! The specialized-learning trainer at a small size: data collection, the emulator's fit, and
//! the gradient path (the controller learns through the emulator; the emulator stays frozen).
use hisrl_train::config::TrainConfig;
use hisrl_train::emulator::{
    emulator_loss_and_grad, emulator_rollout_at, grads_on_objective, ControllerObjective,
    EmulatorTrainer, Scales, Windows,
};
use hisrl_train::logging::ScalarLog;
use hisrl_train::ppo::RunPaths;

fn small() -> TrainConfig {
    TrainConfig::load(
        Some(std::path::Path::new("train/configs/emulator.toml")),
        &[
            "env.set=['episode.seconds=0.5']".into(),
            "env.num_envs=2".into(),
            "emulator.rounds=1".into(),
            "emulator.collect_steps=20000".into(),
            "emulator.emulator_epochs=25".into(),
            "emulator.emulator_hidden=[32, 32]".into(),
            "emulator.minibatch_size=64".into(),
            "emulator.controller_steps=100".into(),
            "emulator.horizon=3".into(),
            "network.actor_hidden=[8]".into(),
            "eval.episodes=1".into(),
        ],
    )
    .unwrap()
}

/// Scales of `d` entries already normalised (mean 0, std 1), one-step spread `delta`.
fn unit_scales(d: usize, delta: f32) -> Scales {
    Scales {
        obs_mean: vec![0.0; d],
        obs_std: vec![1.0; d],
        delta_std: vec![delta; d],
    }
}

fn trainer(dir: &std::path::Path) -> EmulatorTrainer {
    let paths = RunPaths {
        log_dir: dir.join("runs"),
        checkpoint_dir: dir.join("checkpoints"),
    };
    EmulatorTrainer::new(small(), paths, None).unwrap()
}

#[test]
fn the_controller_learns_through_the_emulator_and_the_emulator_stays_frozen() {
    let dir = tempfile::tempdir().unwrap();
    let mut t = trainer(dir.path());
    let mut log = ScalarLog::open(&dir.path().join("runs"), 0).unwrap();
    t.collect_round().unwrap();
    let before = t.measure_accuracy().unwrap();
    let loss = t.fit_emulator(&mut log).unwrap();
    assert!(loss.is_finite());
    // fitting lowers the held-out one-step error, below persistence (ô' = o)
    let after = t.measure_accuracy().unwrap();
    // (measured: one step 0.078 → 0.021 against persistence 0.058; 40 steps against persistence
    // as for 20 steps, 0.34 against 1.09)
    assert!(
        after.one_step_mse < 0.5 * before.one_step_mse,
        "{before:?} → {after:?}"
    );
    assert!(
        after.one_step_mse < 0.5 * after.one_step_persistence_mse,
        "{after:?}"
    );
    assert!(
        after.multi_step_mse < 0.5 * after.multi_step_persistence_mse,
        "{after:?}"
    );

    let (emu, ctl) = (t.emulator_params(), t.controller_params());
    let j = t.train_controller(&mut log).unwrap();
    assert!(j.is_finite());
    assert_eq!(
        t.emulator_params(),
        emu,
        "controller training leaves the emulator as it was"
    );
    // and the objective through the emulator falls: its first logged value (step 0) against
    // the mean of the last tenth
    log.flush().unwrap();
    let csv = std::fs::read_to_string(dir.path().join("runs/scalars.csv")).unwrap();
    let first: f32 = csv
        .lines()
        .find_map(|l| {
            l.split_once(",controller/objective,")
                .map(|(_, v)| v.parse().unwrap())
        })
        .unwrap();
    assert!(j < first, "objective {first} → {j}");
    assert_ne!(t.controller_params(), ctl);
}

#[test]
fn the_objective_has_gradient_for_the_controller_and_none_for_the_frozen_emulator() {
    use burn::tensor::Device;
    use hisrl_train::quaternion::QuaternionMlpConfig;
    let device = Device::flex().autodiff();
    let emulator = QuaternionMlpConfig::new(16, vec![8], 12)
        .with_seed(3)
        .init(&device);
    let controller = QuaternionMlpConfig::new(12, vec![8], 2)
        .with_seed(4)
        .init(&device);
    let scales = unit_scales(12, 0.1);
    let weights = [1.0f32; 12];
    let obj = ControllerObjective {
        emulators: std::slice::from_ref(&emulator),
        scales: &scales,
        weights: &weights,
        change_weights: &[],
        dt: 0.005,
        action_penalty: 0.0,
        rate_penalty: 0.0,
        horizon: 2,
        act_dim: 2,
        exogenous: &[0.0; 12],
    };
    let obs: Vec<f32> = (0..4 * 12)
        .map(|k| ((k * 37 % 11) as f32 - 5.0) / 5.0)
        .collect();
    let window = vec![obs.clone(); 3];
    let (j, grads) = obj.loss_and_grad(&controller, &window, 4, &device);
    assert!(j.is_finite() && j > 0.0);
    let g = hisrl_train::adam::gradient_values(&controller, &grads);
    assert!(
        g.iter().any(|x| x.abs() > 1e-9),
        "the controller gets a gradient"
    );
    let (ge, gc) = grads_on_objective(&obj, &controller, &obs, 4, &device);
    assert!(gc.iter().any(|x| x.abs() > 1e-9));
    assert!(
        ge.iter().all(|x| *x == 0.0),
        "the frozen emulator gets none"
    );
}

#[test]
fn a_run_reports_accuracy_evaluates_and_writes_a_policy() {
    let dir = tempfile::tempdir().unwrap();
    let mut t = trainer(dir.path());
    let out = t.run().unwrap();
    let acc = t.accuracy();
    assert!(acc.one_step_mse.is_finite() && acc.one_step_persistence_mse > 0.0);
    assert_eq!(acc.steps, 40);
    let at: Vec<usize> = acc.curve.iter().map(|e| e.steps).collect();
    // H = 3 among them
    assert_eq!(at, [1, 2, 3, 5, 10, 20, 40]);
    assert_eq!(acc.curve[6].mse, acc.multi_step_mse);
    assert!(out.eval.unwrap().rms_acc_w > 0.0);
    assert_eq!(out.policy.metadata.algorithm, "emulator");
    let step = out.checkpoint.unwrap();
    for f in [
        "controller.bpk",
        "emulator.bpk",
        "state.json",
        "config.toml",
        "policy.json",
    ] {
        assert!(step.join(f).exists(), "{f}");
    }
    // resuming is a PPO feature: the error names the file
    let e = hisrl_train::checkpoint::Checkpoint::load(&step)
        .unwrap_err()
        .to_string();
    assert!(e.contains("state.json") && e.contains("emulator"), "{e}");
}

#[test]
fn exogenous_entries_follow_the_recording_and_a_multi_step_fit_scores_every_step() {
    use burn::tensor::Device;
    use hisrl_train::quaternion::QuaternionMlpConfig;
    let device = Device::flex();
    let emulator = QuaternionMlpConfig::new(8, vec![8], 4)
        .with_seed(5)
        .init(&device);
    let scales = unit_scales(4, 0.5);
    // two samples, three recorded steps; entry 3 is exogenous
    let window: Vec<Vec<f32>> = (0..4)
        .map(|h| (0..8).map(|k| (h * 8 + k) as f32 * 0.1).collect())
        .collect();
    let actions = vec![vec![0.2, -0.1, 0.0, 0.3]; 3];
    let mask = [0.0, 0.0, 0.0, 1.0];
    let all = Windows {
        obs: &window,
        actions: &actions,
        batch: 2,
    };
    let ensemble = std::slice::from_ref(&emulator);
    // the predictions after 0, 1, 1 and 3 steps: obs[0] itself, a repeat, the end
    let at = emulator_rollout_at(ensemble, all, &mask, &scales, &[0, 1, 1, 3], &device);
    assert_eq!(at.len(), 4);
    assert_eq!(at[0], window[0]);
    assert_eq!(at[1], at[2]);
    let end = at[3].clone();
    for b in 0..2 {
        assert_eq!(
            end[b * 4 + 3],
            window[3][b * 4 + 3],
            "the exogenous entry is the recorded one"
        );
        assert_ne!(end[b * 4], window[3][b * 4], "the others are predicted");
    }
    let free = emulator_rollout_at(ensemble, all, &[0.0; 4], &scales, &[3], &device).remove(0);
    assert_ne!(
        free[3], window[3][3],
        "without the mask it is predicted too"
    );
    // a longer fit window scores more predictions: its loss differs from the one-step loss
    let ad = Device::flex().autodiff();
    let emulator = QuaternionMlpConfig::new(8, vec![8], 4)
        .with_seed(5)
        .init(&ad);
    let first = Windows {
        obs: &window[..2],
        actions: &actions[..1],
        batch: 2,
    };
    let (one, _) = emulator_loss_and_grad(&emulator, first, &mask, &scales, &ad);
    let (three, _) = emulator_loss_and_grad(&emulator, all, &mask, &scales, &ad);
    assert!(one.is_finite() && three.is_finite() && one != three);
}

#[test]
fn an_ensemble_fits_every_member_reports_its_spread_and_chooses_the_horizon_by_persistence() {
    let dir = tempfile::tempdir().unwrap();
    let paths = RunPaths {
        log_dir: dir.path().join("runs"),
        checkpoint_dir: dir.path().join("checkpoints"),
    };
    let mut cfg = small();
    if let hisrl_train::config::Algorithm::Emulator(e) = &mut cfg.algorithm {
        e.ensemble = 3;
        e.ensemble_cost = hisrl_train::config::EnsembleCost::Sample;
        e.auto_horizon = true;
        e.horizon = 20;
        e.controller_steps = 20;
        e.emulator_epochs = 10;
    }
    let mut t = EmulatorTrainer::new(cfg, paths, None).unwrap();
    let mut log = ScalarLog::open(&dir.path().join("runs"), 0).unwrap();
    t.collect_round().unwrap();
    let before = t.emulator_params();
    t.fit_emulator(&mut log).unwrap();
    let after = t.emulator_params();
    // three members of equal size, each moved by its fit and different from the others
    let n = after.len() / 3;
    assert_eq!(after.len(), before.len());
    for m in 0..3 {
        assert_ne!(
            after[m * n..(m + 1) * n],
            before[m * n..(m + 1) * n],
            "member {m}"
        );
    }
    assert_ne!(after[..n], after[n..2 * n]);
    let acc = t.measure_accuracy().unwrap();
    assert!(acc.curve.iter().all(|e| e.spread > 0.0), "{acc:?}");
    // H is the longest reported horizon ≤ 20 below persistence all the way
    let want = hisrl_train::emulator::horizon_below_persistence(&acc.curve, 20, true);
    // sampled members: each member's own error, at least the ensemble mean's at every horizon
    // of this fit (measured; not a theorem for other fits)
    assert!(acc.curve.iter().all(|e| e.member_mse > 0.0), "{acc:?}");
    assert_eq!((acc.horizon, t.horizon()), (want, want));
    assert!(want <= 20 && acc.curve.iter().any(|e| e.steps == want));
    // a member sampled per step: the controller still learns, the members stay frozen
    let j = t.train_controller(&mut log).unwrap();
    assert!(j.is_finite());
    assert_eq!(t.emulator_params(), after);
}

#[test]
fn the_horizon_is_the_longest_below_persistence_at_every_shorter_one() {
    use hisrl_train::emulator::{horizon_below_persistence, report_horizons, HorizonError};
    // up to max(H, 40), H itself among them
    assert_eq!(report_horizons(40), [1, 2, 5, 10, 20, 40]);
    assert_eq!(report_horizons(50), [1, 2, 5, 10, 20, 40, 50]);
    assert_eq!(report_horizons(30), [1, 2, 5, 10, 20, 30, 40]);
    assert_eq!(report_horizons(3), [1, 2, 3, 5, 10, 20, 40]);
    // (steps, ensemble mean's error, members' own, persistence)
    let curve: Vec<HorizonError> = [
        (1, 0.1, 0.2, 0.5),
        (5, 0.2, 0.95, 0.9),
        (10, 1.2, 1.3, 1.0),
        (20, 0.5, 0.6, 2.0),
    ]
    .into_iter()
    .map(|(steps, mse, member_mse, persistence_mse)| HorizonError {
        steps,
        mse,
        member_mse,
        persistence_mse,
        spread: 0.0,
    })
    .collect();
    // 10 is above persistence: 20 is not reached though it is below again
    assert_eq!(horizon_below_persistence(&curve, 40, false), 5);
    assert_eq!(horizon_below_persistence(&curve, 3, false), 1);
    assert_eq!(horizon_below_persistence(&curve[2..], 40, false), 1);
    // a sampled member is judged by its own error: above persistence already at 5
    assert_eq!(horizon_below_persistence(&curve, 40, true), 1);
}

#[test]
fn the_comfort_term_charges_the_rate_of_change_of_an_entry_and_the_rate_term_the_actions_change() {
    use burn::tensor::Device;
    use hisrl_train::quaternion::QuaternionMlpConfig;
    let device = Device::flex().autodiff();
    let emulator = QuaternionMlpConfig::new(8, vec![8], 4)
        .with_seed(7)
        .init(&device);
    let controller = QuaternionMlpConfig::new(4, vec![4], 2)
        .with_seed(8)
        .init(&device);
    let scales = unit_scales(4, 0.1);
    let obs: Vec<f32> = (0..2 * 4).map(|k| (k as f32 * 0.7).sin()).collect();
    let window = vec![obs.clone(); 3];
    let objective = |change_weights: &[f32], rate_penalty: f32| {
        let obj = ControllerObjective {
            emulators: std::slice::from_ref(&emulator),
            scales: &scales,
            weights: &[0.0; 4],
            change_weights,
            dt: 0.005,
            action_penalty: 0.0,
            rate_penalty,
            horizon: 2,
            act_dim: 2,
            exogenous: &[0.0; 4],
        };
        obj.loss_and_grad(&controller, &window, 2, &device).0
    };
    // no position or action cost: only the change term is left, and it is positive
    assert_eq!(objective(&[], 0.0), 0.0);
    let one = objective(&[1.0, 0.0, 0.0, 0.0], 0.0);
    let two = objective(&[2.0, 0.0, 0.0, 0.0], 0.0);
    assert!(one > 0.0, "{one}");
    // linear in its weight (f32 sums: 1e-5 relative)
    assert!((two - 2.0 * one).abs() <= 1e-5 * two, "{one} {two}");
    // the action-rate term: the controller's two actions differ (its input moved), so it
    // charges, linearly in μ
    let rate = objective(&[], 1.0);
    assert!(rate > 0.0, "{rate}");
    assert!((objective(&[], 3.0) - 3.0 * rate).abs() <= 1e-5 * 3.0 * rate);
}

#[test]
fn the_shipped_emulator_configs_validate_and_bad_emulator_fields_are_named() {
    use hisrl_train::config::TrainConfig;
    for path in [
        "train/configs/emulator.toml",
        "train/configs/emulator-paper.toml",
        "train/configs/emulator-classic.toml",
    ] {
        let cfg = TrainConfig::load(Some(std::path::Path::new(path)), &[]).unwrap();
        assert!(cfg.emulator().is_some(), "{path}");
    }
    let paper = std::path::Path::new("train/configs/emulator-paper.toml");
    for (bad, field) in [
        ("emulator.ensemble=0", "emulator.ensemble"),
        ("emulator.ensemble=17", "emulator.ensemble"),
        ("emulator.rate_penalty=-1.0", "emulator.rate_penalty"),
        ("emulator.rate_penalty=nan", "emulator.rate_penalty"),
        (
            "emulator.change_weights=[1.0, -1.0]",
            "emulator.change_weights",
        ),
        // one weight per observation entry (16 here), or none
        (
            "emulator.change_weights=[1.0, 1.0]",
            "emulator.change_weights",
        ),
        ("emulator.cost_weights=[1.0]", "emulator.cost_weights"),
        ("emulator.exogenous=[16]", "emulator.exogenous"),
        ("emulator.ensemble_cost=\"median\"", "ensemble_cost"),
    ] {
        let e = TrainConfig::load(Some(paper), &[bad.into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{bad}: {e}");
    }
}
