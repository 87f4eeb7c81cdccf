//! Reading legacy VTK (`.vtk`) files: `DATASET POLYDATA` or `UNSTRUCTURED_GRID`, `ASCII` or
//! `BINARY` (big-endian, as the format prescribes), file versions 2–5 (including the 5.1
//! `OFFSETS`/`CONNECTIVITY` cell layout).
//!
//! Taken: `POINTS`, and from `POINT_DATA` the arrays of `SCALARS` (any number of components),
//! `VECTORS`, `NORMALS`, `TENSORS`, `TEXTURE_COORDINATES` and `FIELD` blocks. Cells, cell data,
//! lookup tables and metadata are skipped: every point is a particle.

use super::points::{Array, PointSet};
use super::vtk_xml::decode::convert;
use crate::error::Error;
use std::path::Path;

/// Read the points and point data of a legacy `.vtk` file.
pub fn read(path: &Path) -> Result<PointSet, Error> {
    let bytes = super::read_bytes(path)?;
    parse(&bytes, path)
}

/// A cursor over the file with the position's line number for messages.
struct Cursor<'a> {
    b: &'a [u8],
    pos: usize,
    binary: bool,
    path: &'a Path,
}

impl<'a> Cursor<'a> {
    fn line_no(&self) -> usize {
        1 + self.b[..self.pos.min(self.b.len())]
            .iter()
            .filter(|&&c| c == b'\n')
            .count()
    }

    fn err(&self, message: impl Into<String>) -> Error {
        Error::Parse {
            path: self.path.to_path_buf(),
            line: self.line_no(),
            column: String::new(),
            message: message.into(),
        }
    }

    /// The rest of the current line (without the newline).
    fn line(&mut self) -> Result<&'a str, Error> {
        if self.pos >= self.b.len() {
            return Err(self.err("unexpected end of file"));
        }
        let rest = &self.b[self.pos..];
        let len = rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
        self.pos += (len + 1).min(rest.len());
        let s = std::str::from_utf8(&rest[..len]).map_err(|_| self.err("line is not text"))?;
        Ok(s.trim_end_matches('\r'))
    }

    /// Next whitespace-separated token, `None` at the end of the file.
    fn token(&mut self) -> Option<&'a str> {
        while self.pos < self.b.len() && self.b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        let start = self.pos;
        while self.pos < self.b.len() && !self.b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        std::str::from_utf8(&self.b[start..self.pos])
            .ok()
            .filter(|s| !s.is_empty())
    }

    fn need(&mut self, what: &str) -> Result<&'a str, Error> {
        self.token()
            .ok_or_else(|| self.err(format!("unexpected end of file, expected {what}")))
    }

    fn count(&mut self, what: &str) -> Result<usize, Error> {
        let t = self.need(what)?;
        t.parse()
            .map_err(|_| self.err(format!("expected {what}, found `{t}`")))
    }

    /// `n` values of legacy type `ty`, as f64.
    fn values(&mut self, n: usize, ty: &str) -> Result<Vec<f64>, Error> {
        let (xml_ty, size) =
            xml_type(ty).ok_or_else(|| self.err(format!("unsupported data type `{ty}`")))?;
        if self.binary {
            let bytes = n
                .checked_mul(size)
                .filter(|&len| len <= self.b.len() - self.pos.min(self.b.len()))
                .ok_or_else(|| self.err(format!("truncated binary data ({n} values of {ty})")))?;
            let raw = &self.b[self.pos..self.pos + bytes];
            self.pos += bytes;
            return Ok(convert(raw, xml_ty, true));
        }
        if n > self.b.len() - self.pos.min(self.b.len()) {
            return Err(self.err(format!("truncated data ({n} values of {ty} announced)")));
        }
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            let t = self.need("a number")?;
            let v: f64 = t
                .parse()
                .map_err(|_| self.err(format!("`{t}` is not a number")))?;
            out.push(v);
        }
        Ok(out)
    }

    /// Binary files: the data start after the header line's newline.
    fn end_header(&mut self) -> Result<(), Error> {
        if self.binary {
            self.skip_line()
        } else {
            Ok(())
        }
    }

    /// Skip the rest of the current line.
    fn skip_line(&mut self) -> Result<(), Error> {
        self.line().map(|_| ())
    }
}

