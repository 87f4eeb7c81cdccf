//! `mpirun -n P sphmoments run case.toml`: the solver's run on P MPI ranks, with the files of
//! the single-process run (docs/mpi.md, "The solver on several ranks").
//!
//! Every rank builds the case's particles (or reads the checkpoint) and keeps a share; the first
//! rebuild hands every particle to its owner ([`halo::CurveHalo`]: pieces of the cell curve of
//! equal work, the ghosts around them). Each rank steps its part
//! ([`crate::solver::Solver::step_shared`]), every collective decision taken on all particles.
//! Rank 0 gathers, in the single-process run's particle order, what the files need: the
//! particles near the probes and gauges at every probe row, all particles at every output
//! (snapshot, moments, criterion, checkpoint) and at the end (summary, figures). So probes.csv,
//! the snapshots, the checkpoint and the summary's figures are those of the single-process run,
//! bit for bit, on any number of ranks, and a checkpoint resumes on any number of ranks or
//! without MPI. Split-and-merge adaptations are planned on rank 0 on the gathered set and
//! shared out again (module `adapt`); resolution levels are refused. Rank 0 also writes
//! `mpi.json`: per rank its particles, ghosts, work balance and the time in the halo's messages
//! (module `report`).

mod adapt;
pub mod halo;
mod pieces;
mod probes;
mod report;
pub mod state;

use super::Comm;
use crate::case::{Case, Method};
use crate::error::Error;
use crate::solver::checkpoint::{self, Checkpoint};
use crate::solver::run_files::{
    Before, Ending, Run, View, save_checkpoint, summarize, write_last_good, write_output,
};
use crate::solver::summary::{RunStatus, RunSummary};
use crate::solver::{LostParticle, Particles, RunOptions, Solver, setup};
use halo::{Balance, CurveHalo};
use state::Packed;
use std::sync::atomic::Ordering;
use std::time::Instant;

/// Run a case on all ranks (collective); rank 0 writes the files and returns the summary, the
/// other ranks `None`. Every MPI call is made on the calling thread; the steps' loops use
/// rayon's global pool (`RAYON_NUM_THREADS` threads per rank). Call it inside
/// [`crate::solver::in_pool`] (the command line does) for the single-process run's
/// busy-waiting pool.
pub fn run_case(
    comm: &Comm,
    case: &Case,
    options: &RunOptions,
) -> Result<Option<RunSummary>, Error> {
    comm.agree(supported(case))?;
    match case.file.dimension {
        2 => run_dim::<2>(comm, case, options),
        _ => run_dim::<3>(comm, case, options),
    }
}

/// Cases the distributed run does not take yet: resolution levels.
fn supported(case: &Case) -> Result<(), Error> {
    let levels = (case.file.adaptivity.as_ref()).is_some_and(|a| a.method == Method::Levels);
    if levels {
        return Err(Error::InvalidInput(
            "cases with [adaptivity] method = \"levels\" do not run on more than one MPI rank yet; run them without mpirun"
                .into(),
        ));
    }
    Ok(())
}

/// This rank's share of a particle set every rank holds: every P-th particle (the first
/// repartition hands each to its owner).
fn share<const D: usize>(
    comm: &Comm,
    mut p: Particles<D>,
    mut acceleration: Vec<[f64; D]>,
) -> (Particles<D>, Vec<[f64; D]>) {
    let keep: Vec<bool> = (0..p.len())
        .map(|a| a % comm.size() == comm.rank())
        .collect();
    p.retain(&keep);
    if !acceleration.is_empty() {
        crate::io::retain_rows(&mut acceleration, &keep);
    }
    (p, acceleration)
}

/// Particles with their accelerations.
type Gathered<const D: usize> = (Particles<D>, Vec<[f64; D]>);

/// The particles this rank owns, gathered on rank 0 in the single-process order (rank by rank,
/// each in its order), with their accelerations; `None` on the other ranks.
fn gather<const D: usize>(
    comm: &Comm,
    p: &Particles<D>,
    acceleration: &[[f64; D]],
    keep: &[bool],
) -> Result<Option<Gathered<D>>, Error> {
    let packed = Packed::of(p, acceleration, None, keep);
    Ok(comm.gather_to_root(packed.words())?.map(|(words, _)| {
        let all = Packed::from_words(words, packed.width());
        let mut p = Particles::default();
        let mut acc = Vec::new();
        all.unpack(&mut p, &mut acc);
        (p, acc)
    }))
}

