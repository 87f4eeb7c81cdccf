//! Decoding the data of a VTK XML `<DataArray>`: ascii text, inline base64 blocks and appended
//! (raw or base64) data, of every integer and float element type, into f64.

use super::document::{Appended, Format, Tag, err, read_uint};
use crate::error::Error;
use base64::Engine;
use std::borrow::Cow;
use std::path::Path;

pub(super) fn element_size(ty: &str) -> Option<usize> {
    Some(match ty {
        "Int8" | "UInt8" => 1,
        "Int16" | "UInt16" => 2,
        "Int32" | "UInt32" | "Float32" => 4,
        "Int64" | "UInt64" | "Float64" => 8,
        _ => return None,
    })
}

/// The values of one `<DataArray>` as f64.
pub(super) fn values(
    t: &Tag,
    format: &Format,
    appended: Appended,
    path: &Path,
) -> Result<Vec<f64>, Error> {
    let name = t.attr("Name").unwrap_or("Points");
    let ty = t.attr("type").unwrap_or("");
    if element_size(ty).is_none() {
        return Err(err(
            path,
            format!("array `{name}` has unsupported type `{ty}`"),
        ));
    }
    let raw = match t.attr("format") {
        Some("ascii") => return ascii_values(t.body, name, path),
        Some("binary") => decode_block(t.body, true, format, name, path)?.into_owned(),
        Some("appended") => return appended_values(t, format, appended, path),
        other => {
            return Err(err(
                path,
                format!(
                    "array `{name}` has unknown format `{}`",
                    other.unwrap_or("")
                ),
            ));
        }
    };
    Ok(convert(&raw, ty, format.big_endian))
}

fn ascii_values(body: &[u8], name: &str, path: &Path) -> Result<Vec<f64>, Error> {
    let text =
        std::str::from_utf8(body).map_err(|_| err(path, format!("array `{name}` is not text")))?;
    text.split_ascii_whitespace()
        .map(|s| {
            s.parse::<f64>()
                .map_err(|_| err(path, format!("array `{name}`: `{s}` is not a number")))
        })
        .collect()
}

/// A header (byte count) followed by that many bytes, raw or base64. Base64 blocks may encode
/// header and data as one stream (VTK's uncompressed form) or as two (header padded with `=`).
fn decode_block<'a>(
    data: &'a [u8],
    base64: bool,
    format: &Format,
    name: &str,
    path: &Path,
) -> Result<Cow<'a, [u8]>, Error> {
    let hsize = if format.header_u64 { 8 } else { 4 };
    let bad = || {
        err(
            path,
            format!("array `{name}`: truncated or corrupt binary data"),
        )
    };
    if base64 {
        return decode_base64(data, hsize, format.big_endian)
            .ok_or_else(bad)
            .map(Cow::Owned);
    }
    let raw = data;
    if raw.len() < hsize {
        return Err(bad());
    }
    let count = read_uint(&raw[..hsize], format.big_endian);
    let count = usize::try_from(count).map_err(|_| bad())?;
    let body = raw.get(hsize..).ok_or_else(bad)?;
    if count > body.len() {
        return Err(bad());
    }
    Ok(Cow::Borrowed(&body[..count]))
}

fn appended_values(
    t: &Tag,
    format: &Format,
    appended: Appended,
    path: &Path,
) -> Result<Vec<f64>, Error> {
    let name = t.attr("Name").unwrap_or("Points");
    let ty = t.attr("type").unwrap_or("");
    let offset: Option<usize> = t.attr("offset").and_then(|s| s.trim().parse().ok());
    let bad_offset = || err(path, format!("array `{name}` has an invalid offset"));
    match appended {
        Appended::None => Err(err(
            path,
            format!("array `{name}` is appended but the file has no AppendedData"),
        )),
        Appended::Memory(data, base64) => {
            let offset = offset.filter(|&o| o <= data.len()).ok_or_else(bad_offset)?;
            let raw = decode_block(&data[offset..], base64, format, name, path)?;
            Ok(convert(&raw, ty, format.big_endian))
        }
        Appended::File(f) => {
            let hsize = if format.header_u64 { 8 } else { 4 };
            let raw = f
                .block(
                    offset.ok_or_else(bad_offset)? as u64,
                    hsize,
                    format.big_endian,
                )
                .ok_or_else(|| {
                    err(
                        path,
                        format!("array `{name}`: truncated or corrupt binary data"),
                    )
                })?;
            Ok(convert(&raw, ty, format.big_endian))
        }
    }
}

/// Base64 block: header and data as one stream (VTK's uncompressed form), or as two streams
/// (the header's own encoding then ends in `=`). `None` when truncated or corrupt.
fn decode_base64(data: &[u8], hsize: usize, big_endian: bool) -> Option<Vec<u8>> {
    let end = data.iter().position(|&c| c == b'<').unwrap_or(data.len());
    let text: Vec<u8> = data[..end]
        .iter()
        .copied()
        .filter(|c| !c.is_ascii_whitespace())
        .collect();
    let engine = &base64::engine::general_purpose::STANDARD;
    let hchars = hsize.div_ceil(3) * 4;
    let head = engine.decode(text.get(..hchars)?).ok()?;
    let count = usize::try_from(read_uint(head.get(..hsize)?, big_endian)).ok()?;
    let separate = text[hchars - 1] == b'=';
    let (start, chars) = if separate {
        (hchars, count.div_ceil(3).checked_mul(4)?)
    } else {
        (0, count.checked_add(hsize)?.div_ceil(3).checked_mul(4)?)
    };
    let mut out = engine
        .decode(text.get(start..start.checked_add(chars)?)?)
        .ok()?;
    let skip = if separate { 0 } else { hsize };
    if out.len() < skip + count {
        return None;
    }
    out.truncate(skip + count);
    out.drain(..skip);
    Some(out)
}

/// Convert raw elements of VTK type `ty` to f64 (trailing partial elements are dropped; the
/// caller's count check reports them).
pub(crate) fn convert(raw: &[u8], ty: &str, big_endian: bool) -> Vec<f64> {
    let size = element_size(ty).unwrap_or(8);
    raw.chunks_exact(size)
        .map(|c| {
            let mut b = [0u8; 8];
            if big_endian {
                b[..size].copy_from_slice(c);
                b[..size].reverse();
            } else {
                b[..size].copy_from_slice(c);
            }
            let u = u64::from_le_bytes(b);
            match ty {
                "Int8" => (u as u8 as i8) as f64,
                "UInt8" => (u as u8) as f64,
                "Int16" => (u as u16 as i16) as f64,
                "UInt16" => (u as u16) as f64,
                "Int32" => (u as u32 as i32) as f64,
                "UInt32" => (u as u32) as f64,
                "Int64" => (u as i64) as f64,
                "UInt64" => u as f64,
                "Float32" => f32::from_bits(u as u32) as f64,
                _ => f64::from_bits(u),
            }
        })
        .collect()
}
