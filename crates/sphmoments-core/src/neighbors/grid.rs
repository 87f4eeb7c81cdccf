//! The cell grid's geometry: origin, cell size and cells per axis, from a bounding box, a
//! particle count and the search radius. [`super::CellList`] and the distributed runs' grids
//! both take their grid from [`GridShape::new`], so that a particle lies in the same cell in
//! both and every neighbour sum adds the same terms in the same order.

use crate::error::Error;

/// Relative margin added to the cell size so that floating-point rounding of the cell
/// coordinates can never put two particles closer than h two cells apart.
pub const CELL_MARGIN: f64 = 1e-6;

/// A uniform grid anchored at the bounding-box minimum: cells of side h·(1 + [`CELL_MARGIN`]),
/// grown by a factor 1.25 while the grid would have more than max(4N, 64) cells (very sparse or
/// spread-out sets: still exact, just more candidates per cell).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridShape<const D: usize> {
    /// Grid origin, the bounding-box minimum (length; zero for an empty set).
    pub origin: [f64; D],
    /// Cell side (length, ≥ h).
    pub cell: f64,
    /// 1 / cell (1/length).
    pub inv_cell: f64,
    /// Cells per axis.
    pub dims: [usize; D],
}

impl<const D: usize> GridShape<D> {
    /// The grid of `n` particles with bounding box `lo`..`hi` (length) and search radius `h`
    /// (length). Errors on h ≤ 0 or non-finite h.
    pub fn new(lo: [f64; D], hi: [f64; D], n: usize, h: f64) -> Result<Self, Error> {
        check_radius(h)?;
        let (lo, hi) = if n == 0 {
            ([0.0; D], [0.0; D])
        } else {
            (lo, hi)
        };
        let max_cells = (4 * n).max(64) as f64;
        let mut cell = h * (1.0 + CELL_MARGIN);
        let count = |cell: f64| -> f64 {
            (0..D)
                .map(|k| ((hi[k] - lo[k]) / cell).floor() + 1.0)
                .product()
        };
        while count(cell) > max_cells {
            cell *= 1.25;
        }
        let mut dims = [1usize; D];
        for k in 0..D {
            dims[k] = ((hi[k] - lo[k]) / cell).floor() as usize + 1;
        }
        Ok(Self {
            origin: lo,
            cell,
            inv_cell: 1.0 / cell,
            dims,
        })
    }

    /// Cell coordinates of a position (clamped into the grid).
    #[inline]
    pub fn cell_of(&self, p: &[f64; D]) -> [usize; D] {
        let mut c = [0usize; D];
        for k in 0..D {
            c[k] = (((p[k] - self.origin[k]) * self.inv_cell) as usize).min(self.dims[k] - 1);
        }
        c
    }

    /// Linear cell index of a position, x fastest.
    #[inline]
    pub fn index_of(&self, p: &[f64; D]) -> usize {
        let c = self.cell_of(p);
        let mut idx = 0;
        for k in (0..D).rev() {
            idx = idx * self.dims[k] + c[k];
        }
        idx
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.dims.iter().product()
    }
}

/// The search radius `h` (length) of a grid: positive and finite.
pub fn check_radius(h: f64) -> Result<(), Error> {
    if h.is_finite() && h > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidInput(format!(
            "search radius h must be positive and finite, got {h}"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_at_least_h_and_at_most_max_of_4n_and_64() {
        // 10 particles spread over 100 h: the cells grow until at most 64 remain
        let g = GridShape::<2>::new([0.0, 0.0], [100.0, 100.0], 10, 1.0).unwrap();
        assert!(g.n_cells() <= 64 && g.cell >= 1.0);
        // a dense set keeps the cell at h(1 + margin)
        let g = GridShape::<3>::new([0.0; 3], [1.0; 3], 10_000, 0.1).unwrap();
        assert_eq!(g.cell, 0.1 * (1.0 + CELL_MARGIN));
        assert_eq!(g.dims, [10; 3]);
        // positions map into the grid, x fastest; the upper corner is clamped
        assert_eq!(g.cell_of(&[0.05, 0.15, 0.95]), [0, 1, 9]);
        assert_eq!(g.index_of(&[0.15, 0.0, 0.0]), 1);
        assert_eq!(g.index_of(&[0.0, 0.15, 0.0]), 10);
        assert_eq!(g.index_of(&[1.0, 1.0, 1.0]), 999);
        assert!(GridShape::<2>::new([0.0; 2], [1.0; 2], 4, 0.0).is_err());
        assert!(GridShape::<2>::new([0.0; 2], [1.0; 2], 4, f64::NAN).is_err());
    }
}
