//! A checkpoint with one file replaced by arbitrary bytes (the first byte picks which):
//! loading it is an error or a checkpoint, never a panic. The valid checkpoint it starts from
//! is the shipped default run's, copied once into a temporary directory.
#![no_main]
use std::path::PathBuf;
use std::sync::OnceLock;

use hisrl_train::checkpoint::{resolve, Checkpoint};
use libfuzzer_sys::fuzz_target;

const FILES: [&str; 5] = [
    "state.json",
    "optimizer.json",
    "config.toml",
    "policy.json",
    "agent.bpk",
];

fn pristine() -> &'static (tempfile::TempDir, PathBuf) {
    static DIR: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    DIR.get_or_init(|| {
        let shipped = concat!(env!("CARGO_MANIFEST_DIR"), "/../checkpoints/ppo-default");
        let step = resolve(std::path::Path::new(shipped)).expect("the shipped checkpoint");
        let dir = tempfile::tempdir().expect("a temporary directory");
        for f in FILES {
            std::fs::copy(step.join(f), dir.path().join(f)).expect("copy a checkpoint file");
        }
        let path = dir.path().to_path_buf();
        (dir, path)
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let (_, base) = pristine();
    let work = tempfile::tempdir().expect("a temporary directory");
    for f in FILES {
        std::fs::copy(base.join(f), work.path().join(f)).expect("copy");
    }
    let target = FILES[usize::from(pick) % FILES.len()];
    std::fs::write(work.path().join(target), bytes).expect("write");
    let _ = Checkpoint::load(work.path());
});
