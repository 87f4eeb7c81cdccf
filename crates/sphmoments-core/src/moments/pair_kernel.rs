//! Kernel values of the pairs of a particle set with one support radius h, or with a support
//! radius per particle and the symmetric pair support h_ab = (h_a + h_b)/2 (variable
//! resolution; another code's per-particle smoothing lengths).

use super::{Diagnostics, compute_impl};
use crate::error::Error;
use crate::kernel::{Kernel, Shape, TypedKernel};
use crate::neighbors::CellList;

/// Diagnostics with a support radius per particle (variable resolution, or another code's
/// per-particle smoothing lengths): pair terms use the symmetric h_ab = (h_a + h_b)/2, so a
/// pair counts when |r_ab| < h_ab; the self term is V_a W(0, h_a) and the cheap matrix uses
/// c = c_K/h_a². With every h_a equal this is [`super::compute`] bit for bit.
///
/// `support` (length), one per particle, positive and finite.
pub fn compute_variable<const D: usize>(
    positions: &[[f64; D]],
    volumes: &[f64],
    support: &[f64],
    kind: crate::kernel::KernelKind,
    cheap: bool,
) -> Result<Diagnostics, Error> {
    if support.len() != positions.len() {
        return Err(Error::InvalidInput(format!(
            "{} support radii for {} particles",
            support.len(),
            positions.len()
        )));
    }
    if let Some(a) = support.iter().position(|h| !(h.is_finite() && *h > 0.0)) {
        return Err(Error::InvalidInput(format!(
            "particle {a} has an invalid support radius {}",
            support[a]
        )));
    }
    let h_max = support.iter().copied().fold(0.0, f64::max);
    let kernel = Kernel::new(kind, if support.is_empty() { 1.0 } else { h_max })?;
    let cells = CellList::new(positions, kernel.support_radius())?;
    let uniform = support.iter().all(|&h| h == h_max);
    let mut out = Diagnostics::default();
    compute_impl(
        &cells,
        cells.rank(),
        volumes,
        (!uniform).then_some(support),
        &kernel,
        cheap,
        &mut out,
    )?;
    Ok(out)
}

/// Kernel values of the pairs of one particle set: one h, or h_ab = (h_a + h_b)/2.
pub(super) trait PairKernel: Sync {
    /// Accumulate the volume-weighted offset Σ V_b r_ab, Σ V_b ([`super::Diagnostics::mean_offset`]).
    const WEIGHTED_OFFSET: bool = false;
    /// (W, s) with ∇_a W = s r_ab for the pair (s, t) of sorted indices, `None` when
    /// |r_ab| ≥ h_ab.
    fn pair(&self, s: usize, t: usize, r2: f64) -> Option<(f64, f64)>;
    /// W(0, h_s).
    fn w0(&self, s: usize) -> f64;
    /// c = c_K/h_s² of the cheap matrix.
    fn c(&self, s: usize) -> f64;
}

pub(super) struct Uniform<const D: usize, S: Shape> {
    pub(super) k: TypedKernel<D, S>,
    pub(super) w0: f64,
    pub(super) c: f64,
}

impl<const D: usize, S: Shape> PairKernel for Uniform<D, S> {
    #[inline(always)]
    fn pair(&self, _: usize, _: usize, r2: f64) -> Option<(f64, f64)> {
        Some(self.k.value_and_gradient_factor(r2))
    }
    fn w0(&self, _: usize) -> f64 {
        self.w0
    }
    fn c(&self, _: usize) -> f64 {
        self.c
    }
}

pub(super) struct Variable<'a, const D: usize, S: Shape> {
    pub(super) k: TypedKernel<D, S>,
    pub(super) h: &'a [f64],
    pub(super) h0: f64,
    pub(super) c_k: f64,
}

impl<const D: usize, S: Shape> PairKernel for Variable<'_, D, S> {
    const WEIGHTED_OFFSET: bool = true;
    #[inline(always)]
    fn pair(&self, s: usize, t: usize, r2: f64) -> Option<(f64, f64)> {
        self.k.pair_values(self.h0, self.h[s], self.h[t], r2)
    }
    fn w0(&self, s: usize) -> f64 {
        self.k
            .with_support(self.h[s])
            .value_and_gradient_factor(0.0)
            .0
    }
    fn c(&self, s: usize) -> f64 {
        self.c_k / (self.h[s] * self.h[s])
    }
}
