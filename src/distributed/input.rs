//! Reading the particles in parallel: every rank reads its own part of the main input and
//! keeps it as its "home" rows (the rows it writes back out).
//!
//! * CSV: one file cut into byte ranges at line starts ([`crate::io::csv_part`]);
//! * `.pvtu`: the pieces, split into contiguous groups, one group per rank;
//! * any other format (`.vtu`, `.vtp`, `.vtk`): every rank reads the file and keeps its share
//!   of rows (no saving of memory while reading; docs/mpi.md).
//!
//! Boundary files are read by every rank, which keeps its share of their particles.

use super::comm::Comm;
use crate::error::Error;
use crate::io::{self, Format, Table, VolumeSource, csv_part, pvtu};
use std::path::Path;

/// The rows a rank read: positions (length), volumes (length^D), carried-through columns.
#[derive(Clone, Debug, Default)]
pub struct Rows<const D: usize> {
    /// Positions.
    pub positions: Vec<[f64; D]>,
    /// Volumes.
    pub volumes: Vec<f64>,
    /// The file's other columns.
    pub extra: Table,
}

/// This rank's share of the rows of the main input (collective).
pub fn read_main<const D: usize>(
    comm: &Comm,
    path: &Path,
    source: &VolumeSource,
    volume: Option<f64>,
) -> Result<Rows<D>, Error> {
    let file = match Format::of(path) {
        Some(Format::Csv) => read_csv_part(comm, path, source)?,
        _ if pvtu::is_pvtu(path) => {
            let pieces = comm.agree(pvtu::pieces(path))?;
            let (p, r) = (comm.size(), comm.rank());
            let mine = &pieces[pieces.len() * r / p..pieces.len() * (r + 1) / p];
            comm.agree(pvtu::read_pieces::<D>(mine, source))?
        }
        _ => {
            let mut f = comm.agree(io::read_particles::<D>(path, source))?;
            let n = f.positions.len();
            let (p, r) = (comm.size(), comm.rank());
            let (a, b) = (n * r / p, n * (r + 1) / p);
            let keep: Vec<bool> = (0..n).map(|i| (a..b).contains(&i)).collect();
            io::retain_rows(&mut f.positions, &keep);
            if let Some(v) = &mut f.volumes {
                io::retain_rows(v, &keep);
            }
            f.extra = f.extra.select_rows(&keep);
            f
        }
    };
    let n = file.positions.len();
    let volumes = comm.agree(volumes_of(path, file.volumes, n, volume))?;
    Ok(Rows {
        positions: file.positions,
        volumes,
        extra: file.extra,
    })
}

/// This rank's byte range of a CSV, parsed with the header and the line count before it.
fn read_csv_part<const D: usize>(
    comm: &Comm,
    path: &Path,
    source: &VolumeSource,
) -> Result<io::csv::ParticleFile<D>, Error> {
    let (body, header_line) = comm.agree(csv_part::header_end(path))?;
    let range = comm.agree(csv_part::part_range(path, body, comm.rank(), comm.size()))?;
    let lines = comm.agree(csv_part::count_lines(path, range.clone()))?;
    let before = comm.exclusive_sum(lines as u64) as usize;
    let part = comm.agree(csv_part::read_part::<D>(path, source, body, range, before))?;
    let total = comm.sum_u64(&[part.positions.len() as u64])[0];
    if total == 0 {
        return Err(Error::Parse {
            path: path.to_path_buf(),
            line: header_line,
            column: String::new(),
            message: "the file has a header but no particles".into(),
        });
    }
    Ok(part)
}

/// The volumes of a file: its own, or `volume` for every particle (the CLI's messages).
fn volumes_of(
    path: &Path,
    own: Option<Vec<f64>>,
    n: usize,
    volume: Option<f64>,
) -> Result<Vec<f64>, Error> {
    match (own, volume) {
        (Some(v), _) => Ok(v),
        (None, Some(v)) if v.is_finite() && v > 0.0 => Ok(vec![v; n]),
        (None, Some(v)) => Err(Error::InvalidInput(format!(
            "--volume must be positive, got {v}"
        ))),
        (None, None) => Err(Error::InvalidInput(format!(
            "{}: no volume (or mass and density) data; pass --volume V or name the arrays with \
             --volume-from / --mass-from and --density-from",
            path.display()
        ))),
    }
}

/// This rank's share of the particles of the boundary files (every rank reads them all):
/// positions and volumes, and the index of the first among the boundary particles.
pub fn read_boundary<const D: usize>(
    comm: &Comm,
    paths: &[std::path::PathBuf],
    source: &VolumeSource,
    volume: Option<f64>,
) -> Result<(Rows<D>, u64), Error> {
    let mut pos = Vec::new();
    let mut vol = Vec::new();
    for path in paths {
        let f = comm.agree(io::read_particles::<D>(path, source))?;
        let n = f.positions.len();
        vol.extend(comm.agree(volumes_of(path, f.volumes, n, volume))?);
        pos.extend(f.positions);
    }
    let n = pos.len();
    let (p, r) = (comm.size(), comm.rank());
    let (a, b) = (n * r / p, n * (r + 1) / p);
    let rows = Rows {
        positions: pos[a..b].to_vec(),
        volumes: vol[a..b].to_vec(),
        extra: Table::default(),
    };
    Ok((rows, a as u64))
}

/// Move the rows whose array `name` has one of `values` (`--boundary-where`) out of `rows`:
/// (the other rows, with their carried-through columns; the boundary rows, positions and
/// volumes). The messages are the serial run's.
pub fn split_where<const D: usize>(
    rows: Rows<D>,
    spec: Option<&(String, Vec<String>)>,
    path: &Path,
) -> Result<(Rows<D>, Rows<D>), Error> {
    let Some((name, values)) = spec else {
        return Ok((rows, Rows::default()));
    };
    let column = rows.extra.get(name).ok_or_else(|| {
        Error::InvalidInput(format!(
            "{}: --boundary-where names the array `{name}`, which the file does not have \
             (its other arrays: {})",
            path.display(),
            if rows.extra.names.is_empty() {
                "none".to_string()
            } else {
                rows.extra.names.join(", ")
            }
        ))
    })?;
    let n = rows.positions.len();
    let is_boundary: Vec<bool> = (0..n).map(|i| column.matches(i, values)).collect();
    let keep: Vec<bool> = is_boundary.iter().map(|b| !b).collect();
    let mut wall = Rows::default();
    for (i, &b) in is_boundary.iter().enumerate() {
        if b {
            wall.positions.push(rows.positions[i]);
            wall.volumes.push(rows.volumes[i]);
        }
    }
    let (mut positions, mut volumes) = (rows.positions, rows.volumes);
    io::retain_rows(&mut positions, &keep);
    io::retain_rows(&mut volumes, &keep);
    let main = Rows {
        positions,
        volumes,
        extra: rows.extra.select_rows(&keep),
    };
    Ok((main, wall))
}
