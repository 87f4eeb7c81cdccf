//! VTK XML UnstructuredGrid (`.vtu`) output and `.pvd` collections for ParaView.
//!
//! A `.vtu` holds the particles as points (always 3 components; z = 0 in 2D) with **one vertex
//! cell per particle** (VTK's readers show no points without cells), and every numeric column as
//! point data: `Float64` for floats, `UInt32` for counts. Text columns are written when every cell
//! parses as a number and are left out otherwise.
//!
//! Binary data are uncompressed, little-endian, with `UInt64` block headers (the byte count of
//! each array), either raw in an `<AppendedData>` block (default; smallest and fastest) or
//! base64-encoded inside each `<DataArray>` (a file that is valid XML text throughout).
//! Reading is in [`mod@super::read`].

use super::super::view::{ColumnView, TableView, component};
use super::super::{Table, atomic_write, progress};
use crate::error::Error;
use base64::Engine;
use std::io::Write;
use std::path::{Path, PathBuf};

/// How binary arrays are stored in a `.vtu`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// Raw bytes in one `<AppendedData encoding="raw">` block at the end of the file.
    #[default]
    Appended,
    /// Base64 text inside each `<DataArray format="binary">`.
    Base64,
}

/// Write particles and every numeric column of `table` as point data to a `.vtu`
/// (appended raw binary), atomically.
pub fn write_vtu<const D: usize>(
    path: &Path,
    positions: &[[f64; D]],
    table: &Table,
) -> Result<(), Error> {
    write_vtu_view(path, positions, &table.view(), Encoding::Appended)
}

/// Write particles and the numeric columns of a borrowed view to a `.vtu`, atomically.
pub fn write_vtu_view<const D: usize>(
    path: &Path,
    positions: &[[f64; D]],
    table: &TableView,
    encoding: Encoding,
) -> Result<(), Error> {
    check_lengths(path, positions.len(), table)?;
    atomic_write(path, |w| write_vtu_to(w, positions, table, encoding))
}

fn check_lengths(path: &Path, n: usize, table: &TableView) -> Result<(), Error> {
    if !table.columns.is_empty() && table.n_rows() != n {
        return Err(Error::InvalidInput(format!(
            "{}: {} positions but {} rows of data",
            path.display(),
            n,
            table.n_rows()
        )));
    }
    Ok(())
}

/// One array to write: name, components, element type and a value source.
struct Array<'a> {
    name: String,
    components: usize,
    integer: bool,
    columns: Vec<ColumnView<'a>>,
}

impl Array<'_> {
    fn bytes(&self, n: usize) -> u64 {
        (n * self.components * if self.integer { 4 } else { 8 }) as u64
    }

    fn type_name(&self) -> &'static str {
        if self.integer { "UInt32" } else { "Float64" }
    }

    /// Write the little-endian values of rows 0..n (components interleaved).
    fn write_values(&self, n: usize, w: &mut impl Write) -> std::io::Result<()> {
        const BLOCK_ROWS: usize = 1 << 13;
        let bar = progress::rows(n as u64, "writing VTU");
        let mut buf = Vec::with_capacity(BLOCK_ROWS * self.components * 8);
        for start in (0..n).step_by(BLOCK_ROWS) {
            let rows = start..(start + BLOCK_ROWS).min(n);
            buf.clear();
            if let [c] = self.columns.as_slice() {
                c.extend_le_bytes(rows, &mut buf);
            } else if !self.integer {
                // components interleaved: each column fills its slots of the block
                let width = 8 * self.columns.len();
                buf.resize(rows.len() * width, 0);
                for (k, c) in self.columns.iter().enumerate() {
                    for (slot, i) in buf.chunks_exact_mut(width).zip(rows.clone()) {
                        slot[8 * k..8 * k + 8].copy_from_slice(&c.f64_at(i).to_le_bytes());
                    }
                }
            } else {
                for i in rows {
                    for c in &self.columns {
                        buf.extend_from_slice(&c.u32_at(i).to_le_bytes());
                    }
                }
            }
            w.write_all(&buf)?;
            bar.set_position(start as u64);
        }
        bar.finish_and_clear();
        Ok(())
    }
}

