//! One part of a particle CSV, for processes that read one file by byte ranges (a distributed
//! run, docs/mpi.md): the body after the header is cut into `parts` nearly equal byte ranges,
//! each moved forward to the start of a line, so every line belongs to exactly one part.
//! A part is parsed with the file's header and the number of lines before it, so its rows,
//! volumes and error messages (file, line, column) are those of the serial reader.

use super::{VolumeSource, csv};
use crate::error::Error;
use std::fs::File;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::ops::Range;
use std::path::Path;

/// The byte offset just after the header line (blank and `#` lines before it skipped) and the
/// header's line number; the file size when there is no header (the reader then reports the
/// empty file).
pub fn header_end(path: &Path) -> Result<(u64, usize), Error> {
    let mut r = BufReader::new(open(path)?);
    let mut offset = 0u64;
    let mut line = Vec::new();
    let mut number = 0;
    loop {
        line.clear();
        let n = r
            .read_until(b'\n', &mut line)
            .map_err(|e| Error::io(path, e))?;
        if n == 0 {
            return Ok((offset, number));
        }
        number += 1;
        offset += n as u64;
        let t = String::from_utf8_lossy(&line);
        let t = t.trim();
        if !t.is_empty() && !t.starts_with('#') {
            return Ok((offset, number));
        }
    }
}

/// The byte range of part `part` of `parts` (0-based) of the body that starts at `body`.
pub fn part_range(path: &Path, body: u64, part: usize, parts: usize) -> Result<Range<u64>, Error> {
    let size = open(path)?
        .metadata()
        .map_err(|e| Error::io(path, e))?
        .len();
    let start = line_start(path, body, size, part, parts)?;
    let end = line_start(path, body, size, part + 1, parts)?;
    Ok(start..end.max(start))
}

/// The first line start at or after the nominal start of part `part`.
fn line_start(path: &Path, body: u64, size: u64, part: usize, parts: usize) -> Result<u64, Error> {
    if part == 0 || body >= size {
        return Ok(body.min(size));
    }
    if part >= parts {
        return Ok(size);
    }
    let len = size - body;
    let nominal = body + (u128::from(len) * part as u128 / parts as u128) as u64;
    // the line containing byte nominal − 1 ends at the first newline from there
    let mut f = open(path)?;
    f.seek(SeekFrom::Start(nominal - 1))
        .map_err(|e| Error::io(path, e))?;
    let mut r = BufReader::new(f);
    let mut skipped = Vec::new();
    let n = r
        .read_until(b'\n', &mut skipped)
        .map_err(|e| Error::io(path, e))?;
    Ok((nominal - 1 + n as u64).min(size))
}

/// Number of line ends in `range`.
pub fn count_lines(path: &Path, range: Range<u64>) -> Result<usize, Error> {
    let mut f = open(path)?;
    f.seek(SeekFrom::Start(range.start))
        .map_err(|e| Error::io(path, e))?;
    let mut r = f.take(range.end - range.start);
    let mut buf = vec![0u8; 1 << 20];
    let mut count = 0;
    loop {
        let n = r.read(&mut buf).map_err(|e| Error::io(path, e))?;
        if n == 0 {
            return Ok(count);
        }
        count += memchr::memchr_iter(b'\n', &buf[..n]).count();
    }
}

/// Read the rows of `range` (from [`part_range`]) with the file's header (ending at `body`);
/// `lines_before` lines lie between the header and the range. Volumes as
/// [`super::read_particles`]. A part may have no rows.
pub fn read_part<const D: usize>(
    path: &Path,
    source: &VolumeSource,
    body: u64,
    range: Range<u64>,
    lines_before: usize,
) -> Result<csv::ParticleFile<D>, Error> {
    let header = open(path)?.take(body);
    let mut rows = open(path)?;
    rows.seek(SeekFrom::Start(range.start))
        .map_err(|e| Error::io(path, e))?;
    let reader =
        BufReader::with_capacity(1 << 20, header.chain(rows.take(range.end - range.start)));
    let p = csv::read_rows::<D>(reader, path, csv::BLOCK_BYTES, lines_before, true)?;
    super::format::csv_volumes(p, source, path)
}

fn open(path: &Path) -> Result<File, Error> {
    if path.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::other("is a directory, expected a file"),
        ));
    }
    File::open(path).map_err(|e| Error::io(path, e))
}
