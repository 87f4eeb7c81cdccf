//! Checkpoints: the complete solver state in a little-endian binary file, written atomically.
//!
//! Layout: magic `SPHMCKP1`, then length-prefixed records (u64 counts, f64/u32/u8 values): the
//! case TOML, the scalars (time, steps, next output and probe indices), every particle array in
//! its current (cell-sorted) order (with h_a and the refinement bookkeeping), the accelerations of
//! the last evaluation, the probe history, the snapshot list, the adaptivity state (counters,
//! next id, lineage) and the run totals (particle-steps, fluid counts, start mass and momentum).
//! Version 2 (`SPHMCKP2`); older checkpoints are refused with a message. Restoring all of it makes a resumed run bitwise identical to an uninterrupted
//! one.

use super::particles::{Particles, Refinement};
use crate::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"SPHMCKP2";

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
    /// Adaptivity state.
    pub adaptivity: super::adaptivity::State,
    /// Run totals since t = 0.
    pub totals: Totals,
}

/// Totals of a run since t = 0, kept across `--resume`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Totals {
    /// Σ over steps of the particles (fluid and wall) in the step.
    pub particle_steps: u64,
    /// Σ over steps of the fluid particles in the step.
    pub fluid_particle_steps: u64,
    /// Fluid particles at t = 0.
    pub fluid_start: u64,
    /// Largest fluid particle count seen.
    pub fluid_max: u64,
    /// Fluid mass at t = 0 (kg per m^{3−D}).
    pub mass_start: f64,
    /// Fluid linear momentum at t = 0 (kg m/s per m^{3−D}), D values.
    pub momentum_start: Vec<f64>,
    /// Fluid particles excluded from the run so far (left the tank or ended inside a wall).
    pub excluded: Vec<Excluded>,
}

/// A fluid particle excluded from the run (`summary.json`, `excluded_particles`).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Excluded {
    /// Particle id.
    pub id: u32,
    /// Time of the exclusion (s).
    pub time: f64,
    /// Position when excluded (m), D values.
    pub position: Vec<f64>,
    /// Velocity when excluded (m/s), D values.
    pub velocity: Vec<f64>,
    /// Mass (kg per m^{3−D}).
    pub mass: f64,
}

impl Totals {
    /// Σ of the excluded particles' masses in the order of exclusion (kg per m^{3−D}).
    pub fn excluded_mass(&self) -> f64 {
        self.excluded.iter().fold(0.0, |s, e| s + e.mass)
    }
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
            put_f64s(w, p.support_radius.iter().copied())?;
            let mut tags = Vec::with_capacity(p.len() * 17);
            for r in &p.refinement {
                tags.push(r.level);
                tags.extend(r.family.to_le_bytes());
                tags.extend(r.born.to_le_bytes());
                tags.extend(r.calm.to_le_bytes());
            }
            put_bytes(w, &tags)?;
            let a = &self.adaptivity;
            for x in [
                a.splits,
                a.merges,
                u64::from(a.next_id),
                a.lineage.len() as u64,
            ] {
                w.write_all(&x.to_le_bytes())?;
            }
            for (k, v) in &a.lineage {
                w.write_all(&k.to_le_bytes())?;
                w.write_all(&v.to_le_bytes())?;
            }
            let t = &self.totals;
            for x in [
                t.particle_steps,
                t.fluid_particle_steps,
                t.fluid_start,
                t.fluid_max,
            ] {
                w.write_all(&x.to_le_bytes())?;
            }
            put_f64s(w, [t.mass_start].into_iter())?;
            put_f64s(w, t.momentum_start.iter().copied())?;
            // trailer (absent in files of earlier versions: nothing excluded)
            w.write_all(&(t.excluded.len() as u64).to_le_bytes())?;
            for e in &t.excluded {
                w.write_all(&u64::from(e.id).to_le_bytes())?;
                put_f64s(w, [e.time, e.mass].into_iter())?;
                put_f64s(w, e.position.iter().copied())?;
                put_f64s(w, e.velocity.iter().copied())?;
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
        let magic = r.take(8).ok_or_else(|| bad("magic"))?;
        if magic == b"SPHMCKP1" {
            return Err(bad(
                "written by an earlier version without variable resolution; rerun the case",
            ));
        }
        if magic != MAGIC {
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
        p.support_radius = r.f64s().ok_or_else(|| bad("support radii"))?;
        let tags = r.bytes().ok_or_else(|| bad("refinement"))?;
        if p.support_radius.len() != n || tags.len() != 17 * n {
            return Err(bad("array lengths"));
        }
        p.refinement = tags
            .chunks_exact(17)
            .map(|c| Refinement {
                level: c[0],
                family: u32::from_le_bytes([c[1], c[2], c[3], c[4]]),
                born: u64::from_le_bytes(c[5..13].try_into().unwrap_or([0; 8])),
                calm: u32::from_le_bytes([c[13], c[14], c[15], c[16]]),
            })
            .collect();
        let mut adaptivity = super::adaptivity::State {
            splits: r.u64().ok_or_else(|| bad("adaptivity"))?,
            merges: r.u64().ok_or_else(|| bad("adaptivity"))?,
            next_id: u32::try_from(r.u64().ok_or_else(|| bad("adaptivity"))?)
                .map_err(|_| bad("adaptivity"))?,
            ..Default::default()
        };
        let n_lineage = r.u64().ok_or_else(|| bad("lineage"))?;
        for _ in 0..n_lineage {
            let kv = r.take(8).ok_or_else(|| bad("lineage"))?;
            adaptivity.lineage.insert(
                u32::from_le_bytes([kv[0], kv[1], kv[2], kv[3]]),
                u32::from_le_bytes([kv[4], kv[5], kv[6], kv[7]]),
            );
        }
        let mut totals = Totals {
            particle_steps: r.u64().ok_or_else(|| bad("totals"))?,
            fluid_particle_steps: r.u64().ok_or_else(|| bad("totals"))?,
            fluid_start: r.u64().ok_or_else(|| bad("totals"))?,
            fluid_max: r.u64().ok_or_else(|| bad("totals"))?,
            ..Default::default()
        };
        totals.mass_start = r
            .f64s()
            .and_then(|v| v.first().copied())
            .ok_or_else(|| bad("totals"))?;
        totals.momentum_start = r.f64s().ok_or_else(|| bad("totals"))?;
        if r.at < r.b.len() {
            let n = r.u64().ok_or_else(|| bad("excluded"))?;
            for _ in 0..n {
                let id = r.u64().and_then(|i| u32::try_from(i).ok());
                let tm = r.f64s().filter(|v| v.len() == 2);
                let (Some(id), Some(tm)) = (id, tm) else {
                    return Err(bad("excluded"));
                };
                let position = r.f64s().filter(|v| v.len() == D);
                let velocity = r.f64s().filter(|v| v.len() == D);
                let (Some(position), Some(velocity)) = (position, velocity) else {
                    return Err(bad("excluded"));
                };
                totals.excluded.push(Excluded {
                    id,
                    time: tm[0],
                    position,
                    velocity,
                    mass: tm[1],
                });
            }
        }
        if r.at != r.b.len() {
            return Err(bad("trailing bytes"));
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
            adaptivity,
            totals,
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
    let ok = matches!(r.take(8), Some(m) if m == MAGIC.as_slice() || m == b"SPHMCKP1".as_slice());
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
