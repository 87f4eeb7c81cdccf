//! Uniform cell list with cell size ≥ h, particles counting-sorted by cell, the cells stored
//! along a Morton curve of tiles of cells ([`super::curve`]).

use super::NeighborList;
use super::grid::GridShape;
use crate::error::Error;
use rayon::prelude::*;

/// A cell list over a fixed set of positions.
///
/// Cells are cubes of side `cell_size ≥ h` on a grid anchored at the bounding-box minimum.
/// Particles are counting-sorted by cell, the cells along a Morton curve of tiles of cells
/// ([`super::curve`]), so that the particles of neighbouring cells lie close together in memory; inside a cell they keep
/// ascending input index ([`CellList::new`]) or ascending key ([`CellList::with_keys`]). The
/// neighbours of a particle are visited in a fixed order that does not depend on the storage
/// order: neighbour cells in lexicographic order of their coordinates (z, y, x; x fastest),
/// inside a cell by input index or key. That makes every per-particle sum independent of the
/// thread count, and the same as with the row-major cell order this type had before.
#[derive(Clone, Debug)]
pub struct CellList<const D: usize> {
    h2: f64,
    /// Cell side (length).
    cell: f64,
    /// Absolute rounding slack of the cell bounds (length).
    slack: f64,
    origin: [f64; D],
    inv_cell: f64,
    dims: [usize; D],
    /// Sorted-index range `[start, end)` of every cell, indexed by the row-major cell index.
    bounds: Vec<[u32; 2]>,
    order: Vec<u32>,
    rank: Vec<u32>,
    sorted: Vec<[f64; D]>,
    cell_of_sorted: Vec<u32>,
}

impl<const D: usize> CellList<D> {
    /// Build the cell list for `positions` and search radius `h` (length unit of the positions);
    /// inside a cell, particles keep ascending input index.
    ///
    /// Errors on h ≤ 0, non-finite h or positions, or more than 2³² − 1 particles. The number of
    /// cells is kept ≤ max(4N, 64): for very sparse or spread-out sets the cells grow beyond h
    /// (still exact, just more candidates per cell).
    pub fn new(positions: &[[f64; D]], h: f64) -> Result<Self, Error> {
        Self::build(positions, h, None, None)
    }

    /// As [`CellList::new`], with the particles of a cell in ascending `keys` (one distinct
    /// key per particle, e.g. particle ids), so that the order in which a particle's
    /// neighbours are visited depends on the positions and keys only, not on the order the
    /// positions come in. Errors also when `keys` has another length.
    pub fn with_keys(positions: &[[f64; D]], h: f64, keys: &[u32]) -> Result<Self, Error> {
        if keys.len() != positions.len() {
            return Err(Error::InvalidInput(format!(
                "{} keys for {} particles",
                keys.len(),
                positions.len()
            )));
        }
        Self::build(positions, h, Some(keys), None)
    }

    /// As [`CellList::with_keys`], on a given grid instead of the one of the positions'
    /// bounding box: the grid of a larger set that these positions are part of (a distributed
    /// run's rank holds its own and its halo particles on the grid of all particles), so that
    /// every particle lies in the cell it has in the larger set and its neighbours are visited
    /// in the same order. Every position must lie in the grid's box; errors otherwise, and as
    /// [`CellList::with_keys`].
    pub fn on_grid(
        positions: &[[f64; D]],
        h: f64,
        keys: &[u32],
        grid: GridShape<D>,
    ) -> Result<Self, Error> {
        if keys.len() != positions.len() {
            return Err(Error::InvalidInput(format!(
                "{} keys for {} particles",
                keys.len(),
                positions.len()
            )));
        }
        if grid.cell < h {
            return Err(Error::InvalidInput(format!(
                "grid cells of {} are smaller than the search radius {h}",
                grid.cell
            )));
        }
        Self::build(positions, h, Some(keys), Some(grid))
    }

