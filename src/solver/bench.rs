//! Solver benchmark: particle-steps per second of the Colagrossi dam break, with the time split
//! into neighbour search (Verlet-list checks and rebuilds), forces (with the pairs' kernel
//! values), integration and the run-time criterion (moments + flags), and
//! a baseline measured in the same run (one neighbour traversal of the same particles, the
//! cheapest possible loop over all pairs).

use super::{output, setup};
use crate::case::COLAGROSSI;
use crate::case::Case;
use crate::error::Error;
use crate::moments;
use crate::neighbors::CellList;
use std::path::Path;
use std::time::Instant;

/// Result of [`solver_benchmark`].
#[derive(Clone, Debug)]
pub struct SolverBench {
    /// H/dx.
    pub resolution: f64,
    /// Fluid + wall particles.
    pub particles: usize,
    /// Steps timed.
    pub steps: u64,
    /// Wall time of the steps (s).
    pub t_total: f64,
    /// Neighbour search and reordering (s).
    pub t_neighbors: f64,
    /// Forces (s).
    pub t_forces: f64,
    /// Integration (s).
    pub t_integration: f64,
    /// One criterion evaluation (moments of all particles + flags) (s).
    pub t_criterion: f64,
    /// Steps between two outputs of the case at this resolution (from the first step's dt).
    pub steps_per_output: f64,
    /// One neighbour traversal of the same particles (s, best of 5), the baseline.
    pub t_baseline: f64,
    /// Verlet-list rebuilds during the timed steps.
    pub rebuilds: u64,
}

impl SolverBench {
    /// Particle-steps per second (walls counted).
    pub fn particle_steps_per_s(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.t_total
    }

    /// Criterion share of a run that evaluates it at every output.
    pub fn criterion_share(&self) -> f64 {
        let per_output = self.t_total / self.steps as f64 * self.steps_per_output;
        self.t_criterion / (per_output + self.t_criterion)
    }

    /// Time of one step in units of the traversal baseline.
    pub fn step_over_baseline(&self) -> f64 {
        self.t_total / self.steps as f64 / self.t_baseline
    }
}

/// Run `steps` steps of the Colagrossi case at H/dx = `resolution` (after one warm-up step),
/// `repeat` times from the same initial state; the repetition with the shortest wall time is
/// reported (with its own split into phases). Every repetition does the same computation, bit
/// for bit. `steps` and `repeat` must be at least 1.
pub fn solver_benchmark(resolution: f64, steps: u64, repeat: usize) -> Result<SolverBench, Error> {
    if steps == 0 || repeat == 0 {
        return Err(Error::InvalidInput(format!(
            "bench solver needs at least one step and one repetition (got steps = {steps}, repeat = {repeat})"
        )));
    }
    super::in_pool(|| {
        let mut best: Option<SolverBench> = None;
        for _ in 0..repeat {
            let b = solver_benchmark_in_pool(resolution, steps)?;
            if best.as_ref().is_none_or(|x| b.t_total < x.t_total) {
                best = Some(b);
            }
        }
        Ok(best.expect("repeat >= 1"))
    })
}

