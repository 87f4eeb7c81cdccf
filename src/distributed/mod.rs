//! `mpirun -n P sphmoments moments|classify …`: the moments and the criterion over particles
//! spread across P MPI ranks, with results identical to the single-process run bit for bit
//! (cargo feature `mpi`; docs/mpi.md).
//!
//! 1. [`input`]: every rank reads its share of the main input (CSV by byte ranges, `.pvtu` by
//!    pieces) and of the boundary files: its *home* rows, global ids by a prefix sum.
//! 2. [`decompose`]: recursive coordinate bisection over all particles; each rank *owns* the
//!    particles of its box, about N/P.
//! 3. [`exchange`]: one all-to-all sends every particle to its owner and, as a *halo* particle,
//!    to every rank whose box lies within the support radius h.
//! 4. [`grid`]: each rank rebuilds the serial cell grid (global origin and cell size) over its
//!    owned and halo particles in global-index order, so each particle's sums visit its
//!    neighbours in the serial order; [`crate::moments::compute_subset`] computes them.
//! 5. [`select`]: the criterion's medians and spreads by an exact distributed selection
//!    ([`crate::criterion::classify_part`] with [`select::GlobalStats`]).
//! 6. The result rows go back to their home rank, which adds the carried-through columns;
//!    [`output`] writes one `.pvtu` piece per rank or gathers one `.csv`/`.vtu`/`.npz` file.
//!
//! Every collective step is taken by every rank in the same order; an error on one rank
//! reaches all ranks ([`Comm::agree`]) before the next.

mod comm;
pub mod decompose;
pub mod exchange;
pub mod grid;
mod home;
pub mod input;
pub mod output;
pub mod run;
pub mod select;

pub use comm::{Comm, Session};
pub use home::HomeRows;

use crate::criterion::{Classification, Params};
use crate::error::Error;
use crate::io::{Table, VolumeSource};
use crate::kernel::{Kernel, KernelKind};
use crate::moments::Diagnostics;
use crate::neighbors::resolution::{self, Check};
use decompose::Decomposition;
use exchange::Particles;
use grid::{GlobalGrid, LocalGrid};
use std::path::PathBuf;

/// What to read: the main input, its volumes, the boundary files and the kernel.
#[derive(Clone, Debug)]
pub struct Spec {
    /// The main input (`.csv`, `.pvtu`, `.vtu`, `.vtp`, `.vtk`).
    pub input: PathBuf,
    /// Arrays holding volumes (or masses and densities).
    pub source: VolumeSource,
    /// Volume of every particle of a file without volume data (length^D).
    pub volume: Option<f64>,
    /// Boundary particle files.
    pub boundary: Vec<PathBuf>,
    /// Kernel shape.
    pub kind: KernelKind,
    /// Support radius h (length).
    pub h: f64,
    /// Rows of the main input that are boundary particles: an array name and its values
    /// (`--boundary-where NAME=V[,V...]`).
    pub boundary_where: Option<(String, Vec<String>)>,
}

/// Sizes of a rank's part, for the report of a run (docs/mpi.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sizes {
    /// Rows read by this rank.
    pub home: u64,
    /// Particles owned (main rows and boundary particles).
    pub owned: u64,
    /// Halo particles received.
    pub halo: u64,
}

/// One rank's part of a distributed particle set.
pub struct Part<'c, const D: usize> {
    comm: &'c Comm,
    kernel: Kernel<D>,
    /// Home id ranges: rank q read the main rows starts[q]..starts[q + 1].
    starts: Vec<u64>,
    extra: Table,
    local: Particles<D>,
    grid: GlobalGrid<D>,
    decomposition: Decomposition<D>,
    check: Option<Check>,
    sizes: Sizes,
}

