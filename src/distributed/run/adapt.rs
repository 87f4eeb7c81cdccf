//! The split-and-merge adaptivity of a distributed run ([`crate::solver::adaptivity::adapt`]),
//! planned on rank 0 on all particles.
//!
//! Every adaptation gathers the owned particles on rank 0 in the single-process order, with
//! their accelerations; rank 0 sets up the single-process solver on them (the cell order and a
//! fresh neighbour search the adaptation itself starts with) and adapts it with the run's
//! bookkeeping (counters, next id, lineage), which only rank 0 keeps. The adapted set goes back
//! in shares (every P-th particle to each rank), and the parts are refreshed
//! ([`Solver::refresh_shared`]: each particle to its owner, the ghosts, the pairs). So the
//! triggers, merges, splits, support radii and shifting are the single-process run's, bit for
//! bit, and so is every step after them.
//!
//! The cost is two transfers of all particles and the adaptation's serial time on rank 0 every
//! `every` steps: the adaptation does not scale with the ranks (docs/mpi.md).

use super::state::{Packed, width};
use super::{CurveHalo, gather};
use crate::distributed::Comm;
use crate::error::Error;
use crate::solver::adaptivity::{self, Params};
use crate::solver::halo::Halo;
use crate::solver::run_files::Run;
use crate::solver::{Particles, Solver};

/// Adapt the particles of all ranks as the single-process run does (collective).
pub(super) fn gathered<const D: usize>(
    comm: &Comm,
    solver: &mut Solver<D>,
    halo: &mut CurveHalo<'_, D>,
    params: &Params<D>,
    run: &mut Run,
) -> Result<(), Error> {
    let owned = halo.owned().to_vec();
    let all = gather(comm, &solver.particles, solver.acceleration(), &owned)?;
    let planned = match all {
        Some((p, acc)) => adapt_whole(solver, p, acc, params, run).map(Some),
        None => Ok(None),
    };
    let planned = comm.agree(planned)?;
    // rank 0 sends every rank its share of the adapted set
    let p = comm.size();
    let (mut send, mut counts) = (Vec::new(), vec![0usize; p]);
    let mut rebuilds = 0u64;
    if let Some((packed, extra)) = &planned {
        rebuilds = *extra;
        for (r, count) in counts.iter_mut().enumerate() {
            for i in (r..packed.len()).step_by(p) {
                send.extend_from_slice(packed.row(i));
                *count += width(D);
            }
        }
    }
    let (words, _) = comm.all_to_all(&send, &counts)?;
    let rebuilds = comm.sum_u64(&[rebuilds])[0];
    let mine = Packed::from_words(words, width(D));
    let (particles, acceleration) = solver.state_mut();
    mine.unpack(particles, acceleration);
    halo.hold_all(particles.len());
    // the single-process adaptation's rebuilds, less the refresh below
    solver.rebuilds += rebuilds.saturating_sub(1);
    comm.agree(solver.refresh_shared(halo))
}

/// Rank 0's part: the single-process solver on all particles `p` (accelerations `acc`),
/// adapted; the adapted particles packed in its order, and the neighbour rebuilds the
/// adaptation made.
fn adapt_whole<const D: usize>(
    solver: &Solver<D>,
    p: Particles<D>,
    acc: Vec<[f64; D]>,
    params: &Params<D>,
    run: &mut Run,
) -> Result<(Packed, u64), Error> {
    let (time, steps) = (solver.time, solver.steps);
    let prm = solver.params.clone();
    let whole = adaptivity::adapt_state(prm, p, acc, time, steps, params, &mut run.adaptivity)?;
    let extra = whole.rebuilds;
    let keep = vec![true; whole.particles.len()];
    let packed = Packed::of(&whole.particles, whole.acceleration(), None, &keep);
    Ok((packed, extra))
}
