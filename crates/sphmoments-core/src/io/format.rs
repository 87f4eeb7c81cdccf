//! File formats by extension, and reading particles from / writing tables to any of them.

use super::{
    Column, ColumnView, Table, TableView, VolumeSource, atomic_write, csv, npz, points, pvtu, view,
    vtk_legacy, vtk_xml,
};
use crate::error::Error;
use std::path::Path;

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
        Some(Format::Npz) => npz::read_npz(path)?,
        _ => {
            return Err(super::unknown_input(
                path,
                ".csv, .vtu, .vtp, .vtk, .pvtu or .npz",
            ));
        }
    };
    set.into_particles(path, source)
}

/// CSV with streaming progress; named volume columns are taken from the carried-through text.
fn read_csv<const D: usize>(
    path: &Path,
    source: &VolumeSource,
) -> Result<csv::ParticleFile<D>, Error> {
    let (reader, _) = super::file::open_with_progress(path)?;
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
        Some(Format::Vtu) => {
            vtk_xml::write_vtu_view(path, positions, table, vtk_xml::Encoding::Appended)?
        }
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
