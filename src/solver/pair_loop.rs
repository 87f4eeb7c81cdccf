//! Neighbour pairs with their kernel values, and the parallel per-particle loop over them.
//!
//! [`PairList`] is rebuilt once per step from the cell list (the positions do not change between
//! the four loops that use it: walls, momentum, density gradient, continuity); it stores, per
//! directed pair (a, b) except wall–wall pairs, r_ab = r_a − r_b, W_ab and the factor s_ab with ∇_a W_ab = s_ab r_ab.
//! Each stage implements [`PairLoop`]: `particle(pairs, a)` computes the whole result of
//! particle `a` from its pairs in the list's fixed order, so every result is bitwise
//! independent of the thread count.

use crate::kernel::{Kernel, KernelVisitor, Shape, TypedKernel};
use crate::neighbors::CellList;
use rayon::prelude::*;

/// Particles per rayon task and per pair-list chunk.
const CHUNK: usize = 256;

/// One directed pair (a, b): the neighbour index and the kernel values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair<const D: usize> {
    /// r_ab = r_a − r_b (m).
    pub r: [f64; D],
    /// W_ab (1/m^D).
    pub w: f64,
    /// s_ab with ∇_a W_ab = s_ab r_ab (1/m^{D+2}).
    pub s: f64,
    /// Neighbour index b.
    pub b: u32,
}

/// The pairs of CHUNK consecutive particles in compressed-row form.
#[derive(Clone, Debug, Default)]
pub struct Chunk<const D: usize> {
    /// Row offsets into `pairs`, one more than the chunk's particles.
    pub offsets: Vec<usize>,
    /// The pairs, row after row.
    pub pairs: Vec<Pair<D>>,
}

impl<const D: usize> Chunk<D> {
    fn clear(&mut self) {
        self.offsets.clear();
        self.offsets.push(0);
        self.pairs.clear();
    }
}

/// Directed neighbour pairs (b ≠ a, |r_ab| < h), stored per chunk of particles so that every
/// rebuild reuses the previous allocation and needs no concatenation.
#[derive(Clone, Debug, Default)]
pub struct PairList<const D: usize> {
    chunks: Vec<Chunk<D>>,
    n: usize,
}

impl<const D: usize> PairList<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Particle a's chunk and the index range of its pairs in it.
    #[inline]
    pub fn row(&self, a: usize) -> (&Chunk<D>, std::ops::Range<usize>) {
        let c = &self.chunks[a / CHUNK];
        let i = a % CHUNK;
        (c, c.offsets[i]..c.offsets[i + 1])
    }

    /// Total number of stored pairs.
    pub fn n_pairs(&self) -> usize {
        self.chunks.iter().map(|c| c.pairs.len()).sum()
    }

    /// Rebuild for the cell list's particles (indices = cell-sorted positions), leaving out
    /// pairs of two wall particles (no stage uses them; `is_wall` in cell-sorted order).
    ///
    /// `support` holds h_a per particle (m, cell-sorted) when the resolution is mixed, `None`
    /// when every particle has the kernel's support radius. With mixed h a pair (a, b) is kept
    /// when |r_ab| < h_ab = (h_a + h_b)/2 and its kernel values use h_ab (the cell list must
    /// then be built with the largest h); where h_ab equals the kernel's h the values are the
    /// kernel's own, bit for bit.
    pub fn rebuild(
        &mut self,
        cells: &CellList<D>,
        kernel: &Kernel<D>,
        is_wall: &[bool],
        support: Option<&[f64]>,
    ) {
        self.n = cells.len();
        self.chunks
            .resize_with(self.n.div_ceil(CHUNK), Chunk::default);
        kernel.dispatch(Builder {
            cells,
            is_wall,
            support,
            h0: kernel.support_radius(),
            chunks: &mut self.chunks,
        });
    }
}

struct Builder<'a, const D: usize> {
    cells: &'a CellList<D>,
    is_wall: &'a [bool],
    support: Option<&'a [f64]>,
    h0: f64,
    chunks: &'a mut Vec<Chunk<D>>,
}

