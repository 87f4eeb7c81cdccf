//! The run's health check: the closing kick's report, and the error that stops a run at an
//! unhealthy particle.

use super::{Error, Solver, integrator};

impl<const D: usize> Solver<D> {
    /// Closing half kick v += τ a with the next step's maxima and the health check: a fluid
    /// particle is unhealthy with a non-finite position, velocity or density, or with
    /// |ρ/ρ₀ − 1| beyond [`Params::max_density_deviation`].
    pub(super) fn closing_kick(&mut self, tau: f64) -> integrator::KickReport {
        let healthy = self.health_check();
        integrator::kick_and_report(&mut self.particles, &self.acceleration, tau, healthy)
    }

    /// The health check `healthy(x_a, v_a, ρ_a)` of a fluid particle (see
    /// [`Solver::closing_kick`]).
    pub(super) fn health_check(
        &self,
    ) -> impl Fn(&[f64; D], &[f64; D], f64) -> bool + Sync + Copy + use<D> {
        let rho0 = self.params.eos.rest_density;
        let limit = self.params.max_density_deviation;
        move |x: &[f64; D], v: &[f64; D], rho: f64| {
            rho.is_finite()
                && (rho / rho0 - 1.0).abs() <= limit
                && x.iter().all(|x| x.is_finite())
                && v.iter().all(|v| v.is_finite())
        }
    }

    /// The error that stops the run at fluid particle `a`, which has a NaN or a density
    /// deviation beyond the limit (step, time, particle).
    pub(super) fn unhealthy(&self, a: usize) -> Error {
        let p = &self.particles;
        Error::Simulation(format!(
            "step {}, t = {:.6e} s: particle {} has density {} kg/m^{D} (rest {}, limit ±{:.0} %), position {:?}",
            self.steps,
            self.time,
            p.id[a],
            p.density[a],
            self.params.eos.rest_density,
            100.0 * self.params.max_density_deviation,
            p.position[a]
        ))
    }
}