fn run_dim<const D: usize>(
    comm: &Comm,
    case: &Case,
    options: &RunOptions,
) -> Result<Option<RunSummary>, Error> {
    let start = Instant::now();
    let out = &options.out;
    if comm.is_root() {
        comm.agree(std::fs::create_dir_all(out).map_err(|e| Error::io(out, e)))?;
    } else {
        comm.agree(Ok(()))?;
    }
    let balance = Balance {
        threshold: options.rebalance,
    };
    let mut halo = CurveHalo::<D>::new(comm, balance);
    let prm = setup::params::<D>(case);
    let (mut solver, mut run, mass) = if options.resume {
        let mut ck = comm.agree(Checkpoint::<D>::load(&checkpoint::path_in(out)))?;
        let all = std::mem::take(&mut ck.particles).into_owned();
        let mass = all.fluid_mass();
        let (p, acc) = share(comm, all, std::mem::take(&mut ck.acceleration).into_owned());
        let (time, steps) = (ck.time, ck.steps);
        let run = Run::resumed(ck);
        let solver = Solver::from_state_shared(prm, p, acc, time, steps, &mut halo);
        (comm.agree(solver)?, run, mass)
    } else {
        let all = comm.agree(setup::build(
            &setup::geometry::<D>(case),
            &prm.eos,
            case.file.fluid.gravity,
        ))?;
        let run = Run::fresh(&all);
        let mass = all.fluid_mass();
        let (p, acc) = share(comm, all, Vec::new());
        let mut solver = comm.agree(Solver::from_state_shared(prm, p, acc, 0.0, 0, &mut halo))?;
        comm.agree(solver.evaluate_shared(&mut halo))?;
        (solver, run, mass)
    };
    let before = Before {
        start,
        mass,
        steps: solver.steps,
        rebuilds: solver.rebuilds,
        particle_steps: run.totals.particle_steps,
        timings: solver.timings,
    };
    let loop_start = Instant::now();
    let mut looped = Loop {
        comm,
        case,
        options,
        halo,
        last_good: (Particles::default(), Vec::new()),
        removed: false,
    };
    let ending = looped.time_loop(&mut solver, &mut run)?;
    let loop_time = loop_start.elapsed().as_secs_f64();
    let Loop {
        halo, last_good, ..
    } = looped;
    // the summary describes the last good state of a failed run, as the single-process one
    let (set, owned, acc): (&Particles<D>, Vec<bool>, &[[f64; D]]) =
        if ending.status == RunStatus::Failed {
            (&last_good.0, last_good.1.clone(), &[])
        } else {
            let owned = crate::solver::halo::Halo::owned(&halo).to_vec();
            (&solver.particles, owned, solver.acceleration())
        };
    let gathered = gather(comm, set, acc, &owned)?;
    let summary = if let Some((p, acc)) = &gathered {
        let view = View::with_particles(&solver, p, acc);
        finish(
            case, options, &view, &mut run, &solver, &before, loop_time, &ending,
        )
    } else {
        Ok(None)
    };
    let summary = comm.agree(summary)?;
    let report = report::write(comm, &halo, &solver, loop_time, out);
    comm.agree(report)?;
    match ending.failure {
        Some((message, _)) => Err(Error::Simulation(message)),
        None => Ok(summary),
    }
}

/// Rank 0's end of the run: probes.csv, the figures, summary.json.
#[allow(clippy::too_many_arguments)]
fn finish<const D: usize>(
    case: &Case,
    options: &RunOptions,
    view: &View<'_, D>,
    run: &mut Run,
    solver: &Solver<D>,
    before: &Before,
    loop_time: f64,
    ending: &Ending,
) -> Result<Option<RunSummary>, Error> {
    let out = &options.out;
    crate::solver::probes::write(case, &run.probe_rows, out)?;
    run.phases.neighbors = solver.timings.neighbors - before.timings.neighbors;
    run.phases.forces = solver.timings.forces - before.timings.forces;
    run.phases.integration = solver.timings.integration - before.timings.integration;
    let validation = if options.figures && ending.status == RunStatus::Completed {
        crate::solver::figures::write_all::<D>(
            case,
            &run.probe_rows,
            &run.snapshots,
            out,
            view.kernel,
        )?
    } else {
        crate::solver::validation::Validation::default()
    };
    let summary = summarize(case, view, run, before, loop_time, ending, validation);
    crate::solver::summary::write(&summary, out)?;
    Ok(Some(summary))
}

