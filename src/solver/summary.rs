//! The run summary (`summary.json`) and its parts.

use serde::Serialize;

/// Wall time per phase (s).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct PhaseTimes {
    /// Verlet list rebuilds (cell list, reordering).
    pub neighbors: f64,
    /// First half kick with continuity, walls, momentum (with the step pairs' kernel values).
    pub forces: f64,
    /// Drift with the EOS and the displacement check, closing kick with the time-step maxima
    /// and the health check.
    pub integration: f64,
    /// Moments diagnostics and criterion flags at the outputs.
    pub criterion: f64,
    /// Snapshots, probes, checkpoints.
    pub output: f64,
    /// Adaptation (criterion, split, merge, shifting, pair-list refresh).
    pub adaptivity: f64,
}

/// What a run did (also written as `summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    /// Case name.
    pub case: String,
    /// `completed`, `interrupted` (Ctrl-C, with a checkpoint) or `failed` (a step failed; the
    /// summary describes the last good state).
    pub status: String,
    /// Dimension.
    pub dimension: usize,
    /// Particle spacing dx (m).
    pub spacing: f64,
    /// Support radius h (m).
    pub support_radius: f64,
    /// Kernel name.
    pub kernel: String,
    /// Fluid particles.
    pub n_fluid: usize,
    /// Wall particles.
    pub n_wall: usize,
    /// Steps taken in total.
    pub steps: u64,
    /// Steps taken by this invocation.
    pub steps_this_run: u64,
    /// Verlet-list rebuilds in this invocation (cell list and reordering; a rebuild is due
    /// when a particle moved more than half the skin, after adaptations and after outputs).
    pub neighbor_rebuilds: u64,
    /// Simulated time reached (s).
    pub time: f64,
    /// Wall time of this invocation (s).
    pub wall_time: f64,
    /// Σ over this invocation's steps of the (fluid + wall) particles in the step / wall time of
    /// the time loop.
    pub particle_steps_per_second: f64,
    /// Wall time per phase (s).
    pub phases: PhaseTimes,
    /// Total fluid mass at the start of this invocation and at its end (kg per m^{3−D}).
    pub fluid_mass: [f64; 2],
    /// Particles split since t = 0.
    pub splits: u64,
    /// Merge events (families or pairs coalescing) since t = 0.
    pub merges: u64,
    /// Fluid particles at t = 0, at the end and the largest count seen.
    pub fluid_count: FluidCount,
    /// Σ over steps since t = 0 of the particles (fluid and wall) in the step.
    pub particle_steps: u64,
    /// Σ over steps since t = 0 of the fluid particles in the step.
    pub fluid_particle_steps: u64,
    /// Fluid mass at t = 0 and at the end (kg per m^{3−D}).
    pub mass: [f64; 2],
    /// Fluid linear momentum at t = 0 and at the end (kg m/s per m^{3−D}).
    pub momentum: [Vec<f64>; 2],
    /// Fluid particles outside the tank's bounding box (walls extended to infinity upward).
    pub particles_outside: usize,
    /// Fluid particles excluded since t = 0: they left the tank (beyond a wall's outer face or
    /// below the floor) or ended inside a wall, and were removed from the run.
    pub excluded: usize,
    /// Their mass (kg per m^{3−D}): `mass[0]` = `mass[1]` + `excluded_mass` up to rounding.
    pub excluded_mass: f64,
    /// Each excluded particle: id, time, position, velocity, mass.
    pub excluded_particles: Vec<super::checkpoint::Excluded>,
    /// Why the run failed (status `failed`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// Comparison with experiments, when the case has reference data.
    pub validation: super::validation::Validation,
}

/// Fluid particle counts of a run.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct FluidCount {
    /// At t = 0.
    pub start: u64,
    /// At the end.
    pub end: u64,
    /// Largest count seen.
    pub max: u64,
}
