//! The levels checkpoints of format version 2 (`SPHMLVL2`; see [`super`]).
//!
//! Checkpoints of a run with resolution levels: every level's state and the run's bookkeeping
//! in a little-endian binary file, written atomically, for a bitwise resume.
//!
//! Layout: magic `SPHMLVL2`, then the records of `super::checkpoint` (u64 counts, f64/u8
//! values, the same primitives through the same `Codec`): the case TOML and the dimension
//! (first, so that [`header`] reads them alone), then per level its time, steps, particle
//! arrays in their stored order (with h_a and the refinement bookkeeping), the accelerations
//! of the last evaluation, the next fresh id and the counters; the active mass books, the
//! coupling counts; the zones' placement (a flag, then the next placement's time, each
//! level's blocks with their unflagged counts and the zone history, all as f64 lists); the
//! next output and probe indices, the probe rows, the snapshot list, the
//! excluded particles and the run totals (active mass, momentum and particle count at t = 0,
//! the largest active count).
//!
//! The particles' booked active status is not stored: at the end of every step it is the
//! status their positions give, so [`crate::solver::levels::Levels::restore`] rebuilds it.
//! The uniform loader (`super::checkpoint::Checkpoint::load`) refuses these files by their
//! magic, and [`LevelsCheckpoint::load`] refuses the uniform ones, each with a message.

use super::{
    Codec, Fault, LEVELS_MAGIC, Reader, Writer, excluded, particles, refinements, scalar, seq, text,
};
use crate::error::Error;
use crate::solver::checkpoint::Excluded;
use crate::solver::levels::LevelStats;
use crate::solver::levels::books::MassBooks;
use crate::solver::levels::coupling::CouplingCounts;
use crate::solver::levels::placement::{Block, ZoneRecord};
use crate::solver::particles::Particles;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// The saved state of one level.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LevelState<const D: usize> {
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// The level's particles (fluid, passive and walls).
    pub particles: Particles<D>,
    /// dv/dt of the last evaluation (m/s²).
    pub acceleration: Vec<[f64; D]>,
    /// The next fresh particle id of the level.
    pub next_id: u32,
    /// The level's counters since t = 0.
    pub stats: LevelStats,
}

/// The saved state of the zones' placement (the core's `Placer`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SavedPlacement<const D: usize> {
    /// Time of the next placement (s).
    pub next_update: f64,
    /// Per level above the base: the blocks and their unflagged placements.
    pub blocks: Vec<BTreeMap<Block<D>, u32>>,
    /// Every placement since t = 0.
    pub history: Vec<ZoneRecord>,
}

/// Everything needed to continue a levels run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LevelsCheckpoint<const D: usize> {
    /// The case, as TOML text (with command-line overrides applied).
    pub case_toml: String,
    /// Level 0 (base) first.
    pub levels: Vec<LevelState<D>>,
    /// The active mass books (kg per m^{3−D}).
    pub books: MassBooks,
    /// What the coupling passes did since t = 0.
    pub coupling: CouplingCounts,
    /// The zones' placement (`None`: fixed boxes).
    pub placement: Option<SavedPlacement<D>>,
    /// Index of the next snapshot.
    pub next_output: u64,
    /// Index of the next probe sample.
    pub next_probe: u64,
    /// Probe rows written so far (probes.csv).
    pub probe_rows: Vec<Vec<f64>>,
    /// Snapshots written so far: (time in s, file name).
    pub snapshots: Vec<(f64, String)>,
    /// Fluid particles excluded so far, in the order of exclusion.
    pub excluded: Vec<Excluded>,
    /// Active fluid mass at t = 0 (kg per m^{3−D}).
    pub mass_start: f64,
    /// Active fluid momentum at t = 0 (kg m/s per m^{3−D}), D values.
    pub momentum_start: Vec<f64>,
    /// Active fluid particles at t = 0.
    pub fluid_start: u64,
    /// Largest active fluid particle count seen.
    pub fluid_max: u64,
}

