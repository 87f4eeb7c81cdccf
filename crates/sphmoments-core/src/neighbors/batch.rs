//! The neighbours of one particle in batches of structure of arrays: r_ab per axis, r², and
//! the neighbour's sorted position, in the search's visiting order. A consumer runs one pass per
//! group of sums over a batch (kernel values, then the sums), each pass a short loop with its
//! sums in registers, where one loop over the neighbours that updates every sum keeps some of
//! them in memory; every sum still adds its terms one neighbour after the other in the
//! visiting order, so the results are those of the neighbour-by-neighbour loop bit for bit.

/// Neighbours per batch.
pub const BATCH: usize = 128;

/// Up to [`BATCH`] neighbours of one particle (see the module's docs).
#[derive(Clone, Debug)]
pub struct NeighborBatch<const D: usize> {
    len: usize,
    t: [u32; BATCH],
    r: [[f64; BATCH]; D],
    r2: [f64; BATCH],
}

impl<const D: usize> Default for NeighborBatch<D> {
    fn default() -> Self {
        Self {
            len: 0,
            t: [0; BATCH],
            r: [[0.0; BATCH]; D],
            r2: [0.0; BATCH],
        }
    }
}

impl<const D: usize> NeighborBatch<D> {
    /// Number of neighbours held.
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when empty.
    #[inline(always)]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Sorted positions of the neighbours.
    #[inline(always)]
    pub fn t(&self) -> &[u32] {
        &self.t[..self.len]
    }

    /// Component `k` of r_ab = r_a − r_b of every neighbour (length).
    #[inline(always)]
    pub fn r(&self, k: usize) -> &[f64] {
        &self.r[k][..self.len]
    }

    /// r² = |r_ab|² of every neighbour (length²).
    #[inline(always)]
    pub fn r2(&self) -> &[f64] {
        &self.r2[..self.len]
    }

    /// Keep the neighbours whose `keep` is true, in order (`keep` has [`Self::len`] entries).
    pub fn retain(&mut self, keep: &[bool]) {
        let mut m = 0;
        for k in 0..self.len {
            if keep[k] {
                self.t[m] = self.t[k];
                self.r2[m] = self.r2[k];
                for d in 0..D {
                    self.r[d][m] = self.r[d][k];
                }
                m += 1;
            }
        }
        self.len = m;
    }

    /// Empty the batch.
    #[inline(always)]
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Append a neighbour; true when the batch is then full (to be consumed and cleared).
    #[inline(always)]
    pub fn push(&mut self, t: usize, r: [f64; D], r2: f64) -> bool {
        let k = self.len % BATCH;
        self.t[k] = t as u32;
        self.r2[k] = r2;
        for d in 0..D {
            self.r[d][k] = r[d];
        }
        self.len = k + 1;
        self.len == BATCH
    }
}
