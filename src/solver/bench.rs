//! Solver benchmark: particle-steps per second of the Colagrossi dam break, with the time split
//! into neighbour search, forces, integration and the run-time criterion (moments + flags), and
//! a baseline measured in the same run (one neighbour traversal of the same particles, the
//! cheapest possible loop over all pairs).

use super::{Solver, output, setup};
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

/// Run `steps` steps of the Colagrossi case at H/dx = `resolution` (after one warm-up step).
pub fn solver_benchmark(resolution: f64, steps: u64) -> Result<SolverBench, Error> {
    let case = Case::parse(COLAGROSSI, Path::new("dambreak_colagrossi_2d.toml"))?.with_overrides(
        Some(resolution),
        None,
        None,
    )?;
    let prm = setup::params::<2>(&case);
    let particles = setup::build(
        &setup::geometry::<2>(&case),
        &prm.eos,
        case.file.fluid.gravity,
    )?;
    let mut solver = Solver::new(prm, particles)?;
    let dt0 = solver.stable_dt();
    solver.step(dt0)?;
    let t0 = solver.timings;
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
    })
}

/// Markdown header of the benchmark table.
pub fn table_header() -> String {
    "| H/dx | particles | steps | particle-steps/s | neighbours (s) | forces (s) | integration (s) | criterion/output (s) | criterion share | step / traversal baseline |\n|---|---|---|---|---|---|---|---|---|---|".into()
}

/// One Markdown row.
pub fn table_row(b: &SolverBench) -> String {
    format!(
        "| {} | {} | {} | {:.3e} | {:.3} | {:.3} | {:.3} | {:.4} | {:.1} % | {:.2} |",
        b.resolution,
        b.particles,
        b.steps,
        b.particle_steps_per_s(),
        b.t_neighbors,
        b.t_forces,
        b.t_integration,
        b.t_criterion,
        100.0 * b.criterion_share(),
        b.step_over_baseline()
    )
}
