//! Particle files: tables of named columns, read from and written to disk.
//!
//! Every write goes to a temporary file in the target directory that is renamed into place, so
//! an interrupted run never leaves a half-written file (docs/conventions.md § 6).
//!
//! Formats follow the file extension ([`read_particles`], [`write_view`]): CSV (`.csv`), VTK XML
//! (`.vtu`, `.vtp` in; `.vtu` out), legacy VTK (`.vtk` in) and NumPy (`.npz` out).

pub mod csv;
pub mod csv_part;
pub mod npz;
pub mod numfmt;
pub mod points;
pub mod progress;
pub mod pvtu;
pub mod table;
pub mod view;
pub mod vtk_legacy;
pub mod vtk_xml;
pub mod vtu;

pub use points::VolumeSource;
pub use table::read_table;
pub use view::{ColumnView, TableView};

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

/// Keep the entries of `v` whose `keep` flag is true, in order (`keep` has one flag per entry).
pub fn retain_rows<T>(v: &mut Vec<T>, keep: &[bool]) {
    let mut flags = keep.iter();
    v.retain(|_| flags.next().copied().unwrap_or(false));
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

    /// The rows whose `keep` entry is true, in order.
    pub fn select_rows(&self, keep: &[bool]) -> Table {
        fn pick<T: Clone>(v: &[T], keep: &[bool]) -> Vec<T> {
            v.iter()
                .zip(keep)
                .filter(|(_, k)| **k)
                .map(|(x, _)| x.clone())
                .collect()
        }
        Table {
            names: self.names.clone(),
            columns: self
                .columns
                .iter()
                .map(|c| match c {
                    Column::F64(v) => Column::F64(pick(v, keep)),
                    Column::U32(v) => Column::U32(pick(v, keep)),
                    Column::Text(v) => Column::Text(pick(v, keep)),
                })
                .collect(),
        }
    }
}

impl Column {
    /// True when row `i` equals one of `values` (numbers compare as numbers, so `1` matches
    /// 1.0 in a float column; other text compares exactly).
    pub fn matches(&self, i: usize, values: &[String]) -> bool {
        let num = |x: f64| {
            values
                .iter()
                .any(|v| v.trim().parse::<f64>().is_ok_and(|y| y == x))
        };
        match self {
            Column::F64(v) => num(v[i]),
            Column::U32(v) => num(f64::from(v[i])),
            Column::Text(v) => match v[i].trim().parse::<f64>() {
                Ok(x) => num(x) || values.iter().any(|s| s.trim() == v[i].trim()),
                Err(_) => values.iter().any(|s| s.trim() == v[i].trim()),
            },
        }
    }
}

/// Write a file atomically: `write` fills a temporary file next to `path`, which is then
/// renamed onto `path`. On error the temporary file is removed and `path` is untouched.
pub fn atomic_write(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<SyncingFile>) -> std::io::Result<()>,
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
        let file = SyncingFile::new(std::fs::File::create(&tmp)?);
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

/// A file being written that has the data written so far flushed to disk in the background
/// (`sync_data` on a second handle every [`SyncingFile::AHEAD`] bytes), so that the final
/// `sync_all` of a large file waits for its last part only.
#[derive(Debug)]
pub struct SyncingFile {
    file: std::fs::File,
    unsynced: u64,
    pending: Option<std::thread::JoinHandle<std::io::Result<()>>>,
}

impl SyncingFile {
    /// Bytes written between two background flushes.
    pub const AHEAD: u64 = 64 << 20;

    fn new(file: std::fs::File) -> Self {
        Self {
            file,
            unsynced: 0,
            pending: None,
        }
    }

    /// Wait for the background flush, if any, and report its error.
    fn join(&mut self) -> std::io::Result<()> {
        match self.pending.take() {
            Some(h) => h
                .join()
                .unwrap_or_else(|_| Err(std::io::Error::other("flush thread panicked"))),
            None => Ok(()),
        }
    }

    /// Wait for the background flush, then flush data and metadata.
    fn sync_all(mut self) -> std::io::Result<()> {
        self.join()?;
        self.file.sync_all()
    }
}

