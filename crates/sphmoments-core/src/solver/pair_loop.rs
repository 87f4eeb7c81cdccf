//! Neighbour pairs with their kernel values, and the parallel per-particle loop over them.
//!
//! Pairs come from the candidates of the [`VerletList`], filtered by the current distance
//! (|r_ab| < h, or h_ab = (h_a + h_b)/2 with mixed resolution), wall–wall pairs left out:
//! * [`StepPairs`], the compact pairs (b, s_ab with ∇_a W_ab = s_ab r_ab) of the fluid rows,
//!   formed once per step by the momentum loop and read by the next step's continuity;
//! * [`PairList`], the full records (r_ab, W_ab, s_ab) that the adaptivity's planning reads,
//!   filled only at adaptations.
//!
//! Both are [`Rows`] (per-chunk compressed rows). Each stage implements [`PairLoop`]:
//! `particle(pairs, a)` computes the whole result of particle `a` from its pairs in the list's
//! fixed order, so every result is bitwise independent of the thread count.

use super::rows::{CHUNK, Rows};
use super::verlet::VerletList;
use crate::kernel::{Kernel, Shape, TypedKernel, pair_support};
use rayon::prelude::*;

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

/// Directed neighbour pairs (b ≠ a, |r_ab| < h) with their kernel values, per particle.
#[derive(Clone, Debug, Default)]
pub struct PairList<const D: usize> {
    rows: Rows<Vec<Pair<D>>>,
}

impl<const D: usize> PairList<D> {
    /// Particle a's pairs.
    #[inline]
    pub fn row(&self, a: usize) -> &[Pair<D>] {
        let (pairs, range) = self.rows.row(a);
        &pairs[range]
    }

    /// Total number of stored pairs.
    #[cfg(test)]
    pub fn n_pairs(&self) -> usize {
        self.rows.n_records()
    }

    /// Fill from the candidates of `list` at the current (cell-sorted) `positions` (m): every
    /// candidate b with |r_ab| < h (uniform) or < h_ab = (h_a + h_b)/2 (`support` holds h_a
    /// per particle, m, when the resolution is mixed) with its kernel values; with mixed h the
    /// values use h_ab, and where h_ab equals the kernel's h they are the kernel's own, bit for
    /// bit. The list leaves out wall–wall pairs.
    pub fn fill(
        &mut self,
        list: &VerletList<D>,
        x: &[[f64; D]],
        kernel: &Kernel<D>,
        support: Option<&[f64]>,
    ) {
        let h0 = kernel.support_radius();
        crate::with_typed_kernel!(kernel, |k| {
            self.rows.fill(list.len(), |a, pairs| {
                for &b in list.row(a) {
                    let r = separation(x, a, b as usize);
                    let r2 = distance2(x[a], x[b as usize]);
                    let Some((w, s)) = pair_kernel(&k, support, h0, a, b as usize, r2) else {
                        continue;
                    };
                    pairs.push(Pair { r, w, s, b });
                }
            })
        })
    }
}

/// W_ab and s_ab (∇_a W_ab = s_ab r_ab) of the pair (a, b) at squared distance `r2` (m²), or
/// `None` beyond its support: h₀ for a uniform set (`support` = `None`), h_ab = (h_a + h_b)/2 with
/// `support` (h_a per particle, m) for a mixed one, where h_ab = h₀ uses the kernel's own
/// constants bit for bit.
#[inline(always)]
pub fn pair_kernel<const D: usize, S: Shape>(
    k: &TypedKernel<D, S>,
    support: Option<&[f64]>,
    h0: f64,
    a: usize,
    b: usize,
    r2: f64,
) -> Option<(f64, f64)> {
    match support {
        None => (r2 < h0 * h0).then(|| k.value_and_gradient_factor(r2)),
        Some(h) => k.pair_values(h0, h[a], h[b], r2),
    }
}

/// |r_ab|² (m²) of two positions, summed over the axes in order.
#[inline(always)]
pub fn distance2<const D: usize>(xa: [f64; D], xb: [f64; D]) -> f64 {
    let mut r2 = 0.0;
    for d in 0..D {
        let r = xa[d] - xb[d];
        r2 += r * r;
    }
    r2
}

