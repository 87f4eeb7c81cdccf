//! The serial run's cell grid, rebuilt on each rank over its own and its halo particles.
//!
//! [`GlobalGrid`] takes the serial [`crate::neighbors::CellList`]'s grid
//! ([`crate::neighbors::grid::GridShape`]: origin, cell size and cell coordinates) from the
//! global bounding box and count.
//! [`LocalGrid`] keeps a rank's particles in global-index order, counting-sorted by cell, and
//! visits a particle's neighbours row by row of neighbouring cells, as the serial cell list does.
//! So every neighbour sum adds the same terms in the same order as the serial run.

use crate::error::Error;
use crate::moments::NeighborSearch;
use crate::neighbors::grid::GridShape;

/// The serial run's grid: origin, cell size and cells per axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlobalGrid<const D: usize> {
    grid: GridShape<D>,
    h2: f64,
}

impl<const D: usize> GlobalGrid<D> {
    /// The grid of `n` particles with bounding box `lo`..`hi` (length) and search radius `h`.
    pub fn new(lo: [f64; D], hi: [f64; D], n: usize, h: f64) -> Result<Self, Error> {
        let grid = GridShape::new(lo, hi, n, h)?;
        Ok(Self { grid, h2: h * h })
    }

    /// Cell coordinates of a position (as the serial cell list computes them).
    #[inline]
    pub fn cell(&self, p: &[f64; D]) -> [usize; D] {
        self.grid.cell_of(p)
    }

    /// Cells per axis.
    pub fn dims(&self) -> [usize; D] {
        self.grid.dims
    }
}

/// A rank's particles on the serial grid (see the module docs).
#[derive(Clone, Debug)]
pub struct LocalGrid<const D: usize> {
    h2: f64,
    global: [usize; D],
    cmin: [usize; D],
    ldims: [usize; D],
    cell_start: Vec<u32>,
    order: Vec<u32>,
    rank: Vec<u32>,
    sorted: Vec<[f64; D]>,
    cell_of_sorted: Vec<[u32; D]>,
}

impl<const D: usize> LocalGrid<D> {
    /// `positions` in ascending global index (so that, sorted by cell, the particles of a cell
    /// keep the serial order).
    pub fn new(grid: &GlobalGrid<D>, positions: &[[f64; D]]) -> Result<Self, Error> {
        let n = positions.len();
        if n >= u32::MAX as usize {
            return Err(Error::InvalidInput(format!("too many particles ({n})")));
        }
        if let Some(i) = positions
            .iter()
            .position(|p| p.iter().any(|x| !x.is_finite()))
        {
            return Err(Error::InvalidInput(format!(
                "particle {i} has a non-finite coordinate"
            )));
        }
        let cells: Vec<[usize; D]> = positions.iter().map(|p| grid.cell(p)).collect();
        let mut cmin = [usize::MAX; D];
        let mut cmax = [0usize; D];
        for c in &cells {
            for k in 0..D {
                cmin[k] = cmin[k].min(c[k]);
                cmax[k] = cmax[k].max(c[k]);
            }
        }
        if n == 0 {
            cmin = [0; D];
        }
        let mut ldims = [1usize; D];
        for k in 0..D {
            ldims[k] = cmax[k].saturating_sub(cmin[k]) + 1;
        }
        let n_cells: usize = ldims.iter().product();
        let lin = |c: &[usize; D]| -> usize {
            let mut idx = 0;
            for k in (0..D).rev() {
                idx = idx * ldims[k] + (c[k] - cmin[k]);
            }
            idx
        };
        let mut cell_start = vec![0u32; n_cells + 1];
        for c in &cells {
            cell_start[lin(c) + 1] += 1;
        }
        for c in 0..n_cells {
            cell_start[c + 1] += cell_start[c];
        }
        let mut fill = cell_start.clone();
        let mut order = vec![0u32; n];
        for (i, c) in cells.iter().enumerate() {
            let slot = &mut fill[lin(c)];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        let mut rank = vec![0u32; n];
        for (s, &a) in order.iter().enumerate() {
            rank[a as usize] = s as u32;
        }
        let sorted = order.iter().map(|&i| positions[i as usize]).collect();
        let cell_of_sorted = order
            .iter()
            .map(|&i| cells[i as usize].map(|c| c as u32))
            .collect();
        Ok(Self {
            h2: grid.h2,
            global: grid.dims(),
            cmin,
            ldims,
            cell_start,
            order,
            rank,
            sorted,
            cell_of_sorted,
        })
    }

    /// Sorted position of each particle (input order).
    pub fn rank(&self) -> &[u32] {
        &self.rank
    }

    /// The sorted ranges of the candidates of sorted particle `s`, one per row of neighbouring
    /// cells that this rank holds, rows in the serial order.
    #[inline]
    fn for_each_candidate_range(&self, s: usize, mut f: impl FnMut(std::ops::Range<usize>)) {
        let c = self.cell_of_sorted[s];
        let span = |k: usize| -> Option<(usize, usize)> {
            let ck = c[k] as usize;
            let lo = ck.saturating_sub(1).max(self.cmin[k]);
            let hi = (ck + 1)
                .min(self.global[k] - 1)
                .min(self.cmin[k] + self.ldims[k] - 1);
            (lo <= hi).then_some((lo - self.cmin[k], hi - self.cmin[k]))
        };
        let Some((x_lo, x_hi)) = span(0) else { return };
        let Some((y_lo, y_hi)) = span(1) else { return };
        let (z_lo, z_hi) = if D == 3 {
            match span(2) {
                Some(z) => z,
                None => return,
            }
        } else {
            (0, 0)
        };
        let (nx, ny) = (self.ldims[0], self.ldims[1]);
        for z in z_lo..=z_hi {
            for y in y_lo..=y_hi {
                let base = (z * ny + y) * nx;
                f(
                    self.cell_start[base + x_lo] as usize
                        ..self.cell_start[base + x_hi + 1] as usize,
                );
            }
        }
    }
}

impl<const D: usize> NeighborSearch<D> for LocalGrid<D> {
    fn len(&self) -> usize {
        self.order.len()
    }

