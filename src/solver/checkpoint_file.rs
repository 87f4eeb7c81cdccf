//! The file both checkpoint formats are stored in (`super::checkpoint`, the uniform runs, and
//! `super::levels_checkpoint`, the runs with resolution levels): an 8-byte magic naming the kind
//! of run (`SPHMCKP3`, `SPHMLVL3`), the format version (a little-endian u32, [`VERSION`]), then
//! the payload in postcard, serde's compact binary format (fields in order without names,
//! counts and integers as varints, f64 as 8 little-endian bytes): the dimension (2 or 3), then
//! the state's serde form.
//!
//! A save streams the (borrowed) state through the atomic writer's buffer, so it holds no
//! copy of it. A load reads the file whole and refuses it, with a [`Fault`] that the message
//! names, when it is not a checkpoint, is one of the other kind of run, has another version
//! (the hand-written layouts of versions 1 and 2 included: their magics end in their version),
//! ends early, goes on after the state, or is inconsistent.
//!
//! The layout is the types' serde derives, some of them shared with `summary.json` and
//! `zones.csv` (`Excluded`, `LevelStats`, `MassBooks`, `ZoneRecord`): postcard is not
//! self-describing, so an attribute that skips a field there changes the checkpoints too. A
//! change of the layout takes a new [`VERSION`] (`tests/solver_checkpoint.rs` loads a file of
//! this one and saves it back to the same bytes).

use crate::error::Error;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::io::Write;
use std::path::Path;

/// The version of the checkpoint layout this build writes and reads.
pub const VERSION: u32 = 3;

/// The kind of run a checkpoint continues.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    /// A uniform run (`super::checkpoint`).
    Uniform,
    /// A run with resolution levels (`super::levels_checkpoint`).
    Levels,
}

impl Kind {
    /// The magic this build writes: the family's 7 bytes, then `3`.
    fn magic(self) -> &'static [u8; 8] {
        match self {
            Kind::Uniform => b"SPHMCKP3",
            Kind::Levels => b"SPHMLVL3",
        }
    }

    /// The kind whose magic `magic`'s first 7 bytes are (of any version).
    fn of(magic: &[u8; 8]) -> Option<Kind> {
        [Kind::Uniform, Kind::Levels]
            .into_iter()
            .find(|k| magic[..7] == k.magic()[..7])
    }

    /// What a loader calls such a file in its messages.
    fn noun(self) -> &'static str {
        match self {
            Kind::Uniform => "checkpoint",
            Kind::Levels => "levels checkpoint",
        }
    }

    /// What such a file is, said when the other kind's loader is given it.
    fn description(self) -> &'static str {
        match self {
            Kind::Uniform => {
                "a checkpoint of a uniform run, without resolution levels; resume it with its own case"
            }
            Kind::Levels => {
                "a checkpoint of a run with resolution levels (`method = \"levels\"`), which the uniform solver cannot continue; resume it with its own case"
            }
        }
    }
}

/// Why a file is not a checkpoint this build can continue.
#[derive(Debug, thiserror::Error)]
pub(super) enum Fault {
    /// No checkpoint magic.
    #[error("magic: not a sphmoments checkpoint")]
    Foreign,
    /// A checkpoint of the other kind of run.
    #[error("{}", .0.description())]
    OtherKind(Kind),
    /// A checkpoint of another format version.
    #[error(
        "format version {found}, written by {} version of sphmoments; this build reads version {VERSION} only{}",
        if *found < VERSION { "an earlier" } else { "a later" },
        if *found < VERSION { ": rerun the case" } else { "" }
    )]
    Version {
        /// The file's version.
        found: u32,
    },
    /// The file ends inside the header or the state.
    #[error("truncated: the file ends early, the checkpoint is incomplete")]
    Truncated,
    /// Bytes after the state.
    #[error("trailing bytes: {0} after the end of the state")]
    Trailing(usize),
    /// The state's dimension is not the loader's.
    #[error("dimension: the file holds a {found}D state, not {expected}D")]
    Dimension {
        /// The file's dimension.
        found: u8,
        /// The loader's.
        expected: usize,
    },
    /// A malformed value (postcard's message).
    #[error("corrupt: {0}")]
    Corrupt(postcard::Error),
    /// The named part disagrees with the rest (array lengths, vector sizes).
    #[error("{0}: inconsistent")]
    Inconsistent(&'static str),
}

impl From<postcard::Error> for Fault {
    fn from(e: postcard::Error) -> Self {
        match e {
            postcard::Error::DeserializeUnexpectedEnd => Fault::Truncated,
            e => Fault::Corrupt(e),
        }
    }
}

impl Fault {
    /// The error of a `kind` loader refusing the file at `path`.
    pub(super) fn at(self, path: &Path, kind: Kind) -> Error {
        Error::Parse {
            path: path.to_path_buf(),
            line: 0,
            column: String::new(),
            message: format!("not a valid {} ({self})", kind.noun()),
        }
    }
}

/// `Ok` where `ok`, else the named part is inconsistent.
pub(super) fn check(ok: bool, part: &'static str) -> Result<(), Fault> {
    if ok {
        Ok(())
    } else {
        Err(Fault::Inconsistent(part))
    }
}