impl<const D: usize> KernelVisitor<D> for Builder<'_, D> {
    type Output = ();
    fn visit<S: Shape>(self, k: TypedKernel<D, S>) {
        let (cells, is_wall, support, h0) = (self.cells, self.is_wall, self.support, self.h0);
        let n = cells.len();
        self.chunks
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, part)| {
                part.clear();
                for a in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let wall = is_wall[a];
                    match support {
                        None => cells.for_each_neighbor(a, |b, r_ab, r2| {
                            if wall && is_wall[b] {
                                return;
                            }
                            let (w, s) = k.value_and_gradient_factor(r2);
                            part.pairs.push(Pair {
                                r: r_ab,
                                w,
                                s,
                                b: b as u32,
                            });
                        }),
                        Some(h) => cells.for_each_neighbor(a, |b, r_ab, r2| {
                            let h_ab = 0.5 * (h[a] + h[b]);
                            if (wall && is_wall[b]) || r2 >= h_ab * h_ab {
                                return;
                            }
                            let (w, s) = if h_ab == h0 {
                                k.value_and_gradient_factor(r2)
                            } else {
                                k.with_support(h_ab).value_and_gradient_factor(r2)
                            };
                            part.pairs.push(Pair {
                                r: r_ab,
                                w,
                                s,
                                b: b as u32,
                            });
                        }),
                    }
                    part.offsets.push(part.pairs.len());
                }
            });
    }
}

/// h_ab / h₀ of the pair (a, b), h_ab = (h_a + h_b)/2 with h_a from `support` (m): exactly 1
/// when both particles have the base support radius `h0`, so that uniform runs multiply by 1.
#[inline(always)]
pub fn support_ratio(support: &[f64], a: usize, b: usize, h0: f64) -> f64 {
    let (ha, hb) = (support[a], support[b]);
    if ha == h0 && hb == h0 {
        1.0
    } else {
        0.5 * (ha + hb) / h0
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::KernelKind;

    #[test]
    fn the_mixed_path_with_equal_support_is_the_uniform_path_bit_for_bit() {
        let dx = 0.1;
        let pos: Vec<[f64; 2]> = (0..400)
            .map(|k| {
                let (i, j) = ((k % 20) as f64, (k / 20) as f64);
                [
                    i * dx + 0.013 * (j * 1.7).sin() * dx,
                    j * dx + 0.02 * (i * 0.9).cos() * dx,
                ]
            })
            .collect();
        let is_wall: Vec<bool> = (0..400).map(|k| k < 40).collect();
        for kind in [KernelKind::WendlandC2, KernelKind::QuinticSpline] {
            let h = 3.0 * dx;
            let kernel = Kernel::<2>::new(kind, h).unwrap();
            let cells = CellList::new(&pos, h).unwrap();
            let wall_sorted: Vec<bool> =
                cells.order().iter().map(|&i| is_wall[i as usize]).collect();
            let mut uniform = PairList::default();
            uniform.rebuild(&cells, &kernel, &wall_sorted, None);
            let same = vec![h; 400];
            let mut mixed = PairList::default();
            mixed.rebuild(&cells, &kernel, &wall_sorted, Some(&same));
            assert_eq!(uniform.n_pairs(), mixed.n_pairs());
            for a in 0..400 {
                let (cu, ru) = uniform.row(a);
                let (cm, rm) = mixed.row(a);
                assert_eq!(cu.pairs[ru], cm.pairs[rm]);
            }
            // with_support(h) reproduces the kernel's own constants
            let mut direct = None;
            kernel.dispatch(Probe(&mut direct, h));
            let (w1, s1, w2, s2) = direct.unwrap();
            assert_eq!(w1.to_bits(), w2.to_bits());
            assert_eq!(s1.to_bits(), s2.to_bits());
        }
    }

    struct Probe<'a>(&'a mut Option<(f64, f64, f64, f64)>, f64);

    impl KernelVisitor<2> for Probe<'_> {
        type Output = ();
        fn visit<S: Shape>(self, k: TypedKernel<2, S>) {
            let r2 = (0.37 * self.1).powi(2);
            let (w1, s1) = k.value_and_gradient_factor(r2);
            let (w2, s2) = k.with_support(self.1).value_and_gradient_factor(r2);
            *self.0 = Some((w1, s1, w2, s2));
        }
    }
}
