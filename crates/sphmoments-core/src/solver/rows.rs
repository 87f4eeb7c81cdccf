//! Per-particle rows of records in compressed-row form, stored per chunk of [`CHUNK`]
//! consecutive particles, and the chunk sizes of the solver's parallel loops.
//!
//! The Verlet list's candidates ([`super::verlet::VerletList`]), the step's compact pairs
//! ([`super::pair_loop::StepPairs`]) and the full pair records ([`super::pair_loop::PairList`])
//! are all [`Rows`]: a chunk holds its particles' row offsets and their records (one
//! [`Columns`] set: a `Vec` or a tuple of `Vec`s), so a rebuild reuses the previous allocation,
//! needs no concatenation, and each chunk is filled by one rayon task in particle order. Which
//! thread fills which chunk never changes a row, so rows are bitwise independent of the thread
//! count.

use rayon::prelude::*;
use std::ops::Range;

/// Particles per rayon task and per chunk of [`Rows`].
///
/// Every per-particle loop of a step gives each task at most one chunk (`with_max_len`), the
/// kicks and the drift at most [`PASS_TASK`]. Left to itself, rayon splits a loop into only a
/// few pieces per thread and lets a thread steal only pieces that have not started; since a
/// wall row costs next to nothing and a fluid row costs its pairs, one thread could be left with
/// most of the fluid (3D dam break: about a fifth of both threads' time idle; 4 % with one
/// chunk per task).
pub const CHUNK: usize = 256;

/// Particles per rayon task of the passes whose fluid particles all cost alike (the kicks and
/// the drift): the least and the most, so that stealing still balances them.
pub const PASS_TASK: usize = 4 * CHUNK;

/// The record storage of one chunk: one `Vec` per field, all of the same length.
pub trait Columns: Default + Send {
    /// Number of records.
    fn len(&self) -> usize;
    /// Remove every record (keeping the allocation).
    fn clear(&mut self);
}

impl<T: Send> Columns for Vec<T> {
    fn len(&self) -> usize {
        Vec::len(self)
    }
    fn clear(&mut self) {
        Vec::clear(self)
    }
}

impl<A: Columns, B: Columns> Columns for (A, B) {
    fn len(&self) -> usize {
        self.0.len()
    }
    fn clear(&mut self) {
        self.0.clear();
        self.1.clear();
    }
}

/// The rows of [`CHUNK`] consecutive particles: offsets (one more than the particles) into
/// `columns`.
#[derive(Clone, Debug, Default)]
struct Chunk<C> {
    offsets: Vec<u32>,
    columns: C,
}

impl<C: Columns> Chunk<C> {
    /// Fill the rows of particles `first..end` in order: `row(a, columns)` appends particle
    /// a's records.
    fn fill(&mut self, first: usize, end: usize, mut row: impl FnMut(usize, &mut C)) {
        self.offsets.clear();
        self.offsets.push(0);
        self.columns.clear();
        for a in first..end {
            row(a, &mut self.columns);
            self.offsets.push(self.columns.len() as u32);
        }
    }
}

/// Rows of records for `len()` particles, per chunk of [`CHUNK`] particles.
#[derive(Clone, Debug, Default)]
pub struct Rows<C> {
    chunks: Vec<Chunk<C>>,
    n: usize,
}

impl<C: Columns> Rows<C> {
    /// Number of particles (rows).
    pub fn len(&self) -> usize {
        self.n
    }

    /// Particle a's records: its chunk's columns and the index range of its row in them.
    #[inline]
    pub fn row(&self, a: usize) -> (&C, Range<usize>) {
        let c = &self.chunks[a / CHUNK];
        let i = a % CHUNK;
        (&c.columns, c.offsets[i] as usize..c.offsets[i + 1] as usize)
    }

    /// Total number of records.
    pub fn n_records(&self) -> usize {
        self.chunks.iter().map(|c| c.columns.len()).sum()
    }

    /// Chunks for `n` particles (the allocations of earlier fills are kept).
    fn resize(&mut self, n: usize) {
        self.n = n;
        self.chunks.resize_with(n.div_ceil(CHUNK), Chunk::default);
        self.chunks.truncate(n.div_ceil(CHUNK));
    }

    /// Fill the rows of `n` particles, in parallel over chunks: `row(a, columns)` appends
    /// particle a's records.
    pub fn fill(&mut self, n: usize, row: impl Fn(usize, &mut C) + Sync) {
        self.resize(n);
        self.chunks
            .par_iter_mut()
            .enumerate()
            .with_max_len(1)
            .for_each(|(c, chunk)| chunk.fill(c * CHUNK, ((c + 1) * CHUNK).min(n), &row));
    }

    /// Fill the rows of `n` particles as [`Rows::fill`], where `row(a, columns)` also returns
    /// two results of particle a, written to `first[a]` and `second[a]` (both resized to `n`
    /// with `blank`): a loop that forms a particle's records and uses them at once, while they
    /// are in cache.
    pub fn fill_with<X, Y>(
        &mut self,
        n: usize,
        (first, second): (&mut Vec<X>, &mut Vec<Y>),
        blank: (X, Y),
        row: impl Fn(usize, &mut C) -> (X, Y) + Sync,
    ) where
        X: Clone + Send,
        Y: Clone + Send,
    {
        self.resize(n);
        first.resize(n, blank.0);
        second.resize(n, blank.1);
        self.chunks
            .par_iter_mut()
            .zip(first.par_chunks_mut(CHUNK))
            .zip(second.par_chunks_mut(CHUNK))
            .enumerate()
            .with_max_len(1)
            .for_each(|(c, ((chunk, x), y))| {
                let start = c * CHUNK;
                chunk.fill(start, start + x.len(), |a, columns| {
                    (x[a - start], y[a - start]) = row(a, columns);
                });
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_hold_what_each_particle_appended_in_order() {
        // particle a appends a mod 5 records (a, a·10 + j), over several chunks
        let n = 3 * CHUNK + 17;
        let mut rows: Rows<(Vec<u32>, Vec<f64>)> = Rows::default();
        for _ in 0..2 {
            rows.fill(n, |a, (ids, values)| {
                for j in 0..a % 5 {
                    ids.push(a as u32);
                    values.push((a * 10 + j) as f64);
                }
            });
        }
        assert_eq!(rows.len(), n);
        let mut total = 0;
        for a in 0..n {
            let ((ids, values), range) = rows.row(a);
            assert_eq!(range.len(), a % 5);
            for (j, q) in range.enumerate() {
                assert_eq!(ids[q], a as u32);
                assert_eq!(values[q], (a * 10 + j) as f64);
            }
            total += a % 5;
        }
        assert_eq!(rows.n_records(), total);
        // fewer particles later: the rows shrink with them
        let (mut x, mut y) = (Vec::new(), Vec::new());
        rows.fill_with(
            5,
            (&mut x, &mut y),
            (0, 0),
            |a, ids: &mut (Vec<u32>, Vec<f64>)| {
                ids.0.push(7);
                ids.1.push(0.5);
                (a, 2 * a)
            },
        );
        assert_eq!((rows.len(), rows.n_records()), (5, 5));
        assert_eq!((x, y), ((0..5).collect(), (0..5).map(|a| 2 * a).collect()));
    }
}