/// VTK XML element type and size of a legacy type name.
fn xml_type(ty: &str) -> Option<(&'static str, usize)> {
    Some(match ty.to_ascii_lowercase().as_str() {
        "unsigned_char" => ("UInt8", 1),
        "char" => ("Int8", 1),
        "unsigned_short" => ("UInt16", 2),
        "short" => ("Int16", 2),
        "unsigned_int" => ("UInt32", 4),
        "int" => ("Int32", 4),
        "unsigned_long" | "vtktypeuint64" => ("UInt64", 8),
        "long" | "vtktypeint64" | "vtkidtype" => ("Int64", 8),
        "float" => ("Float32", 4),
        "double" => ("Float64", 8),
        _ => return None,
    })
}

/// Parse a legacy VTK document held in memory; `path` is only used in messages.
pub fn parse(bytes: &[u8], path: &Path) -> Result<PointSet, Error> {
    let mut c = Cursor {
        b: bytes,
        pos: 0,
        binary: false,
        path,
    };
    let magic = c.line()?;
    if !magic
        .to_ascii_lowercase()
        .starts_with("# vtk datafile version")
    {
        return Err(
            c.err("not a legacy VTK file (the first line must be `# vtk DataFile Version …`)")
        );
    }
    let new_cells = magic
        .rsplit(' ')
        .next()
        .and_then(|v| v.split('.').next())
        .and_then(|v| v.parse::<u32>().ok())
        .is_some_and(|major| major >= 5);
    c.skip_line()?; // title
    c.binary = match c.need("ASCII or BINARY")?.to_ascii_uppercase().as_str() {
        "ASCII" => false,
        "BINARY" => true,
        other => return Err(c.err(format!("expected ASCII or BINARY, found `{other}`"))),
    };
    if !c.need("DATASET")?.eq_ignore_ascii_case("DATASET") {
        return Err(c.err("expected `DATASET`"));
    }
    let kind = c.need("a dataset type")?.to_ascii_uppercase();
    if kind != "POLYDATA" && kind != "UNSTRUCTURED_GRID" {
        return Err(c.err(format!(
            "DATASET {kind} is not supported (expected POLYDATA or UNSTRUCTURED_GRID)"
        )));
    }
    read_sections(&mut c, new_cells)
}

/// Sections until the end of the file.
fn read_sections(c: &mut Cursor, new_cells: bool) -> Result<PointSet, Error> {
    let mut set = PointSet::default();
    let mut n_points = None;
    let mut in_point_data = false;
    let mut data_n = 0;
    while let Some(key) = c.token() {
        match key.to_ascii_uppercase().as_str() {
            "POINTS" => {
                let n = c.count("the number of points")?;
                let ty = c.need("a data type")?;
                c.end_header()?;
                let v = c.values(
                    n.checked_mul(3).ok_or_else(|| c.err("too many points"))?,
                    ty,
                )?;
                set.points = v.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
                n_points = Some(n);
            }
            "VERTICES" | "LINES" | "POLYGONS" | "TRIANGLE_STRIPS" | "CELLS" => {
                skip_cells(c, new_cells)?;
            }
            "CELL_TYPES" => {
                let n = c.count("the number of cells")?;
                c.end_header()?;
                c.values(n, "int")?;
            }
            "POINT_DATA" | "CELL_DATA" => {
                in_point_data = key.eq_ignore_ascii_case("POINT_DATA");
                data_n = c.count("the number of tuples")?;
                if in_point_data && n_points.is_some_and(|n| n != data_n) {
                    return Err(c.err(format!(
                        "POINT_DATA {data_n} but the file has {} points",
                        n_points.unwrap_or(0)
                    )));
                }
            }
            "FIELD" => {
                c.need("a field name")?;
                let arrays = c.count("the number of arrays")?;
                for _ in 0..arrays {
                    let name = c.need("an array name")?.to_string();
                    let components = c.count("the number of components")?;
                    let tuples = c.count("the number of tuples")?;
                    let ty = c.need("a data type")?.to_string();
                    c.end_header()?;
                    let n = components
                        .checked_mul(tuples)
                        .ok_or_else(|| c.err("array too large"))?;
                    let values = c.values(n, &ty)?;
                    skip_metadata(c)?;
                    if in_point_data {
                        set.arrays.push(Array {
                            name,
                            components,
                            values,
                        });
                    }
                }
            }
            "METADATA" => skip_metadata_block(c)?,
            "LOOKUP_TABLE" => {
                c.need("a table name")?;
                let size = c.count("the table size")?;
                let n = size
                    .checked_mul(4)
                    .ok_or_else(|| c.err("table too large"))?;
                c.end_header()?;
                c.values(n, if c.binary { "unsigned_char" } else { "float" })?;
            }
            kw @ ("SCALARS"
            | "VECTORS"
            | "NORMALS"
            | "TENSORS"
            | "TEXTURE_COORDINATES"
            | "COLOR_SCALARS") => {
                let array = attribute(c, kw, data_n)?;
                if in_point_data {
                    set.arrays.push(array);
                }
            }
            other => return Err(c.err(format!("unknown section `{other}`"))),
        }
    }
    if n_points.is_none() {
        return Err(c.err("the file has no POINTS section"));
    }
    Ok(set)
}

