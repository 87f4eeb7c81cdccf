//! Reading VTK XML `.vtu` (UnstructuredGrid) and `.vtp` (PolyData) files: points and point data.
//!
//! Supported: `ascii`, inline `binary` (base64) and `appended` (raw or base64) arrays, little-
//! or big-endian, `UInt32` or `UInt64` headers, all integer and float element types, several
//! pieces (concatenated). Not supported (clear error): compressed files (`compressor=…`).
//! Cells are ignored: every point is a particle. Non-numeric arrays (strings) are skipped.

use super::super::points::{Array, PointSet};
use super::decode::{element_size, values};
use super::document::{Appended, Format, RawFile, Tag, err};
use crate::error::Error;
use std::cell::RefCell;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

/// Read the points and point data of a `.vtu` or `.vtp` file. Files with raw appended data
/// are streamed: only the XML header is held, each array is read from its offset in turn.
pub fn read(path: &Path) -> Result<PointSet, Error> {
    if path.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::other("is a directory, expected a file"),
        ));
    }
    let io_err = |e| Error::io(path, e);
    let mut file = File::open(path).map_err(io_err)?;
    let len = file.metadata().map_err(io_err)?.len();
    let bar = super::super::progress::bytes(len, "reading");
    let mut head = Vec::new();
    let mut chunk = vec![0u8; 1 << 16];
    let mut appended_at = None;
    let split = loop {
        let n = file.read(&mut chunk).map_err(io_err)?;
        if n == 0 {
            break None;
        }
        bar.inc(n as u64);
        let from = head.len().saturating_sub(16);
        head.extend_from_slice(&chunk[..n]);
        if appended_at.is_none() {
            appended_at = find(&head, from, b"<AppendedData");
        }
        if let Some(a) = appended_at
            && let Some(u) = find(&head, a, b"_")
        {
            break Some((a, u));
        }
    };
    let raw = split.filter(|&(a, u)| {
        let tag = String::from_utf8_lossy(&head[a..u]);
        tag.contains("encoding=\"raw\"") || tag.contains("encoding='raw'")
    });
    let Some((_, u)) = raw else {
        file.read_to_end(&mut head).map_err(io_err)?;
        bar.finish_and_clear();
        return parse(&head, path);
    };
    file.seek(SeekFrom::Start(len.saturating_sub(64)))
        .map_err(io_err)?;
    let mut tail = Vec::new();
    file.read_to_end(&mut tail).map_err(io_err)?;
    if !tail.trim_ascii_end().ends_with(b"</VTKFile>") {
        return Err(err(
            path,
            "truncated file (it does not end with </VTKFile>)",
        ));
    }
    head.truncate(u + 1);
    let source = RawFile {
        file: RefCell::new(file),
        start: (u + 1) as u64,
        len,
        bar,
    };
    let set = parse_with(&head, Some(&source), path);
    source.bar.finish_and_clear();
    set
}

/// Split the XML part (everything before the appended data) into tags.
fn tags<'a>(xml: &'a [u8], path: &Path) -> Result<Vec<Tag<'a>>, Error> {
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(lt) = find(xml, i, b"<") {
        let rest = &xml[lt..];
        let end_pat: &[u8] = if rest.starts_with(b"<!--") {
            b"-->"
        } else if rest.starts_with(b"<?") {
            b"?>"
        } else {
            b">"
        };
        let gt = find(xml, lt + 1, end_pat).ok_or_else(|| err(path, "unterminated XML tag"))?;
        if end_pat == b">" {
            let inner = std::str::from_utf8(&xml[lt + 1..gt])
                .map_err(|_| err(path, "an XML tag is not valid UTF-8"))?;
            let body_end = find(xml, gt + 1, b"<").unwrap_or(xml.len());
            let tag = parse_tag(inner, &xml[gt + 1..body_end], path)?;
            let appended = tag.name == "AppendedData" && !tag.closing;
            out.push(tag);
            if appended {
                break;
            }
        }
        i = gt + end_pat.len();
    }
    Ok(out)
}

fn find(hay: &[u8], from: usize, pat: &[u8]) -> Option<usize> {
    hay.get(from..)?
        .windows(pat.len())
        .position(|w| w == pat)
        .map(|p| p + from)
}

fn parse_tag<'a>(inner: &'a str, body: &'a [u8], path: &Path) -> Result<Tag<'a>, Error> {
    let (closing, inner) = match inner.strip_prefix('/') {
        Some(s) => (true, s),
        None => (false, inner),
    };
    let inner = inner.strip_suffix('/').unwrap_or(inner);
    let name_end = inner.find(char::is_whitespace).unwrap_or(inner.len());
    let name = &inner[..name_end];
    let mut attrs = Vec::new();
    let mut rest = inner[name_end..].trim_start();
    while !rest.is_empty() {
        let eq = rest
            .find('=')
            .ok_or_else(|| err(path, format!("malformed attribute in <{name}>")))?;
        let key = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let quote = after
            .chars()
            .next()
            .filter(|c| *c == '"' || *c == '\'')
            .ok_or_else(|| err(path, format!("unquoted attribute `{key}` in <{name}>")))?;
        let close = after[1..]
            .find(quote)
            .ok_or_else(|| err(path, format!("unterminated attribute `{key}` in <{name}>")))?;
        attrs.push((key, &after[1..1 + close]));
        rest = after[close + 2..].trim_start();
    }
    Ok(Tag {
        name,
        attrs,
        closing,
        body,
    })
}

