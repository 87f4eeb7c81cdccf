//! CSV particle files (docs/conventions.md § 6, docs/io.md).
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

/// Bytes of rows parsed per task by [`read_particles_from`].
pub(super) const BLOCK_BYTES: usize = 1 << 18;

/// Read a particle CSV from any reader; `path` is only used in messages.
///
/// The rows are parsed in parallel, in blocks of whole lines; the result, and the error for the
/// first bad line, are those of reading line by line.
pub fn read_particles_from<const D: usize>(
    reader: impl BufRead,
    path: &Path,
) -> Result<ParticleFile<D>, Error> {
    read_particles_in_blocks(reader, path, BLOCK_BYTES)
}

/// [`read_particles_from`] with blocks of about `block_bytes` bytes (for tests of the block
/// boundaries).
#[doc(hidden)]
pub fn read_particles_in_blocks<const D: usize>(
    reader: impl BufRead,
    path: &Path,
    block_bytes: usize,
) -> Result<ParticleFile<D>, Error> {
    read_rows(reader, path, block_bytes, 0, false)
}

/// The reader of [`read_particles_in_blocks`]: `skipped` lines of the file lie between the
/// header and the rows `reader` gives (a part of a file, see [`super::csv_part`]), and
/// `allow_empty` accepts a part without rows.
pub(super) fn read_rows<const D: usize>(
    mut reader: impl BufRead,
    path: &Path,
    block_bytes: usize,
    skipped: usize,
    allow_empty: bool,
) -> Result<ParticleFile<D>, Error> {
    let (header_line, names) = read_header(&mut reader, path)?;
    let columns = Columns::<D>::find(&names, header_line, path)?;
    let schema = Schema {
        names: &names,
        axis_cols: &columns.axis,
        vol_col: columns.volume,
        mass_col: columns.mass,
        dens_col: columns.density,
        extra_cols: &columns.extra,
    };
    let rows = read_body(reader, &schema, path, block_bytes, header_line + skipped)?;
    if rows.positions.is_empty() && !allow_empty {
        return Err(parse_err(
            path,
            header_line,
            "",
            "the file has a header but no particles",
        ));
    }
    let mut table = Table::default();
    for (col, &c) in rows.extra.into_iter().zip(&columns.extra) {
        table.push(names[c].clone(), Column::Text(col));
    }
    let has_vol = columns.volume.is_some() || (columns.mass.is_some() && columns.density.is_some());
    Ok(ParticleFile {
        positions: rows.positions,
        volumes: has_vol.then_some(rows.volumes),
        extra: table,
    })
}

