//! Writing files atomically (a temporary file renamed into place, flushed to disk as it is
//! written) and reading whole files, with clear errors for directories and missing files.

use super::progress;
use crate::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Write a file atomically: `write` fills a temporary file next to `path`, which is then
/// renamed onto `path`. On error the temporary file is removed and `path` is untouched.
pub fn atomic_write(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<SyncingFile>) -> std::io::Result<()>,
) -> Result<(), Error> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if path.is_dir() {
        return Err(Error::io(path, std::io::Error::other("is a directory")));
    }
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let file = SyncingFile::new(std::fs::File::create(&tmp)?);
        let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// A file being written that has the data written so far flushed to disk in the background
/// (`sync_data` on a second handle every [`SyncingFile::AHEAD`] bytes), so that the final
/// `sync_all` of a large file waits for its last part only.
#[derive(Debug)]
pub struct SyncingFile {
    file: std::fs::File,
    unsynced: u64,
    pending: Option<std::thread::JoinHandle<std::io::Result<()>>>,
}

impl SyncingFile {
    /// Bytes written between two background flushes.
    pub const AHEAD: u64 = 64 << 20;

    fn new(file: std::fs::File) -> Self {
        Self {
            file,
            unsynced: 0,
            pending: None,
        }
    }

    /// Wait for the background flush, if any, and report its error.
    fn join(&mut self) -> std::io::Result<()> {
        match self.pending.take() {
            Some(h) => h
                .join()
                .unwrap_or_else(|_| Err(std::io::Error::other("flush thread panicked"))),
            None => Ok(()),
        }
    }

    /// Wait for the background flush, then flush data and metadata.
    fn sync_all(mut self) -> std::io::Result<()> {
        self.join()?;
        self.file.sync_all()
    }
}

impl Write for SyncingFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.unsynced += n as u64;
        if self.unsynced >= Self::AHEAD && self.pending.as_ref().is_none_or(|h| h.is_finished()) {
            self.join()?;
            let file = self.file.try_clone()?;
            self.pending = Some(std::thread::spawn(move || file.sync_data()));
            self.unsynced = 0;
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl std::io::Seek for SyncingFile {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.file.seek(pos)
    }
}

/// Open `path` for reading behind a byte progress bar, with a clear error for directories and
/// missing files; also returns the file's size in bytes (0 when unknown).
pub fn open_with_progress(path: &Path) -> Result<(progress::Reader<std::fs::File>, u64), Error> {
    if path.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::other("is a directory, expected a file"),
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let size = file.metadata().map(|m| m.len()).unwrap_or(0);
    Ok((
        progress::Reader::new(file, progress::bytes(size, "reading")),
        size,
    ))
}

/// Read a whole file into memory, with a clear error for directories and missing files.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, Error> {
    let (mut reader, size) = open_with_progress(path)?;
    let mut bytes = Vec::with_capacity(size as usize);
    std::io::Read::read_to_end(&mut reader, &mut bytes).map_err(|e| Error::io(path, e))?;
    Ok(bytes)
}
