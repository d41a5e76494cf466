//! `hisrl train` as a real child process under faults: SIGKILL at random moments (during
//! checkpoint writes too), a second process on the same run, a read-only or full output
//! directory, damaged files in the run directory. The run always resumes to the policy of an
//! uninterrupted run, and no checkpoint is ever left half-valid.
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::Duration;

use hisrl::envs::policy::PolicyFile;
use hisrl::train::checkpoint::Checkpoint;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// 2 passive-car envs × 32 steps per update, a checkpoint after every update, 512 updates.
const TINY: [&str; 15] = [
    "name=tiny",
    "env.id=Passive-Active-v0",
    "env.set=['episode.seconds=0.25']",
    "env.num_envs=2",
    "env.threads=1",
    "ppo.rollout_steps=32",
    "ppo.minibatch_size=16",
    "ppo.epochs=2",
    "ppo.total_steps=32768",
    "network.actor_hidden=[8]",
    "ppo.critic_hidden=[8]",
    "ppo.eval_every_steps=2048",
    "eval.episodes=1",
    "ppo.checkpoint_every_steps=64",
    "checkpoint.keep_last=2",
];

fn train_command(out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hisrl"));
    c.arg("train");
    for s in TINY {
        c.args(["--set", s]);
    }
    c.args(["--out", out.to_str().unwrap(), "--compare-episodes", "0"]);
    c.args(extra);
    c.stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

fn resume_command(out: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hisrl"));
    c.args(["train", "--resume"]).arg(run_dir(out)).args([
        "--out",
        out.to_str().unwrap(),
        "--compare-episodes",
        "0",
    ]);
    c.stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

fn run_dir(out: &Path) -> PathBuf {
    out.join("checkpoints").join("tiny")
}

fn finished(o: &Output) -> bool {
    o.status.success()
}

fn final_policy(out: &Path) -> PolicyFile {
    PolicyFile::load(&run_dir(out).join("policy.json")).unwrap()
}

/// After a kill: `latest`, if present, names a complete checkpoint that loads.
fn assert_checkpoints_valid(out: &Path, kill: usize) {
    let dir = run_dir(out);
    if dir.join("latest").exists() {
        let c = Checkpoint::load(&dir);
        assert!(c.is_ok(), "after kill {kill}: {:?}", c.err());
    }
}

fn leftover_temporaries(out: &Path) -> bool {
    std::fs::read_dir(run_dir(out))
        .map(|d| {
            d.flatten()
                .any(|e| e.file_name().to_string_lossy().starts_with(".tmp-"))
        })
        .unwrap_or(false)
}

fn kill_after(mut child: Child, delay: Duration) -> Option<Output> {
    std::thread::sleep(delay);
    match child.try_wait().unwrap() {
        Some(_) => Some(child.wait_with_output().unwrap()),
        None => {
            child.kill().unwrap(); // SIGKILL
            child.wait().unwrap();
            None
        }
    }
}

#[test]
fn sigkill_at_random_moments_resumes_to_the_uninterrupted_policy() {
    let reference = tempfile::tempdir().unwrap();
    let start = std::time::Instant::now();
    let o = train_command(reference.path(), &[]).output().unwrap();
    let wall = start.elapsed();
    assert!(finished(&o), "{}", String::from_utf8_lossy(&o.stderr));
    let uninterrupted = final_policy(reference.path());

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut kills, mut during_writes) = (0, 0);
    let mut done = false;
    for _ in 0..20 {
        let started = run_dir(out).join("latest").exists();
        let mut cmd = if started {
            resume_command(out)
        } else {
            train_command(out, &["--force"])
        };
        if kills >= 10 {
            // enough kills: let it finish
            let o = cmd.output().unwrap();
            assert!(finished(&o), "{}", String::from_utf8_lossy(&o.stderr));
            done = true;
            break;
        }
        // kill delays of 1/50 to 1/12 of the uninterrupted run: ten kills cannot finish it
        let delay = wall.mul_f64(rng.random_range(0.02..0.083));
        match kill_after(cmd.spawn().unwrap(), delay) {
            Some(o) => {
                assert!(finished(&o), "{}", String::from_utf8_lossy(&o.stderr));
                done = true;
                break;
            }
            None => {
                kills += 1;
                during_writes += usize::from(leftover_temporaries(out));
                assert_checkpoints_valid(out, kills);
            }
        }
    }
    assert!(done, "the run finished");
    assert!(kills >= 10, "{kills} kills");
    eprintln!("{kills} kills, {during_writes} of them during a checkpoint write");
    assert_eq!(
        final_policy(out),
        uninterrupted,
        "bit-identical to the uninterrupted run"
    );
}

#[test]
fn a_second_train_on_the_same_run_is_refused_and_a_killed_one_can_resume() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    let first = train_command(out, &["--set", "ppo.total_steps=1000000"])
        .spawn()
        .unwrap();
    // wait for the first checkpoint: the first process holds the run
    for _ in 0..200 {
        if run_dir(out).join("latest").exists() {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let second = train_command(out, &["--force"]).output().unwrap();
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(2), "{err}");
    assert!(err.contains("being trained by another process"), "{err}");
    let resume = resume_command(out).output().unwrap();
    assert_eq!(resume.status.code(), Some(2), "a resume is refused as well");
    assert_checkpoints_valid(out, 0);
    assert!(kill_after(first, Duration::ZERO).is_none());
    // the lock died with the process: the run resumes (and is stopped again)
    let resumed = resume_command(out).spawn().unwrap();
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        kill_after(resumed, Duration::ZERO).is_none(),
        "it was running"
    );
    assert_checkpoints_valid(out, 1);
}

#[test]
fn unwritable_output_and_damaged_run_files_are_clear_errors_and_spare_the_last_checkpoint() {
    // /proc refuses new directories, even to root: an output directory that cannot be written
    let o = train_command(Path::new("/proc/hisrl-no-such-dir"), &[])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("/proc/hisrl-no-such-dir"), "{err}");
    assert!(!err.contains("panicked"), "{err}");

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    let o = train_command(out, &["--set", "ppo.total_steps=256"])
        .output()
        .unwrap();
    assert!(finished(&o), "{}", String::from_utf8_lossy(&o.stderr));
    let run = run_dir(out);
    // a foreign file in the run directory is left alone by resume and pruning
    std::fs::write(run.join("notes.txt"), "mine").unwrap();
    let latest = std::fs::read_to_string(run.join("latest")).unwrap();
    let step = run.join(latest.trim());
    let weights = std::fs::read(step.join("agent.bpk")).unwrap();

    // a truncated weights file: exit 2 naming it
    std::fs::write(step.join("agent.bpk"), &weights[..weights.len() / 3]).unwrap();
    let o = resume_command(out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("agent.bpk"), "{err}");
    std::fs::write(step.join("agent.bpk"), &weights).unwrap();

    // `latest` naming something outside the run: exit 2 naming `latest`
    std::fs::write(run.join("latest"), "../../elsewhere\n").unwrap();
    let o = resume_command(out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("latest"), "{err}");
    std::fs::write(run.join("latest"), &latest).unwrap();

    // repaired, the run resumes (nothing left to train) and the foreign file survives
    let o = resume_command(out).output().unwrap();
    assert!(finished(&o), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(run.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(Checkpoint::load(&run).is_ok());
}
