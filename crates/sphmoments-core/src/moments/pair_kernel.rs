//! Kernel values of the pairs of a particle set with one support radius h, or with a support
//! radius per particle and the symmetric pair support h_ab = (h_a + h_b)/2 (variable
//! resolution; another code's per-particle smoothing lengths).

use crate::kernel::{Shape, TypedKernel};

/// Kernel values of the pairs of one particle set: one h, or h_ab = (h_a + h_b)/2.
pub(super) trait PairKernel: Sync {
    /// Accumulate the volume-weighted offset Σ V_b r_ab, Σ V_b ([`super::Diagnostics::mean_offset`]).
    const WEIGHTED_OFFSET: bool = false;
    /// (W, s) with ∇_a W = s r_ab for the pair (s, t) of sorted indices, `None` when
    /// |r_ab| ≥ h_ab.
    fn pair(&self, s: usize, t: usize, r2: f64) -> Option<(f64, f64)>;
    /// [`Self::pair`] of the neighbours `t` of s at squared distances `r2` (as many): (W, s)
    /// into `w`, `gs` and whether the pair counts into `keep` ((0, 0) where not); true when
    /// every pair counts.
    #[inline(always)]
    fn pairs(
        &self,
        s: usize,
        t: &[u32],
        r2: &[f64],
        w: &mut [f64],
        gs: &mut [f64],
        keep: &mut [bool],
    ) -> bool {
        let mut all = true;
        for (k, (&t, &r2)) in t.iter().zip(r2).enumerate() {
            let (pair, inside) = match self.pair(s, t as usize, r2) {
                Some(pair) => (pair, true),
                None => ((0.0, 0.0), false),
            };
            (w[k], gs[k]) = pair;
            keep[k] = inside;
            all &= inside;
        }
        all
    }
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
    /// One loop over r² alone, without a branch out of it, which the compiler vectorises
    /// (two pairs per square root and per multiplication).
    #[inline(always)]
    fn pairs(
        &self,
        _: usize,
        _: &[u32],
        r2: &[f64],
        w: &mut [f64],
        gs: &mut [f64],
        _: &mut [bool],
    ) -> bool {
        for ((w, gs), &r2) in w.iter_mut().zip(gs.iter_mut()).zip(r2) {
            (*w, *gs) = self.k.value_and_gradient_factor(r2);
        }
        true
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
