//! The parameters of a run: equation of state, gravity, kernel and resolution, δ-SPH and
//! viscosity coefficients, walls and the time-step factor.

use super::adami2012::WallCondition;
use super::eos::Tait;
use super::{tank, time_step};
pub use crate::case::PressureGradient;
use crate::kernel::KernelKind;

/// Physical and numerical parameters of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Params<const D: usize> {
    /// Equation of state (rest density kg/m^D, speed of sound m/s).
    pub eos: Tait,
    /// Gravity (m/s²).
    pub gravity: [f64; D],
    /// Kernel.
    pub kernel: KernelKind,
    /// Particle spacing dx (m).
    pub spacing: f64,
    /// Kernel support radius h (m); the default is 3 dx (h_s = 1.5 dx).
    pub support_radius: f64,
    /// δ-SPH coefficient δ (dimensionless, 0.1).
    pub delta: f64,
    /// Artificial-viscosity coefficient α (dimensionless, 0.1 for the dam break).
    pub alpha: f64,
    /// Wall velocity condition.
    pub wall: WallCondition,
    /// Factor on the time-step limits (1 = published values).
    pub cfl: f64,
    /// A run stops when some |ρ/ρ₀ − 1| exceeds this (dimensionless).
    pub max_density_deviation: f64,
    /// The tank's walls: the face normals for the wall's acoustic dissipation
    /// ([`super::momentum::wall_dissipation`]) and the exclusion of fluid particles that leave the tank
    /// or end inside a wall ([`super::Solver::exclude_lost`]); `None`: neither.
    pub tank: Option<tank::TankWalls<D>>,
    /// The no-penetration guard ([`NoPenetration`]); `None`: no guard (it needs `tank`).
    pub no_penetration: Option<NoPenetration>,
    /// The kernel support of the pressure term in a pair of mixed resolution (uniform runs:
    /// no difference).
    pub pressure_gradient: PressureGradient,
}

impl<const D: usize> Params<D> {
    /// Smoothing length h_s = h/2 (m) of the cited papers.
    pub fn smoothing_length(&self) -> f64 {
        0.5 * self.support_radius
    }

    /// Time-step limits for the smallest support radius `h_min` (m) of the set.
    pub(super) fn limits(&self, h_min: f64) -> time_step::Limits {
        time_step::Limits {
            smoothing_length: 0.5 * h_min,
            speed_of_sound: self.eos.speed_of_sound,
            alpha: self.alpha,
            dim: D,
            cfl: self.cfl,
        }
    }
}

/// The no-penetration guard ([`super::tank::TankWalls::hold_off`]): after the first half kick
/// of a step, a fluid particle within `reach` of a wall face (or beyond it) that approaches the
/// face at a normal speed of at most `speed` loses that speed before it drifts. Both scale with
/// the particle's own spacing ℓ: reach = `fraction`·ℓ, speed = √(2 g ℓ), the speed of a free
/// fall over one spacing; ℓ = dx in a uniform set, (m_a/ρ_a)^{1/D} in a set of mixed
/// resolution ([`NoPenetration::at_spacing`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoPenetration {
    /// Distance from the wall face at the case's spacing dx (m).
    pub reach: f64,
    /// The fastest approach held at dx (m/s); faster ones are left to the wall's pressure and
    /// its acoustic dissipation.
    pub speed: f64,
    /// The reach as a fraction of the spacing (dimensionless).
    pub fraction: f64,
    /// |g| (m/s²).
    pub gravity: f64,
}

impl NoPenetration {
    /// The guard of a case: reach `fraction`·dx and speed √(2 g dx) (spacing `dx` in m,
    /// gravity `g` in m/s²); `None` for `fraction` = 0.
    pub fn of_case(fraction: f64, dx: f64, g: f64) -> Option<Self> {
        (fraction > 0.0).then(|| Self {
            reach: fraction * dx,
            speed: (2.0 * g * dx).sqrt(),
            fraction,
            gravity: g,
        })
    }

    /// (reach in m, speed in m/s) for a particle of spacing `l` (m).
    #[inline]
    pub fn at_spacing(&self, l: f64) -> (f64, f64) {
        (self.fraction * l, (2.0 * self.gravity * l).sqrt())
    }
}
