//! Neighbour pairs with their kernel values, and the parallel per-particle loop over them.
//!
//! [`PairList`] is built once per step from the cell list (the positions do not change between
//! the four loops that use it: walls, momentum, density gradient, continuity); it stores, per
//! directed pair (a, b) except wall–wall pairs, r_ab = r_a − r_b, W_ab and the factor s_ab with ∇_a W_ab = s_ab r_ab.
//! Each stage implements [`PairLoop`]: `particle(pairs, a)` computes the whole result of
//! particle `a` from its pairs in the list's fixed order, so every result is bitwise
//! independent of the thread count.

use crate::kernel::{Kernel, KernelVisitor, Shape, TypedKernel};
use crate::neighbors::CellList;
use rayon::prelude::*;

/// Particles per rayon task.
const CHUNK: usize = 256;

/// Directed neighbour pairs (b ≠ a, |r_ab| < h) in compressed-row form.
#[derive(Clone, Debug, Default)]
pub struct PairList<const D: usize> {
    /// Row offsets, length N + 1.
    pub offsets: Vec<usize>,
    /// Neighbour index b.
    pub index: Vec<u32>,
    /// r_ab = r_a − r_b (m).
    pub r: Vec<[f64; D]>,
    /// W_ab (1/m^D).
    pub w: Vec<f64>,
    /// s_ab with ∇_a W_ab = s_ab r_ab (1/m^{D+2}).
    pub s: Vec<f64>,
}

impl<const D: usize> PairList<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The index range of particle a's pairs.
    #[inline]
    pub fn range(&self, a: usize) -> std::ops::Range<usize> {
        self.offsets[a]..self.offsets[a + 1]
    }

    /// The pairs of the cell list's particles (indices = cell-sorted positions), leaving out
    /// pairs of two wall particles (no stage uses them; `is_wall` in cell-sorted order).
    pub fn build(cells: &CellList<D>, kernel: &Kernel<D>, is_wall: &[bool]) -> Self {
        kernel.dispatch(Builder { cells, is_wall })
    }
}

struct Builder<'a, const D: usize> {
    cells: &'a CellList<D>,
    is_wall: &'a [bool],
}

impl<const D: usize> KernelVisitor<D> for Builder<'_, D> {
    type Output = PairList<D>;
    fn visit<S: Shape>(self, k: TypedKernel<D, S>) -> PairList<D> {
        let (cells, is_wall) = (self.cells, self.is_wall);
        let n = cells.len();
        let chunks: Vec<PairList<D>> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut part = PairList::default();
                for a in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let wall = is_wall[a];
                    cells.for_each_neighbor(a, |b, r_ab, r2| {
                        if wall && is_wall[b] {
                            return;
                        }
                        let (w, s) = k.value_and_gradient_factor(r2);
                        part.index.push(b as u32);
                        part.r.push(r_ab);
                        part.w.push(w);
                        part.s.push(s);
                    });
                    part.offsets.push(part.index.len());
                }
                part
            })
            .collect();
        let total: usize = chunks.iter().map(|c| c.index.len()).sum();
        let mut list = PairList {
            offsets: Vec::with_capacity(n + 1),
            index: Vec::with_capacity(total),
            r: Vec::with_capacity(total),
            w: Vec::with_capacity(total),
            s: Vec::with_capacity(total),
        };
        list.offsets.push(0);
        for c in chunks {
            let base = list.index.len();
            list.offsets.extend(c.offsets.iter().map(|o| o + base));
            list.index.extend_from_slice(&c.index);
            list.r.extend_from_slice(&c.r);
            list.w.extend_from_slice(&c.w);
            list.s.extend_from_slice(&c.s);
        }
        list
    }
}

/// A per-particle computation over neighbour pairs.
pub trait PairLoop<const D: usize>: Sync {
    /// Result of one particle.
    type Out: Send;
    /// Result of particle `a` (index into the cell-sorted particle arrays).
    fn particle(&self, pairs: &PairList<D>, a: usize) -> Self::Out;
}

/// Run `stage` for every particle, writing particle a's result to `out[a]` (the vector's
/// allocation is reused).
pub fn run<const D: usize, L: PairLoop<D>>(stage: &L, pairs: &PairList<D>, out: &mut Vec<L::Out>) {
    (0..pairs.len())
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(|a| stage.particle(pairs, a))
        .collect_into_vec(out);
}
