//! One training process per run: `hisrl train` holds an exclusive OS file lock (`flock`) on
//! `<checkpoints>/.<run name>.lock` for its lifetime. A second process on the same run name
//! is refused, naming the holder's pid; the OS releases the lock when the holder exits, also
//! when it is killed (`kill -9`), so a crashed run never blocks its own resume.
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// A held run lock; released on drop or process exit.
#[derive(Debug)]
pub struct RunLock {
    _file: File,
}

/// Why a run could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds the run.
    #[error(
        "run {run:?} is being trained by another process (pid {pid}); wait for it to finish or \
         stop it (its lock file: {path:?})"
    )]
    Busy {
        /// The run directory.
        run: PathBuf,
        /// The holder's pid as it wrote it (`?` if unreadable).
        pid: String,
        /// The lock file.
        path: PathBuf,
    },
    /// The lock file cannot be created or locked.
    #[error("cannot lock {path:?}")]
    Io {
        /// The lock file.
        path: PathBuf,
        /// The I/O cause.
        #[source]
        source: std::io::Error,
    },
}

impl RunLock {
    /// The lock file of the run whose checkpoints live in `run_dir`: beside it, so that
    /// replacing the run directory (`--force`) happens under the lock.
    pub fn path_for(run_dir: &Path) -> PathBuf {
        let name = run_dir
            .file_name()
            .map_or_else(|| "run".into(), |n| n.to_string_lossy().to_string());
        let parent = run_dir.parent().unwrap_or_else(|| Path::new("."));
        parent.join(format!(".{name}.lock"))
    }

    /// Takes the run's lock without waiting, writing this process's pid into the file.
    pub fn acquire(run_dir: &Path) -> Result<Self, LockError> {
        let path = Self::path_for(run_dir);
        let io = |source| LockError::Io {
            path: path.clone(),
            source,
        };
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(io)?;
        }
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut pid = String::new();
                let _ = file.read_to_string(&mut pid);
                let pid = pid.trim().to_string();
                return Err(LockError::Busy {
                    run: run_dir.to_path_buf(),
                    pid: if pid.is_empty() { "?".into() } else { pid },
                    path,
                });
            }
            Err(TryLockError::Error(e)) => return Err(io(e)),
        }
        file.set_len(0).map_err(io)?;
        file.seek(SeekFrom::Start(0)).map_err(io)?;
        writeln!(file, "{}", std::process::id()).map_err(io)?;
        Ok(Self { _file: file })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_on_the_same_run_is_refused_until_the_first_is_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let run = dir.path().join("checkpoints").join("ppo-x");
        let first = RunLock::acquire(&run).unwrap();
        assert_eq!(
            RunLock::path_for(&run),
            dir.path().join("checkpoints/.ppo-x.lock")
        );
        let pid = std::fs::read_to_string(RunLock::path_for(&run)).unwrap();
        assert_eq!(pid.trim(), std::process::id().to_string());
        let e = RunLock::acquire(&run).unwrap_err().to_string();
        assert!(e.contains(&std::process::id().to_string()), "{e}");
        assert!(e.contains("another process"), "{e}");
        // another run is independent
        RunLock::acquire(&dir.path().join("checkpoints").join("ppo-y")).unwrap();
        drop(first);
        RunLock::acquire(&run).unwrap();
    }
}
