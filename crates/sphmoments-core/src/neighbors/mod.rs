//! Fixed-radius neighbour search: every pair (a, b), b ≠ a, with |r_a − r_b| < h.
//!
//! [`CellList`] is the fast search (cell size ≥ h, particles counting-sorted by cell, the cells
//! along the Morton curve of tiles of cells of [`curve`], O(N));
//! [`brute_force`] is the O(N²) reference it is tested against. Both decide "neighbour" by the
//! same floating-point test `Σ_k (x_a^k − x_b^k)² < h²`, so they agree exactly, also for pairs at
//! distance h·(1 ± 1e−12).

pub mod batch;
mod cell_list;
pub mod curve;
pub mod grid;
pub use cell_list::visit_range;
pub mod periodic;
pub mod resolution;

pub use cell_list::{CellList, search};

use rayon::prelude::*;

/// Neighbour lists in compressed-row form: the neighbours of particle `a` are
/// `indices[offsets[a]..offsets[a + 1]]`, sorted ascending, self excluded.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct NeighborList {
    /// Row offsets, length N + 1.
    pub offsets: Vec<usize>,
    /// Neighbour indices (into the input positions).
    pub indices: Vec<u32>,
}

impl NeighborList {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Neighbours of particle `a`.
    pub fn neighbors(&self, a: usize) -> &[u32] {
        &self.indices[self.offsets[a]..self.offsets[a + 1]]
    }

    /// Total number of (directed) neighbour pairs.
    pub fn n_pairs(&self) -> usize {
        self.indices.len()
    }

    /// Build from one `Vec` per particle.
    pub fn from_rows(rows: Vec<Vec<u32>>) -> Self {
        let mut offsets = Vec::with_capacity(rows.len() + 1);
        offsets.push(0);
        let mut indices = Vec::with_capacity(rows.iter().map(Vec::len).sum());
        for row in rows {
            indices.extend_from_slice(&row);
            offsets.push(indices.len());
        }
        Self { offsets, indices }
    }
}

/// Squared distance with the fixed operation order shared by every search.
#[inline(always)]
pub fn dist2<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let mut s = 0.0;
    for k in 0..D {
        let d = a[k] - b[k];
        s += d * d;
    }
    s
}

/// O(N²) reference search: all b ≠ a with |r_a − r_b|² < h².
pub fn brute_force<const D: usize>(positions: &[[f64; D]], h: f64) -> NeighborList {
    let h2 = h * h;
    let rows: Vec<Vec<u32>> = (0..positions.len())
        .into_par_iter()
        .map(|a| {
            (0..positions.len())
                .filter(|&b| b != a && dist2(&positions[a], &positions[b]) < h2)
                .map(|b| b as u32)
                .collect()
        })
        .collect();
    NeighborList::from_rows(rows)
}