fn solver_benchmark_in_pool(resolution: f64, steps: u64) -> Result<SolverBench, Error> {
    let case = Case::parse(COLAGROSSI, Path::new("dambreak_colagrossi_2d.toml"))?.with_overrides(
        Some(resolution),
        None,
        None,
    )?;
    let mut solver = setup::solver::<2>(&case)?;
    let dt0 = solver.stable_dt();
    solver.step(dt0)?;
    let t0 = solver.timings;
    let rebuilds0 = solver.rebuilds;
    let start = Instant::now();
    for _ in 0..steps {
        let dt = solver.stable_dt();
        solver.step(dt)?;
    }
    let t_total = start.elapsed().as_secs_f64();
    let tm = solver.timings;
    let c0 = Instant::now();
    let diag = output::diagnostics(&solver.particles, solver.kernel())?;
    let flags =
        output::criterion_flags(&solver.particles, &diag, solver.kernel().support_radius())?;
    let t_criterion = c0.elapsed().as_secs_f64();
    std::hint::black_box(&flags);
    let cells = CellList::new(&solver.particles.position, solver.kernel().support_radius())?;
    let t_baseline = (0..5)
        .map(|_| {
            let b0 = Instant::now();
            std::hint::black_box(moments::traversal_baseline(&cells));
            b0.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    Ok(SolverBench {
        resolution,
        particles: solver.particles.len(),
        steps,
        t_total,
        t_neighbors: tm.neighbors - t0.neighbors,
        t_forces: tm.forces - t0.forces,
        t_integration: tm.integration - t0.integration,
        t_criterion,
        steps_per_output: case.file.output.output_interval / dt0,
        t_baseline,
        rebuilds: solver.rebuilds - rebuilds0,
    })
}

/// Markdown header of the benchmark table.
pub fn table_header() -> String {
    "| H/dx | particles | steps | particle-steps/s | neighbour rebuilds | neighbours (s) | forces (s) | integration (s) | criterion/output (s) | criterion share | step / traversal baseline |\n|---|---|---|---|---|---|---|---|---|---|---|".into()
}

/// One Markdown row.
pub fn table_row(b: &SolverBench) -> String {
    format!(
        "| {} | {} | {} | {:.3e} | {} | {:.3} | {:.3} | {:.3} | {:.4} | {:.1} % | {:.2} |",
        b.resolution,
        b.particles,
        b.steps,
        b.particle_steps_per_s(),
        b.rebuilds,
        b.t_neighbors,
        b.t_forces,
        b.t_integration,
        b.t_criterion,
        100.0 * b.criterion_share(),
        b.step_over_baseline()
    )
}

/// Result of [`adaptivity_benchmark`].
#[derive(Clone, Debug)]
pub struct AdaptivityBench {
    /// H/dx of the base particles.
    pub resolution: f64,
    /// Trigger name.
    pub trigger: &'static str,
    /// Steps timed.
    pub steps: u64,
    /// Adaptations in them.
    pub adaptations: u64,
    /// Fluid particles at the start and at the end.
    pub fluid: (usize, usize),
    /// Splits and merges.
    pub splits: u64,
    /// Merge events.
    pub merges: u64,
    /// Wall time of the steps (s).
    pub t_steps: f64,
    /// Wall time of the adaptations (s).
    pub t_adapt: f64,
}

impl AdaptivityBench {
    /// Adaptation share of the run's wall time.
    pub fn share(&self) -> f64 {
        self.t_adapt / (self.t_steps + self.t_adapt)
    }
}

/// The Colagrossi column at H/dx = `resolution` with the right half of the column, x ≥ H, as
/// refinement region (lattice stencil, one level) and adaptation every 10 steps: `steps` steps,
/// timing the steps and the adaptations (split, merge, pair-list refresh; with
/// `criterion = true` the trigger is the criterion's refine flag in that region, so moments and
/// flags are evaluated at every adaptation).
pub fn adaptivity_benchmark(
    resolution: f64,
    steps: u64,
    criterion: bool,
) -> Result<AdaptivityBench, Error> {
    super::in_pool(|| adaptivity_benchmark_in_pool(resolution, steps, criterion))
}

fn adaptivity_benchmark_in_pool(
    resolution: f64,
    steps: u64,
    criterion: bool,
) -> Result<AdaptivityBench, Error> {
    use super::adaptivity;
    let trigger = if criterion {
        "region-and-criterion"
    } else {
        "region"
    };
    let text = format!(
        "{COLAGROSSI}\n[adaptivity]\nversion = 1\ntrigger = \"{trigger}\"\nevery = 10\n\
         region_min = [0.6, 0.0]\nregion_max = [1.2, 0.6]\nfinest_mass = 0.2\n"
    );
    let case = Case::parse(&text, Path::new("dambreak_colagrossi_2d.toml"))?.with_overrides(
        Some(resolution),
        None,
        None,
    )?;
    let ap = setup::adaptivity_params::<2>(&case).ok_or_else(|| Error::Config {
        path: "dambreak_colagrossi_2d.toml".into(),
        message: "the case has no [adaptivity]".into(),
    })?;
    let mut solver = setup::solver::<2>(&case)?;
    let mut state = adaptivity::State::new(solver.particles.len() as u32);
    let n0 = solver.particles.n_fluid();
    let (mut t_steps, mut t_adapt, mut adaptations) = (0.0, 0.0, 0);
    for _ in 0..steps {
        let s0 = Instant::now();
        let dt = solver.stable_dt();
        solver.step(dt)?;
        t_steps += s0.elapsed().as_secs_f64();
        if solver.steps.is_multiple_of(ap.every) {
            let a0 = Instant::now();
            adaptivity::adapt(&mut solver, &ap, &mut state)?;
            t_adapt += a0.elapsed().as_secs_f64();
            adaptations += 1;
        }
    }
    Ok(AdaptivityBench {
        resolution,
        trigger,
        steps,
        adaptations,
        fluid: (n0, solver.particles.n_fluid()),
        splits: state.splits,
        merges: state.merges,
        t_steps,
        t_adapt,
    })
}

/// Markdown header of the adaptivity table.
pub fn adaptivity_header() -> String {
    "| H/dx | trigger | steps | adaptations | fluid start → end | splits | merges | steps (s) | adaptation (s) | adaptation share |\n|---|---|---|---|---|---|---|---|---|---|".into()
}

/// One Markdown row of the adaptivity table.
pub fn adaptivity_row(b: &AdaptivityBench) -> String {
    format!(
        "| {} | {} | {} | {} | {} → {} | {} | {} | {:.3} | {:.3} | {:.1} % |",
        b.resolution,
        b.trigger,
        b.steps,
        b.adaptations,
        b.fluid.0,
        b.fluid.1,
        b.splits,
        b.merges,
        b.t_steps,
        b.t_adapt,
        100.0 * b.share()
    )
}
