//! `hisrl export`: a frozen policy (a policy file or checkpoint directory) as a file a
//! deployment toolchain reads: ONNX (`hisrl_envs::policy::OnnxPolicy`).
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use hisrl::envs::policy::{
    OnnxPolicy, PolicyError, QnnPolicy, ACTION, FORCE, IR_VERSION, OBS, OPSET,
};
use hisrl::study::factory::policy_path;

use super::output::{create_dir, Written};
use super::CliError;

/// Arguments of `hisrl export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// File format.
    #[arg(long, value_enum, default_value_t = Format::Onnx)]
    format: Format,
    /// A policy file, or a checkpoint directory (run directory or `step_<N>/`).
    #[arg(long)]
    policy: PathBuf,
    /// The file to write (its directory is created), e.g. `policy.onnx`.
    #[arg(long)]
    out: PathBuf,
}

/// What `hisrl export` writes.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    /// An ONNX model: input `obs` [batch, obs_dim], outputs `action` [batch, act_dim] in [-1,
    /// 1] and, for active envs, `force` [batch, act_dim] in newtons.
    Onnx,
}

/// Runs `hisrl export`.
pub fn run(args: ExportArgs) -> Result<(), CliError> {
    let path = policy_path(&args.policy)?;
    let policy = QnnPolicy::load(&path).map_err(CliError::Policy)?;
    let onnx = match args.format {
        Format::Onnx => OnnxPolicy::new(&policy),
    };
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        create_dir(dir)?;
    }
    onnx.save(&args.out).map_err(|e| match e {
        PolicyError::Write { path, source } => CliError::Io { path, source },
        other => CliError::Policy(other),
    })?;
    let file = policy.file();
    let (d, a) = (file.obs_dim, file.act_dim);
    println!(
        "{} ({}, {}): ONNX IR {IR_VERSION}, opset {OPSET}, {} nodes",
        path.display(),
        file.env_id,
        file.metadata.algorithm,
        onnx.model.graph.as_ref().map_or(0, |g| g.node.len())
    );
    println!("  input  {OBS:<6} float32 [batch, {d}]");
    println!("  output {ACTION:<6} float32 [batch, {a}] in [-1, 1]");
    match onnx.force.max_force() {
        Some(_) => println!(
            "  output {FORCE:<6} float32 [batch, {a}] [N]: {}",
            onnx.force
        ),
        None => println!("  {}", onnx.force),
    }
    Written(vec![args.out]).report();
    Ok(())
}
