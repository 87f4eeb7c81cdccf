//! The neighbour search the moments sum over, and the moments of some particles of a set
//! (a distributed run's own particles over its own and its halo particles, docs/mpi.md).

use super::{Diagnostics, compute_impl};
use crate::error::Error;
use crate::kernel::Kernel;
use crate::neighbors::CellList;
use crate::neighbors::batch::NeighborBatch;

/// A neighbour search with a fixed visiting order, over particles kept in a sorted order
/// ([`CellList`], or a distributed run's local cell grid that reproduces the serial one):
/// what [`compute_subset`] sums over.
pub trait NeighborSearch<const D: usize>: Sync {
    /// Number of particles.
    fn len(&self) -> usize;
    /// True when empty.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Input index of the particle at sorted position `s`.
    fn order(&self) -> &[u32];
    /// Visit every neighbour b ≠ a (|r_ab| < h) of the particle at sorted position `s`,
    /// calling `visit(t, r_ab, r²)` with t the neighbour's sorted position, in a fixed order.
    fn for_each_neighbor(&self, s: usize, visit: impl FnMut(usize, [f64; D], f64));
    /// The neighbours of [`Self::for_each_neighbor`], in its order, in batches
    /// ([`crate::neighbors::batch`]): `consume(acc, batch)` for every full batch and for the
    /// last one, which holds at least one neighbour (no call without neighbours). `batch` is
    /// scratch space, reused from particle to particle; the consumer may change it.
    #[inline(always)]
    fn for_each_batch<A>(
        &self,
        s: usize,
        batch: &mut NeighborBatch<D>,
        acc: &mut A,
        mut consume: impl FnMut(&mut A, &mut NeighborBatch<D>),
    ) {
        batch.clear();
        self.for_each_neighbor(s, |t, r, r2| {
            if batch.push(t, r, r2) {
                consume(acc, batch);
                batch.clear();
            }
        });
        if !batch.is_empty() {
            consume(acc, batch);
        }
    }
}

impl<const D: usize> NeighborSearch<D> for CellList<D> {
    fn len(&self) -> usize {
        CellList::len(self)
    }
    fn order(&self) -> &[u32] {
        CellList::order(self)
    }
    #[inline]
    fn for_each_neighbor(&self, s: usize, visit: impl FnMut(usize, [f64; D], f64)) {
        CellList::for_each_neighbor(self, s, visit)
    }
}

/// The diagnostics of some particles of a set: `targets` are their sorted positions in
/// `search` (output in that order), `volumes` are in the search's input order (length^D), one
/// support radius h (`kernel`). Each target's sums visit its neighbours in the search's order,
/// so with the serial run's cell grid and order the values are those of
/// [`compute`](super::compute) bit for bit (a distributed run computes its own particles over
/// its own and its halo particles).
pub fn compute_subset<const D: usize, S: NeighborSearch<D>>(
    search: &S,
    targets: &[u32],
    volumes: &[f64],
    kernel: &Kernel<D>,
    cheap: bool,
) -> Result<Diagnostics, Error> {
    if let Some(&s) = targets.iter().find(|&&s| s as usize >= search.len()) {
        return Err(Error::InvalidInput(format!(
            "target {s} outside a set of {} particles",
            search.len()
        )));
    }
    let mut out = Diagnostics::default();
    compute_impl(search, targets, volumes, None, kernel, cheap, &mut out)?;
    Ok(out)
}