/// The pairs of one step in compact form, for the solver's fluid loops: per directed pair
/// (a fluid) the neighbour b and s_ab (∇_a W_ab = s_ab r_ab, 1/m^{D+2}); wall rows are empty
/// (the wall stage reads the candidates itself). r_ab is recomputed from the positions (the
/// same subtraction, so the same bits): 12 bytes per pair instead of [`Pair`]'s 40 or 48,
/// which is what the loops are limited by. Filled by the momentum loop
/// ([`super::momentum::Acceleration::run`]) or, after the set changed, by [`StepPairs::fill`].
#[derive(Clone, Debug, Default)]
pub struct StepPairs<const D: usize> {
    rows: Rows<(Vec<u32>, Vec<f64>)>,
}

impl<const D: usize> StepPairs<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Particle a's neighbours and their s_ab (empty for walls).
    #[inline]
    pub fn row(&self, a: usize) -> (&[u32], &[f64]) {
        let ((b, s), range) = self.rows.row(a);
        (&b[range.clone()], &s[range])
    }

    /// Fill the rows of `n` particles with `row(a, b, s)`, which appends particle a's pairs
    /// to `b` and `s` and returns its two results, written to `first[a]` and `second[a]`; in
    /// parallel over chunks of particles, each row in its own fixed order.
    pub fn fill_with<F>(
        &mut self,
        n: usize,
        first: &mut Vec<[f64; D]>,
        second: &mut Vec<[f64; D]>,
        row: F,
    ) where
        F: Fn(usize, &mut Vec<u32>, &mut Vec<f64>) -> ([f64; D], [f64; D]) + Sync,
    {
        self.rows
            .fill_with(n, (first, second), ([0.0; D], [0.0; D]), |a, (b, s)| {
                row(a, b, s)
            });
    }

    /// Fill the fluid rows as [`PairList::fill`] (same pairs, same order, same s_ab), with
    /// `own_support` also the pairs within max(h_a, h_b) ([`fluid_row`]).
    pub fn fill(
        &mut self,
        list: &VerletList<D>,
        x: &[[f64; D]],
        kernel: &Kernel<D>,
        is_wall: &[bool],
        support: Option<&[f64]>,
        own_support: bool,
    ) {
        let h0 = kernel.support_radius();
        crate::with_typed_kernel!(kernel, |k| {
            self.rows.fill(list.len(), |a, (b, s)| {
                if !is_wall[a] {
                    fluid_row(&k, list.row(a), x, support, own_support, h0, a, b, s);
                }
            })
        })
    }
}

/// The compact pairs (b, s_ab) of fluid particle `a` from its candidates `cand`, appended to
/// `b_out` and `s_out`: those within h (uniform) or h_ab (mixed), and with `own_support` (mixed
/// only) also those within max(h_a, h_b), with s_ab = 0 beyond h_ab.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn fluid_row<const D: usize, S: Shape>(
    k: &TypedKernel<D, S>,
    cand: &[u32],
    x: &[[f64; D]],
    support: Option<&[f64]>,
    own_support: bool,
    h0: f64,
    a: usize,
    b_out: &mut Vec<u32>,
    s_out: &mut Vec<f64>,
) {
    let xa = x[a];
    if let Some(h) = support {
        for &b in cand {
            let r2 = distance2(xa, x[b as usize]);
            let values = pair_kernel(k, support, h0, a, b as usize, r2);
            if let Some((_, s)) = values {
                b_out.push(b);
                s_out.push(s);
            } else if own_support {
                // the own-support pressure term also needs the pairs within the larger of the
                // two supports beyond h_ab; their h_ab terms are zero
                let h_max = h[a].max(h[b as usize]);
                if r2 < h_max * h_max {
                    b_out.push(b);
                    s_out.push(0.0);
                }
            }
        }
        return;
    }
    // Uniform h: every candidate is written (b and r²) and the row advances only for
    // |r_ab| < h, so the loop has no data-dependent branch; then the kernel of the pairs
    // alone, in a loop without control flow that the compiler vectorises.
    let start = b_out.len();
    b_out.resize(start + cand.len(), 0);
    s_out.resize(start + cand.len(), 0.0);
    let (bs, ss) = (&mut b_out[start..], &mut s_out[start..]);
    let h2 = h0 * h0;
    let mut n = 0;
    for &b in cand {
        let r2 = distance2(xa, x[b as usize]);
        bs[n] = b;
        ss[n] = r2;
        n += usize::from(r2 < h2);
    }
    for s in &mut ss[..n] {
        *s = k.value_and_gradient_factor(*s).1;
    }
    b_out.truncate(start + n);
    s_out.truncate(start + n);
}

