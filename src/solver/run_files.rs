//! What a run writes of its state, shared by the single-process driver and the distributed
//! run (whose rank 0 holds a gathered copy of the particles): the snapshot with its moments,
//! the checkpoint, and the summary; with the run's bookkeeping besides the solver.

use super::checkpoint::{self, Checkpoint, Totals};
use super::setup;
use super::summary::{FluidCount, PhaseTimes, RunStatus, RunSummary};
use super::{Solver, output, probes};
use crate::case::Case;
use crate::error::Error;
use crate::kernel::Kernel;
use crate::solver::adaptivity;
use crate::solver::particles::Particles;
use std::borrow::Cow;
use std::path::Path;
use std::time::Instant;

/// What the run's files read of the solver's state: the particles in the solver's order with
/// the accelerations of the last evaluation, the time and the counters.
pub(crate) struct View<'a, const D: usize> {
    pub(crate) particles: &'a Particles<D>,
    pub(crate) acceleration: &'a [[f64; D]],
    pub(crate) kernel: &'a Kernel<D>,
    pub(crate) time: f64,
    pub(crate) steps: u64,
    pub(crate) rebuilds: u64,
}

impl<'a, const D: usize> View<'a, D> {
    /// `solver`'s time, counters and kernel with other particles (a distributed run's, gathered
    /// on rank 0).
    #[cfg(feature = "mpi")]
    pub(crate) fn with_particles(
        solver: &'a Solver<D>,
        particles: &'a Particles<D>,
        acceleration: &'a [[f64; D]],
    ) -> Self {
        Self {
            particles,
            acceleration,
            ..Self::of(solver)
        }
    }

    /// The view of a single-process solver.
    pub(crate) fn of(solver: &'a Solver<D>) -> Self {
        Self {
            particles: &solver.particles,
            acceleration: solver.acceleration(),
            kernel: solver.kernel(),
            time: solver.time,
            steps: solver.steps,
            rebuilds: solver.rebuilds,
        }
    }
}

/// The run's mutable bookkeeping besides the solver.
pub(crate) struct Run {
    pub(crate) next_output: u64,
    pub(crate) next_probe: u64,
    pub(crate) probe_rows: Vec<Vec<f64>>,
    /// The running sums of the sensors with a sample rate since the last probe row.
    pub(crate) acquisition: super::sensors::Acquisition,
    pub(crate) snapshots: Vec<(f64, String)>,
    pub(crate) phases: PhaseTimes,
    pub(crate) adaptivity: adaptivity::State,
    pub(crate) totals: Totals,
}

impl Run {
    /// The bookkeeping of a run starting at t = 0 with the particles `p`.
    pub(crate) fn fresh<const D: usize>(p: &Particles<D>) -> Self {
        let n_fluid = p.n_fluid() as u64;
        let totals = Totals {
            fluid_start: n_fluid,
            fluid_max: n_fluid,
            mass_start: p.fluid_mass(),
            momentum_start: p.fluid_momentum().to_vec(),
            ..Default::default()
        };
        let max_id = p.id.iter().copied().max().unwrap_or(0);
        Self {
            next_output: 0,
            next_probe: 0,
            probe_rows: Vec::new(),
            acquisition: Default::default(),
            snapshots: Vec::new(),
            phases: PhaseTimes::default(),
            adaptivity: adaptivity::State::new(max_id),
            totals,
        }
    }

    /// The bookkeeping stored in a checkpoint.
    pub(crate) fn resumed<const D: usize>(ck: Checkpoint<'_, D>) -> Self {
        Self {
            next_output: ck.next_output,
            next_probe: ck.next_probe,
            probe_rows: ck.probe_rows.into_owned(),
            acquisition: super::sensors::Acquisition {
                sums: ck.acquisition.into_owned(),
            },
            snapshots: ck.snapshots.into_owned(),
            phases: PhaseTimes::default(),
            adaptivity: ck.adaptivity.into_owned(),
            totals: ck.totals.into_owned(),
        }
    }
}

/// The state at the start of this invocation, for the summary's per-invocation figures.
pub(crate) struct Before {
    pub(crate) start: Instant,
    pub(crate) mass: f64,
    pub(crate) steps: u64,
    pub(crate) rebuilds: u64,
    pub(crate) particle_steps: u64,
    pub(crate) timings: super::Timings,
}

/// How the time loop ended: the status and, for a failed run, the message and the time of the
/// last good state.
pub(crate) struct Ending {
    pub(crate) status: RunStatus,
    pub(crate) failure: Option<(String, f64)>,
}