impl Write for SyncingFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.unsynced += n as u64;
        if self.unsynced >= Self::AHEAD && self.pending.as_ref().is_none_or(|h| h.is_finished()) {
            self.join()?;
            let file = self.file.try_clone()?;
            self.pending = Some(std::thread::spawn(move || file.sync_data()));
            self.unsynced = 0;
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl std::io::Seek for SyncingFile {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.file.seek(pos)
    }
}

/// Read a whole file into memory, with a clear error for directories and missing files.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, Error> {
    if path.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::other("is a directory, expected a file"),
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let size = file.metadata().map(|m| m.len()).unwrap_or(0);
    let mut bytes = Vec::with_capacity(size as usize);
    let mut reader = progress::Reader::new(file, progress::bytes(size, "reading"));
    std::io::Read::read_to_end(&mut reader, &mut bytes).map_err(|e| Error::io(path, e))?;
    Ok(bytes)
}

/// File formats known by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values with a header line (`.csv`).
    Csv,
    /// VTK XML UnstructuredGrid (`.vtu`).
    Vtu,
    /// VTK XML PolyData (`.vtp`, input only).
    Vtp,
    /// Legacy VTK (`.vtk`, input only).
    LegacyVtk,
    /// NumPy archive (`.npz`, output only).
    Npz,
}

impl Format {
    /// The format of `path` by its extension (case-insensitive).
    pub fn of(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "csv" => Format::Csv,
            "vtu" => Format::Vtu,
            "vtp" => Format::Vtp,
            "vtk" => Format::LegacyVtk,
            "npz" => Format::Npz,
            _ => return None,
        })
    }
}

/// Read particles in `D` dimensions from a `.csv`, `.vtu`, `.vtp` or `.vtk` file. Volumes come
/// from the arrays named in `source`, or else from recognised names ([`points::VOLUME_NAMES`],
/// …; CSV: `volume`, or `mass` and `density`).
pub fn read_particles<const D: usize>(
    path: &Path,
    source: &VolumeSource,
) -> Result<csv::ParticleFile<D>, Error> {
    if path.is_dir() {
        return Err(Error::InvalidInput(format!(
            "{}: is a directory, expected a particle file",
            path.display()
        )));
    }
    if pvtu::is_pvtu(path) {
        return pvtu::read_particles(path, source);
    }
    let set = match Format::of(path) {
        Some(Format::Csv) => return read_csv(path, source),
        Some(Format::Vtu | Format::Vtp) => vtk_xml::read(path)?,
        Some(Format::LegacyVtk) => vtk_legacy::read(path)?,
        _ => {
            return Err(Error::InvalidInput(format!(
                "{}: unknown input format (use .csv, .vtu, .vtp, .vtk or .pvtu)",
                path.display()
            )));
        }
    };
    set.into_particles(path, source)
}

/// CSV with streaming progress; named volume columns are taken from the carried-through text.
fn read_csv<const D: usize>(
    path: &Path,
    source: &VolumeSource,
) -> Result<csv::ParticleFile<D>, Error> {
    if path.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::other("is a directory, expected a file"),
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let size = file.metadata().map(|m| m.len()).unwrap_or(0);
    let reader = progress::Reader::new(file, progress::bytes(size, "reading"));
    let p =
        csv::read_particles_from::<D>(std::io::BufReader::with_capacity(1 << 20, reader), path)?;
    csv_volumes(p, source, path)
}