/// r_ab = r_a − r_b (m).
#[inline(always)]
pub fn separation<const D: usize>(x: &[[f64; D]], a: usize, b: usize) -> [f64; D] {
    let (xa, xb) = (x[a], x[b]);
    let mut r = [0.0; D];
    for d in 0..D {
        r[d] = xa[d] - xb[d];
    }
    r
}

/// h_ab / h₀ of the pair (a, b), h_ab = (h_a + h_b)/2 with h_a from `support` (m): exactly 1
/// when both particles have the base support radius `h0`, so that uniform runs multiply by 1.
#[inline(always)]
pub fn support_ratio(support: &[f64], a: usize, b: usize, h0: f64) -> f64 {
    let (ha, hb) = (support[a], support[b]);
    if ha == h0 && hb == h0 {
        1.0
    } else {
        pair_support(ha, hb) / h0
    }
}

/// A per-particle computation over neighbour pairs.
pub trait PairLoop<const D: usize>: Sync {
    /// Result of one particle.
    type Out: Send;
    /// Result of particle `a` (index into the cell-sorted particle arrays).
    fn particle(&self, pairs: &StepPairs<D>, a: usize) -> Self::Out;
}

/// Run `stage` for every particle, writing particle a's result to `out[a]` (the vector's
/// allocation is reused).
pub fn run<const D: usize, L: PairLoop<D>>(stage: &L, pairs: &StepPairs<D>, out: &mut Vec<L::Out>) {
    (0..pairs.len())
        .into_par_iter()
        .with_min_len(CHUNK)
        .with_max_len(CHUNK)
        .map(|a| stage.particle(pairs, a))
        .collect_into_vec(out);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::KernelKind;
    use crate::neighbors::CellList;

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
            let skin = 0.1 * h;
            let cells = CellList::new(&pos, h + skin).unwrap();
            let wall_sorted: Vec<bool> =
                cells.order().iter().map(|&i| is_wall[i as usize]).collect();
            let x = cells.sorted_positions();
            let mut list = VerletList::default();
            list.rebuild(&cells, &wall_sorted, None, false, skin);
            let mut uniform = PairList::default();
            uniform.fill(&list, x, &kernel, None);
            let same = vec![h; 400];
            let mut mixed = PairList::default();
            mixed.fill(&list, x, &kernel, Some(&same));
            // against brute force: every pair within h except wall–wall, with its kernel values
            for a in 0..400 {
                let found: Vec<u32> = uniform.row(a).iter().map(|p| p.b).collect();
                let expected: Vec<u32> = (0..400u32)
                    .filter(|&b| {
                        let r2: f64 = (0..2).map(|d| (x[a][d] - x[b as usize][d]).powi(2)).sum();
                        b as usize != a
                            && r2 < h * h
                            && !(wall_sorted[a] && wall_sorted[b as usize])
                    })
                    .collect();
                let mut sorted = found.clone();
                sorted.sort_unstable();
                assert_eq!(sorted, expected, "particle {a}");
                for p in uniform.row(a) {
                    let r2: f64 = p.r.iter().map(|v| v * v).sum();
                    let r = r2.sqrt();
                    assert!((p.w - kernel.value(r)).abs() <= 1e-12 * kernel.value(0.0));
                }
            }
            assert_eq!(uniform.n_pairs(), mixed.n_pairs());
            for a in 0..400 {
                assert_eq!(uniform.row(a), mixed.row(a));
            }
            // with_support(h) reproduces the kernel's own constants
            let (w1, s1, w2, s2) = crate::with_typed_kernel!(kernel, |k| {
                let r2 = (0.37 * h).powi(2);
                let (w1, s1) = k.value_and_gradient_factor(r2);
                let (w2, s2) = k.with_support(h).value_and_gradient_factor(r2);
                (w1, s1, w2, s2)
            });
            assert_eq!(w1.to_bits(), w2.to_bits());
            assert_eq!(s1.to_bits(), s2.to_bits());
        }
    }
}
