//! Checkpoints: the complete solver state for a bitwise resume, in the file of
//! `super::checkpoint_file` (magic `SPHMCKP3`, the format version, then postcard).
//!
//! The state is the serde form of [`Checkpoint`], its fields in order: the case TOML, the
//! scalars (time, steps, next output and probe indices), every particle array in its current
//! (cell-sorted) order (with h_a and the refinement bookkeeping: the serde form of
//! [`Particles`]), the accelerations of the last evaluation, the probe history, the snapshot
//! list, the adaptivity state (counters, next id, lineage) and the run totals (particle-steps,
//! fluid counts, start mass and momentum, the excluded particles), and the running sums of the
//! sensors with a sample rate (empty without such sensors). Restoring all of it makes a
//! resumed run bitwise identical to an uninterrupted one. The parts a run holds are borrowed
//! (`Cow`) when it saves, so a save copies none of them.
//!
//! The checkpoints of a run with resolution levels (`super::levels_checkpoint`, magic
//! `SPHMLVL3`) are in the same file; this loader refuses them by their magic.

use super::adaptivity;
use super::checkpoint_file::{self, Fault, Kind, check};
use super::particles::Particles;
use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// Everything needed to continue a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint<'a, const D: usize> {
    /// The case, as TOML text (with command-line overrides applied).
    pub case_toml: Cow<'a, str>,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Index of the next snapshot.
    pub next_output: u64,
    /// Index of the next probe sample.
    pub next_probe: u64,
    /// Particles.
    pub particles: Cow<'a, Particles<D>>,
    /// dv/dt of the last evaluation (m/s²).
    #[serde(with = "super::serde_arrays::points")]
    pub acceleration: Cow<'a, [[f64; D]]>,
    /// Probe rows written so far (probes.csv).
    pub probe_rows: Cow<'a, [Vec<f64>]>,
    /// Snapshots written so far: (time in s, file name).
    pub snapshots: Cow<'a, [(f64, String)]>,
    /// Adaptivity state.
    pub adaptivity: Cow<'a, adaptivity::State>,
    /// Run totals since t = 0.
    pub totals: Cow<'a, Totals>,
    /// The running sums of the sensors with a sample rate since the last probe row
    /// (`super::sensors::Acquisition`); empty without such sensors.
    pub acquisition: Cow<'a, [f64]>,
}

/// Totals of a run since t = 0, kept across `--resume`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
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
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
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

impl<const D: usize> Checkpoint<'_, D> {
    /// Write atomically to `path`, streaming the state (borrowed parts included) into the file.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        checkpoint_file::write(path, Kind::Uniform, D, self)
    }
}

impl<const D: usize> Checkpoint<'static, D> {
    /// Read a checkpoint written by [`Checkpoint::save`] (of dimension D), refusing a file that
    /// is not one (see `super::checkpoint_file`) with the reason in the message.
    pub fn load(path: &Path) -> Result<Self, Error> {
        checkpoint_file::read(path, Kind::Uniform, D, |ck: &Self| ck.consistent())
    }

    /// Every particle array as long as the positions, D values in every vector.
    fn consistent(&self) -> Result<(), Fault> {
        check(
            particles_consistent(&self.particles, &self.acceleration),
            "array lengths",
        )?;
        check(self.totals.momentum_start.len() == D, "totals")?;
        excluded_consistent::<D>(&self.totals.excluded)
    }
}

/// Every array of `p`, and `acceleration`, as long as the positions.
pub(super) fn particles_consistent<const D: usize>(
    p: &Particles<D>,
    acceleration: &[[f64; D]],
) -> bool {
    let n = p.position.len();
    [
        p.velocity.len(),
        p.density.len(),
        p.pressure.len(),
        p.mass.len(),
        p.is_wall.len(),
        p.id.len(),
        p.support_radius.len(),
        p.refinement.len(),
        acceleration.len(),
    ]
    .iter()
    .all(|&l| l == n)
}

/// D values in the position and velocity of every excluded particle.
pub(super) fn excluded_consistent<const D: usize>(excluded: &[Excluded]) -> Result<(), Fault> {
    check(
        excluded
            .iter()
            .all(|e| e.position.len() == D && e.velocity.len() == D),
        "excluded",
    )
}

/// The checkpoint file of an output directory.
pub fn path_in(dir: &Path) -> PathBuf {
    dir.join("checkpoint.bin")
}

/// Dimension stored in a checkpoint file (2 or 3), read from its header.
pub fn dimension(path: &Path) -> Result<usize, Error> {
    let bytes = checkpoint_file::bytes(path)?;
    checkpoint_file::head::<()>(&bytes, Kind::Uniform)
        .map(|(dimension, ())| dimension)
        .map_err(|f| f.at(path, Kind::Uniform))
}
