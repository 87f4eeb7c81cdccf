//! The library's error type.

use std::path::PathBuf;

/// Errors of the sphmoments library. Input problems carry enough context (file, line, column,
/// parameter) to be shown to a user as they are.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter or data value is invalid (e.g. h ≤ 0, empty particle set).
    #[error("{0}")]
    InvalidInput(String),
    /// A file could not be parsed; `line` and `column` are 1-based where known (0 = unknown).
    #[error("{}: {}", location(path, *line, column), message)]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number (0 when not known).
        line: usize,
        /// Column name (empty when not known).
        column: String,
        /// What is wrong.
        message: String,
    },
    /// A case/configuration file is invalid.
    #[error("{path}: {message}")]
    Config {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An I/O operation failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A simulation failed (NaN, exploding density, …).
    #[error("{0}")]
    Simulation(String),
}

fn location(path: &std::path::Path, line: usize, column: &str) -> String {
    let mut s = path.display().to_string();
    if line > 0 {
        s.push_str(&format!(":{line}"));
    }
    if !column.is_empty() {
        s.push_str(&format!(", column `{column}`"));
    }
    s
}

impl Error {
    /// Wrap an I/O error with its path.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// True when the error was caused by the user's input (CLI exit code 2), false for internal
    /// failures (exit code 1).
    pub fn is_user_error(&self) -> bool {
        !matches!(self, Error::Simulation(_))
    }
}

/// Result alias of the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;
