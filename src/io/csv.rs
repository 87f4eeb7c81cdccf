//! CSV particle files (DESIGN.md §3).
//!
//! Input: a header line, then one row per particle; columns `x,y` (2D) or `x,y,z` (3D),
//! optionally `volume`, or `mass` and `density`; any other column is carried through as text.
//! Lines that are empty or start with `#` are skipped. Every problem is reported with file, line
//! and column.

use super::{Column, Table, atomic_write};
use crate::error::Error;
use std::io::{BufRead, Write};
use std::path::Path;

/// Particles read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleFile<const D: usize> {
    /// Positions (length).
    pub positions: Vec<[f64; D]>,
    /// Volumes V = m/ρ (length^D) from `volume` or `mass`/`density`, `None` when the file has
    /// neither.
    pub volumes: Option<Vec<f64>>,
    /// Columns that are not positions or volumes, as text, in file order.
    pub extra: Table,
}

const AXES: [&str; 3] = ["x", "y", "z"];

fn parse_err(path: &Path, line: usize, column: &str, message: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line,
        column: column.to_string(),
        message: message.into(),
    }
}

/// Read a particle CSV with positions in `D` dimensions.
pub fn read_particles<const D: usize>(path: &Path) -> Result<ParticleFile<D>, Error> {
    if path.is_dir() {
        return Err(parse_err(
            path,
            0,
            "",
            "is a directory, expected a CSV file",
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    read_particles_from(std::io::BufReader::with_capacity(1 << 20, file), path)
}

/// Read a particle CSV from any reader; `path` is only used in messages.
pub fn read_particles_from<const D: usize>(
    reader: impl BufRead,
    path: &Path,
) -> Result<ParticleFile<D>, Error> {
    let mut lines = reader.lines().enumerate().map(|(i, l)| (i + 1, l));
    let (header_line, header) = loop {
        match lines.next() {
            None => {
                return Err(parse_err(
                    path,
                    0,
                    "",
                    "the file is empty (expected a header line)",
                ));
            }
            Some((n, l)) => {
                let l = l.map_err(|e| parse_err(path, n, "", e.to_string()))?;
                let t = l.trim();
                if !t.is_empty() && !t.starts_with('#') {
                    break (n, t.to_string());
                }
            }
        }
    };
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
    for (i, name) in names.iter().enumerate() {
        if name.is_empty() {
            return Err(parse_err(
                path,
                header_line,
                "",
                format!("header field {} is empty", i + 1),
            ));
        }
        if names[..i].contains(name) {
            return Err(parse_err(path, header_line, name, "duplicate column"));
        }
    }
    let find = |n: &str| names.iter().position(|s| s == n);
    let mut axis_cols = [0usize; D];
    for k in 0..D {
        axis_cols[k] = find(AXES[k]).ok_or_else(|| {
            parse_err(
                path,
                header_line,
                AXES[k],
                format!(
                    "missing column (a {D}D file needs columns {})",
                    AXES[..D].join(",")
                ),
            )
        })?;
    }
    if D == 2 && find("z").is_some() {
        return Err(parse_err(
            path,
            header_line,
            "z",
            "the file has a z column but the dimension is 2 (use --dim 3)",
        ));
    }
    let vol_col = find("volume");
    let mass_col = find("mass");
    let dens_col = find("density");
    if vol_col.is_none() && (mass_col.is_some() != dens_col.is_some()) {
        let missing = if mass_col.is_none() {
            "mass"
        } else {
            "density"
        };
        return Err(parse_err(
            path,
            header_line,
            missing,
            "volumes need both mass and density (or a volume column)",
        ));
    }
    let mut numeric: Vec<usize> = axis_cols.to_vec();
    numeric.extend(vol_col.or(mass_col));
    if vol_col.is_none() {
        numeric.extend(dens_col);
    }
    let extra_cols: Vec<usize> = (0..names.len()).filter(|i| !numeric.contains(i)).collect();

    let mut positions = Vec::new();
    let mut volumes = Vec::new();
    let mut extra: Vec<Vec<String>> = vec![Vec::new(); extra_cols.len()];
    for (n, line) in lines {
        let line = line.map_err(|e| parse_err(path, n, "", e.to_string()))?;
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = t.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(parse_err(
                path,
                n,
                "",
                format!("{} fields, the header has {}", fields.len(), names.len()),
            ));
        }
        let num = |c: usize| -> Result<f64, Error> {
            let v: f64 = fields[c].parse().map_err(|_| {
                parse_err(
                    path,
                    n,
                    &names[c],
                    format!("`{}` is not a number", fields[c]),
                )
            })?;
            if !v.is_finite() {
                return Err(parse_err(
                    path,
                    n,
                    &names[c],
                    format!("`{}` is not a finite number", fields[c]),
                ));
            }
            Ok(v)
        };
        let mut p = [0.0; D];
        for k in 0..D {
            p[k] = num(axis_cols[k])?;
        }
        positions.push(p);
        if let Some(c) = vol_col {
            let v = num(c)?;
            if v <= 0.0 {
                return Err(parse_err(
                    path,
                    n,
                    "volume",
                    format!("volume must be positive, got {v}"),
                ));
            }
            volumes.push(v);
        } else if let (Some(mc), Some(dc)) = (mass_col, dens_col) {
            let (m, rho) = (num(mc)?, num(dc)?);
            if m <= 0.0 {
                return Err(parse_err(
                    path,
                    n,
                    "mass",
                    format!("mass must be positive, got {m}"),
                ));
            }
            if rho <= 0.0 {
                return Err(parse_err(
                    path,
                    n,
                    "density",
                    format!("density must be positive, got {rho}"),
                ));
            }
            volumes.push(m / rho);
        }
        for (e, &c) in extra.iter_mut().zip(&extra_cols) {
            e.push(fields[c].to_string());
        }
    }
    if positions.is_empty() {
        return Err(parse_err(
            path,
            header_line,
            "",
            "the file has a header but no particles",
        ));
    }
    let mut table = Table::default();
    for (col, &c) in extra.into_iter().zip(&extra_cols) {
        table.push(names[c].clone(), Column::Text(col));
    }
    let has_vol = vol_col.is_some() || (mass_col.is_some() && dens_col.is_some());
    Ok(ParticleFile {
        positions,
        volumes: has_vol.then_some(volumes),
        extra: table,
    })
}

/// Write a table as CSV (header, one row per particle, floats in shortest round-trip form),
/// atomically.
pub fn write_table(path: &Path, table: &Table) -> Result<(), Error> {
    atomic_write(path, |w| write_table_to(w, table))
}

/// Write a table as CSV to any writer (the same bytes as [`super::view::write_csv_to`], without a
/// progress bar).
pub fn write_table_to(w: &mut (impl Write + Send), table: &Table) -> std::io::Result<()> {
    super::view::write_csv_rows(w, &table.view(), |_| {})
}
