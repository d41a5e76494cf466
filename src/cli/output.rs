//! Writing results: the output directory, JSON files and stdout, and the "wrote …" lines.
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::CliError;

/// Creates `dir` (and parents).
pub fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Io {
        path: dir.to_path_buf(),
        source,
    })
}

/// Pretty JSON of `value`.
pub fn to_json<T: Serialize>(value: &T, what: &'static str) -> Result<String, CliError> {
    serde_json::to_string_pretty(value).map_err(|source| CliError::Json { what, source })
}

/// Writes `value` as pretty JSON to `path`.
pub fn write_json<T: Serialize>(
    path: &Path,
    value: &T,
    what: &'static str,
) -> Result<(), CliError> {
    let text = to_json(value, what)?;
    std::fs::write(path, text + "\n").map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// A CSV writer on `path`.
fn csv_writer(path: &Path) -> Result<csv::Writer<std::fs::File>, CliError> {
    csv::Writer::from_path(path).map_err(|source| CliError::Csv {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes the CSV file `path`: `rows` writes its records, then it is flushed; an error names
/// the file.
pub fn write_csv(
    path: &Path,
    rows: impl FnOnce(&mut csv::Writer<std::fs::File>) -> Result<(), csv::Error>,
) -> Result<(), CliError> {
    let mut w = csv_writer(path)?;
    rows(&mut w).map_err(csv_error(path))?;
    w.flush().map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Maps a CSV error on `path`.
fn csv_error(path: &Path) -> impl Fn(csv::Error) -> CliError + '_ {
    move |source| CliError::Csv {
        path: path.to_path_buf(),
        source,
    }
}

/// The files a command wrote, printed to stderr (stdout stays clean for `--json`).
#[derive(Debug, Default)]
pub struct Written(pub Vec<PathBuf>);

impl Written {
    /// Records a written file.
    pub fn push(&mut self, p: PathBuf) {
        self.0.push(p);
    }

    /// Prints one "wrote" line per file to stderr.
    pub fn report(&self) {
        for p in &self.0 {
            eprintln!("wrote {}", p.display());
        }
    }
}