/// The time loop's state besides the solver and the bookkeeping.
struct Loop<'a, 'c, const D: usize> {
    comm: &'c Comm,
    case: &'a Case,
    options: &'a RunOptions,
    halo: CurveHalo<'c, D>,
    /// The particles before the current step, with their owned flags.
    last_good: (Particles<D>, Vec<bool>),
    /// True after a step that removed particles (the counts are then renewed).
    removed: bool,
}

impl<const D: usize> Loop<'_, '_, D> {
    /// The single-process time loop, collective (see [`crate::solver::driver`]).
    fn time_loop(&mut self, solver: &mut Solver<D>, run: &mut Run) -> Result<Ending, Error> {
        let (case, comm) = (self.case, self.comm);
        let o = &case.file.output;
        let end = o.end_time;
        let bar =
            crate::solver::progress::bar(self.options.progress && comm.is_root(), end, solver.time);
        let loop_start = Instant::now();
        let steps0 = solver.steps;
        let counts = |s: &Solver<D>, h: &CurveHalo<'_, D>| {
            let owned = crate::solver::halo::Halo::owned(h);
            let p = &s.particles;
            let n: u64 = owned.iter().filter(|&&o| o).count() as u64;
            let f: u64 = (0..p.len()).filter(|&a| owned[a] && !p.is_wall[a]).count() as u64;
            [n, f]
        };
        let [mut n_all, mut fluid_now] = {
            let c = counts(solver, &self.halo);
            let s = comm.sum_u64(&c);
            [s[0], s[1]]
        };
        let rated = case.file.probe.iter().any(|p| p.sample_rate.is_some());
        let adapt = crate::solver::setup::adaptivity_params::<D>(case);
        let mut ending = Ending {
            status: RunStatus::Completed,
            failure: None,
        };
        loop {
            let t = solver.time;
            if t >= run.next_probe as f64 * o.probe_interval - 1e-9 * o.probe_interval {
                if let Some(mut row) = probes::row(comm, case, solver, &self.halo)? {
                    run.acquisition.fill(case, &mut row);
                    run.probe_rows.push(row);
                }
                run.next_probe = (t / o.probe_interval + 1e-9).floor() as u64 + 1;
            }
            let t_out = run.next_output as f64 * o.output_interval;
            if t >= t_out - 1e-9 * o.output_interval {
                self.output(solver, run, true)?;
                comm.agree(solver.refresh_shared(&mut self.halo))?;
            }
            if t >= end * (1.0 - 1e-12) {
                break;
            }
            let stop = self
                .options
                .stop
                .as_ref()
                .is_some_and(|s| s.load(Ordering::SeqCst));
            if crate::solver::halo::Halo::any(&mut self.halo, stop)? {
                self.output(solver, run, false)?;
                ending.status = RunStatus::Interrupted;
                break;
            }
            if let Some(failure) = self.advance(solver, run, n_all, fluid_now)? {
                ending = Ending {
                    status: RunStatus::Failed,
                    failure: Some(failure),
                };
                break;
            }
            if std::mem::take(&mut self.removed) {
                let c = comm.sum_u64(&counts(solver, &self.halo));
                [n_all, fluid_now] = [c[0], c[1]];
            }
            if rated {
                probes::acquire(
                    comm,
                    case,
                    solver,
                    &self.halo,
                    &mut run.acquisition,
                    solver.time - t,
                )?;
            }
            if let Some(ap) = &adapt
                && solver.steps.is_multiple_of(ap.every)
            {
                let t0 = Instant::now();
                adapt::gathered(comm, solver, &mut self.halo, ap, run)?;
                run.phases.adaptivity += t0.elapsed().as_secs_f64();
                let c = comm.sum_u64(&counts(solver, &self.halo));
                [n_all, fluid_now] = [c[0], c[1]];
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

    /// An output (`snapshot`: the snapshot with the checkpoint, else the checkpoint alone):
    /// every owned particle gathered on rank 0, which writes the files.
    fn output(&mut self, solver: &Solver<D>, run: &mut Run, snapshot: bool) -> Result<(), Error> {
        if snapshot && self.options.pieces {
            pieces::write(
                self.comm,
                self.case,
                solver,
                &self.halo,
                run,
                &self.options.out,
            )?;
            return self.output(solver, run, false);
        }
        let owned = crate::solver::halo::Halo::owned(&self.halo).to_vec();
        let gathered = gather(self.comm, &solver.particles, solver.acceleration(), &owned)?;
        let written = match &gathered {
            Some((p, acc)) => {
                let view = View::with_particles(solver, p, acc);
                let t0 = Instant::now();
                let r = if snapshot {
                    write_output(self.case, &view, run, &self.options.out)
                } else {
                    save_checkpoint(self.case, &view, run, &self.options.out)
                };
                run.phases.output += t0.elapsed().as_secs_f64();
                r
            }
            None => {
                if snapshot {
                    run.next_output += 1;
                }
                Ok(())
            }
        };
        self.comm.agree(written)
    }

    /// One step landing on the next output time, then the exclusion of lost particles
    /// (collective); the failure's message and the time of the last good state.
    fn advance(
        &mut self,
        solver: &mut Solver<D>,
        run: &mut Run,
        n_all: u64,
        fluid_now: u64,
    ) -> Result<Option<(String, f64)>, Error> {
        let (case, comm) = (self.case, self.comm);
        let o = &case.file.output;
        let t = solver.time;
        let target = (run.next_output as f64 * o.output_interval).min(o.end_time);
        // every rank gets the same maxima, so the same dt (no agreement needed)
        let mut dt = solver.stable_dt_shared(&mut self.halo)?;
        let land = t + dt >= target - 1e-9 * dt;
        if land {
            dt = target - t;
        }
        self.last_good.0.clone_from(&solver.particles);
        self.last_good.1.clear();
        (self.last_good.1).extend_from_slice(crate::solver::halo::Halo::owned(&self.halo));
        if let Err(e) = comm.agree(solver.step_shared(dt, &mut self.halo)) {
            let (p, owned) = &self.last_good;
            let written = match gather(comm, p, &[], owned)? {
                Some((all, _)) => write_last_good(&self.options.out, &all, &e).map(Some),
                None => Ok(None),
            };
            // every rank returns rank 0's message
            let mut bytes = comm.agree(written)?.unwrap_or_default().into_bytes();
            comm.broadcast_bytes(0, &mut bytes);
            return Ok(Some((String::from_utf8_lossy(&bytes).into_owned(), t)));
        }
        if land {
            solver.time = target;
        }
        run.totals.particle_steps += n_all;
        run.totals.fluid_particle_steps += fluid_now;
        let lost = comm.agree(solver.exclude_lost_shared(&mut self.halo))?;
        let message = self.record_lost(solver, run, &lost)?;
        Ok(message.map(|m| (m, solver.time)))
    }

    /// The lost particles of every rank recorded on rank 0 (in id order, as the single-process
    /// run records them); the message of a run that lost too much, on every rank.
    fn record_lost(
        &mut self,
        solver: &Solver<D>,
        run: &mut Run,
        lost: &[LostParticle<D>],
    ) -> Result<Option<String>, Error> {
        let comm = self.comm;
        if comm.sum_u64(&[lost.len() as u64])[0] == 0 {
            return Ok(None);
        }
        self.removed = true;
        let mut words = Vec::new();
        for l in lost {
            words.push(u64::from(l.id));
            words.push(l.time.to_bits());
            words.extend(l.position.iter().map(|x| x.to_bits()));
            words.extend(l.velocity.iter().map(|x| x.to_bits()));
            words.push(l.mass.to_bits());
        }
        let mut bytes = Vec::new();
        if let Some((all, _)) = comm.gather_to_root(&words)? {
            let f = f64::from_bits;
            let mut all: Vec<LostParticle<D>> = all
                .chunks_exact(2 * D + 3)
                .map(|w| LostParticle {
                    id: w[0] as u32,
                    time: f(w[1]),
                    position: std::array::from_fn(|k| f(w[2 + k])),
                    velocity: std::array::from_fn(|k| f(w[2 + D + k])),
                    mass: f(w[2 + 2 * D]),
                })
                .collect();
            all.sort_unstable_by_key(|l| l.id);
            let message = crate::solver::exclusion::record(
                self.case,
                &all,
                &mut run.totals,
                solver.steps,
                solver.time,
            );
            bytes = message.unwrap_or_default().into_bytes();
        }
        comm.broadcast_bytes(0, &mut bytes);
        Ok((!bytes.is_empty()).then(|| String::from_utf8_lossy(&bytes).into_owned()))
    }
}
