//! `VecEnv`: N environments stepped in batch into preallocated structure-of-arrays buffers,
//! with next-step autoreset (Gymnasium 1.x / EnvPool): the step after an episode ends resets
//! that environment and returns its first observation with reward 0. Environment i is seeded
//! `seed + i`; each owns its streams, so results do not depend on the thread count. A step is
//! all or nothing: the whole action batch is checked before any environment steps.
//!
//! Parallelism: the environments are split into contiguous blocks, one per thread; the first
//! block is stepped on the caller's thread, each other block lives on a persistent worker
//! thread that owns it. Workers wait for the next step by spinning briefly, then yielding, then
//! sleeping: on this 2-core VM waking a parked thread (a rayon worker, a fresh spawn) cost
//! ~100 µs per step, as much as stepping four HIS environments.
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::spaces::BoxSpace;
use super::{Env, EnvError, Info};
use crate::error::ConfigError;

/// What a block is asked to do.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Command {
    Step,
    /// Reset the environments of the block's reset mask: env i with `seed + i`, or each
    /// continuing its own stream (`None`).
    Reset(Option<u64>),
}

/// One block of environments and its step buffers.
struct Block<E> {
    first: usize,
    envs: Vec<E>,
    actions: Vec<f32>,
    obs: Vec<f32>,
    rewards: Vec<f64>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    infos: Vec<Info>,
    needs_reset: Vec<bool>,
    /// Which environments a [`Command::Reset`] resets.
    reset_mask: Vec<bool>,
    command: Command,
    result: Result<(), (usize, EnvError)>,
}

impl<E: Env> Block<E> {
    fn new(first: usize, envs: Vec<E>, obs_dim: usize, act_dim: usize) -> Self {
        let n = envs.len();
        Self {
            first,
            envs,
            actions: vec![0.0; n * act_dim],
            obs: vec![0.0; n * obs_dim],
            rewards: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            infos: vec![Info::default(); n],
            needs_reset: vec![false; n],
            reset_mask: vec![true; n],
            command: Command::Step,
            result: Ok(()),
        }
    }

    /// The first of the block's environments that would reject its row of `actions` (the
    /// block's rows, `[k × act_dim]`) on the next step; those due for their autoreset ignore
    /// their action.
    fn check_actions(&self, actions: &[f32], act_dim: usize) -> Result<(), (usize, EnvError)> {
        for (j, env) in self.envs.iter().enumerate() {
            if self.needs_reset[j] {
                continue;
            }
            env.check_action(&actions[j * act_dim..(j + 1) * act_dim])
                .map_err(|e| (self.first + j, e))?;
        }
        Ok(())
    }

    /// Runs the pending command on every environment of the block.
    fn run(&mut self, obs_dim: usize, act_dim: usize) {
        let (d, a) = (obs_dim, act_dim);
        self.result = Ok(());
        for j in 0..self.envs.len() {
            let o = &mut self.obs[j * d..(j + 1) * d];
            // an explicit reset, or the next-step autoreset after an episode end
            let reset = match self.command {
                Command::Reset(_) if !self.reset_mask[j] => continue,
                Command::Reset(seed) => Some(seed.map(|s| s.wrapping_add((self.first + j) as u64))),
                Command::Step if self.needs_reset[j] => Some(None),
                Command::Step => None,
            };
            if let Some(seed) = reset {
                self.infos[j] = self.envs[j].reset_into(seed, o);
                self.rewards[j] = 0.0;
                self.terminated[j] = false;
                self.truncated[j] = false;
                self.needs_reset[j] = false;
                continue;
            }
            match self.envs[j].step_into(&self.actions[j * a..(j + 1) * a], o) {
                Ok(t) => {
                    self.rewards[j] = t.reward;
                    self.terminated[j] = t.terminated;
                    self.truncated[j] = t.truncated;
                    self.needs_reset[j] = t.terminated || t.truncated;
                    self.infos[j] = t.info;
                }
                Err(e) => {
                    self.result = Err((self.first + j, e));
                    return;
                }
            }
        }
    }
}

/// The hand-off between the caller and one worker.
struct Channel<E> {
    block: Mutex<Block<E>>,
    /// Commands posted so far.
    posted: AtomicU64,
    /// Commands finished so far.
    finished: AtomicU64,
    stop: AtomicBool,
}

/// Waits until `ready()` holds: spin, then yield, then sleep in short naps.
fn wait_for(ready: impl Fn() -> bool) {
    let start = Instant::now();
    let mut spins = 0u32;
    while !ready() {
        spins += 1;
        if spins < 2000 {
            std::hint::spin_loop();
        } else if start.elapsed() < Duration::from_millis(2) {
            std::thread::yield_now();
        } else {
            std::thread::sleep(Duration::from_micros(200));
        }
    }
}