/// The volumes of a CSV read: its own `volume`, or `mass` and `density`, columns, or the
/// carried-through columns named in `source` (or recognised names), taken out of the extras.
pub(crate) fn csv_volumes<const D: usize>(
    mut p: csv::ParticleFile<D>,
    source: &VolumeSource,
    path: &Path,
) -> Result<csv::ParticleFile<D>, Error> {
    let native = |e: &Option<String>, n: &str| e.as_deref().is_none_or(|x| x == n);
    if p.volumes.is_some()
        && native(&source.volume, "volume")
        && native(&source.mass, "mass")
        && native(&source.density, "density")
    {
        return Ok(p); // the CSV's own volume, or mass and density, columns
    }
    // explicit names, else the recognised names of other codes (case-insensitive)
    let pick = |t: &Table, explicit: &Option<String>, known: &[&str]| -> Option<String> {
        match explicit {
            Some(n) => Some(n.clone()),
            None => t
                .names
                .iter()
                .find(|n| known.iter().any(|k| n.eq_ignore_ascii_case(k)))
                .cloned(),
        }
    };
    let take = |t: &mut Table, name: &str| -> Result<Vec<f64>, Error> {
        let i = t.names.iter().position(|n| n == name).ok_or_else(|| {
            Error::InvalidInput(format!("{}: no column `{name}`", path.display()))
        })?;
        t.names.remove(i);
        let Column::Text(cells) = t.columns.remove(i) else {
            unreachable!("CSV extra columns are text")
        };
        cells
            .iter()
            .enumerate()
            .map(|(row, s)| match s.parse::<f64>() {
                Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
                _ => Err(Error::Parse {
                    path: path.to_path_buf(),
                    line: 0,
                    column: name.to_string(),
                    message: format!("particle {row}: `{s}` is not a positive number"),
                }),
            })
            .collect()
    };
    let explicit_md = source.mass.is_some() || source.density.is_some();
    let volume = if explicit_md {
        None
    } else {
        pick(&p.extra, &source.volume, points::VOLUME_NAMES)
    };
    if let Some(v) = volume {
        p.volumes = Some(take(&mut p.extra, &v)?);
        return Ok(p);
    }
    let mass = pick(&p.extra, &source.mass, points::MASS_NAMES);
    let density = pick(&p.extra, &source.density, points::DENSITY_NAMES);
    match (mass, density) {
        (Some(m), Some(r)) => {
            let m = take(&mut p.extra, &m)?;
            let r = take(&mut p.extra, &r)?;
            p.volumes = Some(m.iter().zip(&r).map(|(m, r)| m / r).collect());
        }
        (m, _) if explicit_md => {
            let missing = if m.is_none() {
                "mass (--mass-from)"
            } else {
                "density (--density-from)"
            };
            return Err(Error::InvalidInput(format!(
                "{}: no {missing} column",
                path.display()
            )));
        }
        _ => {}
    }
    Ok(p)
}

/// Write a table view to `.csv`, `.vtu` (with `positions` as points) or `.npz` by the file
/// extension, atomically. Returns the names of text columns left out of `.vtu`/`.npz` because
/// they are not numbers.
pub fn write_view<const D: usize>(
    path: &Path,
    positions: &[[f64; D]],
    table: &TableView,
) -> Result<Vec<String>, Error> {
    let format = Format::of(path);
    if format == Some(Format::Csv) {
        atomic_write(path, |w| view::write_csv_to(w, table))?;
        return Ok(vec![]);
    }
    let skipped = table.non_numeric().into_iter().map(String::from).collect();
    match format {
        Some(Format::Vtu) => vtu::write_vtu_view(path, positions, table, vtu::Encoding::Appended)?,
        Some(Format::Npz) => npz::write_npz_view(path, table)?,
        _ => {
            return Err(Error::InvalidInput(format!(
                "{}: unknown output format (use .csv, .vtu or .npz)",
                path.display()
            )));
        }
    }
    Ok(skipped)
}

/// Write a table to `.csv`, `.vtu` or `.npz` by the file extension, atomically, taking the
/// points of a `.vtu` from the table's float columns `x`, `y`[, `z`] (a table without them gets
/// no points). Returns the names of text columns left out of `.vtu`/`.npz`.
pub fn write_table(path: &Path, table: &TableView) -> Result<Vec<String>, Error> {
    let axis = |name: &str| {
        let i = table.names.iter().position(|n| n == name)?;
        match table.columns[i] {
            c @ (ColumnView::F64(_) | ColumnView::Strided { .. }) => Some(c),
            _ => None,
        }
    };
    let n = table.n_rows();
    match (axis("x"), axis("y"), axis("z")) {
        (Some(x), Some(y), Some(z)) => {
            let pos: Vec<[f64; 3]> = (0..n)
                .map(|i| [x.f64_at(i), y.f64_at(i), z.f64_at(i)])
                .collect();
            write_view(path, &pos, table)
        }
        (Some(x), Some(y), None) => {
            let pos: Vec<[f64; 2]> = (0..n).map(|i| [x.f64_at(i), y.f64_at(i)]).collect();
            write_view(path, &pos, table)
        }
        _ => write_view::<3>(path, &[], table),
    }
}