    fn build(
        positions: &[[f64; D]],
        h: f64,
        keys: Option<&[u32]>,
        given: Option<GridShape<D>>,
    ) -> Result<Self, Error> {
        const { assert!(D == 2 || D == 3, "particles live in 2 or 3 dimensions") };
        super::grid::check_radius(h)?;
        let n = positions.len();
        if n >= u32::MAX as usize {
            return Err(Error::InvalidInput(format!("too many particles ({n})")));
        }
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for (i, p) in positions.iter().enumerate() {
            for k in 0..D {
                if !p[k].is_finite() {
                    return Err(Error::InvalidInput(format!(
                        "particle {i} has a non-finite coordinate"
                    )));
                }
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let grid = match given {
            Some(grid) => {
                let top = |k: usize| grid.origin[k] + grid.dims[k] as f64 * grid.cell;
                if n > 0 && (0..D).any(|k| lo[k] < grid.origin[k] || hi[k] >= top(k)) {
                    return Err(Error::InvalidInput(
                        "a particle lies outside the given cell grid".into(),
                    ));
                }
                grid
            }
            None => GridShape::new(lo, hi, n, h)?,
        };
        let (lo, hi) = if n == 0 || given.is_some() {
            let top: [f64; D] =
                std::array::from_fn(|k| grid.origin[k] + grid.dims[k] as f64 * grid.cell);
            (grid.origin, top)
        } else {
            (lo, hi)
        };
        let (cell, inv_cell, dims) = (grid.cell, grid.inv_cell, grid.dims);
        let n_cells = grid.n_cells();
        let curve = super::curve::curve_ranks(dims);
        let cells: Vec<u32> = positions
            .par_iter()
            .map(|p| grid.index_of(p) as u32)
            .collect();
        // counting sort by the cells' places on the curve (stable: input order inside a cell)
        let mut start = vec![0u32; n_cells + 1];
        for &c in &cells {
            start[curve[c as usize] as usize + 1] += 1;
        }
        for r in 0..n_cells {
            start[r + 1] += start[r];
        }
        let mut fill = start.clone();
        let mut order = vec![0u32; n];
        for (i, &c) in cells.iter().enumerate() {
            let slot = &mut fill[curve[c as usize] as usize];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        drop(fill);
        if let Some(keys) = keys {
            // each cell's particles by key (cells hold a few dozen particles)
            let mut rest = &mut order[..];
            let mut runs = Vec::with_capacity(n_cells);
            for r in 0..n_cells {
                let (run, tail) =
                    std::mem::take(&mut rest).split_at_mut((start[r + 1] - start[r]) as usize);
                if run.len() > 1 {
                    runs.push(run);
                }
                rest = tail;
            }
            runs.into_par_iter()
                .with_min_len(256)
                .for_each(|run| run.sort_unstable_by_key(|&i| keys[i as usize]));
        }
        let bounds: Vec<[u32; 2]> = curve
            .iter()
            .map(|&r| [start[r as usize], start[r as usize + 1]])
            .collect();
        let sorted: Vec<[f64; D]> = order.par_iter().map(|&i| positions[i as usize]).collect();
        let cell_of_sorted: Vec<u32> = order.par_iter().map(|&i| cells[i as usize]).collect();
        let mut rank = vec![0u32; n];
        for (s, &a) in order.iter().enumerate() {
            rank[a as usize] = s as u32;
        }
        // cell bounds origin + i·cell carry rounding errors of a few ulps of the coordinates
        let magnitude = (0..D).fold(cell, |m, k| m.max(lo[k].abs()).max(hi[k].abs()));
        Ok(Self {
            h2: h * h,
            cell,
            slack: 1e-9 * h + 16.0 * f64::EPSILON * magnitude,
            origin: grid.origin,
            inv_cell,
            dims,
            bounds,
            order,
            rank,
            sorted,
            cell_of_sorted,
        })
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Original index of the particle at sorted position `s`.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Sorted position of each original particle (the inverse of [`CellList::order`]).
    pub fn rank(&self) -> &[u32] {
        &self.rank
    }

    /// Positions in cell-sorted order.
    pub fn sorted_positions(&self) -> &[[f64; D]] {
        &self.sorted
    }

    /// Grid dimensions (cells per axis).
    pub fn dims(&self) -> [usize; D] {
        self.dims
    }

    /// Grid origin (bounding-box minimum).
    pub fn origin(&self) -> [f64; D] {
        self.origin
    }

    /// Cell side length (≥ h).
    pub fn cell_size(&self) -> f64 {
        1.0 / self.inv_cell
    }

    /// Visit every neighbour b ≠ a (|r_ab| < h) of the particle at sorted position `s`, calling
    /// `visit(t, r_ab, r²)` with t the neighbour's sorted position and r_ab = r_a − r_b.
    /// The visiting order is fixed (see the type's docs).
    #[inline]
    pub fn for_each_neighbor(&self, s: usize, mut visit: impl FnMut(usize, [f64; D], f64)) {
        self.for_each_candidate_range(s, |range| {
            visit_range(&self.sorted, s, self.h2, range, &mut visit)
        });
    }

    /// Call `f` with the sorted-index ranges of the candidate particles of sorted particle `s`,
    /// the neighbouring cells in lexicographic order (rows of up to 3 cells along x: 3 rows in
    /// 2D, 9 in 3D), each row one contiguous range, or two where it crosses the end of a tile
    /// of the curve; empty ranges are left out. In 3D, rows and end cells that lie entirely at h or farther from the particle are
    /// left out (about a quarter of the candidates); the particles that remain are visited in
    /// the same order, so every sum over the neighbours is unchanged bit for bit.
    #[inline]
    pub fn for_each_candidate_range(&self, s: usize, mut f: impl FnMut(std::ops::Range<usize>)) {
        let nx = self.dims[0];
        let c = self.cell_of_sorted[s] as usize;
        let cx = c % nx;
        let x_lo = cx.saturating_sub(1);
        let x_hi = (cx + 1).min(nx - 1);
        let row = c / nx;
        let (ny, cy) = if D == 2 {
            (self.dims[1], row)
        } else {
            (self.dims[1], row % self.dims[1])
        };
        let (cz, z_lo, z_hi) = if D == 2 {
            (0, 0, 0)
        } else {
            let cz = row / ny;
            (cz, cz.saturating_sub(1), (cz + 1).min(self.dims[2] - 1))
        };
        let xa = self.sorted[s];
        // distance from the particle to the slab of cell index `other` along axis k (0 for
        // its own cell), shortened by the rounding slack so that no neighbour is skipped
        let gap = |k: usize, own: usize, other: usize| -> f64 {
            let cell = self.cell;
            let g = if other < own {
                xa[k] - (self.origin[k] + own as f64 * cell)
            } else if other > own {
                self.origin[k] + (own + 1) as f64 * cell - xa[k]
            } else {
                return 0.0;
            };
            (g - self.slack).max(0.0)
        };
        if D == 2 {
            // in 2D the pruning saves about one cell in nine, no more than its own cost
            for y in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                self.row_ranges(y * nx, x_lo, x_hi, &mut f);
            }
            return;
        }
        let h2 = self.h2;
        for z in z_lo..=z_hi {
            let gz = if D == 3 { gap(2, cz, z) } else { 0.0 };
            for y in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                let gy = gap(1, cy, y);
                let rem = h2 - gy * gy - gz * gz;
                if rem <= 0.0 {
                    continue;
                }
                let lo_x = if x_lo < cx && gap(0, cx, x_lo).powi(2) >= rem {
                    cx
                } else {
                    x_lo
                };
                let hi_x = if x_hi > cx && gap(0, cx, x_hi).powi(2) >= rem {
                    cx
                } else {
                    x_hi
                };
                self.row_ranges((z * ny + y) * nx, lo_x, hi_x, &mut f);
            }
        }
    }

    /// The sorted-index ranges of the cells `row + x_lo ..= row + x_hi` (row-major indices, at
    /// most 3 cells), in that order: one range, or two where the cells cross the end of a tile
    /// of the curve ([`super::curve::TILE`], the cells of a tile are contiguous in memory);
    /// empty ranges left out.
    #[inline(always)]
    fn row_ranges(
        &self,
        row: usize,
        x_lo: usize,
        x_hi: usize,
        f: &mut impl FnMut(std::ops::Range<usize>),
    ) {
        const { assert!(super::curve::TILE >= 3) };
        let b = &self.bounds;
        let (first, last) = (b[row + x_lo][0] as usize, b[row + x_hi][1] as usize);
        let tile_end = (x_lo / super::curve::TILE + 1) * super::curve::TILE;
        if x_hi < tile_end {
            if first < last {
                f(first..last);
            }
            return;
        }
        let (end, start) = (
            b[row + tile_end - 1][1] as usize,
            b[row + tile_end][0] as usize,
        );
        if first < end {
            f(first..end);
        }
        if start < last {
            f(start..last);
        }
    }

    /// Neighbour lists in the original particle order (each row sorted ascending).
    pub fn neighbor_list(&self) -> NeighborList {
        let n = self.len();
        let mut rows_sorted: Vec<Vec<u32>> = (0..n)
            .into_par_iter()
            .map(|s| {
                let mut row = Vec::new();
                self.for_each_neighbor(s, |t, _, _| row.push(self.order[t]));
                row.sort_unstable();
                row
            })
            .collect();
        let mut rows = vec![Vec::new(); n];
        for (s, row) in rows_sorted.iter_mut().enumerate() {
            rows[self.order[s] as usize] = std::mem::take(row);
        }
        NeighborList::from_rows(rows)
    }

    /// Squared search radius h².
    pub fn h2(&self) -> f64 {
        self.h2
    }
}

/// Bit k of a 64-bit mask, for k = 0..64 ([`visit_range`]).
const BITS: [u64; 64] = {
    let mut bits = [0u64; 64];
    let mut k = 0;
    while k < 64 {
        bits[k] = 1 << k;
        k += 1;
    }
    bits
};

/// Visit the particles of the sorted-index `range` within √h2 of sorted particle `s` (itself
/// excluded) in order, calling `visit(t, r_st, r²)`: the inner loop of every cell-list
/// traversal (this one's and the per-rank grid's of `distributed`), so both sum alike.
#[inline(always)]
pub fn visit_range<const D: usize>(
    sorted: &[[f64; D]],
    s: usize,
    h2: f64,
    range: std::ops::Range<usize>,
    visit: &mut impl FnMut(usize, [f64; D], f64),
) {
    let xa = sorted[s];
    let separation = |xb: &[f64; D]| {
        let mut r = [0.0; D];
        let mut r2 = 0.0;
        for d in 0..D {
            r[d] = xa[d] - xb[d];
            r2 += r[d] * r[d];
        }
        (r, r2)
    };
    if D == 2 {
        // about a third of a 2D row's candidates are neighbours: the direct loop is faster
        for (k, xb) in sorted[range.clone()].iter().enumerate() {
            let (r, r2) = separation(xb);
            let t = range.start + k;
            if r2 < h2 && t != s {
                visit(t, r, r2);
            }
        }
        return;
    }
    // 3D, in blocks of 64 candidates: first a bit mask of the neighbours (|r_ab| < h) in a
    // loop without a data-dependent branch (the direct loop mispredicts its test about once
    // per neighbour, a hundred times per particle), then the set bits in order, with r_ab and
    // r² recomputed by the same operations (so the same bits as the direct loop)
    let mut start = range.start;
    while start < range.end {
        let end = (start + 64).min(range.end);
        let mut mask = 0u64;
        // the bits from a table rather than by a shift of a lane's own count, which SSE2 has
        // not (a shift per lane and a shuffle for every two candidates)
        for (xb, &bit) in sorted[start..end].iter().zip(&BITS) {
            mask |= if separation(xb).1 < h2 { bit } else { 0 };
        }
        while mask != 0 {
            let t = start + mask.trailing_zeros() as usize;
            mask &= mask - 1;
            if t != s {
                let (r, r2) = separation(&sorted[t]);
                visit(t, r, r2);
            }
        }
        start = end;
    }
}

/// Neighbour lists of `positions` within `h`, by cell list.
pub fn search<const D: usize>(positions: &[[f64; D]], h: f64) -> Result<NeighborList, Error> {
    Ok(CellList::new(positions, h)?.neighbor_list())
}
