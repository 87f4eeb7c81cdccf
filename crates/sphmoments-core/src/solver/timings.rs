//! Wall-clock time per phase of the solver's steps.

use super::Solver;
use std::time::Instant;

/// The phases of [`Timings`].
#[derive(Clone, Copy, Debug)]
pub(super) enum Phase {
    Neighbors,
    Forces,
    Integration,
}

/// Wall-clock time spent per phase (s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Verlet list rebuilds (cell list, reordering).
    pub neighbors: f64,
    /// Continuity (with the half kick before it), walls, momentum with the density gradient
    /// and the step pairs' kernel values.
    pub forces: f64,
    /// Drift (with the equation of state and the Verlet list's reach check), the closing kick
    /// with the time-step maxima and the health check.
    pub integration: f64,
}

impl<const D: usize> Solver<D> {
    /// Run `f` and add its wall-clock time to `phase` of [`Solver::timings`].
    pub(super) fn timed<R>(&mut self, phase: Phase, f: impl FnOnce(&mut Self) -> R) -> R {
        let start = Instant::now();
        let result = f(self);
        let spent = start.elapsed().as_secs_f64();
        let t = &mut self.timings;
        *match phase {
            Phase::Neighbors => &mut t.neighbors,
            Phase::Forces => &mut t.forces,
            Phase::Integration => &mut t.integration,
        } += spent;
        result
    }
}
