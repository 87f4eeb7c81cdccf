//! `mpi.json`: what each rank of a distributed run held and where its time went (docs/mpi.md,
//! "The solver on several ranks").

use super::halo::{CurveHalo, HaloStats};
use crate::distributed::Comm;
use crate::error::Error;
use crate::solver::Solver;
use serde::Serialize;
use std::path::Path;

/// One rank's figures.
#[derive(Clone, Debug, Serialize)]
struct Rank {
    rank: usize,
    /// Particles owned and ghosts held at the last repartition.
    owned: u64,
    ghosts: u64,
    /// Ghosts over owned particles.
    ghost_fraction: f64,
    /// Wall time of the time loop (s), and its parts in the halo's messages and repartitions.
    loop_time: f64,
    exchange_time: f64,
    repartition_time: f64,
    /// The solver's phases on this rank (s).
    neighbors_time: f64,
    forces_time: f64,
    integration_time: f64,
    /// Bytes sent to other ranks.
    bytes_sent: u64,
}

/// The whole report.
#[derive(Clone, Debug, Serialize)]
struct Report {
    ranks: usize,
    repartitions: u64,
    /// Times the curve was cut anew, and the work imbalance at the last repartition.
    cuts: u64,
    imbalance: f64,
    /// Ghost renewals (three per step).
    exchanges: u64,
    per_rank: Vec<Rank>,
}

/// Gather every rank's figures and write `out/mpi.json` on rank 0 (collective).
pub(super) fn write<const D: usize>(
    comm: &Comm,
    halo: &CurveHalo<'_, D>,
    solver: &Solver<D>,
    loop_time: f64,
    out: &Path,
) -> Result<(), Error> {
    let s: HaloStats = halo.stats();
    let t = solver.timings;
    let f = f64::to_bits;
    let words = [
        s.owned,
        s.ghosts,
        f(loop_time),
        f(s.exchange_time),
        f(s.repartition_time),
        f(t.neighbors),
        f(t.forces),
        f(t.integration),
        comm.bytes_sent(),
    ];
    let Some((all, _)) = comm.gather_to_root(&words)? else {
        return Ok(());
    };
    let g = f64::from_bits;
    let per_rank = all
        .chunks_exact(words.len())
        .enumerate()
        .map(|(rank, w)| Rank {
            rank,
            owned: w[0],
            ghosts: w[1],
            ghost_fraction: w[1] as f64 / (w[0] as f64).max(1.0),
            loop_time: g(w[2]),
            exchange_time: g(w[3]),
            repartition_time: g(w[4]),
            neighbors_time: g(w[5]),
            forces_time: g(w[6]),
            integration_time: g(w[7]),
            bytes_sent: w[8],
        })
        .collect();
    let report = Report {
        ranks: comm.size(),
        repartitions: s.repartitions,
        cuts: s.cuts,
        imbalance: s.imbalance,
        exchanges: s.exchanges,
        per_rank,
    };
    let path = out.join("mpi.json");
    crate::io::atomic_write(&path, |w| {
        serde_json::to_writer_pretty(&mut *w, &report).map_err(std::io::Error::other)?;
        std::io::Write::write_all(w, b"\n")
    })
}
