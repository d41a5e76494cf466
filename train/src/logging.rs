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

/// Cuts a partial last row (one a killed run left without its newline) off `path`.
fn drop_partial_row(path: &Path) -> std::io::Result<()> {
    use std::io::{Read, Seek, SeekFrom};
    let mut f = OpenOptions::new().read(true).write(true).open(path)?;
    let len = f.metadata()?.len();
    // rows are a few dozen bytes: the last newline is within the last 4 KiB
    let tail = len.min(4096);
    f.seek(SeekFrom::Start(len - tail))?;
    let mut buf = vec![0u8; tail as usize];
    f.read_exact(&mut buf)?;
    if buf.last().is_none_or(|&c| c == b'\n') {
        return Ok(());
    }
    let keep = buf
        .iter()
        .rposition(|&c| c == b'\n')
        .map_or(0, |i| len - tail + i as u64 + 1);
    f.set_len(keep)
}

/// A run's scalar log.
pub struct ScalarLog {
    dir: PathBuf,
    tensorboard: SummaryWriter,
    csv: std::fs::File,
}

impl ScalarLog {
    /// Opens (creating) `dir`; appends to an existing `scalars.csv` when resuming (first cutting
    /// off a partial last row that a killed run left), and starts a new event file beside any
    /// earlier ones (TensorBoard merges them).
    pub fn open(dir: &Path) -> Result<Self, LogError> {
        let err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| LogError { path, source }
        };
        std::fs::create_dir_all(dir).map_err(err(dir))?;
        let csv_path = dir.join("scalars.csv");
        let fresh = !csv_path.exists();
        if !fresh {
            drop_partial_row(&csv_path).map_err(err(&csv_path))?;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_partial_row_left_by_a_killed_run_is_cut_before_the_next_one() {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("scalars.csv");
        std::fs::write(&csv, "step,tag,value\n64,train/loss,0.5\n128,train/lo").unwrap();
        let mut log = ScalarLog::open(dir.path()).unwrap();
        log.scalar("train/loss", 0.25, 128).unwrap();
        log.flush().unwrap();
        let text = std::fs::read_to_string(&csv).unwrap();
        assert_eq!(
            text,
            "step,tag,value\n64,train/loss,0.5\n128,train/loss,0.25\n"
        );
        // a clean file is left whole
        drop(log);
        let mut log = ScalarLog::open(dir.path()).unwrap();
        log.scalar("train/loss", 0.125, 192).unwrap();
        log.flush().unwrap();
        assert!(std::fs::read_to_string(&csv)
            .unwrap()
            .ends_with("0.25\n192,train/loss,0.125\n"));
    }
}
