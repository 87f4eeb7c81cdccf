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

use super::eos::Tait;
use super::particles::Particles;
use super::rows::PASS_TASK;
use super::time_step::norm;
use super::verlet::Displacement;
use rayon::prelude::*;

/// Kick of one fluid particle: v += τ a (τ in s). Applied by
/// `super::continuity::kick_and_pack` (the first half kick) and `kick_and_report` (the
/// closing one), each in one pass with other per-particle work.
#[inline(always)]
pub fn kick<const D: usize>(v: &mut [f64; D], a: &[f64; D], tau: f64) {
    for d in 0..D {
        v[d] += tau * a[d];
    }
}

/// Drift: x += Δt v, ρ += Δt dρ/dt for fluid particles (Δt in s); then the pressure of every
/// particle from its new density (walls are overwritten by the wall stage). Returns true when
/// some fluid particle moved beyond the Verlet list's reach (`displacement`): the pairs must be
/// searched anew. One pass over the particles instead of three (drift, reach check, EOS).
pub(crate) fn drift<const D: usize>(
    particles: &mut Particles<D>,
    density_rate: &[f64],
    dt: f64,
    eos: &Tait,
    displacement: Displacement<'_, D>,
) -> bool {
    let Particles {
        position,
        velocity,
        density,
        pressure,
        is_wall,
        ..
    } = particles;
    position
        .par_iter_mut()
        .zip(density.par_iter_mut())
        .zip(pressure.par_iter_mut())
        .enumerate()
        .with_min_len(PASS_TASK)
        .with_max_len(PASS_TASK)
        .map(|(a, ((x, rho), p))| {
            let moved = !is_wall[a] && {
                for d in 0..D {
                    x[d] += dt * velocity[a][d];
                }
                *rho += dt * density_rate[a];
                displacement.too_far(a, x)
            };
            *p = eos.pressure(*rho);
            moved
        })
        .reduce(|| false, |x, y| x || y)
}

/// What the closing kick of a step reports of the fluid particles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct KickReport {
    /// Largest |v| (m/s) after the kick.
    pub v_max: f64,
    /// Largest |a| (m/s²) of the accelerations used.
    pub a_max: f64,
    /// The lowest index of a fluid particle that `healthy` rejects.
    pub first_unhealthy: Option<usize>,
}

/// The closing half kick of the fluid particles ([`kick`]), reporting on the way the maxima of
/// the next time step (exact, independent of the thread count, as [`super::time_step::maxima`]) and the first fluid particle for which
/// `healthy(x_a, v_a, ρ_a)` is false (the run's health check).
pub(crate) fn kick_and_report<const D: usize>(
    particles: &mut Particles<D>,
    acceleration: &[[f64; D]],
    tau: f64,
    healthy: impl Fn(&[f64; D], &[f64; D], f64) -> bool + Sync,
) -> KickReport {
    let Particles {
        position,
        velocity,
        density,
        is_wall,
        ..
    } = particles;
    let none = KickReport {
        v_max: 0.0,
        a_max: 0.0,
        first_unhealthy: None,
    };
    velocity
        .par_iter_mut()
        .enumerate()
        .with_min_len(PASS_TASK)
        .with_max_len(PASS_TASK)
        .map(|(a, v)| {
            if is_wall[a] {
                return none;
            }
            kick(v, &acceleration[a], tau);
            KickReport {
                v_max: norm(v),
                a_max: norm(&acceleration[a]),
                first_unhealthy: (!healthy(&position[a], v, density[a])).then_some(a),
            }
        })
        .reduce(
            || none,
            |x, y| KickReport {
                v_max: x.v_max.max(y.v_max),
                a_max: x.a_max.max(y.a_max),
                first_unhealthy: match (x.first_unhealthy, y.first_unhealthy) {
                    (Some(i), Some(j)) => Some(i.min(j)),
                    (i, j) => i.or(j),
                },
            },
        )
}
