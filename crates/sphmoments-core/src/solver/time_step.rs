//! Adaptive time step (Adami et al. 2012, Sec. 4; Monaghan 1992).
//!
//! With the smoothing length h_s = h/2 of those papers (h = our support radius):
//! * acoustic CFL:   Δt ≤ 0.25 h_s / (c₀ + |v|_max),
//! * force limit:    Δt ≤ 0.25 √(h_s / |a|_max),
//! * viscous limit:  Δt ≤ 0.125 h_s² / ν, with the artificial viscosity's equivalent kinematic
//!   viscosity ν = α h_s c₀ / (2(d + 2)) (Monaghan 2005).
//!
//! `cfl` scales all three (1 = the published factors).

use rayon::prelude::*;

/// Inputs of the time-step limit.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Smoothing length h_s = h/2 (m).
    pub smoothing_length: f64,
    /// Speed of sound c₀ (m/s).
    pub speed_of_sound: f64,
    /// Artificial-viscosity coefficient α.
    pub alpha: f64,
    /// Dimension d.
    pub dim: usize,
    /// Factor on all limits (1 = published values).
    pub cfl: f64,
}

/// Euclidean norm |x| (the maxima's, so that every caller gets the same bits).
#[inline(always)]
pub fn norm<const D: usize>(x: &[f64; D]) -> f64 {
    x.iter().map(|c| c * c).sum::<f64>().sqrt()
}

/// Largest |v| and |a| over the fluid particles (exact maxima: independent of thread count).
pub fn maxima<const D: usize>(
    velocity: &[[f64; D]],
    acceleration: &[[f64; D]],
    is_wall: &[bool],
) -> (f64, f64) {
    (0..velocity.len())
        .into_par_iter()
        .filter(|&a| !is_wall[a])
        .map(|a| (norm(&velocity[a]), norm(&acceleration[a])))
        .reduce(|| (0.0, 0.0), |x, y| (x.0.max(y.0), x.1.max(y.1)))
}

impl Limits {
    /// The time step (s) for the given maximum speed (m/s) and acceleration (m/s²).
    pub fn dt(&self, v_max: f64, a_max: f64) -> f64 {
        let hs = self.smoothing_length;
        let acoustic = 0.25 * hs / (self.speed_of_sound + v_max);
        let force = if a_max > 0.0 {
            0.25 * (hs / a_max).sqrt()
        } else {
            f64::INFINITY
        };
        let nu = self.alpha * hs * self.speed_of_sound / (2.0 * (self.dim as f64 + 2.0));
        let viscous = if nu > 0.0 {
            0.125 * hs * hs / nu
        } else {
            f64::INFINITY
        };
        self.cfl * acoustic.min(force).min(viscous)
    }
}
