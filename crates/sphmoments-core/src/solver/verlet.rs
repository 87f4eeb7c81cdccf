//! Verlet neighbour list with a skin: the candidate pairs of every particle within its search
//! radius plus a skin, kept over several steps.
//!
//! A pair (a, b) is a candidate when |r_ab| < h_ab + skin at the positions of the last rebuild
//! (h_ab = (h_a + h_b)/2, or h for a uniform set; max(h_a, h_b) with the own supports of
//! [`super::PressureGradient::OwnSupport`]). As long as no particle has moved more than skin/2
//! since then, every pair with |r_ab| < h_ab (or max(h_a, h_b)) now is a candidate (the distance of two
//! particles changes by at most the sum of their displacements), so filtering the candidates
//! by the current distance gives exactly the pairs of a fresh search. The solver rebuilds the
//! list (and reorders the particles by cell) only when some particle has moved farther
//! ([`VerletList::needs_rebuild`]), after the particle set changed, and after every output.
//!
//! Wall–wall pairs are left out (no stage of the solver uses them), so a wall particle far from
//! the fluid has an empty row and costs nothing between rebuilds; at a rebuild it skips the rows
//! of cells that hold no fluid particle. Rows list candidates in the
//! cell list's fixed neighbour order, so every per-particle sum is independent of the thread
//! count.

use super::rows::{PASS_TASK, Rows};
use crate::neighbors::{CellList, visit_range};
use rayon::prelude::*;

/// Safety factor on the skin: a rebuild is due when a displacement reaches this fraction of
/// skin/2, which keeps the guarantee against rounding of the distances.
const SKIN_USE: f64 = 0.999;

/// Candidate neighbours of every particle, in compressed-row form per chunk of particles.
#[derive(Clone, Debug, Default)]
pub struct VerletList<const D: usize> {
    /// The candidates of every particle.
    rows: Rows<Vec<u32>>,
    /// Positions at the last rebuild (m).
    reference: Vec<[f64; D]>,
    /// Skin (m).
    skin: f64,
    /// Rebuild scratch: the number of fluid particles before each sorted index.
    fluid_upto: Vec<u32>,
}

impl<const D: usize> VerletList<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.reference.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.reference.is_empty()
    }

    /// The candidates of particle `a` (indices into the cell-sorted arrays).
    #[inline]
    pub fn row(&self, a: usize) -> &[u32] {
        let (cand, range) = self.rows.row(a);
        &cand[range]
    }

    /// Total number of candidate pairs (directed).
    pub fn n_candidates(&self) -> usize {
        self.rows.n_records()
    }

    /// Rebuild from a cell list of the current (cell-sorted) positions whose search radius is
    /// at least the largest h_ab + `skin` (m). `support` holds h_a per particle (m) when the
    /// resolution is mixed, `None` when every particle has the same support radius (all the
    /// cell list's neighbours are then candidates); `own_support` takes max(h_a, h_b) instead of
    /// h_ab as a pair's reach.
    pub fn rebuild(
        &mut self,
        cells: &CellList<D>,
        is_wall: &[bool],
        support: Option<&[f64]>,
        own_support: bool,
        skin: f64,
    ) {
        self.rebuild_rows_of(cells, is_wall, support, own_support, skin, None);
    }

    /// [`VerletList::rebuild`] with the rows of the particles `a` with `rows[a]` false left
    /// empty (a distributed run's ghosts, whose rates come from their owners): their own sums
    /// then cost nothing, and every other row is unchanged.
    pub fn rebuild_rows_of(
        &mut self,
        cells: &CellList<D>,
        is_wall: &[bool],
        support: Option<&[f64]>,
        own_support: bool,
        skin: f64,
        rows: Option<&[bool]>,
    ) {
        let n = cells.len();
        self.skin = skin;
        self.reference.clear();
        self.reference.extend_from_slice(cells.sorted_positions());
        // fluid particles among the first s sorted ones: a wall particle skips the rows of
        // cells that hold walls only (all their candidates would be wall–wall pairs), which in
        // a 3D tank is most of the walls' traversal; the candidates are the same
        let fluid_upto = &mut self.fluid_upto;
        fluid_upto.clear();
        fluid_upto.push(0);
        let mut count = 0;
        fluid_upto.extend(is_wall.iter().map(|&w| {
            count += u32::from(!w);
            count
        }));
        let fluid_upto = &*fluid_upto;
        let (sorted, h2) = (cells.sorted_positions(), cells.h2());
        self.rows.fill(n, |a, cand| {
            if rows.is_some_and(|r| !r[a]) {
                return;
            }
            let wall = is_wall[a];
            let mut visit = |b: usize, _: [f64; D], r2: f64| {
                if wall && is_wall[b] {
                    return;
                }
                if let Some(h) = support {
                    // h_ab, or the larger support for the own-support pressure term
                    let reach = if own_support {
                        h[a].max(h[b])
                    } else {
                        crate::kernel::pair_support(h[a], h[b])
                    } + skin;
                    if r2 >= reach * reach {
                        return;
                    }
                }
                cand.push(b as u32);
            };
            cells.for_each_candidate_range(a, |range| {
                if wall && fluid_upto[range.end] == fluid_upto[range.start] {
                    return;
                }
                visit_range(sorted, a, h2, range, &mut visit);
            });
        });
    }

    /// True when the list no longer covers every pair within h_ab at `positions` (same
    /// particles, same order as at the rebuild): some particle moved more than skin/2, or the
    /// number of particles changed.
    pub fn needs_rebuild(&self, positions: &[[f64; D]]) -> bool {
        if !self.is_current_for(positions.len()) {
            return true;
        }
        let displacement = self.displacement();
        positions
            .par_iter()
            .with_min_len(PASS_TASK)
            .enumerate()
            .any(|(a, x)| displacement.too_far(a, x))
    }

    /// True when the list was built for `n` particles (it may still be out of reach, see
    /// [`Self::displacement`]).
    pub fn is_current_for(&self, n: usize) -> bool {
        n == self.reference.len() && self.rows.len() == n
    }

    /// The displacement test of [`Self::needs_rebuild`] for one particle at a time, for a loop
    /// that moves the particles (the drift) to apply on the way.
    pub fn displacement(&self) -> Displacement<'_, D> {
        let limit = 0.5 * self.skin * SKIN_USE;
        Displacement {
            reference: &self.reference,
            limit2: limit * limit,
        }
    }
}