/// One attribute array (`SCALARS name type [ncomp]` + `LOOKUP_TABLE`, `VECTORS name type`, …).
fn attribute(c: &mut Cursor, kw: &str, n: usize) -> Result<Array, Error> {
    let name = c.need("an array name")?.to_string();
    let header = c.line()?;
    let mut words = header.split_ascii_whitespace();
    let (components, ty) = match kw {
        "COLOR_SCALARS" => {
            let k = words
                .next()
                .and_then(|w| w.parse().ok())
                .ok_or_else(|| c.err("COLOR_SCALARS needs a component count"))?;
            (k, if c.binary { "unsigned_char" } else { "float" })
        }
        "TEXTURE_COORDINATES" => {
            let k = words
                .next()
                .and_then(|w| w.parse().ok())
                .ok_or_else(|| c.err("TEXTURE_COORDINATES needs a dimension"))?;
            (k, words.next().ok_or_else(|| c.err("missing data type"))?)
        }
        _ => {
            let ty = words
                .next()
                .ok_or_else(|| c.err(format!("{kw} `{name}` needs a data type")))?;
            let k = match kw {
                "SCALARS" => words
                    .next()
                    .map_or(Some(1), |w| w.parse().ok())
                    .ok_or_else(|| c.err("invalid component count"))?,
                "TENSORS" => 9,
                _ => 3,
            };
            (k, ty)
        }
    };
    if components == 0 {
        return Err(c.err(format!("array `{name}` has 0 components")));
    }
    if kw == "SCALARS" {
        // optional `LOOKUP_TABLE name` line before the data
        let save = c.pos;
        match c.token() {
            Some(t) if t.eq_ignore_ascii_case("LOOKUP_TABLE") => c.skip_line()?,
            _ => c.pos = save,
        }
    }
    let total = n
        .checked_mul(components)
        .ok_or_else(|| c.err("array too large"))?;
    let values = c.values(total, ty)?;
    Ok(Array {
        name,
        components,
        values,
    })
}

/// Skip a cell block: `KEY n size` + size ints, or (version ≥ 5) `KEY n_offsets n_conn` +
/// `OFFSETS type` + data + `CONNECTIVITY type` + data.
fn skip_cells(c: &mut Cursor, new_cells: bool) -> Result<(), Error> {
    let a = c.count("a cell count")?;
    let b = c.count("a cell array size")?;
    if !new_cells {
        c.end_header()?;
        c.values(b, "int")?;
        return Ok(());
    }
    for (label, n) in [("OFFSETS", a), ("CONNECTIVITY", b)] {
        let key = c.need(label)?;
        if !key.eq_ignore_ascii_case(label) {
            return Err(c.err(format!("expected {label}, found `{key}`")));
        }
        let ty = c.need("a data type")?.to_string();
        c.end_header()?;
        c.values(n, &ty)?;
    }
    Ok(())
}

/// An optional `METADATA` block after a FIELD array.
fn skip_metadata(c: &mut Cursor) -> Result<(), Error> {
    let save = c.pos;
    match c.token() {
        Some(t) if t.eq_ignore_ascii_case("METADATA") => skip_metadata_block(c),
        _ => {
            c.pos = save;
            Ok(())
        }
    }
}

/// Lines up to and including the next empty line.
fn skip_metadata_block(c: &mut Cursor) -> Result<(), Error> {
    c.skip_line()?;
    while c.pos < c.b.len() {
        if c.line()?.trim().is_empty() {
            break;
        }
    }
    Ok(())
}
