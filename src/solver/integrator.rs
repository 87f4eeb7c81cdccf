//! Kick–drift–kick (velocity Verlet) integrator with density and position as the "positions"
//! and velocity as the "momentum" of the scheme:
//!
//! v^{n+½} = v^n + ½Δt a^n                                            (kick)
//! ρ^{n+1} = ρ^n + Δt (dρ/dt)(x^n, v^{n+½}, ρ^n),  x^{n+1} = x^n + Δt v^{n+½}   (drift)
//! v^{n+1} = v^{n+½} + ½Δt a(x^{n+1}, v^{n+½}, ρ^{n+1})               (kick)
//!
//! The continuity rate is taken with the half-step velocity, so the acoustic mode
//! (ρ̇ = −ρ∇·v, v̇ = −∇p/ρ) is integrated by a leapfrog and stays stable at the acoustic CFL
//! limit; the viscous term sees the half-step velocity, as in Adami et al. (2012). Walls do
//! not move.

use super::particles::Particles;
use rayon::prelude::*;

/// Kick: v += τ a for fluid particles (τ in s).
pub fn kick<const D: usize>(particles: &mut Particles<D>, acceleration: &[[f64; D]], tau: f64) {
    let is_wall = &particles.is_wall;
    particles
        .velocity
        .par_iter_mut()
        .enumerate()
        .filter(|(a, _)| !is_wall[*a])
        .for_each(|(a, v)| {
            for d in 0..D {
                v[d] += tau * acceleration[a][d];
            }
        });
}

/// Drift: x += Δt v, ρ += Δt dρ/dt for fluid particles (Δt in s).
pub fn drift<const D: usize>(particles: &mut Particles<D>, density_rate: &[f64], dt: f64) {
    let is_wall = &particles.is_wall;
    let velocity = &particles.velocity;
    particles
        .position
        .par_iter_mut()
        .zip(particles.density.par_iter_mut())
        .enumerate()
        .filter(|(a, _)| !is_wall[*a])
        .for_each(|(a, (x, rho))| {
            for d in 0..D {
                x[d] += dt * velocity[a][d];
            }
            *rho += dt * density_rate[a];
        });
}
