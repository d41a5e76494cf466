//! PPO at a small size: same seed ⇒ same bits on any thread count, a run killed between
//! checkpoints resumes from the last complete one to the very policy of the uninterrupted run
//! (with CAPS smoothing too), and damaged checkpoints are errors naming the file.
use std::path::Path;

use hisrl_envs::policy::PolicyFile;
use hisrl_train::checkpoint::Checkpoint;
use hisrl_train::config::TrainConfig;
use hisrl_train::ppo::{LossTerms, PpoTrainer, RunPaths};

/// 2 envs × 32 steps, 4 updates, 1 s episodes on the (fast) passive car; a checkpoint every
/// 2 updates.
fn small(threads: usize) -> TrainConfig {
    TrainConfig::load(
        None,
        &[
            "env.id=Passive-Active-v0".into(),
            "env.set=['episode.seconds=0.25']".into(),
            "env.num_envs=2".into(),
            format!("env.threads={threads}"),
            "ppo.rollout_steps=32".into(),
            "ppo.minibatch_size=16".into(),
            "ppo.epochs=2".into(),
            "ppo.total_steps=256".into(),
            "network.actor_hidden=[8]".into(),
            "ppo.critic_hidden=[8]".into(),
            "ppo.eval_every_steps=128".into(),
            "eval.episodes=1".into(),
            "ppo.checkpoint_every_steps=128".into(),
            "checkpoint.keep_last=2".into(),
            // the default recipe smooths; these runs test the plain objective
            "ppo.smooth_temporal=0".into(),
            "ppo.smooth_spatial=0".into(),
            "ppo.smooth_spatial_std=0".into(),
        ],
    )
    .unwrap()
}

fn paths(dir: &Path) -> RunPaths {
    RunPaths {
        log_dir: dir.join("runs"),
        checkpoint_dir: dir.join("checkpoints"),
    }
}

fn train(cfg: TrainConfig, dir: &Path) -> PolicyFile {
    let mut t = PpoTrainer::new(cfg, paths(dir), None).unwrap();
    t.run(None).unwrap().policy
}

#[test]
fn same_seed_gives_the_same_policy_on_any_thread_count() {
    let (a, b, c) = (
        tempfile::tempdir().unwrap(),
        tempfile::tempdir().unwrap(),
        tempfile::tempdir().unwrap(),
    );
    let one = train(small(1), a.path());
    let two = train(small(2), b.path());
    assert_eq!(one, two);
    assert_eq!(one.metadata.steps, 256);
    // and training changed the actor
    let start = PpoTrainer::new(small(1), paths(c.path()), None)
        .unwrap()
        .policy_file();
    assert_ne!(one.layers, start.layers);
    let mut other = small(1);
    other.seed = 2;
    assert_ne!(
        train(other, c.path()).layers,
        one.layers,
        "the seed matters"
    );
}

/// `small(threads)` with both CAPS smoothness terms on.
fn smoothed(threads: usize) -> TrainConfig {
    let entries = [
        "ppo.smooth_temporal=0.5".to_string(),
        "ppo.smooth_spatial=0.5".into(),
        "ppo.smooth_spatial_std=0.1".into(),
    ];
    TrainConfig::parse(&small(threads).to_toml(), "small", &entries).unwrap()
}

#[test]
fn a_killed_run_resumes_from_its_last_complete_checkpoint_to_the_same_policy() {
    resumes_to_the_same_policy(small);
}

#[test]
fn a_run_with_caps_smoothing_resumes_to_the_same_policy_on_any_thread_count() {
    // the spatial noise is drawn per minibatch from the seed and the update, epoch and
    // minibatch indices, so a resumed run draws what the uninterrupted one did
    resumes_to_the_same_policy(smoothed);
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let one = train(smoothed(1), a.path());
    assert_eq!(one, train(smoothed(2), b.path()));
    assert_ne!(
        one.layers,
        train(small(1), b.path()).layers,
        "smoothing acts"
    );
    let csv = std::fs::read_to_string(a.path().join("runs/scalars.csv")).unwrap();
    assert!(csv.contains(",losses/smooth_temporal,") && csv.contains(",losses/smooth_spatial,"));
    let plain = std::fs::read_to_string(b.path().join("runs/scalars.csv")).unwrap();
    assert!(
        !plain.contains("smooth_"),
        "terms that are off are not logged"
    );
}

