//! Running a case: set-up or resume, the time loop with snapshots, probes and checkpoints,
//! fault handling, and the run summary.
//!
//! Output directory: `snapshot_NNNN.vtu` per output time with `snapshots.pvd`, `probes.csv`, `summary.json`,
//! `checkpoint.bin` (after every output and on interruption), figures. Every file is written
//! atomically. A NaN or a density outside the allowed deviation stops the run with the step,
//! time and particle, after writing the last good state as `snapshot_last_good.vtu`.

use super::adaptivity;
use super::checkpoint::{self, Checkpoint};
use super::run_files::{
    Before, Ending, Run, View, save_checkpoint, summarize, write_last_good, write_output,
};
use super::setup;
use super::summary::{RunStatus, RunSummary};
use super::{Solver, probes};
use crate::case::Case;
use crate::error::Error;
use crate::report::Section;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// How to run a case.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Output directory (created if missing).
    pub out: PathBuf,
    /// Continue from `out/checkpoint.bin` instead of starting at t = 0.
    pub resume: bool,
    /// Show a progress bar (only drawn when stderr is a terminal).
    pub progress: bool,
    /// Set to true (e.g. by a Ctrl-C handler) to stop after the current step with a checkpoint.
    pub stop: Option<Arc<AtomicBool>>,
    /// Write the figures at the end.
    pub figures: bool,
    /// Write each snapshot as one `.vtu` piece per MPI rank under a `.pvtu` index (a
    /// distributed run only; docs/mpi.md).
    pub pieces: bool,
    /// The largest tolerated imbalance of a distributed run's work (the largest rank's over
    /// the mean, minus one) before its pieces are cut anew; 0 cuts at every rebuild. Default
    /// 0.1.
    pub rebalance: f64,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            out: PathBuf::new(),
            resume: false,
            progress: false,
            stop: None,
            figures: false,
            pieces: false,
            rebalance: 0.1,
        }
    }
}

/// Run a case (dimension chosen by the case file).
pub fn run_case(case: &Case, options: &RunOptions) -> Result<RunSummary, Error> {
    if options.pieces {
        return Err(Error::InvalidInput(
            "--pieces writes one snapshot piece per MPI rank: run under mpirun with more than one rank"
                .into(),
        ));
    }
    let levels = case
        .file
        .adaptivity
        .as_ref()
        .is_some_and(|a| a.method == crate::case::Method::Levels);
    super::in_pool(|| match (case.file.dimension, levels) {
        (2, false) => run_dim::<2>(case, options),
        (_, false) => run_dim::<3>(case, options),
        (2, true) => super::levels_run::run_dim::<2>(case, options),
        (_, true) => super::levels_run::run_dim::<3>(case, options),
    })
}

/// Resume from `dir/checkpoint.bin` (the case stored in it, with an optional new end time): a
/// uniform run's checkpoint or a levels run's.
pub fn resume(
    dir: &Path,
    end_time: Option<f64>,
    options: &RunOptions,
) -> Result<RunSummary, Error> {
    let case = resumed_case(dir, end_time)?;
    run_case(
        &case,
        &RunOptions {
            resume: true,
            ..options.clone()
        },
    )
}

/// The case stored in `dir/checkpoint.bin` (a uniform run's or a levels run's), with an
/// optional new end time (s).
pub fn resumed_case(dir: &Path, end_time: Option<f64>) -> Result<Case, Error> {
    let path = checkpoint::path_in(dir);
    let case_toml = match super::levels_checkpoint::header(&path)? {
        Some((case_toml, _)) => case_toml,
        None => match checkpoint::dimension(&path)? {
            2 => Checkpoint::<2>::load(&path)?.case_toml.into_owned(),
            _ => Checkpoint::<3>::load(&path)?.case_toml.into_owned(),
        },
    };
    Case::parse(&case_toml, &path)?.with_overrides(None, end_time, None)
}

