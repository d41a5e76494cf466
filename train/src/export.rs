//! The frozen policy a trainer exports: its actor layers with the observation layout, the
//! normaliser and the metadata that let `untrained` rebuild its starting point.
use hisrl_envs::env::{PinnedEnv, RunningMeanVar};
use hisrl_envs::policy::{LayerFile, NormalizerFile, PolicyFile};

use crate::config::TrainConfig;

/// How the exported policy came about.
pub struct Provenance<'a> {
    /// `ppo`, `emulator`.
    pub algorithm: &'a str,
    /// Environment steps taken.
    pub steps: u64,
    /// Git commit of the trainer, if known.
    pub git_commit: Option<String>,
}

/// A policy file holding `layers` (driving `act_dim` actions) for the pinned `env` (stored in
/// the file; observation entry names `observation`), inputs normalised by `norm`, with the
/// run's seed, init scheme and output gain in its metadata.
pub fn export_policy(
    layers: &[LayerFile],
    act_dim: usize,
    env: &PinnedEnv,
    observation: &[String],
    norm: &RunningMeanVar,
    cfg: &TrainConfig,
    provenance: Provenance<'_>,
) -> PolicyFile {
    let obs_dim = layers.first().map_or(0, |l| l.d_input);
    let mut f = PolicyFile::zeros(&env.config.id, &env.hash(), obs_dim, act_dim, &[]);
    f.env = Some(env.clone());
    f.layers = layers.to_vec();
    f.observation = observation.to_vec();
    f.obs_norm = Some(NormalizerFile {
        mean: norm.mean.clone(),
        var: norm.var.clone(),
    });
    f.metadata.algorithm = provenance.algorithm.into();
    f.metadata.steps = provenance.steps;
    f.metadata.seed = cfg.seed;
    f.metadata.git_commit = provenance.git_commit;
    f.metadata.init_scheme = Some(cfg.network.init_scheme());
    f.metadata.init_output_gain = Some(cfg.network.actor_output_gain);
    f
}