impl<'c, const D: usize> Part<'c, D> {
    /// Read, decompose and exchange (collective).
    pub fn load(comm: &'c Comm, spec: &Spec) -> Result<Self, Error> {
        let kernel = comm.agree(Kernel::<D>::new(spec.kind, spec.h))?;
        let mut rows = input::read_main::<D>(comm, &spec.input, &spec.source, spec.volume)?;
        rows.extra = same_columns(comm, rows.extra, rows.positions.len())?;
        // rows of the main input that are boundary particles come first among the boundary
        // particles, in row order, then the boundary files' (as in the serial run)
        let (rows, wall) = comm.agree(input::split_where(
            rows,
            spec.boundary_where.as_ref(),
            &spec.input,
        ))?;
        let extra = rows.extra;
        let n_wall = wall.positions.len();
        let wfirst = comm.exclusive_sum(n_wall as u64);
        let n_wall_all = comm.sum_u64(&[n_wall as u64])[0];
        let (boundary, bfirst) =
            input::read_boundary::<D>(comm, &spec.boundary, &spec.source, spec.volume)?;
        let mut bpos = wall.positions;
        bpos.extend(boundary.positions);
        let mut bvol = wall.volumes;
        bvol.extend(boundary.volumes);
        let home = rows.positions.len() as u64;
        let counts = comm.all_gather_u64(home);
        let mut starts = vec![0u64];
        for c in &counts {
            starts.push(starts.last().copied().unwrap_or(0) + c);
        }
        let n_main = starts[comm.size()];
        let first = starts[comm.rank()];
        let n_boundary = comm.sum_u64(&[bpos.len() as u64])[0];
        // the serial grid: bounding box and count of every particle
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in rows.positions.iter().chain(&bpos) {
            for k in 0..D {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let lo: [f64; D] = comm.min_f64(&lo).try_into().unwrap_or([0.0; D]);
        let hi: [f64; D] = comm.max_f64(&hi).try_into().unwrap_or([0.0; D]);
        let n_all = (n_main + n_boundary) as usize;
        let grid = comm.agree(GlobalGrid::new(lo, hi, n_all, kernel.support_radius()))?;
        let check = resolution_check(comm, &rows.positions, kernel.support_radius())?;
        let mut all = rows.positions;
        all.extend(bpos);
        let mut vols = rows.volumes;
        vols.extend(bvol);
        let decomposition = Decomposition::bisect(comm, &all);
        // main rows first..first + home, then boundary particles after all main rows
        let n_home = home as usize;
        let id = |i: usize| {
            if i < n_home {
                first + i as u64
            } else if i < n_home + n_wall {
                n_main + wfirst + (i - n_home) as u64
            } else {
                n_main + n_wall_all + bfirst + (i - n_home - n_wall) as u64
            }
        };
        let local = exchange::distribute(
            comm,
            &decomposition,
            &all,
            &vols,
            id,
            kernel.support_radius(),
        )?;
        drop((all, vols));
        let owned = local.owned.iter().filter(|&&o| o).count() as u64;
        let sizes = Sizes {
            home,
            owned,
            halo: local.len() as u64 - owned,
        };
        Ok(Self {
            comm,
            kernel,
            starts,
            extra,
            local,
            grid,
            decomposition,
            check,
            sizes,
        })
    }

    /// The ranks.
    pub fn comm(&self) -> &Comm {
        self.comm
    }

    /// Number of main rows over all ranks.
    pub fn n_main(&self) -> u64 {
        self.starts[self.comm.size()]
    }

    /// The resolution check of the serial run (on rank 0's rows; docs/mpi.md).
    pub fn resolution(&self) -> Option<&Check> {
        self.check.as_ref()
    }

    /// This rank's sizes.
    pub fn sizes(&self) -> Sizes {
        self.sizes
    }

    /// This rank's region.
    pub fn region(&self) -> decompose::Region<D> {
        self.decomposition.regions[self.comm.rank()]
    }

    fn is_target(&self, i: usize) -> bool {
        self.local.owned[i] && self.local.index[i] < self.n_main()
    }

    /// Global ids of the main rows this rank owns, ascending (the order of its diagnostics).
    pub fn owned_ids(&self) -> Vec<u64> {
        (0..self.local.len())
            .filter(|&i| self.is_target(i))
            .map(|i| self.local.index[i])
            .collect()
    }

    /// Positions of the owned main rows (ascending id), then of the halo main rows.
    pub fn main_positions(&self) -> (Vec<[f64; D]>, usize) {
        let n = self.n_main();
        let mut pos: Vec<[f64; D]> = (0..self.local.len())
            .filter(|&i| self.is_target(i))
            .map(|i| self.local.position[i])
            .collect();
        let owned = pos.len();
        pos.extend(
            (0..self.local.len())
                .filter(|&i| !self.local.owned[i] && self.local.index[i] < n)
                .map(|i| self.local.position[i]),
        );
        (pos, owned)
    }

    /// Moments diagnostics of the owned main rows (ascending id), over owned and halo
    /// particles; `cheap` also computes det_err_con.
    pub fn diagnostics(&self, cheap: bool) -> Result<Diagnostics, Error> {
        let r = LocalGrid::new(&self.grid, &self.local.position).and_then(|g| {
            let targets: Vec<u32> = (0..self.local.len())
                .filter(|&i| self.is_target(i))
                .map(|i| g.rank()[i])
                .collect();
            crate::moments::compute_subset(&g, &targets, &self.local.volume, &self.kernel, cheap)
        });
        self.comm.agree(r)
    }

    /// The criterion's flags of the owned main rows, with the set statistics of all ranks.
    pub fn classify(&self, diag: &Diagnostics, params: &Params) -> Result<Classification, Error> {
        let (pos, _) = self.main_positions();
        let stats = select::GlobalStats { comm: self.comm };
        let r = crate::criterion::classify_part(
            &pos,
            diag,
            self.kernel.support_radius(),
            params,
            &stats,
        );
        self.comm.agree(r)
    }
}

/// The flag counts of the whole set.
pub fn global_counts(comm: &Comm, c: &Classification) -> Vec<(&'static str, u64)> {
    let counts = c.counts();
    let local: Vec<u64> = counts.iter().map(|&(_, n)| n as u64).collect();
    let total = comm.sum_u64(&local);
    counts.iter().map(|&(name, _)| name).zip(total).collect()
}

/// Ranks without rows take the column names and types of the first rank with rows, so that
/// every rank's output rows have the same columns.
fn same_columns(comm: &Comm, extra: Table, rows: usize) -> Result<Table, Error> {
    let counts = comm.all_gather_u64(rows as u64);
    let Some(first) = counts.iter().position(|&c| c > 0) else {
        return Ok(extra);
    };
    let mut bytes = Vec::new();
    if comm.rank() == first {
        let none = vec![false; rows];
        let words = exchange::pack_table(&extra.select_rows(&none).view());
        bytes = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    }
    comm.broadcast_bytes(first, &mut bytes);
    if rows > 0 {
        return Ok(extra);
    }
    let words: Vec<u64> = bytes
        .chunks_exact(8)
        .map(|c| u64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect();
    exchange::unpack_table(&words)
}

/// The serial resolution check on rank 0's rows, its outcome on every rank.
fn resolution_check<const D: usize>(
    comm: &Comm,
    positions: &[[f64; D]],
    h: f64,
) -> Result<Option<Check>, Error> {
    let mut bytes = Vec::new();
    if comm.is_root() {
        match resolution::check(positions, h) {
            Ok(None) => bytes.push(0),
            Ok(Some(Check::TooMany(m))) => {
                bytes.push(1);
                bytes.extend_from_slice(m.as_bytes());
            }
            Ok(Some(Check::TooFew(m))) => {
                bytes.push(2);
                bytes.extend_from_slice(m.as_bytes());
            }
            Err(_) => bytes.push(0),
        }
    }
    comm.broadcast_bytes(0, &mut bytes);
    let message = String::from_utf8_lossy(bytes.get(1..).unwrap_or_default()).into_owned();
    Ok(match bytes.first() {
        Some(1) => Some(Check::TooMany(message)),
        Some(2) => Some(Check::TooFew(message)),
        _ => None,
    })
}

/// Peak resident memory of this process (MiB, from /proc/self/status; 0 where unknown).
pub fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or(0.0, |kb| kb / 1024.0)
}
