//! Checkpoints: the complete solver state in a little-endian binary file, written atomically.
//!
//! Layout: magic `SPHMCKP1`, then length-prefixed records (u64 counts, f64/u32/u8 values): the
//! case TOML, the scalars (time, steps, next output and probe indices), every particle array in
//! its current (cell-sorted) order, the accelerations of the last evaluation, the probe history and the
//! snapshot list. Restoring all of it makes a resumed run bitwise identical to an uninterrupted
//! one.

use super::particles::Particles;
use crate::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"SPHMCKP1";

/// Everything needed to continue a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint<const D: usize> {
    /// The case, as TOML text (with command-line overrides applied).
    pub case_toml: String,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Index of the next snapshot.
    pub next_output: u64,
    /// Index of the next probe sample.
    pub next_probe: u64,
    /// Particles.
    pub particles: Particles<D>,
    /// dv/dt of the last evaluation (m/s²).
    pub acceleration: Vec<[f64; D]>,
    /// Probe rows written so far (probes.csv).
    pub probe_rows: Vec<Vec<f64>>,
    /// Snapshots written so far: (time in s, file name).
    pub snapshots: Vec<(f64, String)>,
}

fn put_f64s(w: &mut impl Write, v: impl Iterator<Item = f64> + Clone) -> std::io::Result<()> {
    w.write_all(&(v.clone().count() as u64).to_le_bytes())?;
    for x in v {
        w.write_all(&x.to_le_bytes())?;
    }
    Ok(())
}

fn put_bytes(w: &mut impl Write, b: &[u8]) -> std::io::Result<()> {
    w.write_all(&(b.len() as u64).to_le_bytes())?;
    w.write_all(b)
}

