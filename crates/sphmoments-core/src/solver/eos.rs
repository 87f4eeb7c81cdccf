//! Tait equation of state (Monaghan 1994; Batchelor 1967), γ = 7.
//!
//! p = B [(ρ/ρ₀)^γ − 1], B = ρ₀ c₀² / γ, inverse ρ = ρ₀ (p/B + 1)^{1/γ}.
//! Weak compressibility: with c₀ ≥ 10·U_max the density varies by about 1 % (Mach 0.1).

use rayon::prelude::*;

/// The Tait exponent γ.
pub const GAMMA: f64 = 7.0;

/// Tait equation of state with rest density ρ₀ (kg/m^D) and speed of sound c₀ (m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tait {
    /// Rest density ρ₀ (kg/m^D).
    pub rest_density: f64,
    /// Speed of sound c₀ (m/s).
    pub speed_of_sound: f64,
}

impl Tait {
    /// Stiffness B = ρ₀ c₀² / γ (Pa).
    pub fn stiffness(&self) -> f64 {
        self.rest_density * self.speed_of_sound * self.speed_of_sound / GAMMA
    }

    /// p(ρ) = B [(ρ/ρ₀)^7 − 1] (Pa).
    #[inline]
    pub fn pressure(&self, density: f64) -> f64 {
        let x = density / self.rest_density;
        let x2 = x * x;
        let x7 = x2 * x2 * x2 * x;
        self.stiffness() * (x7 - 1.0)
    }

    /// ρ(p) = ρ₀ (p/B + 1)^{1/7} (kg/m^D). Pressures below −B (no real density) are clamped to a
    /// density of 1e-3 ρ₀.
    #[inline]
    pub fn density(&self, pressure: f64) -> f64 {
        let base = (pressure / self.stiffness() + 1.0).max(1e-21);
        self.rest_density * base.powf(1.0 / GAMMA)
    }
}

/// Pressure of every particle from its density (walls are overwritten later by the wall stage).
pub fn pressure(eos: &Tait, density: &[f64], pressure: &mut [f64]) {
    pressure
        .par_iter_mut()
        .zip(density.par_iter())
        .for_each(|(p, &rho)| *p = eos.pressure(rho));
}