impl<const D: usize> LevelsCheckpoint<D> {
    /// Write atomically to `path`.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        let mut fields = self.clone();
        crate::io::atomic_write(path, |w| {
            w.write_all(LEVELS_MAGIC)?;
            walk(&mut Writer { w }, &mut fields).map_err(|fault| match fault {
                Fault::Io(e) => e,
                Fault::Bad(what) => std::io::Error::other(format!("checkpoint {what}")),
            })
        })
    }

    /// Read a checkpoint written by [`LevelsCheckpoint::save`].
    pub fn load(path: &Path) -> Result<Self, Error> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let mut r = Reader { b: &bytes, at: 0 };
        let magic = r.take(8).ok_or_else(|| bad(path, "magic"))?;
        if magic != LEVELS_MAGIC {
            let what = if magic.starts_with(b"SPHMCKP") {
                "a checkpoint of a uniform run, without resolution levels; resume it with its own case"
            } else if magic.starts_with(b"SPHMLVL") {
                "written by an earlier version, without placed zones; rerun the case"
            } else {
                "magic"
            };
            return Err(bad(path, what));
        }
        let mut ck = Self::default();
        walk(&mut r, &mut ck).map_err(|fault| match fault {
            Fault::Io(e) => Error::io(path, e),
            Fault::Bad(what) => bad(path, what),
        })?;
        if r.at != r.b.len() {
            return Err(bad(path, "trailing bytes"));
        }
        Ok(ck)
    }
}

/// The case TOML and the dimension (2 or 3) of the levels checkpoint at `path`; `None` when
/// the file is not one (a uniform checkpoint, or no checkpoint at all).
pub fn header(path: &Path) -> Result<Option<(String, usize)>, Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let mut r = Reader { b: &bytes, at: 0 };
    if r.take(8) != Some(LEVELS_MAGIC.as_slice()) {
        return Ok(None);
    }
    let mut case = String::new();
    let mut dim = 0;
    text(&mut r, &mut case, "case")
        .and_then(|()| Codec::u64(&mut r, &mut dim, "dimension"))
        .map_err(|_| bad(path, "case"))?;
    match dim {
        2 | 3 => Ok(Some((case, dim as usize))),
        _ => Err(bad(path, "dimension")),
    }
}

/// A malformed file, naming the part.
fn bad(path: &Path, what: &str) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line: 0,
        column: String::new(),
        message: format!("not a valid levels checkpoint ({what})"),
    }
}

/// The layout after the magic, once for both directions (as `checkpoint::walk`).
fn walk<C: Codec, const D: usize>(c: &mut C, ck: &mut LevelsCheckpoint<D>) -> Result<(), Fault> {
    text(c, &mut ck.case_toml, "case")?;
    let mut dim = D as u64;
    c.u64(&mut dim, "dimension")?;
    c.check(dim == D as u64, "dimension")?;
    seq(c, &mut ck.levels, "levels", level::<C, D>)?;
    books(c, &mut ck.books)?;
    let k = &mut ck.coupling;
    for x in [&mut k.corrected, &mut k.shepard, &mut k.no_support] {
        c.u64(x, "coupling")?;
    }
    placement(c, &mut ck.placement)?;
    c.u64(&mut ck.next_output, "outputs")?;
    c.u64(&mut ck.next_probe, "probes")?;
    seq(c, &mut ck.probe_rows, "probe rows", |c, row| {
        c.f64s(row, "probe rows")
    })?;
    seq(c, &mut ck.snapshots, "snapshots", |c, (t, name)| {
        scalar(c, t, "snapshots")?;
        text(c, name, "snapshots")
    })?;
    seq(c, &mut ck.excluded, "excluded", excluded::<C, D>)?;
    scalar(c, &mut ck.mass_start, "totals")?;
    c.f64s(&mut ck.momentum_start, "totals")?;
    c.check(ck.momentum_start.len() == D, "totals")?;
    c.u64(&mut ck.fluid_start, "totals")?;
    c.u64(&mut ck.fluid_max, "totals")
}

