//! The sums of one particle over its neighbours (paper Eq. 3 and the diagnostics' sums), in
//! passes over batches of neighbours ([`crate::neighbors::batch`]): the kernel values V_b W_ab
//! and V_b s_ab (∇_a W_ab = s_ab r_ab) of a batch first, then the Shepard sum, the first
//! moments and the gradient sums, then the lower-right block (and, when asked for, the cheap
//! matrix's second moments and the volume-weighted offset). Each pass keeps its sums in
//! registers; every sum adds its terms one neighbour after the other in the search's order,
//! with the operations of a loop that adds one neighbour to every sum, so the values are that
//! loop's bit for bit (x − y is x + (−y) exactly, so no sign is rearranged either).

use super::Acc;
use super::pair_kernel::PairKernel;
use super::search::NeighborSearch;
use crate::neighbors::batch::{BATCH, NeighborBatch};

/// Scratch space of [`accumulate`], reused from particle to particle: a batch and its
/// per-neighbour V_b W_ab, V_b s_ab and V_b.
pub(super) struct Scratch<const D: usize> {
    batch: NeighborBatch<D>,
    vw: [f64; BATCH],
    g: [f64; BATCH],
    vb: [f64; BATCH],
    keep: [bool; BATCH],
}

impl<const D: usize> Default for Scratch<D> {
    fn default() -> Self {
        Self {
            batch: NeighborBatch::default(),
            vw: [0.0; BATCH],
            g: [0.0; BATCH],
            vb: [0.0; BATCH],
            keep: [true; BATCH],
        }
    }
}

/// Running sums of one particle (the entries of M before assembly, module docs of
/// [`super`]).
#[derive(Clone, Copy)]
struct Sums<const D: usize> {
    /// Σ V W (Shepard sum, the self term included)
    m00: f64,
    /// −Σ V r^j W
    first: [f64; D],
    /// Σ V ∂_i W
    grad: [f64; D],
    /// −Σ V r^j ∂_i W
    block: [[f64; D]; D],
    /// Σ V W r^i r^j (cheap matrix, Eq. 13)
    s2: [[f64; D]; D],
    /// Σ r_ab (Sec. II-D.1)
    sum_r: [f64; D],
    /// Σ V_b r_ab and Σ V_b (variable support only)
    vsum_r: [f64; D],
    vsum: f64,
    n_h: u32,
}

/// The sums of the particle at sorted position `s` over its neighbours.
#[inline(always)]
pub(super) fn accumulate<const D: usize, N: NeighborSearch<D>, K: PairKernel>(
    cells: &N,
    vol: &[f64],
    kernel: &K,
    s: usize,
    cheap: bool,
    scratch: &mut Scratch<D>,
) -> Acc<D> {
    let mut a = Sums::<D> {
        m00: vol[s] * kernel.w0(s), // self term V_a W(0)
        first: [0.0; D],
        grad: [0.0; D],
        block: [[0.0; D]; D],
        s2: [[0.0; D]; D],
        sum_r: [0.0; D],
        vsum_r: [0.0; D],
        vsum: 0.0,
        n_h: 0,
    };
    let Scratch {
        batch,
        vw,
        g,
        vb,
        keep,
    } = scratch;
    cells.for_each_batch(s, batch, &mut a, |a, b| {
        weights(kernel, s, b, vw, g, keep);
        let n = b.len();
        a.n_h += n as u32;
        zeroth_and_first(a, b, vol, &mut vw[..n], &mut g[..n], &mut vb[..n]);
        lower_block(a, b, &g[..n]);
        if cheap {
            second(a, b, &vw[..n]);
        }
        if K::WEIGHTED_OFFSET {
            weighted_offset(a, b, &vb[..n]);
        }
    });
    let side = D + 1;
    let mut acc = Acc::<D> {
        m: [0.0; 16],
        s2: [0.0; 9],
        sum_r: a.sum_r,
        n_h: a.n_h,
        vsum_r: a.vsum_r,
        vsum: a.vsum,
    };
    acc.m[0] = a.m00;
    for i in 0..D {
        acc.m[1 + i] = a.first[i];
        acc.m[(1 + i) * side] = a.grad[i];
        for j in 0..D {
            acc.m[(1 + i) * side + 1 + j] = a.block[i][j];
            acc.s2[i * D + j] = a.s2[i][j];
        }
    }
    acc
}