/// Write `state` of dimension `dimension` as a `kind` checkpoint, atomically, to `path`.
pub(super) fn write<T: Serialize>(
    path: &Path,
    kind: Kind,
    dimension: usize,
    state: &T,
) -> Result<(), Error> {
    crate::io::atomic_write(path, |w| {
        w.write_all(kind.magic())?;
        w.write_all(&VERSION.to_le_bytes())?;
        let mut out = KeepingErrors { w, error: None };
        match postcard::to_io(&(dimension as u8, state), &mut out) {
            Ok(_) => Ok(()),
            Err(e) => Err(out.error.take().unwrap_or_else(|| std::io::Error::other(e))),
        }
    })
}

/// A writer that keeps the first I/O error (postcard reports any as a full buffer).
struct KeepingErrors<'w, W: Write> {
    w: &'w mut W,
    error: Option<std::io::Error>,
}

impl<W: Write> KeepingErrors<'_, W> {
    fn keep<T>(&mut self, r: std::io::Result<T>) -> std::io::Result<T> {
        r.map_err(|e| {
            let copy = std::io::Error::new(e.kind(), e.to_string());
            self.error.get_or_insert(e);
            copy
        })
    }
}

impl<W: Write> Write for KeepingErrors<'_, W> {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        let r = self.w.write(b);
        self.keep(r)
    }
    fn write_all(&mut self, b: &[u8]) -> std::io::Result<()> {
        let r = self.w.write_all(b);
        self.keep(r)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        let r = self.w.flush();
        self.keep(r)
    }
}

/// The bytes of the file at `path`.
pub(super) fn bytes(path: &Path) -> Result<Vec<u8>, Error> {
    std::fs::read(path).map_err(|e| Error::io(path, e))
}

/// The kind of checkpoint `bytes` start with (of any version), if any.
pub(super) fn kind_of(bytes: &[u8]) -> Option<Kind> {
    bytes.first_chunk::<8>().and_then(Kind::of)
}

/// The payload of a `kind` checkpoint of this build's version: the bytes after the header.
fn payload(bytes: &[u8], kind: Kind) -> Result<&[u8], Fault> {
    let Some((magic, rest)) = bytes.split_first_chunk::<8>() else {
        let started = [Kind::Uniform, Kind::Levels]
            .iter()
            .any(|k| k.magic().starts_with(bytes));
        return Err(if started {
            Fault::Truncated
        } else {
            Fault::Foreign
        });
    };
    let found = Kind::of(magic).ok_or(Fault::Foreign)?;
    if found != kind {
        return Err(Fault::OtherKind(found));
    }
    match magic[7] {
        b'3' => {}
        d @ b'1'..=b'2' => {
            return Err(Fault::Version {
                found: u32::from(d - b'0'),
            });
        }
        _ => return Err(Fault::Foreign),
    }
    let (version, rest) = rest.split_first_chunk::<4>().ok_or(Fault::Truncated)?;
    match u32::from_le_bytes(*version) {
        VERSION => Ok(rest),
        found => Err(Fault::Version { found }),
    }
}

/// The dimension (2 or 3) of the `kind` checkpoint `bytes`, and what follows it.
fn dimension_and_state(bytes: &[u8], kind: Kind) -> Result<(u8, &[u8]), Fault> {
    let (dimension, rest) = postcard::take_from_bytes::<u8>(payload(bytes, kind)?)?;
    match dimension {
        2 | 3 => Ok((dimension, rest)),
        _ => Err(Fault::Inconsistent("dimension")),
    }
}

/// The dimension of the `kind` checkpoint `bytes` and the first part `H` of its state (e.g.
/// its first field), without reading the rest.
pub(super) fn head<H: DeserializeOwned>(bytes: &[u8], kind: Kind) -> Result<(usize, H), Fault> {
    let (dimension, rest) = dimension_and_state(bytes, kind)?;
    let (head, _) = postcard::take_from_bytes::<H>(rest)?;
    Ok((usize::from(dimension), head))
}

/// The state of the `kind` checkpoint `bytes` of dimension `dimension`, if `check` accepts it.
pub(super) fn decode<T: DeserializeOwned>(
    bytes: &[u8],
    kind: Kind,
    dimension: usize,
    check: impl FnOnce(&T) -> Result<(), Fault>,
) -> Result<T, Fault> {
    let (found, rest) = dimension_and_state(bytes, kind)?;
    if usize::from(found) != dimension {
        return Err(Fault::Dimension {
            found,
            expected: dimension,
        });
    }
    let (state, rest) = postcard::take_from_bytes::<T>(rest)?;
    if !rest.is_empty() {
        return Err(Fault::Trailing(rest.len()));
    }
    check(&state)?;
    Ok(state)
}

/// The state of the `kind` checkpoint at `path` (as [`decode`]).
pub(super) fn read<T: DeserializeOwned>(
    path: &Path,
    kind: Kind,
    dimension: usize,
    check: impl FnOnce(&T) -> Result<(), Fault>,
) -> Result<T, Error> {
    decode(&bytes(path)?, kind, dimension, check).map_err(|f| f.at(path, kind))
}

#[cfg(test)]
#[path = "checkpoint_file_tests.rs"]
mod tests;