/// The summary of the run as it ended.
pub(crate) fn summarize<const D: usize>(
    case: &Case,
    solver: &View<'_, D>,
    run: &Run,
    before: &Before,
    loop_time: f64,
    ending: &Ending,
    validation: super::validation::Validation,
) -> RunSummary {
    let prm = setup::params::<D>(case);
    let p = &solver.particles;
    let n_fluid = p.n_fluid();
    let tank = setup::geometry::<D>(case).tank_size();
    let outside_tank =
        |x: &[f64; D]| (0..D - 1).any(|k| x[k] < 0.0 || x[k] > tank[k]) || x[D - 1] < 0.0;
    let outside = (0..p.len())
        .filter(|&a| !p.is_wall[a] && outside_tank(&p.position[a]))
        .count();
    RunSummary {
        case: case.file.name.clone(),
        status: ending.status,
        dimension: D,
        spacing: prm.spacing,
        support_radius: prm.support_radius,
        kernel: prm.kernel.name().into(),
        n_fluid,
        n_wall: p.len() - n_fluid,
        steps: solver.steps,
        steps_this_run: solver.steps - before.steps,
        neighbor_rebuilds: solver.rebuilds - before.rebuilds,
        time: ending.failure.as_ref().map_or(solver.time, |f| f.1),
        wall_time: before.start.elapsed().as_secs_f64(),
        particle_steps_per_second: (run.totals.particle_steps - before.particle_steps) as f64
            / loop_time.max(1e-12),
        phases: run.phases,
        fluid_mass: [before.mass, p.fluid_mass()],
        splits: run.adaptivity.splits,
        merges: run.adaptivity.merges,
        fluid_count: FluidCount {
            start: run.totals.fluid_start,
            end: n_fluid as u64,
            max: run.totals.fluid_max.max(n_fluid as u64),
        },
        particle_steps: run.totals.particle_steps,
        fluid_particle_steps: run.totals.fluid_particle_steps,
        mass: [run.totals.mass_start, p.fluid_mass()],
        momentum: [
            run.totals.momentum_start.clone(),
            p.fluid_momentum().to_vec(),
        ],
        particles_outside: outside,
        excluded: run.totals.excluded.len(),
        excluded_mass: run.totals.excluded_mass(),
        excluded_by: super::exclusion::ExclusionTally::of(
            &sphmoments_core::solver::setup::geometry::<D>(case).walls(),
            &run.totals.excluded,
        ),
        excluded_particles: run.totals.excluded.clone(),
        failure: ending.failure.as_ref().map(|f| f.0.clone()),
        validation,
        levels: None,
    }
}

pub(crate) fn write_output<const D: usize>(
    case: &Case,
    solver: &View<'_, D>,
    run: &mut Run,
    out: &Path,
) -> Result<(), Error> {
    let t0 = Instant::now();
    // rows in id order, the moments of that copy: the file does not depend on the order in
    // which the solver holds its particles
    let p = &output::in_id_order(solver.particles);
    let moments = if case.file.output.moments {
        let diag = output::diagnostics(p, solver.kernel)?;
        let flags = output::criterion_flags(p, &diag, solver.kernel.support_radius())?;
        Some((diag, flags))
    } else {
        None
    };
    let t1 = Instant::now();
    let table = output::snapshot_table(p, moments.as_ref().map(|(d, f)| (d, f)));
    let stem = out.join(format!("snapshot_{:04}", run.next_output));
    let path = output::write_snapshot(&stem, &p.position, &table)?;
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    run.snapshots.push((solver.time, name));
    if let Some((diag, flags)) = &moments {
        let o = &case.file.output;
        if run.next_output == (0.25 * o.end_time / o.output_interval).round() as u64 {
            super::figures::write_moments_data(p, diag, flags, &out.join("fig_moments.csv"))?;
        }
    }
    run.next_output += 1;
    probes::write_with_series(case, &run.probe_rows, &run.snapshots, out)?;
    save_checkpoint(case, solver, run, out)?;
    run.phases.criterion += (t1 - t0).as_secs_f64();
    run.phases.output += t1.elapsed().as_secs_f64();
    Ok(())
}

pub(crate) fn save_checkpoint<const D: usize>(
    case: &Case,
    solver: &View<'_, D>,
    run: &Run,
    out: &Path,
) -> Result<(), Error> {
    Checkpoint {
        case_toml: case.to_toml().into(),
        time: solver.time,
        steps: solver.steps,
        next_output: run.next_output,
        next_probe: run.next_probe,
        particles: Cow::Borrowed(solver.particles),
        acceleration: Cow::Borrowed(solver.acceleration),
        probe_rows: Cow::Borrowed(&run.probe_rows),
        snapshots: Cow::Borrowed(&run.snapshots),
        adaptivity: Cow::Borrowed(&run.adaptivity),
        totals: Cow::Borrowed(&run.totals),
        acquisition: Cow::Borrowed(&run.acquisition.sums),
    }
    .save(&checkpoint::path_in(out))
}

/// Write `last_good` (the state before a failed step) as `out/snapshot_last_good.vtu`, in id
/// order; the failure's message: `error` and where the state went.
pub(crate) fn write_last_good<const D: usize>(
    out: &Path,
    last_good: &Particles<D>,
    error: &Error,
) -> Result<String, Error> {
    let stem = out.join("snapshot_last_good");
    let by_id = output::in_id_order(last_good);
    let path = output::write_snapshot(
        &stem,
        &by_id.position,
        &output::snapshot_table(&by_id, None),
    )?;
    Ok(format!(
        "{error}; last good state written to {}",
        path.display()
    ))
}