fn worker<E: Env>(ch: Arc<Channel<E>>, obs_dim: usize, act_dim: usize) {
    let mut seen = 0u64;
    loop {
        wait_for(|| ch.posted.load(Ordering::Acquire) > seen || ch.stop.load(Ordering::Acquire));
        if ch.stop.load(Ordering::Acquire) {
            return;
        }
        seen = ch.posted.load(Ordering::Acquire);
        match ch.block.lock() {
            Ok(mut block) => block.run(obs_dim, act_dim),
            Err(_) => return,
        }
        ch.finished.store(seen, Ordering::Release);
    }
}

/// A batch of environments.
pub struct VecEnv<E: Env + Send + 'static> {
    local: Block<E>,
    remote: Vec<Arc<Channel<E>>>,
    handles: Vec<JoinHandle<()>>,
    n: usize,
    obs_dim: usize,
    act_dim: usize,
    observation_space: BoxSpace,
    /// Observations, row-major `[n × obs_dim]`.
    pub obs: Vec<f32>,
    /// Rewards of the last step.
    pub rewards: Vec<f64>,
    /// Terminated flags of the last step.
    pub terminated: Vec<bool>,
    /// Truncated flags of the last step.
    pub truncated: Vec<bool>,
    /// Infos of the last step.
    pub infos: Vec<Info>,
}