/// W_ab and s_ab of the batch's neighbours into `w` and `gs`; the pairs outside their support
/// (h_ab of variable resolution) are dropped from the batch and the two arrays.
#[inline(always)]
fn weights<const D: usize, K: PairKernel>(
    kernel: &K,
    s: usize,
    b: &mut NeighborBatch<D>,
    w: &mut [f64; BATCH],
    gs: &mut [f64; BATCH],
    keep: &mut [bool; BATCH],
) {
    let n = b.len();
    if !kernel.pairs(s, b.t(), b.r2(), &mut w[..n], &mut gs[..n], &mut keep[..n]) {
        let mut m = 0;
        for k in 0..n {
            if keep[k] {
                (w[m], gs[m]) = (w[k], gs[k]);
                m += 1;
            }
        }
        b.retain(&keep[..n]);
    }
}

/// The components of r_ab of the batch's neighbours, each `n` long.
#[inline(always)]
fn components<const D: usize>(b: &NeighborBatch<D>, n: usize) -> [&[f64]; D] {
    std::array::from_fn(|k| &b.r(k)[..n])
}

/// Σ V W, −Σ V r^j W, Σ r_ab and Σ V ∂_i W = Σ (V s) r^i, given W and s in `vw` and `g`,
/// which it turns into V_b W_ab and V_b s_ab (V_b into `vb`).
#[inline(always)]
fn zeroth_and_first<const D: usize>(
    a: &mut Sums<D>,
    b: &NeighborBatch<D>,
    vol: &[f64],
    vw: &mut [f64],
    g: &mut [f64],
    vb: &mut [f64],
) {
    let n = vw.len();
    let r = components(b, n);
    let (t, g, vb) = (&b.t()[..n], &mut g[..n], &mut vb[..n]);
    let (mut m00, mut first, mut sum_r, mut grad) = (a.m00, a.first, a.sum_r, a.grad);
    for k in 0..n {
        let v = vol[t[k] as usize];
        let w = v * vw[k]; // V_b W_ab
        let gk = v * g[k]; // V_b ∇_a W_ab = gk · r_ab
        (vw[k], g[k], vb[k]) = (w, gk, v);
        m00 += w;
        for j in 0..D {
            let rj = r[j][k];
            first[j] -= w * rj;
            sum_r[j] += rj;
            grad[j] += gk * rj; // V_b ∂_j W_ab
        }
    }
    (a.m00, a.first, a.sum_r, a.grad) = (m00, first, sum_r, grad);
}

/// −Σ V r^j ∂_i W, with V ∂_i W = (V s) r^i as in [`zeroth_and_first`].
#[inline(always)]
fn lower_block<const D: usize>(a: &mut Sums<D>, b: &NeighborBatch<D>, g: &[f64]) {
    let n = g.len();
    let r = components(b, n);
    let mut block = a.block;
    for k in 0..n {
        for i in 0..D {
            let gi = g[k] * r[i][k];
            for j in 0..D {
                block[i][j] -= r[j][k] * gi;
            }
        }
    }
    a.block = block;
}

/// Σ V W r^i r^j of the cheap matrix.
#[inline(always)]
fn second<const D: usize>(a: &mut Sums<D>, b: &NeighborBatch<D>, vw: &[f64]) {
    let n = vw.len();
    let r = components(b, n);
    let mut s2 = a.s2;
    for k in 0..n {
        for i in 0..D {
            for j in 0..D {
                s2[i][j] += vw[k] * r[i][k] * r[j][k];
            }
        }
    }
    a.s2 = s2;
}

/// Σ V_b r_ab and Σ V_b.
#[inline(always)]
fn weighted_offset<const D: usize>(a: &mut Sums<D>, b: &NeighborBatch<D>, vb: &[f64]) {
    let n = vb.len();
    let r = components(b, n);
    let (mut vsum_r, mut vsum) = (a.vsum_r, a.vsum);
    for k in 0..n {
        for j in 0..D {
            vsum_r[j] += vb[k] * r[j][k];
        }
        vsum += vb[k];
    }
    (a.vsum_r, a.vsum) = (vsum_r, vsum);
}