    fn order(&self) -> &[u32] {
        &self.order
    }

    #[inline]
    fn for_each_neighbor(&self, s: usize, mut visit: impl FnMut(usize, [f64; D], f64)) {
        self.for_each_candidate_range(s, |range| {
            crate::neighbors::visit_range(&self.sorted, s, self.h2, range, &mut visit)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbors::CellList;
    use rand::{RngExt, SeedableRng};

    fn visits<const D: usize, S: NeighborSearch<D>>(g: &S, s: usize) -> Vec<(u32, u64)> {
        let mut v = Vec::new();
        g.for_each_neighbor(s, |t, _, r2| v.push((g.order()[t], r2.to_bits())));
        v
    }

    /// The local grid over a subset visits a particle's neighbours in the serial order.
    fn same_order<const D: usize>(n: usize, h: f64) {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let pos: Vec<[f64; D]> = (0..n)
            .map(|_| std::array::from_fn(|_| rng.random::<f64>()))
            .collect();
        let cells = CellList::new(&pos, h).unwrap();
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in &pos {
            for k in 0..D {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let grid = GlobalGrid::new(lo, hi, n, h).unwrap();
        // the particles with x < 0.5 and their halo
        let keep: Vec<usize> = (0..n).filter(|&i| pos[i][0] < 0.5 + h).collect();
        let sub: Vec<[f64; D]> = keep.iter().map(|&i| pos[i]).collect();
        let local = LocalGrid::new(&grid, &sub).unwrap();
        for (j, &i) in keep.iter().enumerate() {
            if pos[i][0] >= 0.5 {
                continue;
            }
            let serial = visits(&cells, cells.rank()[i] as usize);
            let mine: Vec<(u32, u64)> = visits(&local, local.rank()[j] as usize)
                .into_iter()
                .map(|(t, r)| (keep[t as usize] as u32, r))
                .collect();
            assert_eq!(serial, mine, "particle {i}");
        }
    }

    #[test]
    fn local_grid_visits_neighbours_in_the_serial_order() {
        same_order::<2>(3000, 0.05);
        same_order::<3>(3000, 0.15);
        // a sparse set: the serial grid grows its cells
        same_order::<2>(50, 0.01);
    }
}
