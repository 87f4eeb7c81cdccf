//! Checkpoints of a run with resolution levels: every level's state and the run's bookkeeping
//! for a bitwise resume, in the file of `super::checkpoint_file` (magic `SPHMLVL3`, the
//! format version, then postcard).
//!
//! The state is the serde form of [`LevelsCheckpoint`], its fields in order: the case TOML
//! (first, so that [`header`] reads it alone), then per level its time, steps, particle arrays
//! in their stored order (with h_a and the refinement bookkeeping), the accelerations of the
//! last evaluation, the next fresh id and the counters; the active mass books, the coupling
//! counts; the zones' placement (none for fixed boxes, else the next placement's time, each
//! level's blocks with their unflagged counts and the zone history); the next output and probe
//! indices, the probe rows, the snapshot list, the excluded particles and the run totals
//! (active mass, momentum and particle count at t = 0, the largest active count). The parts a
//! run holds are borrowed (`Cow`) when it saves.
//!
//! The particles' booked active status is not stored: at the end of every step it is the
//! status their positions give, so [`crate::solver::levels::Levels::restore`] rebuilds it.
//! The uniform loader ([`super::checkpoint::Checkpoint::load`]) refuses these files by their
//! magic, and [`LevelsCheckpoint::load`] refuses the uniform ones, each with a message.

use super::checkpoint::{Excluded, excluded_consistent, particles_consistent};
use super::checkpoint_file::{self, Fault, Kind, check};
use super::levels::LevelStats;
use super::levels::books::MassBooks;
use super::levels::coupling::CouplingCounts;
use super::levels::placement::{Block, ZoneRecord};
use super::particles::Particles;
use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::Path;

/// The saved state of one level.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LevelState<'a, const D: usize> {
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// The level's particles (fluid, passive and walls).
    pub particles: Cow<'a, Particles<D>>,
    /// dv/dt of the last evaluation (m/s²).
    #[serde(with = "super::serde_arrays::points")]
    pub acceleration: Cow<'a, [[f64; D]]>,
    /// The next fresh particle id of the level.
    pub next_id: u32,
    /// The level's counters since t = 0.
    pub stats: LevelStats,
}

/// The saved state of the zones' placement (the core's `Placer`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SavedPlacement<'a, const D: usize> {
    /// Time of the next placement (s).
    pub next_update: f64,
    /// Per level above the base: the blocks and their unflagged placements.
    #[serde(with = "blocks")]
    pub blocks: Cow<'a, [BTreeMap<Block<D>, u32>]>,
    /// Every placement since t = 0.
    pub history: Cow<'a, [ZoneRecord]>,
}

/// Everything needed to continue a levels run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LevelsCheckpoint<'a, const D: usize> {
    /// The case, as TOML text (with command-line overrides applied).
    pub case_toml: Cow<'a, str>,
    /// Level 0 (base) first.
    pub levels: Vec<LevelState<'a, D>>,
    /// The active mass books (kg per m^{3−D}).
    pub books: MassBooks,
    /// What the coupling passes did since t = 0.
    pub coupling: CouplingCounts,
    /// The zones' placement (`None`: fixed boxes).
    pub placement: Option<SavedPlacement<'a, D>>,
    /// Index of the next snapshot.
    pub next_output: u64,
    /// Index of the next probe sample.
    pub next_probe: u64,
    /// Probe rows written so far (probes.csv).
    pub probe_rows: Cow<'a, [Vec<f64>]>,
    /// Snapshots written so far: (time in s, file name).
    pub snapshots: Cow<'a, [(f64, String)]>,
    /// Fluid particles excluded so far, in the order of exclusion.
    pub excluded: Cow<'a, [Excluded]>,
    /// Active fluid mass at t = 0 (kg per m^{3−D}).
    pub mass_start: f64,
    /// Active fluid momentum at t = 0 (kg m/s per m^{3−D}), D values.
    pub momentum_start: Vec<f64>,
    /// Active fluid particles at t = 0.
    pub fluid_start: u64,
    /// Largest active fluid particle count seen.
    pub fluid_max: u64,
}

impl<const D: usize> LevelsCheckpoint<'_, D> {
    /// Write atomically to `path`, streaming the state (borrowed parts included) into the file.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        checkpoint_file::write(path, Kind::Levels, D, self)
    }
}

impl<const D: usize> LevelsCheckpoint<'static, D> {
    /// Read a checkpoint written by [`LevelsCheckpoint::save`] (of dimension D), refusing a
    /// file that is not one with the reason in the message.
    pub fn load(path: &Path) -> Result<Self, Error> {
        checkpoint_file::read(path, Kind::Levels, D, |ck: &Self| ck.consistent())
    }

    /// Every level's arrays as long as its positions, D values in every vector.
    fn consistent(&self) -> Result<(), Fault> {
        for l in &self.levels {
            check(
                particles_consistent(&l.particles, &l.acceleration),
                "array lengths",
            )?;
        }
        check(self.momentum_start.len() == D, "totals")?;
        excluded_consistent::<D>(&self.excluded)
    }
}

/// The case TOML and the dimension (2 or 3) of the levels checkpoint at `path`; `None` when
/// the file is not one of any version (a uniform checkpoint, or no checkpoint at all).
pub fn header(path: &Path) -> Result<Option<(String, usize)>, Error> {
    let bytes = checkpoint_file::bytes(path)?;
    if checkpoint_file::kind_of(&bytes) != Some(Kind::Levels) {
        return Ok(None);
    }
    let (dimension, case) = checkpoint_file::head::<String>(&bytes, Kind::Levels)
        .map_err(|f| f.at(path, Kind::Levels))?;
    Ok(Some((case, dimension)))
}

/// The placement's blocks: per level above the base a map from the block's D coordinates
/// (a tuple) to its count.
mod blocks {
    use super::super::serde_arrays::Array;
    use super::Block;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use std::borrow::Cow;
    use std::collections::BTreeMap;

    /// One level's blocks, borrowed.
    struct Level<'m, const D: usize>(&'m BTreeMap<Block<D>, u32>);

    impl<const D: usize> Serialize for Level<'_, D> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            s.collect_map(self.0.iter().map(|(b, n)| (Array(*b), n)))
        }
    }

    pub(super) fn serialize<S: Serializer, const D: usize>(
        levels: &[BTreeMap<Block<D>, u32>],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        s.collect_seq(levels.iter().map(Level))
    }

    pub(super) fn deserialize<'de, 'a, De: Deserializer<'de>, const D: usize>(
        d: De,
    ) -> Result<Cow<'a, [BTreeMap<Block<D>, u32>]>, De::Error> {
        let levels = Vec::<BTreeMap<Array<i64, D>, u32>>::deserialize(d)?;
        Ok(levels
            .into_iter()
            .map(|m| m.into_iter().map(|(Array(b), n)| (b, n)).collect())
            .collect())
    }
}
