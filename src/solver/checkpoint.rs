//! Checkpoints: the complete solver state in a little-endian binary file, written atomically.
//!
//! Layout: magic `SPHMCKP2`, then length-prefixed records (u64 counts, f64/u32/u8 values): the
//! case TOML, the scalars (time, steps, next output and probe indices), every particle array in
//! its current (cell-sorted) order (with h_a and the refinement bookkeeping), the accelerations of
//! the last evaluation, the probe history, the snapshot list, the adaptivity state (counters,
//! next id, lineage), the run totals (particle-steps, fluid counts, start mass and momentum) and
//! the excluded particles (a trailer, absent in files written before there were exclusions),
//! then the running sums of the sensors with a sample rate (a trailer, written only when the
//! case has such sensors).
//! Version 2 (`SPHMCKP2`); older checkpoints are refused with a message. Restoring all of it
//! makes a resumed run bitwise identical to an uninterrupted one.
//!
//! The layout is described once, by `walk` over the fields, with the primitive records of a
//! `Codec` (u64, a counted list of f64 or bytes, raw bytes); saving walks it with a writer and
//! loading with a reader, so the two directions cannot drift apart. The checkpoints of a run with
//! resolution levels (`super::levels_checkpoint`, magic `SPHMLVL2`) are made of the same records;
//! this loader refuses them by their magic.

use super::checkpoint_codec::points;
pub(super) use super::checkpoint_codec::{Codec, Fault, Reader, Writer, scalar, seq, text};
use super::particles::{Particles, Refinement};
use crate::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"SPHMCKP2";

/// The magic of a checkpoint of a run with resolution levels (`super::levels_checkpoint`),
/// named here so that this loader refuses such a file by what it is.
pub(super) const LEVELS_MAGIC: &[u8; 8] = b"SPHMLVL2";

/// The message for a levels checkpoint given to the uniform loader.
const LEVELS_FILE: &str = "a checkpoint of a run with resolution levels (`method = \"levels\"`), which the uniform solver cannot continue; resume it with its own case";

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
    /// The running sums of the sensors with a sample rate since the last probe row
    /// (`solver::sensors::Acquisition`); empty without such sensors.
    pub acquisition: Vec<f64>,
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

