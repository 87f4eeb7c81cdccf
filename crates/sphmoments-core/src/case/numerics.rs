//! `[numerics]`: the numerical coefficients of a run, with their documented defaults and
//! ranges.

use super::{nonneg, positive};
use serde::{Deserialize, Serialize};

/// `[numerics]`, with the documented defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NumericsSpec {
    /// δ-SPH δ (0.1, Antuono et al. 2010).
    pub delta: f64,
    /// Monaghan α (0.1, the dam-break value of pysph and DualSPHysics).
    pub artificial_viscosity: f64,
    /// Factor on the time-step limits (1).
    pub cfl: f64,
    /// Stop when |ρ/ρ₀ − 1| exceeds it (0.3; weakly compressible flow stays near 0.01).
    pub max_density_deviation: f64,
    /// Stop when the fluid mass excluded from the run (particles that left the tank or ended
    /// inside a wall) exceeds this fraction of the fluid mass at t = 0 (0.01).
    pub max_excluded_fraction: f64,
    /// Reach of the no-penetration guard as a fraction of dx (dimensionless, default 0.25; 0 = off): a fluid
    /// particle closer than `no_penetration`·dx to a wall face, or beyond it, loses its velocity
    /// into the face after the first half kick of a step, before it drifts (docs/solver.md,
    /// "Thin layers at walls").
    pub no_penetration: f64,
}

impl Default for NumericsSpec {
    fn default() -> Self {
        Self {
            delta: 0.1,
            artificial_viscosity: 0.1,
            cfl: 1.0,
            max_density_deviation: 0.3,
            max_excluded_fraction: 0.01,
            no_penetration: 0.25,
        }
    }
}

impl NumericsSpec {
    /// The ranges of the `[numerics]` keys.
    pub(super) fn validate(&self) -> Result<(), String> {
        let n = self;
        nonneg("numerics.delta", n.delta)?;
        nonneg("numerics.artificial_viscosity", n.artificial_viscosity)?;
        positive("numerics.cfl", n.cfl)?;
        positive("numerics.max_density_deviation", n.max_density_deviation)?;
        if !(n.max_excluded_fraction >= 0.0 && n.max_excluded_fraction <= 1.0) {
            return Err(format!(
                "`numerics.max_excluded_fraction` must lie in [0, 1], got {}",
                n.max_excluded_fraction
            ));
        }
        if !(n.no_penetration >= 0.0 && n.no_penetration <= 1.0) {
            return Err(format!(
                "`numerics.no_penetration` must lie in [0, 1] (a fraction of dx), got {}",
                n.no_penetration
            ));
        }
        Ok(())
    }
}
