//! The pieces of a VTK XML document that reading and decoding share: its start tags, its
//! file-wide settings, where its appended data are, and the parse error.

use crate::error::Error;
use std::cell::RefCell;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

/// A parse error of the file `path` (no line: XML offsets are not lines).
pub(super) fn err(path: &Path, message: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line: 0,
        column: String::new(),
        message: message.into(),
    }
}

/// Raw appended data read from the file on demand.
pub(super) struct RawFile {
    pub(super) file: RefCell<File>,
    /// File offset of the first byte after `_`.
    pub(super) start: u64,
    /// File length.
    pub(super) len: u64,
    pub(super) bar: super::super::progress::Bar,
}

impl RawFile {
    /// The block at `offset`: header, then that many bytes. `None` when it runs past the end.
    pub(super) fn block(&self, offset: u64, hsize: usize, big_endian: bool) -> Option<Vec<u8>> {
        let pos = self.start.checked_add(offset)?;
        if pos.checked_add(hsize as u64)? > self.len {
            return None;
        }
        let mut f = self.file.borrow_mut();
        f.seek(SeekFrom::Start(pos)).ok()?;
        let mut header = [0u8; 8];
        f.read_exact(&mut header[..hsize]).ok()?;
        let count = read_uint(&header[..hsize], big_endian);
        if pos + hsize as u64 + count > self.len {
            return None;
        }
        let mut data = vec![0u8; usize::try_from(count).ok()?];
        f.read_exact(&mut data).ok()?;
        self.bar.inc(count);
        Some(data)
    }
}

/// Where the appended data of a file are.
#[derive(Clone, Copy)]
pub(super) enum Appended<'a> {
    None,
    Memory(&'a [u8], bool),
    File(&'a RawFile),
}

/// A start tag with its attributes; `body` is the text up to the next tag.
pub(super) struct Tag<'a> {
    pub(super) name: &'a str,
    pub(super) attrs: Vec<(&'a str, &'a str)>,
    pub(super) closing: bool,
    pub(super) body: &'a [u8],
}

impl Tag<'_> {
    pub(super) fn attr(&self, key: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
    }
}

/// File-wide settings of the `<VTKFile>` element.
pub(super) struct Format {
    pub(super) big_endian: bool,
    pub(super) header_u64: bool,
}

pub(super) fn read_uint(b: &[u8], big_endian: bool) -> u64 {
    let mut v = 0u64;
    for k in 0..b.len() {
        let byte = if big_endian { b[k] } else { b[b.len() - 1 - k] };
        v = (v << 8) | u64::from(byte);
    }
    v
}
