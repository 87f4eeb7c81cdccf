//! The records of the checkpoint files (`super::checkpoint` and `super::levels_checkpoint`):
//! a [`Codec`] of primitive records (u64, a counted list of f64 or bytes, raw bytes) with a
//! [`Writer`] that stores each value and a [`Reader`] that replaces it with the stored one, and
//! the composite records built on it (scalars, text, point lists, sequences). The layouts are
//! described once, by walks over the fields in those modules.

use std::io::Write;

/// Why a walk over a checkpoint stopped: a failed write, or the named part of a file is
/// missing or malformed.
pub(super) enum Fault {
    Io(std::io::Error),
    Bad(&'static str),
}

/// One direction of the checkpoint format: the primitive records. Each takes the value in
/// memory; a writer stores it, a reader replaces it with the stored one.
pub(super) trait Codec {
    /// True when reading.
    fn reading(&self) -> bool;
    /// A reader at the end of the file (a writer never is).
    fn at_end(&self) -> bool;
    /// A little-endian u64.
    fn u64(&mut self, x: &mut u64, what: &'static str) -> Result<(), Fault>;
    /// A u64 count, then that many little-endian f64.
    fn f64s(&mut self, v: &mut Vec<f64>, what: &'static str) -> Result<(), Fault>;
    /// A u64 count, then that many bytes.
    fn bytes(&mut self, v: &mut Vec<u8>, what: &'static str) -> Result<(), Fault>;
    /// N bytes as they are.
    fn raw<const N: usize>(&mut self, b: &mut [u8; N], what: &'static str) -> Result<(), Fault>;
    /// A condition on what was read (a writer does not check).
    fn check(&self, ok: bool, what: &'static str) -> Result<(), Fault> {
        if ok || !self.reading() {
            Ok(())
        } else {
            Err(Fault::Bad(what))
        }
    }
}

/// One f64, stored as a list of one.
pub(super) fn scalar<C: Codec>(c: &mut C, x: &mut f64, what: &'static str) -> Result<(), Fault> {
    let mut v = vec![*x];
    c.f64s(&mut v, what)?;
    *x = *v.first().ok_or(Fault::Bad(what))?;
    Ok(())
}

/// UTF-8 text, stored as bytes.
pub(super) fn text<C: Codec>(c: &mut C, s: &mut String, what: &'static str) -> Result<(), Fault> {
    let mut b = std::mem::take(s).into_bytes();
    c.bytes(&mut b, what)?;
    *s = String::from_utf8(b).map_err(|_| Fault::Bad(what))?;
    Ok(())
}

/// D-vectors, stored as one list of f64 (a last incomplete vector is dropped).
pub(super) fn points<C: Codec, const D: usize>(
    c: &mut C,
    v: &mut Vec<[f64; D]>,
    what: &'static str,
) -> Result<(), Fault> {
    let mut flat: Vec<f64> = v.iter().flatten().copied().collect();
    c.f64s(&mut flat, what)?;
    *v = flat
        .chunks_exact(D)
        .map(|x| std::array::from_fn(|k| x[k]))
        .collect();
    Ok(())
}

/// A u64 count, then each element. A reader grows the list one element at a time, so a
/// corrupt count fails at the end of the file instead of allocating.
pub(super) fn seq<C: Codec, T: Default>(
    c: &mut C,
    v: &mut Vec<T>,
    what: &'static str,
    mut each: impl FnMut(&mut C, &mut T) -> Result<(), Fault>,
) -> Result<(), Fault> {
    let mut n = v.len() as u64;
    c.u64(&mut n, what)?;
    if c.reading() {
        v.clear();
        for _ in 0..n {
            let mut x = T::default();
            each(c, &mut x)?;
            v.push(x);
        }
    } else {
        for x in v.iter_mut() {
            each(c, x)?;
        }
    }
    Ok(())
}

/// Saving: each record in the little-endian layout.
pub(super) struct Writer<'w, W: Write> {
    pub(super) w: &'w mut W,
}

impl<W: Write> Codec for Writer<'_, W> {
    fn reading(&self) -> bool {
        false
    }
    fn at_end(&self) -> bool {
        false
    }
    fn u64(&mut self, x: &mut u64, _: &'static str) -> Result<(), Fault> {
        self.w.write_all(&x.to_le_bytes()).map_err(Fault::Io)
    }
    fn f64s(&mut self, v: &mut Vec<f64>, what: &'static str) -> Result<(), Fault> {
        self.u64(&mut (v.len() as u64), what)?;
        for x in v.iter() {
            self.w.write_all(&x.to_le_bytes()).map_err(Fault::Io)?;
        }
        Ok(())
    }
    fn bytes(&mut self, v: &mut Vec<u8>, what: &'static str) -> Result<(), Fault> {
        self.u64(&mut (v.len() as u64), what)?;
        self.w.write_all(v).map_err(Fault::Io)
    }
    fn raw<const N: usize>(&mut self, b: &mut [u8; N], _: &'static str) -> Result<(), Fault> {
        self.w.write_all(b).map_err(Fault::Io)
    }
}

impl Codec for Reader<'_> {
    fn reading(&self) -> bool {
        true
    }
    fn at_end(&self) -> bool {
        self.at >= self.b.len()
    }
    fn u64(&mut self, x: &mut u64, what: &'static str) -> Result<(), Fault> {
        *x = Reader::u64(self).ok_or(Fault::Bad(what))?;
        Ok(())
    }
    fn f64s(&mut self, v: &mut Vec<f64>, what: &'static str) -> Result<(), Fault> {
        *v = Reader::f64s(self).ok_or(Fault::Bad(what))?;
        Ok(())
    }
    fn bytes(&mut self, v: &mut Vec<u8>, what: &'static str) -> Result<(), Fault> {
        *v = Reader::bytes(self).ok_or(Fault::Bad(what))?.to_vec();
        Ok(())
    }
    fn raw<const N: usize>(&mut self, b: &mut [u8; N], what: &'static str) -> Result<(), Fault> {
        let s = self.take(N).ok_or(Fault::Bad(what))?;
        b.copy_from_slice(s);
        Ok(())
    }
}

/// Loading: the file's bytes and the position of the next record.
pub(super) struct Reader<'a> {
    pub(super) b: &'a [u8],
    pub(super) at: usize,
}

impl<'a> Reader<'a> {
    pub(super) fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let s = self.b.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(s)
    }
    pub(super) fn u64(&mut self) -> Option<u64> {
        self.take(8)
            .map(|s| u64::from_le_bytes(s.try_into().unwrap_or([0; 8])))
    }
    pub(super) fn bytes(&mut self) -> Option<&'a [u8]> {
        let n = usize::try_from(self.u64()?).ok()?;
        self.take(n)
    }
    pub(super) fn f64s(&mut self) -> Option<Vec<f64>> {
        let n = usize::try_from(self.u64()?).ok()?;
        let s = self.take(n.checked_mul(8)?)?;
        Some(
            s.chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
                .collect(),
        )
    }
}