/// The header: its 1-based line (after blank and comment lines) and the column names, none
/// empty or repeated.
fn read_header(reader: &mut impl BufRead, path: &Path) -> Result<(usize, Vec<String>), Error> {
    let mut n = 0;
    let mut text = String::new();
    let (header_line, header) = loop {
        text.clear();
        n += 1;
        match reader.read_line(&mut text) {
            Ok(0) => {
                return Err(parse_err(
                    path,
                    0,
                    "",
                    "the file is empty (expected a header line)",
                ));
            }
            Ok(_) => {
                let t = text.trim();
                if !t.is_empty() && !t.starts_with('#') {
                    break (n, t.to_string());
                }
            }
            Err(e) => return Err(parse_err(path, n, "", e.to_string())),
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
    Ok((header_line, names))
}

/// The columns of a header: the axes, the volume (or mass and density) and the others,
/// carried through as text.
struct Columns<const D: usize> {
    axis: [usize; D],
    volume: Option<usize>,
    mass: Option<usize>,
    density: Option<usize>,
    extra: Vec<usize>,
}

impl<const D: usize> Columns<D> {
    /// Find the columns in `names` (the header at line `header_line`).
    fn find(names: &[String], header_line: usize, path: &Path) -> Result<Self, Error> {
        let find = |n: &str| names.iter().position(|s| s == n);
        let mut axis = [0usize; D];
        for k in 0..D {
            axis[k] = find(AXES[k]).ok_or_else(|| {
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
        let volume = find("volume");
        let mass = find("mass");
        let density = find("density");
        if volume.is_none() && (mass.is_some() != density.is_some()) {
            let missing = if mass.is_none() { "mass" } else { "density" };
            return Err(parse_err(
                path,
                header_line,
                missing,
                "volumes need both mass and density (or a volume column)",
            ));
        }
        let mut numeric: Vec<usize> = axis.to_vec();
        numeric.extend(volume.or(mass));
        if volume.is_none() {
            numeric.extend(density);
        }
        let extra = (0..names.len()).filter(|i| !numeric.contains(i)).collect();
        Ok(Self {
            axis,
            volume,
            mass,
            density,
            extra,
        })
    }
}

/// The rows after the header, read in batches of blocks of whole lines and parsed in parallel;
/// `lines_before` lines of the file precede the first (for the line numbers in errors).
fn read_body<const D: usize>(
    mut reader: impl BufRead,
    schema: &Schema,
    path: &Path,
    block_bytes: usize,
    mut lines_before: usize,
) -> Result<Rows<D>, Error> {
    use rayon::prelude::*;
    let mut all = Rows {
        lines: 0,
        positions: Vec::new(),
        volumes: Vec::new(),
        extra: vec![Vec::new(); schema.extra_cols.len()],
    };
    let batch = 2 * rayon::current_num_threads().max(1);
    let mut blocks: Vec<Vec<u8>> = Vec::new();
    loop {
        let (used, failure) = fill_blocks(&mut reader, &mut blocks, batch, block_bytes);
        let parsed: Vec<Result<Rows<D>, Error>> = blocks[..used]
            .par_iter()
            .map(|block| parse_rows(block, schema, path))
            .collect();
        for rows in parsed {
            let mut rows = rows.map_err(|mut e| {
                if let Error::Parse { line, .. } = &mut e {
                    *line += lines_before;
                }
                e
            })?;
            lines_before += rows.lines;
            all.positions.extend_from_slice(&rows.positions);
            all.volumes.extend_from_slice(&rows.volumes);
            for (e, r) in all.extra.iter_mut().zip(&mut rows.extra) {
                e.append(r);
            }
        }
        if let Some(e) = failure {
            return Err(parse_err(path, lines_before + 1, "", e.to_string()));
        }
        if used < batch {
            return Ok(all);
        }
    }
}

/// Read up to `batch` blocks of whole lines into `blocks` (reusing their buffers): how many
/// were filled, and the read error that stopped it (the lines read in full before it are in
/// the last block).
fn fill_blocks(
    reader: &mut impl BufRead,
    blocks: &mut Vec<Vec<u8>>,
    batch: usize,
    block_bytes: usize,
) -> (usize, Option<std::io::Error>) {
    let mut used = 0;
    while used < batch {
        if blocks.len() == used {
            blocks.push(Vec::with_capacity(block_bytes + 256));
        }
        let block = &mut blocks[used];
        block.clear();
        match read_block(reader, block, block_bytes) {
            Ok(()) if block.is_empty() => break,
            Ok(()) => used += 1,
            Err(e) => {
                let whole = block.iter().rposition(|&c| c == b'\n').map_or(0, |i| i + 1);
                block.truncate(whole);
                return (used + 1, Some(e));
            }
        }
    }
    (used, None)
}

/// Where the columns of a particle CSV are.
struct Schema<'a> {
    names: &'a [String],
    axis_cols: &'a [usize],
    vol_col: Option<usize>,
    mass_col: Option<usize>,
    dens_col: Option<usize>,
    extra_cols: &'a [usize],
}

/// The rows of one block of lines.
struct Rows<const D: usize> {
    /// Lines in the block (counting blank and comment lines).
    lines: usize,
    positions: Vec<[f64; D]>,
    volumes: Vec<f64>,
    extra: Vec<Vec<String>>,
}

/// Append whole lines of about `block_bytes` bytes to `block` (the last line of the input may
/// lack its newline); nothing at the end of the input.
fn read_block(
    reader: &mut impl BufRead,
    block: &mut Vec<u8>,
    block_bytes: usize,
) -> std::io::Result<()> {
    use std::io::Read;
    let got = reader
        .by_ref()
        .take(block_bytes as u64)
        .read_to_end(block)?;
    if got == block_bytes && block.last() != Some(&b'\n') {
        reader.read_until(b'\n', block)?;
    }
    Ok(())
}

/// Parse a block of lines; line numbers in errors count from 1 at the block's first line.
fn parse_rows<const D: usize>(
    block: &[u8],
    schema: &Schema,
    path: &Path,
) -> Result<Rows<D>, Error> {
    let names = schema.names;
    let mut rows = Rows {
        lines: 0,
        positions: Vec::with_capacity(block.len() / 32),
        volumes: Vec::with_capacity(if schema.vol_col.is_some() || schema.mass_col.is_some() {
            block.len() / 32
        } else {
            0
        }),
        extra: vec![Vec::new(); schema.extra_cols.len()],
    };
    let mut fields: Vec<&str> = Vec::with_capacity(names.len());
    let mut rest = block;
    while !rest.is_empty() {
        let (line, next) = match memchr::memchr(b'\n', rest) {
            Some(i) => (&rest[..i], &rest[i + 1..]),
            None => (rest, &rest[rest.len()..]),
        };
        rest = next;
        rows.lines += 1;
        let n = rows.lines;
        let Ok(line) = std::str::from_utf8(line) else {
            return Err(parse_err(path, n, "", UTF8_ERROR));
        };
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        fields.clear();
        fields.extend(t.split(',').map(str::trim));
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
            p[k] = num(schema.axis_cols[k])?;
        }
        rows.positions.push(p);
        if let Some(v) = volume(schema, &num, path, n)? {
            rows.volumes.push(v);
        }
        for (e, &c) in rows.extra.iter_mut().zip(schema.extra_cols) {
            e.push(fields[c].to_string());
        }
    }
    Ok(rows)
}

/// The volume of a row: its `volume` column, or mass / density (`None` without either).
fn volume(
    schema: &Schema,
    num: &impl Fn(usize) -> Result<f64, Error>,
    path: &Path,
    n: usize,
) -> Result<Option<f64>, Error> {
    if let Some(c) = schema.vol_col {
        let v = num(c)?;
        if v <= 0.0 {
            return Err(parse_err(
                path,
                n,
                "volume",
                format!("volume must be positive, got {v}"),
            ));
        }
        Ok(Some(v))
    } else if let (Some(mc), Some(dc)) = (schema.mass_col, schema.dens_col) {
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
        Ok(Some(m / rho))
    } else {
        Ok(None)
    }
}

/// The message of `BufRead::lines` for a line that is not UTF-8.
const UTF8_ERROR: &str = "stream did not contain valid UTF-8";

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