impl<const D: usize> Checkpoint<D> {
    /// Write atomically to `path`.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        let mut fields = self.clone();
        crate::io::atomic_write(path, |w| {
            w.write_all(MAGIC)?;
            walk(&mut Writer { w }, &mut fields).map_err(|fault| match fault {
                Fault::Io(e) => e,
                Fault::Bad(what) => std::io::Error::other(format!("checkpoint {what}")),
            })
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
        if magic.starts_with(b"SPHMLVL") {
            return Err(bad(LEVELS_FILE));
        }
        if magic != MAGIC {
            return Err(bad("magic"));
        }
        let mut ck = Self {
            case_toml: String::new(),
            time: 0.0,
            steps: 0,
            next_output: 0,
            next_probe: 0,
            particles: Particles::default(),
            acceleration: Vec::new(),
            probe_rows: Vec::new(),
            snapshots: Vec::new(),
            adaptivity: Default::default(),
            totals: Totals::default(),
            acquisition: Vec::new(),
        };
        walk(&mut r, &mut ck).map_err(|fault| match fault {
            Fault::Io(e) => Error::io(path, e),
            Fault::Bad(what) => bad(what),
        })?;
        if r.at != r.b.len() {
            return Err(bad("trailing bytes"));
        }
        Ok(ck)
    }
}

/// The layout of a checkpoint after its magic, once for both directions: [`Checkpoint::save`]
/// walks it with a [`Writer`], [`Checkpoint::load`] with a [`Reader`] (which fills the fields
/// in and checks them). The names are the parts a message names when a file is malformed.
fn walk<C: Codec, const D: usize>(c: &mut C, ck: &mut Checkpoint<D>) -> Result<(), Fault> {
    text(c, &mut ck.case_toml, "case")?;
    scalar(c, &mut ck.time, "time")?;
    let mut dim = D as u64;
    c.u64(&mut dim, "dimension")?;
    c.check(dim == D as u64, "dimension")?;
    c.u64(&mut ck.steps, "steps")?;
    c.u64(&mut ck.next_output, "outputs")?;
    c.u64(&mut ck.next_probe, "probes")?;
    particles(c, &mut ck.particles, &mut ck.acceleration)?;
    seq(c, &mut ck.probe_rows, "probe rows", |c, row| {
        c.f64s(row, "probe rows")
    })?;
    seq(c, &mut ck.snapshots, "snapshots", |c, (t, name)| {
        scalar(c, t, "snapshots")?;
        text(c, name, "snapshots")
    })?;
    let p = &mut ck.particles;
    c.f64s(&mut p.support_radius, "support radii")?;
    refinements(c, &mut p.refinement)?;
    let n = p.position.len();
    c.check(
        p.support_radius.len() == n && p.refinement.len() == n,
        "array lengths",
    )?;
    adaptivity(c, &mut ck.adaptivity)?;
    totals::<C, D>(c, &mut ck.totals)?;
    // the sensors' sums: absent in the files of cases without a sample rate
    let absent = if c.reading() {
        c.at_end()
    } else {
        ck.acquisition.is_empty()
    };
    if absent {
        return Ok(());
    }
    // bytes after the totals that are no sensor-sums record are trailing bytes
    c.f64s(&mut ck.acquisition, "trailing bytes")
}

/// The particle arrays in their stored order (the refinement columns come later, after the
/// snapshot list, where version 2 added them) and the accelerations.
pub(super) fn particles<C: Codec, const D: usize>(
    c: &mut C,
    p: &mut Particles<D>,
    acceleration: &mut Vec<[f64; D]>,
) -> Result<(), Fault> {
    points(c, &mut p.position, "positions")?;
    points(c, &mut p.velocity, "velocities")?;
    c.f64s(&mut p.density, "density")?;
    c.f64s(&mut p.pressure, "pressure")?;
    c.f64s(&mut p.mass, "mass")?;
    let mut walls: Vec<u8> = p.is_wall.iter().map(|&b| u8::from(b)).collect();
    c.bytes(&mut walls, "walls")?;
    p.is_wall = walls.iter().map(|&b| b != 0).collect();
    let mut ids: Vec<u8> = p.id.iter().flat_map(|i| i.to_le_bytes()).collect();
    c.bytes(&mut ids, "ids")?;
    p.id = ids
        .chunks_exact(4)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    points(c, acceleration, "acceleration")?;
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
    c.check(lens.iter().all(|&l| l == n), "array lengths")
}

/// The refinement bookkeeping: 17 bytes a particle (level, family, born, calm).
pub(super) fn refinements<C: Codec>(c: &mut C, r: &mut Vec<Refinement>) -> Result<(), Fault> {
    let mut tags = Vec::with_capacity(r.len() * 17);
    for x in r.iter() {
        tags.push(x.level);
        tags.extend(x.family.to_le_bytes());
        tags.extend(x.born.to_le_bytes());
        tags.extend(x.calm.to_le_bytes());
    }
    c.bytes(&mut tags, "refinement")?;
    c.check(tags.len() % 17 == 0, "array lengths")?;
    *r = tags
        .chunks_exact(17)
        .map(|b| Refinement {
            level: b[0],
            family: u32::from_le_bytes([b[1], b[2], b[3], b[4]]),
            born: u64::from_le_bytes(b[5..13].try_into().unwrap_or([0; 8])),
            calm: u32::from_le_bytes([b[13], b[14], b[15], b[16]]),
        })
        .collect();
    Ok(())
}

/// Split and merge counters, the next id (stored as u64) and the lineage (child → parent).
fn adaptivity<C: Codec>(c: &mut C, a: &mut super::adaptivity::State) -> Result<(), Fault> {
    c.u64(&mut a.splits, "adaptivity")?;
    c.u64(&mut a.merges, "adaptivity")?;
    let mut next_id = u64::from(a.next_id);
    c.u64(&mut next_id, "adaptivity")?;
    a.next_id = u32::try_from(next_id).map_err(|_| Fault::Bad("adaptivity"))?;
    let mut lineage: Vec<([u8; 4], [u8; 4])> = a
        .lineage
        .iter()
        .map(|(k, v)| (k.to_le_bytes(), v.to_le_bytes()))
        .collect();
    seq(c, &mut lineage, "lineage", |c, (k, v)| {
        c.raw(k, "lineage")?;
        c.raw(v, "lineage")
    })?;
    a.lineage = lineage
        .into_iter()
        .map(|(k, v)| (u32::from_le_bytes(k), u32::from_le_bytes(v)))
        .collect();
    Ok(())
}

/// The run totals, then the excluded particles (a trailer: absent in files of earlier
/// versions, which excluded nothing).
fn totals<C: Codec, const D: usize>(c: &mut C, t: &mut Totals) -> Result<(), Fault> {
    c.u64(&mut t.particle_steps, "totals")?;
    c.u64(&mut t.fluid_particle_steps, "totals")?;
    c.u64(&mut t.fluid_start, "totals")?;
    c.u64(&mut t.fluid_max, "totals")?;
    scalar(c, &mut t.mass_start, "totals")?;
    c.f64s(&mut t.momentum_start, "totals")?;
    if c.at_end() {
        return Ok(());
    }
    seq(c, &mut t.excluded, "excluded", excluded::<C, D>)
}

/// One excluded particle: its id (as u64), [time, mass], position and velocity.
pub(super) fn excluded<C: Codec, const D: usize>(c: &mut C, e: &mut Excluded) -> Result<(), Fault> {
    let mut id = u64::from(e.id);
    c.u64(&mut id, "excluded")?;
    e.id = u32::try_from(id).map_err(|_| Fault::Bad("excluded"))?;
    let mut time_mass = vec![e.time, e.mass];
    c.f64s(&mut time_mass, "excluded")?;
    c.check(time_mass.len() == 2, "excluded")?;
    (e.time, e.mass) = (time_mass[0], time_mass[1]);
    c.f64s(&mut e.position, "excluded")?;
    c.f64s(&mut e.velocity, "excluded")?;
    c.check(e.position.len() == D && e.velocity.len() == D, "excluded")
}

/// The checkpoint file of an output directory.
pub fn path_in(dir: &Path) -> PathBuf {
    dir.join("checkpoint.bin")
}

/// Dimension stored in a checkpoint file (2 or 3), read from its header.
pub fn dimension(path: &Path) -> Result<usize, Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let mut r = Reader { b: &bytes, at: 0 };
    let magic = r.take(8);
    let ok = matches!(magic, Some(m) if m == MAGIC.as_slice() || m == b"SPHMCKP1".as_slice());
    let dim = if ok {
        r.bytes();
        r.f64s();
        r.u64()
    } else {
        None
    };
    let message = if magic.is_some_and(|m| m.starts_with(b"SPHMLVL")) {
        format!("not a valid checkpoint ({LEVELS_FILE})")
    } else {
        "not a valid checkpoint".into()
    };
    match dim {
        Some(d @ (2 | 3)) => Ok(d as usize),
        _ => Err(Error::Parse {
            path: path.to_path_buf(),
            line: 0,
            column: String::new(),
            message,
        }),
    }
}
