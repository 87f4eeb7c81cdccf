//! Particle files: tables of named columns, read from and written to disk.
//!
//! Every write goes to a temporary file in the target directory that is renamed into place, so
//! an interrupted run never leaves a half-written file (DESIGN.md §3).

pub mod csv;

use crate::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One column of per-particle values.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// Floating-point values.
    F64(Vec<f64>),
    /// Counts and flags.
    U32(Vec<u32>),
    /// Carried-through text (columns of an input file the tool does not interpret).
    Text(Vec<String>),
}

impl Column {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::U32(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Write row `i` in shortest round-trip form.
    pub fn write_cell(&self, i: usize, out: &mut impl Write) -> std::io::Result<()> {
        match self {
            Column::F64(v) => write!(out, "{}", v[i]),
            Column::U32(v) => write!(out, "{}", v[i]),
            Column::Text(v) => out.write_all(v[i].as_bytes()),
        }
    }
}

/// A table of equally long named columns (one row per particle).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names, unique.
    pub names: Vec<String>,
    /// Columns, same order as `names`.
    pub columns: Vec<Column>,
}

impl Table {
    /// Append a column. Panics if its length differs from the existing ones (programmer error).
    pub fn push(&mut self, name: impl Into<String>, column: Column) {
        if let Some(first) = self.columns.first() {
            assert_eq!(first.len(), column.len(), "column length mismatch");
        }
        self.names.push(name.into());
        self.columns.push(column);
    }

    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    /// Column by name.
    pub fn get(&self, name: &str) -> Option<&Column> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| &self.columns[i])
    }
}

/// Write a file atomically: `write` fills a temporary file next to `path`, which is then
/// renamed onto `path`. On error the temporary file is removed and `path` is untouched.
pub fn atomic_write(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), Error> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if path.is_dir() {
        return Err(Error::io(path, std::io::Error::other("is a directory")));
    }
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let file = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}