fn arrays<'a, const D: usize>(positions: &'a [[f64; D]], table: &TableView<'a>) -> Vec<Array<'a>> {
    let zeros = ColumnView::Strided {
        data: &[0.0],
        offset: 0,
        stride: 0,
    };
    let mut points: Vec<ColumnView<'a>> = (0..D).map(|k| component(positions, k)).collect();
    points.resize(3, zeros);
    let mut out = vec![Array {
        name: "Points".into(),
        components: 3,
        integer: false,
        columns: points,
    }];
    for (name, c) in table.names.iter().zip(&table.columns) {
        if c.is_numeric() {
            out.push(Array {
                name: xml_escape(name),
                components: 1,
                integer: c.is_integer(),
                columns: vec![*c],
            });
        }
    }
    out
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Write a `.vtu` document to any writer.
pub fn write_vtu_to<const D: usize>(
    w: &mut impl Write,
    positions: &[[f64; D]],
    table: &TableView,
    encoding: Encoding,
) -> std::io::Result<()> {
    let n = positions.len();
    let arrays = arrays(positions, table);
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    )?;
    writeln!(w, "  <UnstructuredGrid>")?;
    writeln!(
        w,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    )?;
    let mut offset = 0u64;
    let mut data_array =
        |w: &mut dyn Write, a: &Array, ty: &str, bytes: u64| -> std::io::Result<()> {
            let fmt = match encoding {
                Encoding::Appended => format!("format=\"appended\" offset=\"{offset}\""),
                Encoding::Base64 => "format=\"binary\"".to_string(),
            };
            write!(
                w,
                "<DataArray type=\"{ty}\" Name=\"{}\" NumberOfComponents=\"{}\" {fmt}>",
                a.name, a.components
            )?;
            offset += 8 + bytes;
            Ok(())
        };
    let cells = cell_arrays(n);
    write!(w, "      <Points>\n        ")?;
    data_array(w, &arrays[0], "Float64", arrays[0].bytes(n))?;
    inline(w, &arrays[0], n, encoding)?;
    write!(w, "</DataArray>\n      </Points>\n      <Cells>\n")?;
    for (a, ty) in &cells {
        write!(w, "        ")?;
        data_array(w, a, ty, cell_bytes(ty, n))?;
        inline_cells(w, a, ty, n, encoding)?;
        writeln!(w, "</DataArray>")?;
    }
    write!(w, "      </Cells>\n      <PointData>\n")?;
    for a in &arrays[1..] {
        write!(w, "        ")?;
        data_array(w, a, a.type_name(), a.bytes(n))?;
        inline(w, a, n, encoding)?;
        writeln!(w, "</DataArray>")?;
    }
    write!(
        w,
        "      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n"
    )?;
    if encoding == Encoding::Appended {
        write!(w, "  <AppendedData encoding=\"raw\">\n   _")?;
        w.write_all(&arrays[0].bytes(n).to_le_bytes())?;
        arrays[0].write_values(n, w)?;
        for (a, ty) in &cells {
            w.write_all(&cell_bytes(ty, n).to_le_bytes())?;
            write_cells(w, a, ty, n)?;
        }
        for a in &arrays[1..] {
            w.write_all(&a.bytes(n).to_le_bytes())?;
            a.write_values(n, w)?;
        }
        write!(w, "\n  </AppendedData>\n")?;
    }
    writeln!(w, "</VTKFile>")
}

/// The three cell arrays (connectivity, offsets, types) of n vertex cells.
fn cell_arrays(n: usize) -> [(Array<'static>, &'static str); 3] {
    let a = |name: &str| Array {
        name: name.into(),
        components: 1,
        integer: true,
        columns: vec![ColumnView::Index(n)],
    };
    [
        (a("connectivity"), "Int64"),
        (a("offsets"), "Int64"),
        (a("types"), "UInt8"),
    ]
}

fn cell_bytes(ty: &str, n: usize) -> u64 {
    (n * if ty == "UInt8" { 1 } else { 8 }) as u64
}

/// connectivity = 0..n, offsets = 1..=n, types = 1 (VTK_VERTEX).
fn write_cells(w: &mut impl Write, a: &Array, ty: &str, n: usize) -> std::io::Result<()> {
    const BLOCK_ROWS: u64 = 1 << 14;
    let mut buf = Vec::with_capacity(BLOCK_ROWS as usize * 8);
    let shift = u64::from(a.name == "offsets");
    for start in (0..n as u64).step_by(BLOCK_ROWS as usize) {
        let rows = start..(start + BLOCK_ROWS).min(n as u64);
        buf.clear();
        if ty == "UInt8" {
            buf.resize(rows.count(), 1u8);
        } else {
            rows.for_each(|i| buf.extend_from_slice(&(i + shift).to_le_bytes()));
        }
        w.write_all(&buf)?;
    }
    Ok(())
}

/// For base64 encoding: header and values as one base64 stream, as VTK writes uncompressed data.
fn inline(w: &mut impl Write, a: &Array, n: usize, encoding: Encoding) -> std::io::Result<()> {
    if encoding == Encoding::Base64 {
        let mut raw = a.bytes(n).to_le_bytes().to_vec();
        a.write_values(n, &mut raw)?;
        write_base64(w, &raw)?;
    }
    Ok(())
}

fn inline_cells(
    w: &mut impl Write,
    a: &Array,
    ty: &str,
    n: usize,
    encoding: Encoding,
) -> std::io::Result<()> {
    if encoding == Encoding::Base64 {
        let mut raw = cell_bytes(ty, n).to_le_bytes().to_vec();
        write_cells(&mut raw, a, ty, n)?;
        write_base64(w, &raw)?;
    }
    Ok(())
}

fn write_base64(w: &mut impl Write, raw: &[u8]) -> std::io::Result<()> {
    // Encode in chunks of a multiple of 3 bytes so the pieces concatenate to one stream.
    for chunk in raw.chunks(3 << 16) {
        let s = base64::engine::general_purpose::STANDARD.encode(chunk);
        w.write_all(s.as_bytes())?;
    }
    Ok(())
}

/// Write a ParaView `.pvd` collection of `(time, file)` entries, atomically. Files are written
/// relative to the collection's directory where possible, so the series can be moved as a whole.
pub fn write_pvd(path: &Path, entries: &[(f64, PathBuf)]) -> Result<(), Error> {
    let dir = path.parent().unwrap_or(Path::new(""));
    for (t, _) in entries {
        if !t.is_finite() {
            return Err(Error::InvalidInput(format!(
                "{}: time {t} is not a finite number",
                path.display()
            )));
        }
    }
    atomic_write(path, |w| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"
        )?;
        writeln!(w, "  <Collection>")?;
        for (t, file) in entries {
            let rel = file.strip_prefix(dir).unwrap_or(file);
            writeln!(
                w,
                "    <DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{}\"/>",
                xml_escape(&rel.to_string_lossy())
            )?;
        }
        writeln!(w, "  </Collection>\n</VTKFile>")
    })
}