/// Whether a particle has moved beyond the reach of a [`VerletList`] since its rebuild.
#[derive(Clone, Copy, Debug)]
pub struct Displacement<'a, const D: usize> {
    reference: &'a [[f64; D]],
    limit2: f64,
}

impl<const D: usize> Displacement<'_, D> {
    /// True when particle `a`, now at `x` (m), is skin/2 or farther from where it was at the
    /// rebuild (or its position is not a number).
    #[inline(always)]
    pub fn too_far(&self, a: usize, x: &[f64; D]) -> bool {
        let x0 = &self.reference[a];
        let mut d2 = 0.0;
        for k in 0..D {
            d2 += (x[k] - x0[k]) * (x[k] - x0[k]);
        }
        d2 >= self.limit2 || d2.is_nan()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pair within h after moving each particle by less than skin/2 is a candidate.
    #[test]
    fn candidates_cover_all_pairs_within_the_skin() {
        let dx = 0.1;
        let h = 3.0 * dx;
        let skin = 0.3 * h;
        let pos: Vec<[f64; 2]> = (0..900)
            .map(|k| {
                let (i, j) = ((k % 30) as f64, (k / 30) as f64);
                [
                    i * dx + 0.01 * (j * 1.3).sin(),
                    j * dx + 0.01 * (i * 0.7).cos(),
                ]
            })
            .collect();
        let cells = CellList::new(&pos, h + skin).unwrap();
        let sorted = cells.sorted_positions().to_vec();
        let is_wall = vec![false; pos.len()];
        let mut list = VerletList::default();
        list.rebuild(&cells, &is_wall, None, false, skin);
        // deterministic displacements just below skin/2, in varying directions
        let moved: Vec<[f64; 2]> = sorted
            .iter()
            .enumerate()
            .map(|(a, x)| {
                let phi = a as f64 * 2.399;
                let d = 0.49 * skin;
                [x[0] + d * phi.cos(), x[1] + d * phi.sin()]
            })
            .collect();
        assert!(!list.needs_rebuild(&moved));
        for a in 0..moved.len() {
            let row = list.row(a);
            for b in 0..moved.len() {
                let r2 = (moved[a][0] - moved[b][0]).powi(2) + (moved[a][1] - moved[b][1]).powi(2);
                if b != a && r2 < h * h {
                    assert!(row.contains(&(b as u32)), "pair ({a}, {b}) missing");
                }
            }
        }
        // one particle moved beyond skin/2 triggers a rebuild
        let mut far = sorted.clone();
        far[17][1] += 0.51 * skin;
        assert!(list.needs_rebuild(&far));
        assert!(list.needs_rebuild(&sorted[1..]));
    }

    #[test]
    fn wall_pairs_are_left_out_and_mixed_support_limits_the_reach() {
        let pos: Vec<[f64; 2]> = (0..40).map(|k| [0.05 * k as f64, 0.0]).collect();
        let is_wall: Vec<bool> = (0..40).map(|k| k < 20).collect();
        let support: Vec<f64> = (0..40).map(|k| if k < 30 { 0.2 } else { 0.1 }).collect();
        let cells = CellList::new(&pos, 0.2 + 0.02).unwrap();
        let wall: Vec<bool> = cells.order().iter().map(|&i| is_wall[i as usize]).collect();
        let h: Vec<f64> = cells.order().iter().map(|&i| support[i as usize]).collect();
        let x = cells.sorted_positions();
        let mut list = VerletList::default();
        for own in [false, true] {
            list.rebuild(&cells, &wall, Some(&h), own, 0.02);
            for a in 0..40 {
                for b in 0..40 {
                    let r = (x[a][0] - x[b][0]).abs();
                    let reach = if own {
                        h[a].max(h[b])
                    } else {
                        0.5 * (h[a] + h[b])
                    };
                    let expected = a != b && !(wall[a] && wall[b]) && r < reach + 0.02;
                    assert_eq!(list.row(a).contains(&(b as u32)), expected, "({a}, {b})");
                }
            }
        }
    }
}