impl<E: Env + Send + 'static> VecEnv<E> {
    /// Wraps `envs` (all with the same spaces), stepped on `threads` threads (≥ 1).
    pub fn new(mut envs: Vec<E>, threads: usize) -> Result<Self, ConfigError> {
        let first = envs.first().ok_or(ConfigError::NotPositive {
            field: "num_envs".into(),
            value: 0.0,
        })?;
        if threads == 0 {
            return Err(ConfigError::NotPositive {
                field: "threads".into(),
                value: 0.0,
            });
        }
        let observation_space = first.observation_space().clone();
        let (obs_dim, act_dim) = (observation_space.dim(), first.action_space().dim());
        let n = envs.len();
        let threads = threads.min(n);
        let size = n.div_ceil(threads);
        let mut blocks = Vec::new();
        let mut start = 0;
        while !envs.is_empty() {
            let rest = envs.split_off(size.min(envs.len()));
            blocks.push(Block::new(
                start,
                std::mem::replace(&mut envs, rest),
                obs_dim,
                act_dim,
            ));
            start += size;
        }
        let mut blocks = blocks.into_iter();
        let local = blocks.next().ok_or(ConfigError::NotPositive {
            field: "num_envs".into(),
            value: 0.0,
        })?;
        let mut remote = Vec::new();
        let mut handles = Vec::new();
        for block in blocks {
            let ch = Arc::new(Channel {
                block: Mutex::new(block),
                posted: AtomicU64::new(0),
                finished: AtomicU64::new(0),
                stop: AtomicBool::new(false),
            });
            let worker_ch = Arc::clone(&ch);
            let handle = std::thread::Builder::new()
                .name("hisrl-vec-env".into())
                .spawn(move || worker(worker_ch, obs_dim, act_dim))
                .map_err(|source| ConfigError::Spawn { threads, source })?;
            remote.push(ch);
            handles.push(handle);
        }
        Ok(Self {
            local,
            remote,
            handles,
            n,
            obs_dim,
            act_dim,
            observation_space,
            obs: vec![0.0; n * obs_dim],
            rewards: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            infos: vec![Info::default(); n],
        })
    }

    /// Number of environments.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are none (never: construction needs one).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Observation size of one environment.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Action size of one environment.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// The observation space of each environment.
    pub fn observation_space(&self) -> &BoxSpace {
        &self.observation_space
    }

    /// Threads used per step.
    pub fn threads(&self) -> usize {
        1 + self.remote.len()
    }

    /// Posts `command` (with `actions` for steps, `mask` for resets) to every block, runs the
    /// local one, waits for the others and gathers all results into the batch buffers.
    fn dispatch(
        &mut self,
        command: Command,
        actions: &[f32],
        mask: Option<&[bool]>,
    ) -> Result<(), (usize, EnvError)> {
        let (d, a) = (self.obs_dim, self.act_dim);
        let post = |b: &mut Block<E>| {
            b.command = command;
            let (first, k) = (b.first, b.envs.len());
            match command {
                Command::Step => b
                    .actions
                    .copy_from_slice(&actions[first * a..(first + k) * a]),
                Command::Reset(_) => match mask {
                    Some(m) => b.reset_mask.copy_from_slice(&m[first..first + k]),
                    None => b.reset_mask.fill(true),
                },
            }
        };
        for ch in &self.remote {
            if let Ok(mut b) = ch.block.lock() {
                post(&mut b);
            }
            ch.posted.fetch_add(1, Ordering::AcqRel);
        }
        post(&mut self.local);
        self.local.run(d, a);
        let mut result = std::mem::replace(&mut self.local.result, Ok(()));
        gather(
            &self.local,
            d,
            &mut self.obs,
            &mut self.rewards,
            &mut self.terminated,
            &mut self.truncated,
            &mut self.infos,
        );
        for (i, ch) in self.remote.iter().enumerate() {
            let target = ch.posted.load(Ordering::Acquire);
            let handle = &self.handles[i];
            wait_for(|| ch.finished.load(Ordering::Acquire) >= target || handle.is_finished());
            if ch.finished.load(Ordering::Acquire) < target {
                // the worker died: an environment panicked there; carry the panic to the caller
                let h = self.handles.remove(i);
                match h.join() {
                    Err(payload) => std::panic::resume_unwind(payload),
                    Ok(()) => unreachable!("a vector worker stopped without being asked"),
                }
            }
            if let Ok(mut b) = ch.block.lock() {
                let r = std::mem::replace(&mut b.result, Ok(()));
                result = result.and(r);
                gather(
                    &b,
                    d,
                    &mut self.obs,
                    &mut self.rewards,
                    &mut self.terminated,
                    &mut self.truncated,
                    &mut self.infos,
                );
            }
        }
        result
    }

    /// Resets every environment, env i with seed `seed + i`.
    pub fn reset(&mut self, seed: u64) {
        // resets cannot fail
        let _ = self.dispatch(Command::Reset(Some(seed)), &[], None);
    }

    /// Resets the environments where `mask` is true (all of them without a mask): env i with
    /// seed `seed + i`, or, without a seed, continuing its own stream. The others keep their
    /// buffers as the last step left them. A mask of the wrong length is an error.
    pub fn reset_masked(
        &mut self,
        seed: Option<u64>,
        mask: Option<&[bool]>,
    ) -> Result<(), EnvError> {
        if let Some(m) = mask {
            if m.len() != self.n {
                return Err(EnvError::MaskLength {
                    got: m.len(),
                    expected: self.n,
                });
            }
        }
        // resets cannot fail
        let _ = self.dispatch(Command::Reset(seed), &[], mask);
        Ok(())
    }

    /// Steps every environment with its row of `actions` (`[n × act_dim]`); an environment
    /// whose episode ended on the previous step is reset instead (reward 0).
    ///
    /// All or nothing: the whole batch is checked first ([`Env::check_action`]), and a
    /// rejected one (the first offending environment's index and error) leaves every
    /// environment and buffer as it was, whatever the thread count.
    pub fn step(&mut self, actions: &[f32]) -> Result<(), (usize, EnvError)> {
        if actions.len() != self.n * self.act_dim {
            return Err((
                0,
                EnvError::ActionLength {
                    got: actions.len(),
                    expected: self.n * self.act_dim,
                },
            ));
        }
        self.check_actions(actions)?;
        self.dispatch(Command::Step, actions, None)
    }

    /// The first environment that would reject its row of `actions`, in index order (the
    /// workers are idle between commands: their blocks are read under their locks).
    fn check_actions(&self, actions: &[f32]) -> Result<(), (usize, EnvError)> {
        let a = self.act_dim;
        let rows = |b: &Block<E>| &actions[b.first * a..(b.first + b.envs.len()) * a];
        self.local.check_actions(rows(&self.local), a)?;
        for ch in &self.remote {
            if let Ok(b) = ch.block.lock() {
                b.check_actions(rows(&b), a)?;
            }
        }
        Ok(())
    }
}

/// Copies a block's results into the batch buffers at its offset.
fn gather<E>(
    b: &Block<E>,
    d: usize,
    obs: &mut [f32],
    rewards: &mut [f64],
    terminated: &mut [bool],
    truncated: &mut [bool],
    infos: &mut [Info],
) {
    let (f, k) = (b.first, b.envs.len());
    obs[f * d..(f + k) * d].copy_from_slice(&b.obs);
    rewards[f..f + k].copy_from_slice(&b.rewards);
    terminated[f..f + k].copy_from_slice(&b.terminated);
    truncated[f..f + k].copy_from_slice(&b.truncated);
    infos[f..f + k].clone_from_slice(&b.infos);
}

impl<E: Env + Send + 'static> Drop for VecEnv<E> {
    fn drop(&mut self) {
        for ch in &self.remote {
            ch.stop.store(true, Ordering::Release);
        }
        for h in self.handles.drain(..) {
            let _ = h.join();
        }
    }
}
