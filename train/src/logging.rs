//! Training scalars: TensorBoard event files (tensorboard-rs) and the same values as CSV
//! (`scalars.csv`: `step,tag,value`) under `runs/<name>/`.
//!
//! tensorboard-rs panics on I/O errors, so the directory is created and probed for
//! writability here first, and only `add_scalar`/`flush` are used.
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

use tensorboard_rs::summary_writer::SummaryWriter;

/// Why the scalar log could not be opened or written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write the training log {path:?}")]
pub struct LogError {
    /// The file or directory.
    pub path: PathBuf,
    /// The cause.
    #[source]
    pub source: std::io::Error,
}

/// A run's scalar log.
pub struct ScalarLog {
    dir: PathBuf,
    tensorboard: SummaryWriter,
    csv: std::fs::File,
}

impl ScalarLog {
    /// Opens (creating) `dir`; appends to an existing `scalars.csv` when resuming, and starts
    /// a new event file beside any earlier ones (TensorBoard merges them).
    pub fn open(dir: &Path) -> Result<Self, LogError> {
        let err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| LogError { path, source }
        };
        std::fs::create_dir_all(dir).map_err(err(dir))?;
        let csv_path = dir.join("scalars.csv");
        let fresh = !csv_path.exists();
        let mut csv = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&csv_path)
            .map_err(err(&csv_path))?;
        if fresh {
            writeln!(csv, "step,tag,value").map_err(err(&csv_path))?;
        }
        Ok(Self {
            tensorboard: SummaryWriter::new(dir),
            dir: dir.to_path_buf(),
            csv,
        })
    }

    /// Records `value` under `tag` at environment step `step`.
    pub fn scalar(&mut self, tag: &str, value: f64, step: u64) -> Result<(), LogError> {
        self.tensorboard
            .add_scalar(tag, value as f32, step as usize);
        writeln!(self.csv, "{step},{tag},{value}").map_err(|source| LogError {
            path: self.dir.join("scalars.csv"),
            source,
        })
    }

    /// Flushes both files.
    pub fn flush(&mut self) -> Result<(), LogError> {
        self.tensorboard.flush();
        self.csv.flush().map_err(|source| LogError {
            path: self.dir.join("scalars.csv"),
            source,
        })
    }
}