/// One level: time, steps, the particle arrays and accelerations, h_a, the refinement
/// bookkeeping, the next id (as u64) and the counters.
fn level<C: Codec, const D: usize>(c: &mut C, s: &mut LevelState<D>) -> Result<(), Fault> {
    scalar(c, &mut s.time, "level time")?;
    c.u64(&mut s.steps, "level steps")?;
    let p = &mut s.particles;
    particles(c, p, &mut s.acceleration)?;
    c.f64s(&mut p.support_radius, "support radii")?;
    refinements(c, &mut p.refinement)?;
    let n = p.position.len();
    c.check(
        p.support_radius.len() == n && p.refinement.len() == n,
        "array lengths",
    )?;
    let mut next_id = u64::from(s.next_id);
    c.u64(&mut next_id, "next id")?;
    s.next_id = u32::try_from(next_id).map_err(|_| Fault::Bad("next id"))?;
    let t = &mut s.stats;
    for x in [
        &mut t.particle_steps,
        &mut t.fluid_particle_steps,
        &mut t.active_particle_steps,
        &mut t.created,
        &mut t.removed,
        &mut t.excluded,
    ] {
        c.u64(x, "level counters")?;
    }
    Ok(())
}

/// The mass books: one list of their eight terms.
fn books<C: Codec>(c: &mut C, b: &mut MassBooks) -> Result<(), Fault> {
    let mut v = vec![
        b.initial,
        b.created,
        b.activated,
        b.deactivated,
        b.removed,
        b.excluded,
        b.removed_passive,
        b.excluded_passive,
    ];
    c.f64s(&mut v, "books")?;
    c.check(v.len() == 8, "books")?;
    if let [i, cr, a, d, r, e, rp, ep] = v[..] {
        *b = MassBooks {
            initial: i,
            created: cr,
            activated: a,
            deactivated: d,
            removed: r,
            excluded: e,
            removed_passive: rp,
            excluded_passive: ep,
        };
    }
    Ok(())
}

/// The zones' placement: a flag (0: fixed boxes), the next placement's time, per level its
/// blocks (D coordinates and the count each) and the history (six values a record).
fn placement<C: Codec, const D: usize>(
    c: &mut C,
    saved: &mut Option<SavedPlacement<D>>,
) -> Result<(), Fault> {
    let mut flag = u64::from(saved.is_some());
    c.u64(&mut flag, "placement")?;
    c.check(flag <= 1, "placement")?;
    if flag == 0 {
        *saved = None;
        return Ok(());
    }
    let s = saved.get_or_insert_with(SavedPlacement::default);
    scalar(c, &mut s.next_update, "placement")?;
    let mut lists: Vec<Vec<f64>> = s
        .blocks
        .iter()
        .map(|m| {
            m.iter()
                .flat_map(|(b, n)| b.iter().map(|&x| x as f64).chain([f64::from(*n)]))
                .collect()
        })
        .collect();
    seq(c, &mut lists, "placement blocks", |c, v| {
        c.f64s(v, "placement blocks")
    })?;
    if c.reading() {
        s.blocks = Vec::with_capacity(lists.len());
        for v in &lists {
            c.check(v.len().is_multiple_of(D + 1), "placement blocks")?;
            s.blocks.push(
                v.chunks_exact(D + 1)
                    .map(|e| (std::array::from_fn(|k| e[k] as i64), e[D] as u32))
                    .collect(),
            );
        }
    }
    let mut history: Vec<f64> = s
        .history
        .iter()
        .flat_map(|r| {
            [
                r.time,
                f64::from(r.level),
                r.flagged as f64,
                r.blocks as f64,
                r.boxes as f64,
                r.measure,
            ]
        })
        .collect();
    c.f64s(&mut history, "placement history")?;
    c.check(history.len().is_multiple_of(6), "placement history")?;
    if c.reading() {
        s.history = history
            .chunks_exact(6)
            .map(|e| ZoneRecord {
                time: e[0],
                level: e[1] as u8,
                flagged: e[2] as u64,
                blocks: e[3] as u64,
                boxes: e[4] as u64,
                measure: e[5],
            })
            .collect();
    }
    Ok(())
}
