//! How the diagnostics of different particles are made comparable: one support radius for a
//! uniform set, or a support radius and a volume per particle for a set of mixed resolution
//! (the solver's split and merged particles, another code's variable smoothing lengths).
//!
//! With per-particle scales the criterion compares
//! * the neighbour count per support volume, n̂_a = n_h,a V_a / h_a^d (dimensionless): a
//!   refined particle of spacing Δx/2 and support 0.9 h has about 3.2 times the neighbours of a
//!   base particle, and n̂ removes that;
//! * the imbalance from the volume-weighted mean offset,
//!   e_a = ‖Σ_b V_b r_ab‖ / Σ_b V_b · (d+1)/(d h_a) ([`Diagnostics::mean_offset`]), which a
//!   neighbourhood of half fine and half coarse particles does not bias (the unweighted
//!   ‖Σ r_ab‖ of a coarse particle beside a refined region counts four fine neighbours for each
//!   coarse one and flags it non-uniform, which would spread refinement through the whole set).
//!
//! With one radius h both reduce to the paper's quantities (n_h and
//! e_a = ‖Σ r_ab‖ (d+1)/(d h n_h)), and [`super::classify`] is that case.

use crate::error::Error;
use crate::moments::Diagnostics;

/// One support radius, or a support radius and a volume per particle.
#[derive(Clone, Copy, Debug)]
pub enum Scale<'a> {
    /// One support radius h (length) for every particle.
    Uniform(f64),
    /// A support radius h_a (length) and a volume V_a = m_a/ρ_a (length^d) per particle.
    Variable {
        /// h_a (length).
        support: &'a [f64],
        /// V_a (length^d).
        volume: &'a [f64],
    },
}

impl From<f64> for Scale<'_> {
    fn from(h: f64) -> Self {
        Scale::Uniform(h)
    }
}

impl Scale<'_> {
    /// Support radius of particle a (length).
    pub fn h(&self, a: usize) -> f64 {
        match self {
            Scale::Uniform(h) => *h,
            Scale::Variable { support, .. } => support[a],
        }
    }

    /// Neighbour count comparable across resolutions: n_h, or n_h V_a / h_a^d.
    pub fn count(&self, diag: &Diagnostics, a: usize) -> f64 {
        let n = diag.n_h[a] as f64;
        match self {
            Scale::Uniform(_) => n,
            Scale::Variable { support, volume } => n * volume[a] / support[a].powi(diag.dim as i32),
        }
    }

    /// Imbalance e_a ∈ [0, 1] (1 for a particle without neighbours), see the module docs.
    pub fn imbalance(&self, diag: &Diagnostics, a: usize) -> f64 {
        let d = diag.dim as f64;
        if diag.n_h[a] == 0 {
            return 1.0;
        }
        match (self, &diag.mean_offset) {
            (Scale::Variable { support, .. }, Some(off)) => off[a] * (d + 1.0) / (d * support[a]),
            _ => diag.sum_r[a] * (d + 1.0) / (d * self.h(a) * diag.n_h[a] as f64),
        }
    }

    /// Check lengths and values against a set of `n` particles.
    pub fn validate(&self, n: usize) -> Result<(), Error> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        match self {
            Scale::Uniform(h) if !positive(*h) => Err(Error::InvalidInput(format!(
                "support radius h must be positive, got {h}"
            ))),
            Scale::Uniform(_) => Ok(()),
            Scale::Variable { support, volume } => {
                if support.len() != n || volume.len() != n {
                    return Err(Error::InvalidInput(format!(
                        "{} support radii and {} volumes for {n} particles",
                        support.len(),
                        volume.len()
                    )));
                }
                if let Some(a) = support.iter().position(|&h| !positive(h)) {
                    return Err(Error::InvalidInput(format!(
                        "particle {a} has an invalid support radius {}",
                        support[a]
                    )));
                }
                if let Some(a) = volume.iter().position(|&v| !positive(v)) {
                    return Err(Error::InvalidInput(format!(
                        "particle {a} has an invalid volume {}",
                        volume[a]
                    )));
                }
                Ok(())
            }
        }
    }
}