/// The run of `cfg(2)` killed after its third update and resumed from its last complete
/// checkpoint ends with the policy of the uninterrupted run.
fn resumes_to_the_same_policy(cfg: fn(usize) -> TrainConfig) {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let uninterrupted = train(cfg(2), a.path());

    // killed after update 3: the checkpoint of update 2 is the last complete one, and a
    // half-written checkpoint directory is lying around
    let mut t = PpoTrainer::new(cfg(2), paths(b.path()), None).unwrap();
    t.run(Some(3)).unwrap();
    drop(t);
    let run_dir = b.path().join("checkpoints");
    std::fs::create_dir_all(run_dir.join(".tmp-step_0000000192")).unwrap();
    std::fs::write(run_dir.join(".tmp-step_0000000192/agent.bpk"), b"partial").unwrap();
    let ckpt = Checkpoint::load(&run_dir).unwrap();
    assert_eq!(ckpt.state.update, 2);
    assert_eq!(ckpt.state.global_step, 128);
    let mut resumed = PpoTrainer::resume(ckpt, paths(b.path()), None).unwrap();
    let policy = resumed.run(None).unwrap().policy;
    assert_eq!(policy, uninterrupted);
    // keep_last = 2 and the leftover temporary is gone
    let mut names: Vec<String> = std::fs::read_dir(&run_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    assert_eq!(names, ["latest", "step_0000000128", "step_0000000256"]);
}

#[test]
fn damaged_checkpoints_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    train(small(1), dir.path());
    let run_dir = dir.path().join("checkpoints");
    let step = run_dir.join("step_0000000256");
    let fresh = || {
        let copy = tempfile::tempdir().unwrap();
        for f in [
            "agent.bpk",
            "optimizer.json",
            "state.json",
            "config.toml",
            "policy.json",
        ] {
            std::fs::copy(step.join(f), copy.path().join(f)).unwrap();
        }
        copy
    };
    assert!(Checkpoint::load(&step).is_ok());
    let expect_err = |dir: &Path, file: &str| {
        let e = Checkpoint::load(dir).unwrap_err().to_string();
        assert!(e.contains(file), "{file}: {e}");
    };
    // truncated weights
    let c = fresh();
    let bytes = std::fs::read(c.path().join("agent.bpk")).unwrap();
    std::fs::write(c.path().join("agent.bpk"), &bytes[..bytes.len() / 2]).unwrap();
    expect_err(c.path(), "agent.bpk");
    // weights of another architecture
    let c = fresh();
    let cfg = std::fs::read_to_string(c.path().join("config.toml")).unwrap();
    let cfg = cfg.replace("actor_hidden = [8]", "actor_hidden = [12]");
    std::fs::write(c.path().join("config.toml"), cfg).unwrap();
    expect_err(c.path(), "agent.bpk");
    // garbage state, optimizer of the wrong size, missing policy
    let c = fresh();
    std::fs::write(c.path().join("state.json"), b"{\"format\": 3").unwrap();
    expect_err(c.path(), "state.json");
    let c = fresh();
    std::fs::write(
        c.path().join("optimizer.json"),
        br#"{"beta1":0.9,"beta2":0.999,"eps":1e-5,"t":1,"moments":{"actor.layers.0.r":{"m":[0.0],"v":[0.0]}}}"#,
    )
    .unwrap();
    expect_err(c.path(), "optimizer.json");
    let c = fresh();
    std::fs::remove_file(c.path().join("policy.json")).unwrap();
    expect_err(c.path(), "policy.json");
    // a run directory whose `latest` points nowhere
    std::fs::write(run_dir.join("latest"), "step_0000009999\n").unwrap();
    expect_err(&run_dir, "step_0000009999");
    let empty = tempfile::tempdir().unwrap();
    expect_err(empty.path(), &empty.path().display().to_string());
}