fn run_dim<const D: usize>(case: &Case, options: &RunOptions) -> Result<RunSummary, Error> {
    let start = Instant::now();
    let out = &options.out;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let (mut solver, mut run) = if options.resume {
        resumed::<D>(case, out)?
    } else {
        fresh::<D>(case)?
    };
    let before = Before {
        start,
        mass: solver.particles.fluid_mass(),
        steps: solver.steps,
        rebuilds: solver.rebuilds,
        particle_steps: run.totals.particle_steps,
        timings: solver.timings,
    };
    let loop_start = Instant::now();
    let ending = time_loop(case, options, &mut solver, &mut run)?;
    let loop_time = loop_start.elapsed().as_secs_f64();
    probes::write(case, &run.probe_rows, out)?;
    run.phases.neighbors = solver.timings.neighbors - before.timings.neighbors;
    run.phases.forces = solver.timings.forces - before.timings.forces;
    run.phases.integration = solver.timings.integration - before.timings.integration;
    let validation = if options.figures && ending.status == RunStatus::Completed {
        super::figures::write_all::<D>(case, &run.probe_rows, &run.snapshots, out, solver.kernel())?
    } else {
        super::validation::Validation::default()
    };
    let summary = summarize(
        case,
        &View::of(&solver),
        &run,
        &before,
        loop_time,
        &ending,
        validation,
    );
    super::summary::write(&summary, out)?;
    match ending.failure {
        Some((message, _)) => Err(Error::Simulation(message)),
        None => Ok(summary),
    }
}

/// The solver and the run's bookkeeping from the checkpoint in `out`.
fn resumed<const D: usize>(case: &Case, out: &Path) -> Result<(Solver<D>, Run), Error> {
    let prm = setup::params::<D>(case);
    let mut ck = Checkpoint::<D>::load(&checkpoint::path_in(out))?;
    let solver = Solver::from_state(
        prm,
        std::mem::take(&mut ck.particles).into_owned(),
        std::mem::take(&mut ck.acceleration).into_owned(),
        ck.time,
        ck.steps,
    )?;
    let run = Run::resumed(ck);
    Ok((solver, run))
}

/// The solver set up from the case at t = 0, with empty bookkeeping.
fn fresh<const D: usize>(case: &Case) -> Result<(Solver<D>, Run), Error> {
    let solver = setup::solver::<D>(case)?;
    let run = Run::fresh(&solver.particles);
    Ok((solver, run))
}

/// Step to the end time with probes and outputs when due; stops early on request (with a
/// checkpoint) or when a step fails.
fn time_loop<const D: usize>(
    case: &Case,
    options: &RunOptions,
    solver: &mut Solver<D>,
    run: &mut Run,
) -> Result<Ending, Error> {
    let out = &options.out;
    let adapt = setup::adaptivity_params::<D>(case);
    let o = &case.file.output;
    let end = o.end_time;
    let bar = super::progress::bar(options.progress, end, solver.time);
    let mut last_good = solver.particles.clone();
    let loop_start = Instant::now();
    let steps0 = solver.steps;
    // fluid particles in the next step (changes only at adaptations)
    let mut fluid_now = solver.particles.n_fluid() as u64;
    let mut ending = Ending {
        status: RunStatus::Completed,
        failure: None,
    };
    loop {
        let t = solver.time;
        if t >= run.next_probe as f64 * o.probe_interval - 1e-9 * o.probe_interval {
            let mut row = probes::row(case, solver);
            run.acquisition.fill(case, &mut row);
            run.probe_rows.push(row);
            run.next_probe = (t / o.probe_interval + 1e-9).floor() as u64 + 1;
        }
        let t_out = run.next_output as f64 * o.output_interval;
        if t >= t_out - 1e-9 * o.output_interval {
            write_output(case, &View::of(solver), run, out)?;
            // the state a resumed run starts from: cell order and neighbour lists rebuilt
            // from the checkpoint just written, so that the continuation is bitwise the same
            solver.refresh()?;
        }
        if t >= end * (1.0 - 1e-12) {
            break;
        }
        if options
            .stop
            .as_ref()
            .is_some_and(|s| s.load(Ordering::SeqCst))
        {
            let t0 = Instant::now();
            save_checkpoint(case, &View::of(solver), run, out)?;
            run.phases.output += t0.elapsed().as_secs_f64();
            ending.status = RunStatus::Interrupted;
            break;
        }
        let failure = advance(case, solver, run, &mut last_good, &mut fluid_now, out)?;
        if failure.is_some() {
            ending = Ending {
                status: RunStatus::Failed,
                failure,
            };
            break;
        }
        run.acquisition.add(case, solver, solver.time - t);
        if let Some(ap) = &adapt
            && solver.steps.is_multiple_of(ap.every)
        {
            let t0 = Instant::now();
            adaptivity::adapt(solver, ap, &mut run.adaptivity)?;
            run.phases.adaptivity += t0.elapsed().as_secs_f64();
            fluid_now = solver.particles.n_fluid() as u64;
            run.totals.fluid_max = run.totals.fluid_max.max(fluid_now);
        }
        let done = solver.steps - steps0;
        if done.is_multiple_of(50) {
            let rate = done as f64 / loop_start.elapsed().as_secs_f64().max(1e-9);
            bar.set_position((solver.time / end * 1000.0) as u64);
            bar.set_message(format!("t = {:.4} s, {rate:.0} steps/s", solver.time));
        }
    }
    bar.finish_and_clear();
    Ok(ending)
}

