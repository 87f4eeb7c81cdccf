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
    /// A result could not be encoded for output (e.g. the run summary as JSON).
    #[error("encoding {what}: {message}")]
    Encode {
        /// What was being encoded.
        what: String,
        /// The encoder's message.
        message: String,
    },
    /// The communication between processes failed or delivered inconsistent data (MPI).
    #[error("{0}")]
    Distributed(String),
    /// A figure could not be drawn or written by the plotting backend (not the user's input).
    #[error("{path}: drawing the figure failed: {message}")]
    Plot {
        /// The figure file.
        path: PathBuf,
        /// The plotting backend's message.
        message: String,
    },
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
    /// failures (exit code 1): a failed simulation, an encoding, plotting or communication
    /// failure, and an
    /// I/O failure of the machine rather than of the path ([`is_resource_failure`]: a full disk,
    /// a quota, an interrupted or broken-off transfer). A missing, unreadable or malformed file,
    /// or a path that names a directory, is the user's input.
    pub fn is_user_error(&self) -> bool {
        match self {
            Error::InvalidInput(_) | Error::Parse { .. } | Error::Config { .. } => true,
            Error::Io { source, .. } => !is_resource_failure(source.kind()),
            Error::Simulation(_)
            | Error::Encode { .. }
            | Error::Distributed(_)
            | Error::Plot { .. } => false,
        }
    }
}

/// True for the I/O failures that lie with the machine, not with the file the user named:
/// no space or quota left, a file beyond the system's size limit, a write that wrote nothing,
/// memory exhausted, an interrupted, timed-out or broken-off operation, a busy resource.
pub fn is_resource_failure(kind: std::io::ErrorKind) -> bool {
    use std::io::ErrorKind as K;
    matches!(
        kind,
        K::StorageFull
            | K::QuotaExceeded
            | K::FileTooLarge
            | K::WriteZero
            | K::OutOfMemory
            | K::Interrupted
            | K::TimedOut
            | K::BrokenPipe
            | K::ResourceBusy
            | K::StaleNetworkFileHandle
            | K::Deadlock
    )
}

/// Result alias of the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::ErrorKind;

    fn io(kind: ErrorKind) -> Error {
        Error::io("out/table.csv", std::io::Error::from(kind))
    }

    #[test]
    fn a_missing_or_unreadable_input_is_the_users() {
        for kind in [
            ErrorKind::NotFound,
            ErrorKind::PermissionDenied,
            ErrorKind::IsADirectory,
            ErrorKind::InvalidData,
            ErrorKind::Other,
        ] {
            assert!(io(kind).is_user_error(), "{kind:?}");
        }
    }

    #[test]
    fn a_full_disk_is_not_bad_input() {
        for kind in [
            ErrorKind::StorageFull,
            ErrorKind::QuotaExceeded,
            ErrorKind::WriteZero,
            ErrorKind::Interrupted,
        ] {
            assert!(!io(kind).is_user_error(), "{kind:?}");
        }
    }

    #[test]
    fn encoding_and_communication_failures_are_internal() {
        let encode = Error::Encode {
            what: "summary.json".into(),
            message: "key must be a string".into(),
        };
        assert!(!encode.is_user_error());
        assert_eq!(
            encode.to_string(),
            "encoding summary.json: key must be a string"
        );
        assert!(!Error::Distributed("a received table is truncated".into()).is_user_error());
        assert!(!Error::Simulation("NaN".into()).is_user_error());
        let plot = Error::Plot {
            path: "out/fig.png".into(),
            message: "font not found".into(),
        };
        assert!(!plot.is_user_error());
        assert_eq!(
            plot.to_string(),
            "out/fig.png: drawing the figure failed: font not found"
        );
        assert!(Error::InvalidInput("h <= 0".into()).is_user_error());
    }
}
