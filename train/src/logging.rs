//! Training scalars: TensorBoard event files (tensorboard-rs) and the same values as CSV
//! (`scalars.csv`: `step,tag,value`) under `runs/<name>/`.
//!
//! tensorboard-rs panics on I/O errors, so the directory is created and probed for
//! writability here first, and only scalar summaries, one session event and `flush` are
//! written.
//!
//! A resumed run starts its event file with a `SessionLog START` event at the step after its
//! checkpoint: TensorBoard then drops the points at that step and later that the killed run
//! logged in its earlier files (its "orphaned data" purge), as the CSV drops those rows.
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

use tensorboard_proto::event::{Event, SessionLog, SessionLog_SessionStatus};
use tensorboard_rs::summary::scalar;
use tensorboard_rs::summary_writer::FileWriter;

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

/// Keeps the header and the complete rows of `path` at steps up to `last_step`: a run killed
/// after its last checkpoint logged rows past it (and maybe half a row), which the resumed run
/// logs again. Rewritten through a temporary file and a rename.
fn keep_rows_up_to(path: &Path, last_step: u64) -> std::io::Result<()> {
    let text = std::fs::read_to_string(path)?;
    let mut kept = String::with_capacity(text.len());
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let complete = line.ends_with('\n');
        let step = line.split(',').next().and_then(|s| s.parse::<u64>().ok());
        let keep = complete && (i == 0 || step.is_some_and(|s| s <= last_step));
        if keep {
            kept.push_str(line);
        }
    }
    if kept.len() == text.len() {
        return Ok(());
    }
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, kept)?;
    std::fs::rename(&tmp, path)
}

/// A run's scalar log.
pub struct ScalarLog {
    dir: PathBuf,
    tensorboard: FileWriter,
    csv: std::fs::File,
}

impl ScalarLog {
    /// Opens (creating) `dir` for a run at environment step `from_step`; appends to an
    /// existing `scalars.csv` when resuming, first dropping the rows past `from_step` that a
    /// killed run left, and starts a new event file beside any earlier ones. Event files are
    /// not edited: a resumed run's file opens with a `SessionLog START` at `from_step + 1`,
    /// which makes TensorBoard drop the earlier files' points past `from_step`.
    pub fn open(dir: &Path, from_step: u64) -> Result<Self, LogError> {
        let err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| LogError { path, source }
        };
        std::fs::create_dir_all(dir).map_err(err(dir))?;
        let csv_path = dir.join("scalars.csv");
        let fresh = !csv_path.exists();
        if !fresh {
            keep_rows_up_to(&csv_path, from_step).map_err(err(&csv_path))?;
        }
        let mut csv = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&csv_path)
            .map_err(err(&csv_path))?;
        if fresh {
            writeln!(csv, "step,tag,value").map_err(err(&csv_path))?;
        }
        let mut tensorboard = FileWriter::new(dir);
        if from_step > 0 {
            let mut session = SessionLog::new();
            session.set_status(SessionLog_SessionStatus::START);
            let mut start = Event::new();
            start.set_session_log(session);
            tensorboard.add_event(&start, (from_step + 1) as usize);
        }
        Ok(Self {
            tensorboard,
            dir: dir.to_path_buf(),
            csv,
        })
    }

    /// Records `value` under `tag` at environment step `step`.
    pub fn scalar(&mut self, tag: &str, value: f64, step: u64) -> Result<(), LogError> {
        self.tensorboard
            .add_summary(scalar(tag, value as f32), step as usize);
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
    fn rows_a_killed_run_logged_past_its_checkpoint_are_dropped_on_resume() {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("scalars.csv");
        // checkpoint at 128; the run went on to 192 and was killed in the middle of a row
        std::fs::write(
            &csv,
            "step,tag,value\n64,train/loss,0.5\n128,train/loss,0.4\n192,train/loss,0.3\n256,train/lo",
        )
        .unwrap();
        let mut log = ScalarLog::open(dir.path(), 128).unwrap();
        log.scalar("train/loss", 0.35, 192).unwrap();
        log.flush().unwrap();
        let text = std::fs::read_to_string(&csv).unwrap();
        assert_eq!(
            text,
            "step,tag,value\n64,train/loss,0.5\n128,train/loss,0.4\n192,train/loss,0.35\n"
        );
        // a file with nothing past the step is left whole
        drop(log);
        let mut log = ScalarLog::open(dir.path(), 192).unwrap();
        log.scalar("train/loss", 0.25, 256).unwrap();
        log.flush().unwrap();
        assert!(std::fs::read_to_string(&csv)
            .unwrap()
            .ends_with("0.35\n256,train/loss,0.25\n"));
    }
}