#[test]
fn config_errors_name_the_field() {
    // the message and its causes, as the CLI prints them
    let err = |set: &str| {
        let e = TrainConfig::load(None, &[set.to_string()]).unwrap_err();
        let mut text = e.to_string();
        let mut cause = std::error::Error::source(&e);
        while let Some(c) = cause {
            text += &format!(": {c}");
            cause = c.source();
        }
        text
    };
    assert!(err("ppo.gamma=1.5").contains("ppo.gamma"));
    assert!(err("network.actor_hidden=[6]").contains("network.actor_hidden"));
    assert!(err("ppo.epochs=0").contains("ppo.epochs"));
    assert!(err("algorithm=sac").contains("algorithm"));
    assert!(err("ppo.learning_rat=1").contains("learning_rat"));
    assert!(err("eval.seed=9223372036854775808").contains("eval.seed"));
    assert!(err("ppo.eval_every_steps=0").contains("ppo.eval_every_steps"));
    assert!(err("total_steps=5").contains("total_steps"));
    for (set, field) in [
        ("ppo.smooth_temporal=-0.1", "`ppo.smooth_temporal`"),
        ("ppo.smooth_temporal=nan", "`ppo.smooth_temporal`"),
        ("ppo.smooth_spatial=2000", "`ppo.smooth_spatial`"),
        ("ppo.smooth_spatial_std=-1", "`ppo.smooth_spatial_std`"),
    ] {
        let e = err(set);
        assert!(e.contains(field) && e.contains(']'), "{set}: {e}");
    }
    // a spatial term needs a perturbation to measure
    let e = TrainConfig::load(
        None,
        &[
            "ppo.smooth_spatial=0.3".into(),
            "ppo.smooth_spatial_std=0".into(),
        ],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("`ppo.smooth_spatial_std`") && e.contains("(0, 10] when ppo.smooth_spatial > 0"),
        "{e}"
    );
    // the tagged algorithm takes its own section only
    assert!(err("algorithm='emulator'").contains("[emulator]"));
    // a mirror-symmetric actor needs an env with a mirror image: valve openings have none
    let e = err("env.id='HisPaper-SemiActive-v0'");
    assert!(
        e.contains("network.mirror") && e.contains("semi-active"),
        "{e}"
    );
    // and PPO: the emulator trainer has no symmetric actor
    let e = TrainConfig::load(
        Some(std::path::Path::new("train/configs/emulator.toml")),
        &["network.mirror=true".to_string()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("network.mirror"), "{e}");
}

#[test]
fn the_loss_sees_the_acting_policy_s_log_probabilities_ratio_one_before_any_update() {
    ratio_one_before_any_update(None, None);
}

#[test]
fn an_actor_with_no_force_at_rest_has_the_same_mean_in_the_loss_as_in_the_step_loop() {
    // a symmetric rest observation (roll entries 0, the corners alike), normalised
    let rest: Vec<f32> = (0..12).map(|k| [0.3, 0.0, -0.2, 0.0][k % 4]).collect();
    ratio_one_before_any_update(Some(sensor_mirror()), Some(rest));
}

/// A 12-entry observation mirrored as the sensors layout is: roll entries negated, the two
/// corner groups of four swapped; the two forces swapped.
fn sensor_mirror() -> hisrl_envs::env::Mirror {
    let mut source: Vec<usize> = (0..4).collect();
    source.extend(8..12);
    source.extend(4..8);
    let mut sign = vec![1.0f32; 12];
    sign[1] = -1.0;
    sign[3] = -1.0;
    hisrl_envs::env::Mirror {
        observation: hisrl_envs::env::SignedPermutation { source, sign },
        action: hisrl_envs::env::SignedPermutation {
            source: vec![1, 0],
            sign: vec![1.0, 1.0],
        },
    }
}

#[test]
fn a_mirror_symmetric_actor_has_the_same_mean_in_the_loss_as_in_the_step_loop() {
    ratio_one_before_any_update(Some(sensor_mirror()), None);
}

/// log π(a|s) as the rollout computes it (frozen f32 actor, mirror-symmetric under `mirror`,
/// zero at the normalised observation `rest`) against the burn graph's: at the acting
/// parameters the ratio is 1, so approx_kl ≈ 0 and nothing is clipped; a shifted old
/// log-probability moves approx_kl by the expected amount.
fn ratio_one_before_any_update(mirror: Option<hisrl_envs::env::Mirror>, rest: Option<Vec<f32>>) {
    use burn::tensor::Device;
    use hisrl_envs::controller::{Controller, PlantView};
    use hisrl_envs::policy::{PolicyFile, QnnPolicy};
    use hisrl_train::agent::AgentConfig;
    use hisrl_train::ppo::{ppo_loss, LossCoefficients, Minibatch};
    let device = Device::flex().autodiff();
    let agent = AgentConfig::new(12, 2, vec![8], vec![8], 3)
        .with_init_log_std(-0.7)
        .init(&device);
    let log_std = agent.log_std_values();
    let mut file = PolicyFile::zeros("", "", 12, 2, &[]);
    file.layers = agent.actor_layers();
    file.mirror = mirror.clone();
    file.rest_observation = rest.clone();
    let mut actor = QnnPolicy::from_file(file, "actor");
    let plant = PlantView {
        state: &[],
        road: hisrl_envs::corners::PerCorner::default(),
    };
    let b = 16;
    let mut mb = Minibatch {
        size: b,
        ..Minibatch::default()
    };
    let std: Vec<f32> = log_std.iter().map(|l| l.exp()).collect();
    for s in 0..b {
        let obs: Vec<f32> = (0..12)
            .map(|k| (((s * 12 + k) * 7919 % 23) as f32 - 11.0) / 6.0)
            .collect();
        let mut mu = [0.0f32; 2];
        actor.act(&obs, &plant, &mut mu);
        let eps = [0.3 * (s as f32 - 8.0) / 8.0, -0.5 + 0.06 * s as f32];
        let mut lp = 0.0;
        for j in 0..2 {
            mb.actions.push(mu[j] + std[j] * eps[j]);
            lp += -0.5 * eps[j] * eps[j] - log_std[j] - 0.918_938_5;
        }
        mb.obs.extend(obs);
        mb.old_log_probs.push(lp);
        mb.advantages.push(1.0);
        mb.returns.push(0.0);
        mb.old_values.push(0.0);
    }
    let c = LossCoefficients {
        clip: 0.2,
        vf: 0.5,
        ent: 0.0,
        clip_value: false,
        smooth_temporal: 0.0,
        smooth_spatial: 0.0,
    };
    let (_, stats) = ppo_loss(&agent, &mb, c, mirror.as_ref(), rest.as_deref(), &device);
    // burn vs frozen forward agree to 1e-5 (parity test), so log-ratios are ≲ 1e-4 and the
    // KL estimate ≈ ½ l² ≲ 1e-8
    assert!(stats.approx_kl.abs() < 1e-8, "{}", stats.approx_kl);
    assert_eq!(stats.clipfrac, 0.0);
    // policy loss at ratio 1 with unit advantages is −1
    assert!(
        (stats.policy_loss + 1.0).abs() < 1e-4,
        "{}",
        stats.policy_loss
    );
    // entropy of a diagonal Gaussian: Σ (ln σ + ½ ln 2πe)
    let h: f32 = log_std.iter().map(|l| l + 1.418_938_5).sum();
    assert!((stats.entropy - h).abs() < 1e-5);
    // old log-probabilities 0.1 higher: log ratio −0.1 everywhere, KL ≈ e^−0.1 − 1 + 0.1
    mb.old_log_probs.iter_mut().for_each(|l| *l += 0.1);
    let (_, stats) = ppo_loss(&agent, &mb, c, mirror.as_ref(), rest.as_deref(), &device);
    let want = (-0.1f32).exp() - 1.0 + 0.1;
    assert!(
        (stats.approx_kl - want).abs() < 1e-5,
        "{} vs {want}",
        stats.approx_kl
    );
}

/// Mean return of `policy` (deterministic) on `n` validation roads of `cfg`'s env.
fn validation_return(cfg: &TrainConfig, policy: PolicyFile, n: usize) -> f64 {
    use hisrl_envs::env::{env_config, SuspensionEnv};
    use hisrl_envs::runner::run_episode;
    use hisrl_envs::seed_sets::held_out_specs;
    let env_cfg = env_config(&cfg.env.id, &cfg.env.set).unwrap();
    let mut env = SuspensionEnv::new(env_cfg.clone()).unwrap();
    let mut ctl = hisrl_envs::policy::QnnPolicy::from_file(policy, "p");
    let specs = held_out_specs(&env_cfg, n, cfg.eval.seed);
    specs
        .iter()
        .map(|s| {
            run_episode(&mut env, &mut ctl, *s, false)
                .unwrap()
                .summary
                .episode_return
        })
        .sum::<f64>()
        / n as f64
}

#[test]
fn ppo_improves_the_return_it_optimises() {
    // the passive-car recipe for 16 × 128 × 32 steps (≈ 2.5 s) on a comfort-only reward (travel and
    // tyre weights 0, 2 s episodes) with a small initial noise (std e^-2.5 = 8 % of the force
    // range): the deterministic policy's return on validation roads it never trained on rises
    // by more than a fifth (measured: −174 → −112). With the default noise (std 37 %) the mean
    // policy first gets worse before it improves (see the checkpoints README): not a test here.
    let cfg = TrainConfig::load(
        Some(Path::new("train/configs/ppo-passive.toml")),
        &[
            "ppo.total_steps=65536".into(),
            "env.set=['episode.seconds=2','reward.w_travel=0','reward.w_tyre=0']".into(),
            "ppo.init_log_std=-2.5".into(),
        ],
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let start = PpoTrainer::new(cfg.clone(), paths(dir.path()), None)
        .unwrap()
        .policy_file();
    let trained = train(cfg.clone(), dir.path());
    let (before, after) = (
        validation_return(&cfg, start, 4),
        validation_return(&cfg, trained, 4),
    );
    // returns are negative: improving means a smaller magnitude
    assert!(after > 0.8 * before, "return {before:.1} → {after:.1}");
}

/// The terms of the objective, as the trainer records them per minibatch.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Term {
    Policy,
    Value,
    Entropy,
    SmoothTemporal,
    SmoothSpatial,
}

/// `t` by term.
fn by_term(t: &LossTerms) -> [(Term, f32); 5] {
    [
        (Term::Policy, t.policy),
        (Term::Value, t.value),
        (Term::Entropy, t.entropy),
        (Term::SmoothTemporal, t.smooth_temporal),
        (Term::SmoothSpatial, t.smooth_spatial),
    ]
}

/// What one run did: each minibatch step (update, epoch, minibatch) with its loss terms before
/// the step, every parameter (actor, log-std, critic) at the end, and the learning rates as
/// logged.
struct Run {
    minibatches: Vec<((u64, usize, usize), LossTerms)>,
    params: Vec<f32>,
    lrs: Vec<f64>,
}

fn run_of(cfg: TrainConfig) -> Run {
    let dir = tempfile::tempdir().unwrap();
    let mut t = PpoTrainer::new(cfg, paths(dir.path()), None).unwrap();
    let out = t.run(None).unwrap();
    let minibatches = t
        .updates()
        .iter()
        .flat_map(|u| {
            u.minibatches
                .iter()
                .map(move |m| ((u.update, m.epoch, m.index), m.terms))
        })
        .collect();
    let params = hisrl_train::adam::parameter_values(
        &Checkpoint::load(&out.checkpoint.unwrap()).unwrap().agent,
    );
    let csv = std::fs::read_to_string(dir.path().join("runs/scalars.csv")).unwrap();
    let lrs = csv
        .lines()
        .filter_map(|l| l.split_once(",charts/learning_rate,"))
        .map(|(_, v)| v.parse().unwrap())
        .collect();
    Run {
        minibatches,
        params,
        lrs,
    }
}

/// Where a run first departs from the base run.
#[derive(Debug, PartialEq)]
enum Departure {
    /// At the minibatch `at` (update, epoch, minibatch) of both, these terms differ (in bits)
    /// and the others are equal.
    Terms {
        at: (u64, usize, usize),
        moved: Vec<Term>,
    },
    /// Its minibatch steps fall elsewhere from the `at`-th on (every one before it equal).
    Schedule { at: usize },
}

fn departure(base: &Run, other: &Run) -> Option<Departure> {
    let pairs = base.minibatches.iter().zip(&other.minibatches);
    for (k, ((key, a), (other_key, b))) in pairs.enumerate() {
        if key != other_key {
            return Some(Departure::Schedule { at: k });
        }
        let moved: Vec<Term> = by_term(a)
            .iter()
            .zip(by_term(b))
            .filter(|((_, x), (_, y))| x.to_bits() != y.to_bits())
            .map(|((t, _), _)| *t)
            .collect();
        if !moved.is_empty() {
            return Some(Departure::Terms { at: *key, moved });
        }
    }
    (base.minibatches.len() != other.minibatches.len()).then_some(Departure::Schedule {
        at: base.minibatches.len().min(other.minibatches.len()),
    })
}

/// What a setting feeds.
enum Feeds {
    /// These terms of the loss, from the first minibatch where the run departs: the other
    /// terms stay bit-equal there.
    Terms(&'static [Term]),
    /// The step, not the loss: the loss before each update's first step is the base run's, and
    /// after a step every network's term moves.
    Step,
    /// Which minibatches are stepped on: the same losses until a minibatch falls elsewhere.
    Schedule,
}

#[test]
fn every_ppo_setting_moves_the_loss_term_it_feeds_and_no_other() {
    use Term::*;
    let with_all = |entries: &[&str]| {
        let entries: Vec<String> = entries.iter().map(|e| e.to_string()).collect();
        TrainConfig::parse(&small(1).to_toml(), "small", &entries).unwrap()
    };
    let base = run_of(small(1));
    // annealed: 1e-3 · (1 − u/4) for updates u = 0…3
    let expect = [1e-3, 7.5e-4, 5e-4, 2.5e-4];
    assert_eq!(base.lrs.len(), 4);
    for (got, want) in base.lrs.iter().zip(expect) {
        assert!((got - want).abs() < 1e-9, "{:?}", base.lrs);
    }
    // 4 updates × 2 epochs × 64 samples / 16
    assert_eq!(base.minibatches.len(), 32);
    // the smoothness terms are off in the base run: 0 in every minibatch
    assert!(base
        .minibatches
        .iter()
        .all(|(_, t)| t.smooth_temporal == 0.0 && t.smooth_spatial == 0.0));
    // value clipping acts once a value moves more than clip_coef from the rollout's: in this
    // short run the values move less than the default 0.2, so it is tested at 0.001
    let tight = ["ppo.clip_coef=0.001"];
    let entropy = ["ppo.ent_coef=0.1"];
    let cases: [(&[&str], &[&str], Feeds); 21] = [
        (&[], &["ppo.anneal_lr=false"], Feeds::Step),
        (&[], &["ppo.learning_rate=1e-4"], Feeds::Step),
        (&[], &["ppo.max_grad_norm=0.01"], Feeds::Step),
        // the advantages and the value targets
        (&[], &["ppo.gamma=0.9"], Feeds::Terms(&[Policy, Value])),
        (&[], &["ppo.gae_lambda=0.5"], Feeds::Terms(&[Policy, Value])),
        (
            &[],
            &["ppo.normalize_rewards=false"],
            Feeds::Terms(&[Policy, Value]),
        ),
        // the advantages alone
        (
            &[],
            &["ppo.normalize_advantages=false"],
            Feeds::Terms(&[Policy]),
        ),
        (&[], &["ppo.clip_coef=0.01"], Feeds::Terms(&[Policy])),
        (
            &tight,
            &["ppo.clip_value_loss=true"],
            Feeds::Terms(&[Value]),
        ),
        (&[], &["ppo.vf_coef=2.0"], Feeds::Terms(&[Value])),
        (&[], &["ppo.ent_coef=0.1"], Feeds::Terms(&[Entropy])),
        (
            &[],
            &["ppo.smooth_temporal=1.0"],
            Feeds::Terms(&[SmoothTemporal]),
        ),
        (
            &[],
            &["ppo.smooth_spatial=1.0", "ppo.smooth_spatial_std=0.1"],
            Feeds::Terms(&[SmoothSpatial]),
        ),
        // other samples in the first minibatch: the log-std's entropy is the same
        (
            &[],
            &["ppo.minibatch_size=32"],
            Feeds::Terms(&[Policy, Value]),
        ),
        // the critic's values, so the advantages too
        (
            &[],
            &["ppo.critic_hidden=[12]"],
            Feeds::Terms(&[Policy, Value]),
        ),
        // the actor that acts, so the rollout
        (
            &[],
            &["network.actor_output_gain=1.0"],
            Feeds::Terms(&[Policy, Value]),
        ),
        (
            &[],
            &["network.he_init=true"],
            Feeds::Terms(&[Policy, Value]),
        ),
        // the acting noise (so the rollout) and the entropy, which enters with c_H > 0 only
        (
            &[],
            &["ppo.init_log_std=-2.0"],
            Feeds::Terms(&[Policy, Value]),
        ),
        (
            &entropy,
            &["ppo.init_log_std=-2.0"],
            Feeds::Terms(&[Policy, Value, Entropy]),
        ),
        (&[], &["ppo.epochs=1"], Feeds::Schedule),
        (&[], &["ppo.target_kl=1e-6"], Feeds::Schedule),
    ];
    let mut reference = std::collections::HashMap::new();
    for (against, entries, feeds) in cases {
        let base = match against {
            [] => &base,
            _ => reference
                .entry(against)
                .or_insert_with(|| run_of(with_all(against))),
        };
        let all: Vec<&str> = against.iter().chain(entries).copied().collect();
        let run = run_of(with_all(&all));
        let got = departure(base, &run);
        let what = entries.join(" ");
        match feeds {
            Feeds::Terms(terms) => match got {
                Some(Departure::Terms { moved, .. }) => assert_eq!(moved, terms, "{what}"),
                other => panic!("{what}: {other:?}"),
            },
            Feeds::Step => match got {
                Some(Departure::Terms {
                    at: (_, epoch, index),
                    moved,
                }) => {
                    assert!((epoch, index) != (0, 0), "{what} moved the loss itself");
                    assert!(
                        moved.contains(&Policy) && moved.contains(&Value),
                        "{what}: {moved:?}"
                    );
                }
                other => panic!("{what}: {other:?}"),
            },
            Feeds::Schedule => assert!(
                matches!(got, Some(Departure::Schedule { .. })),
                "{what}: {got:?}"
            ),
        }
        assert_ne!(run.params, base.params, "{what} changed nothing");
        if entries == ["ppo.anneal_lr=false"] {
            assert!(
                run.lrs.iter().all(|&l| (l - 1e-3).abs() < 1e-9),
                "{:?}",
                run.lrs
            );
        }
    }
}

#[test]
fn every_shipped_config_parses_and_validates() {
    // the tests run in the crate directory: configs/ is train/configs/
    let mut n = 0;
    for entry in std::fs::read_dir("configs").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            TrainConfig::load(Some(&path), &[]).unwrap_or_else(|e| panic!("{path:?}: {e}"));
            n += 1;
        }
    }
    assert!(n >= 4, "{n} configs");
}

#[test]
fn caps_smoothing_is_off_unless_asked() {
    // the documented default (docs/learning.md, `[ppo]`): absent keys are 0, and 0 is off;
    // the default recipe takes its smoothness from the reward's chatter term instead
    for (path, expected) in [
        ("configs/ppo.toml", (0.0, 0.0, 0.0)),
        ("configs/ppo-passive.toml", (0.0, 0.0, 0.0)),
    ] {
        let cfg = TrainConfig::load(Some(Path::new(path)), &[]).unwrap();
        let p = cfg.ppo().unwrap();
        assert_eq!(
            (p.smooth_temporal, p.smooth_spatial, p.smooth_spatial_std),
            expected,
            "{path}"
        );
    }
}