/// Parse a `.vtu`/`.vtp` document held in memory; `path` is only used in messages.
pub fn parse(bytes: &[u8], path: &Path) -> Result<PointSet, Error> {
    if find(bytes, 0, b"<VTKFile").is_none() {
        return Err(err(path, "not a VTK XML file (no <VTKFile> element)"));
    }
    let tail = bytes.trim_ascii_end();
    if !tail.ends_with(b"</VTKFile>") {
        return Err(err(
            path,
            "truncated file (it does not end with </VTKFile>)",
        ));
    }
    parse_with(bytes, None, path)
}

fn parse_with(bytes: &[u8], file: Option<&RawFile>, path: &Path) -> Result<PointSet, Error> {
    let tags = tags(bytes, path)?;
    let root = tags
        .iter()
        .find(|t| t.name == "VTKFile" && !t.closing)
        .ok_or_else(|| err(path, "not a VTK XML file (no <VTKFile> element)"))?;
    match root.attr("type") {
        Some("UnstructuredGrid" | "PolyData") => {}
        other => {
            return Err(err(
                path,
                format!(
                    "VTK XML type `{}` is not supported (expected UnstructuredGrid or PolyData)",
                    other.unwrap_or("")
                ),
            ));
        }
    }
    if root.attr("compressor").is_some_and(|c| !c.is_empty()) {
        return Err(err(
            path,
            "compressed VTK XML files are not supported; save the file uncompressed",
        ));
    }
    let format = Format {
        big_endian: root.attr("byte_order") == Some("BigEndian"),
        header_u64: root.attr("header_type") == Some("UInt64"),
    };
    let appended = match (file, appended_data(bytes, &tags, path)?) {
        (Some(f), _) => Appended::File(f),
        (None, Some((data, base64))) => Appended::Memory(data, base64),
        (None, None) => Appended::None,
    };
    let mut set = PointSet::default();
    let mut section = "";
    let mut piece_points = 0usize;
    let mut piece_start = 0usize;
    for t in &tags {
        match (t.name, t.closing) {
            ("Piece", false) => {
                piece_points = t
                    .attr("NumberOfPoints")
                    .and_then(|s| s.trim().parse().ok())
                    .ok_or_else(|| err(path, "<Piece> without a valid NumberOfPoints"))?;
                piece_start = set.points.len();
            }
            ("Points" | "PointData" | "CellData" | "Cells" | "Verts" | "FieldData", c) => {
                section = if c { "" } else { t.name };
            }
            ("DataArray", false) if section == "Points" => {
                let values = values(t, &format, appended, path)?;
                if values.len() != 3 * piece_points {
                    return Err(err(
                        path,
                        format!(
                            "Points has {} values, expected 3 × {piece_points}",
                            values.len()
                        ),
                    ));
                }
                set.points
                    .extend(values.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
            }
            ("DataArray", false) if section == "PointData" => {
                add_point_array(&mut set, t, &format, appended, piece_start, path)?;
            }
            _ => {}
        }
    }
    Ok(set)
}

fn add_point_array(
    set: &mut PointSet,
    t: &Tag,
    format: &Format,
    appended: Appended,
    piece_start: usize,
    path: &Path,
) -> Result<(), Error> {
    if element_size(t.attr("type").unwrap_or("")).is_none() {
        return Ok(()); // strings and other non-numeric arrays are not particle data
    }
    let name = t.attr("Name").unwrap_or("unnamed").to_string();
    let components: usize = t
        .attr("NumberOfComponents")
        .map_or(Some(1), |s| s.trim().parse().ok())
        .filter(|&c| c > 0)
        .ok_or_else(|| err(path, format!("array `{name}`: invalid NumberOfComponents")))?;
    let values = values(t, format, appended, path)?;
    match set.arrays.iter_mut().find(|a| a.name == name) {
        Some(a) if a.components == components => a.values.extend(values),
        Some(_) => {
            return Err(err(
                path,
                format!("array `{name}` changes size between pieces"),
            ));
        }
        None if piece_start == 0 => set.arrays.push(Array {
            name,
            components,
            values,
        }),
        None => {
            return Err(err(
                path,
                format!("array `{name}` is missing in the first piece"),
            ));
        }
    }
    Ok(())
}

/// The appended block (bytes after `_`) and whether it is base64.
fn appended_data<'a>(
    bytes: &'a [u8],
    tags: &[Tag],
    path: &Path,
) -> Result<Option<(&'a [u8], bool)>, Error> {
    let Some(t) = tags.iter().find(|t| t.name == "AppendedData") else {
        return Ok(None);
    };
    let base64 = match t.attr("encoding") {
        Some("raw") => false,
        Some("base64") => true,
        other => {
            return Err(err(
                path,
                format!("unknown AppendedData encoding `{}`", other.unwrap_or("")),
            ));
        }
    };
    let start = t.body.as_ptr() as usize - bytes.as_ptr() as usize;
    let underscore =
        find(bytes, start, b"_").ok_or_else(|| err(path, "AppendedData without the `_` marker"))?;
    Ok(Some((&bytes[underscore + 1..], base64)))
}
