//! Parallel VTK XML unstructured grids (`.pvtu`): an index naming the piece files (`.vtu`) and
//! the arrays every piece has. Read as the pieces' points in order; written by a distributed
//! run, one piece per rank (docs/mpi.md). ParaView opens the index as one data set.

use super::{Table, TableView, atomic_write};
use crate::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

/// True for a `.pvtu` path (case-insensitive).
pub fn is_pvtu(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("pvtu"))
}

/// The piece files of an index, in order, relative to the index's folder.
pub fn pieces(path: &Path) -> Result<Vec<PathBuf>, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut out = Vec::new();
    let mut rest = text.as_str();
    while let Some(i) = rest.find("<Piece") {
        rest = &rest[i + 6..];
        let end = rest.find('>').unwrap_or(rest.len());
        let tag = &rest[..end];
        let Some(j) = tag.find("Source=\"") else {
            continue;
        };
        let source = &tag[j + 8..];
        let Some(k) = source.find('"') else {
            continue;
        };
        out.push(dir.join(&source[..k]));
    }
    if out.is_empty() {
        return Err(Error::Parse {
            path: path.to_path_buf(),
            line: 0,
            column: String::new(),
            message: "no <Piece Source=\"…\"/> in the .pvtu index".into(),
        });
    }
    Ok(out)
}

/// The file name of piece `k` of the index `path`: `<stem>_<k>.vtu` beside it.
pub fn piece_path(path: &Path, k: usize) -> PathBuf {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("piece");
    path.with_file_name(format!("{stem}_{k}.vtu"))
}

/// Write the index of `pieces` pieces whose point data are the numeric columns of `table`
/// (the columns of one piece; types as the `.vtu` writer gives them), atomically.
pub fn write_index(path: &Path, table: &TableView, pieces: usize) -> Result<(), Error> {
    atomic_write(path, |w| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
        )?;
        writeln!(w, "  <PUnstructuredGrid GhostLevel=\"0\">")?;
        writeln!(w, "    <PPoints>")?;
        writeln!(
            w,
            "      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>"
        )?;
        writeln!(w, "    </PPoints>")?;
        writeln!(w, "    <PCells>")?;
        for (name, ty) in [
            ("connectivity", "Int64"),
            ("offsets", "Int64"),
            ("types", "UInt8"),
        ] {
            writeln!(w, "      <PDataArray type=\"{ty}\" Name=\"{name}\"/>")?;
        }
        writeln!(w, "    </PCells>")?;
        writeln!(w, "    <PPointData>")?;
        for (name, c) in table.names.iter().zip(&table.columns) {
            if !c.is_numeric() {
                continue;
            }
            let ty = if c.is_integer() { "UInt32" } else { "Float64" };
            writeln!(
                w,
                "      <PDataArray type=\"{ty}\" Name=\"{}\" NumberOfComponents=\"1\"/>",
                escape(name)
            )?;
        }
        writeln!(w, "    </PPointData>")?;
        for k in 0..pieces {
            let piece = piece_path(path, k);
            let name = piece.file_name().and_then(|s| s.to_str()).unwrap_or("");
            writeln!(w, "    <Piece Source=\"{}\"/>", escape(name))?;
        }
        writeln!(w, "  </PUnstructuredGrid>")?;
        writeln!(w, "</VTKFile>")
    })
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Append the rows of `more` to `t` (same columns; a table without columns takes `more`'s).
pub fn append_rows(t: &mut Table, more: Table) -> Result<(), Error> {
    if t.columns.is_empty() {
        *t = more;
        return Ok(());
    }
    if t.names != more.names {
        return Err(Error::InvalidInput(format!(
            "the parts have different arrays: {} and {}",
            t.names.join(", "),
            more.names.join(", ")
        )));
    }
    for (a, b) in t.columns.iter_mut().zip(more.columns) {
        match (a, b) {
            (super::Column::F64(a), super::Column::F64(mut b)) => a.append(&mut b),
            (super::Column::U32(a), super::Column::U32(mut b)) => a.append(&mut b),
            (super::Column::Text(a), super::Column::Text(mut b)) => a.append(&mut b),
            _ => {
                return Err(Error::InvalidInput(
                    "the parts have an array of different types".into(),
                ));
            }
        }
    }
    Ok(())
}

/// The particles of every piece of the index `path`, in order.
pub fn read_particles<const D: usize>(
    path: &Path,
    source: &super::VolumeSource,
) -> Result<super::csv::ParticleFile<D>, Error> {
    read_pieces(&pieces(path)?, source)
}

/// The particles of `pieces` (particle files), concatenated; no piece gives no particles.
pub fn read_pieces<const D: usize>(
    pieces: &[PathBuf],
    source: &super::VolumeSource,
) -> Result<super::csv::ParticleFile<D>, Error> {
    let mut all = super::csv::ParticleFile {
        positions: Vec::new(),
        volumes: Some(Vec::new()),
        extra: Table::default(),
    };
    for (k, piece) in pieces.iter().enumerate() {
        let f = super::read_particles::<D>(piece, source)?;
        all.positions.extend(f.positions);
        all.volumes = match (all.volumes, f.volumes) {
            (Some(mut a), Some(b)) => {
                a.extend(b);
                Some(a)
            }
            _ => None,
        };
        if k == 0 {
            all.extra = f.extra;
        } else {
            append_rows(&mut all.extra, f.extra)?;
        }
    }
    Ok(all)
}