impl<const D: usize> Checkpoint<D> {
    /// Write atomically to `path`.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        crate::io::atomic_write(path, |w| {
            w.write_all(MAGIC)?;
            put_bytes(w, self.case_toml.as_bytes())?;
            put_f64s(w, [self.time].into_iter())?;
            for x in [D as u64, self.steps, self.next_output, self.next_probe] {
                w.write_all(&x.to_le_bytes())?;
            }
            let p = &self.particles;
            put_f64s(w, p.position.iter().flatten().copied())?;
            put_f64s(w, p.velocity.iter().flatten().copied())?;
            put_f64s(w, p.density.iter().copied())?;
            put_f64s(w, p.pressure.iter().copied())?;
            put_f64s(w, p.mass.iter().copied())?;
            put_bytes(
                w,
                &p.is_wall.iter().map(|&b| u8::from(b)).collect::<Vec<_>>(),
            )?;
            put_bytes(
                w,
                &p.id
                    .iter()
                    .flat_map(|i| i.to_le_bytes())
                    .collect::<Vec<_>>(),
            )?;
            put_f64s(w, self.acceleration.iter().flatten().copied())?;
            w.write_all(&(self.probe_rows.len() as u64).to_le_bytes())?;
            for row in &self.probe_rows {
                put_f64s(w, row.iter().copied())?;
            }
            w.write_all(&(self.snapshots.len() as u64).to_le_bytes())?;
            for (t, name) in &self.snapshots {
                put_f64s(w, [*t].into_iter())?;
                put_bytes(w, name.as_bytes())?;
            }
            Ok(())
        })
    }

    /// Read a checkpoint written by [`Checkpoint::save`].
    pub fn load(path: &Path) -> Result<Self, Error> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let bad = |what: &str| Error::Parse {
            path: path.to_path_buf(),
            line: 0,
            column: String::new(),
            message: format!("not a valid checkpoint ({what})"),
        };
        let mut r = Reader { b: &bytes, at: 0 };
        if r.take(8).ok_or_else(|| bad("magic"))? != MAGIC {
            return Err(bad("magic"));
        }
        let case_toml = String::from_utf8(r.bytes().ok_or_else(|| bad("case"))?.to_vec())
            .map_err(|_| bad("case"))?;
        let time = r
            .f64s()
            .and_then(|v| v.first().copied())
            .ok_or_else(|| bad("time"))?;
        let dim = r.u64().ok_or_else(|| bad("dimension"))?;
        if dim != D as u64 {
            return Err(bad("dimension"));
        }
        let (steps, next_output, next_probe) = (
            r.u64().ok_or_else(|| bad("steps"))?,
            r.u64().ok_or_else(|| bad("outputs"))?,
            r.u64().ok_or_else(|| bad("probes"))?,
        );
        let vecs = |v: Vec<f64>| -> Vec<[f64; D]> {
            v.chunks_exact(D)
                .map(|c| std::array::from_fn(|k| c[k]))
                .collect()
        };
        let mut p = Particles::<D> {
            position: vecs(r.f64s().ok_or_else(|| bad("positions"))?),
            velocity: vecs(r.f64s().ok_or_else(|| bad("velocities"))?),
            density: r.f64s().ok_or_else(|| bad("density"))?,
            pressure: r.f64s().ok_or_else(|| bad("pressure"))?,
            mass: r.f64s().ok_or_else(|| bad("mass"))?,
            ..Default::default()
        };
        p.is_wall = r
            .bytes()
            .ok_or_else(|| bad("walls"))?
            .iter()
            .map(|&b| b != 0)
            .collect();
        p.id = r
            .bytes()
            .ok_or_else(|| bad("ids"))?
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        let acceleration = vecs(r.f64s().ok_or_else(|| bad("acceleration"))?);
        let n = p.position.len();
        let lens = [
            p.velocity.len(),
            p.density.len(),
            p.pressure.len(),
            p.mass.len(),
            p.is_wall.len(),
            p.id.len(),
            acceleration.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err(bad("array lengths"));
        }
        let rows = r.u64().ok_or_else(|| bad("probe rows"))?;
        let mut probe_rows = Vec::new();
        for _ in 0..rows {
            probe_rows.push(r.f64s().ok_or_else(|| bad("probe rows"))?);
        }
        let k = r.u64().ok_or_else(|| bad("snapshots"))?;
        let mut snapshots = Vec::new();
        for _ in 0..k {
            let t = r
                .f64s()
                .and_then(|v| v.first().copied())
                .ok_or_else(|| bad("snapshots"))?;
            let name = String::from_utf8(r.bytes().ok_or_else(|| bad("snapshots"))?.to_vec())
                .map_err(|_| bad("snapshots"))?;
            snapshots.push((t, name));
        }
        Ok(Self {
            case_toml,
            time,
            steps,
            next_output,
            next_probe,
            particles: p,
            acceleration,
            probe_rows,
            snapshots,
        })
    }
}

/// The checkpoint file of an output directory.
pub fn path_in(dir: &Path) -> PathBuf {
    dir.join("checkpoint.bin")
}

/// Dimension stored in a checkpoint file (2 or 3), read from its header.
pub fn dimension(path: &Path) -> Result<usize, Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let mut r = Reader { b: &bytes, at: 0 };
    let ok = r.take(8) == Some(MAGIC.as_slice());
    let dim = if ok {
        r.bytes();
        r.f64s();
        r.u64()
    } else {
        None
    };
    match dim {
        Some(d @ (2 | 3)) => Ok(d as usize),
        _ => Err(Error::Parse {
            path: path.to_path_buf(),
            line: 0,
            column: String::new(),
            message: "not a valid checkpoint".into(),
        }),
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let s = self.b.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(s)
    }
    fn u64(&mut self) -> Option<u64> {
        self.take(8)
            .map(|s| u64::from_le_bytes(s.try_into().unwrap_or([0; 8])))
    }
    fn bytes(&mut self) -> Option<&'a [u8]> {
        let n = usize::try_from(self.u64()?).ok()?;
        self.take(n)
    }
    fn f64s(&mut self) -> Option<Vec<f64>> {
        let n = usize::try_from(self.u64()?).ok()?;
        let s = self.take(n.checked_mul(8)?)?;
        Some(
            s.chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
                .collect(),
        )
    }
}