/// One step, landing on the next output time, then the exclusion of lost particles. A failed
/// step writes the last good state (`last_good`, restored into the solver) as
/// `snapshot_last_good.vtu`; returns the failure's message and the time of the last good
/// state, or the exclusion's failure.
fn advance<const D: usize>(
    case: &Case,
    solver: &mut Solver<D>,
    run: &mut Run,
    last_good: &mut super::Particles<D>,
    fluid_now: &mut u64,
    out: &Path,
) -> Result<Option<(String, f64)>, Error> {
    let o = &case.file.output;
    let t = solver.time;
    let target = (run.next_output as f64 * o.output_interval).min(o.end_time);
    let mut dt = solver.stable_dt();
    let land = t + dt >= target - 1e-9 * dt;
    if land {
        dt = target - t;
    }
    last_good.clone_from(&solver.particles);
    let n_all = solver.particles.len() as u64;
    if let Err(e) = solver.step(dt) {
        let message = write_last_good(out, last_good, &e)?;
        // the summary describes the last good state; probes up to it are kept
        solver.particles = std::mem::take(last_good);
        return Ok(Some((message, t)));
    }
    if land {
        solver.time = target;
    }
    run.totals.particle_steps += n_all;
    run.totals.fluid_particle_steps += *fluid_now;
    let excluded = super::exclusion::exclude_and_record(case, solver, &mut run.totals, fluid_now)?;
    Ok(excluded.map(|message| (message, solver.time)))
}

/// Run the Colagrossi dam break (the paper's Sec. III-D case, compiled in) at H/dx =
/// `resolution` into `out_dir`, with figures, and describe it for the `reproduce` report.
pub fn reproduce_section(out_dir: &Path, resolution: f64) -> Result<Section, Error> {
    reproduce_case_section(
        crate::case::COLAGROSSI,
        Path::new("cases/dambreak_colagrossi_2d.toml"),
        out_dir,
        resolution,
    )
}

/// Run a case given as TOML text (`path` only names it in messages) at `resolution` (H/dx)
/// into `out_dir`, with figures, and return its report section.
pub fn reproduce_case_section(
    toml: &str,
    path: &Path,
    out_dir: &Path,
    resolution: f64,
) -> Result<Section, Error> {
    let case = Case::parse(toml, path)?.with_overrides(Some(resolution), None, None)?;
    let options = RunOptions {
        out: out_dir.to_path_buf(),
        figures: true,
        ..Default::default()
    };
    let s = run_case(&case, &options)?;
    super::figures::section(&case, &s, out_dir)
}
