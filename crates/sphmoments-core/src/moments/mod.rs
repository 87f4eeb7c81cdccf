//! The SPH interpolation moments matrix and the paper's per-particle diagnostics.
//!
//! For particle a with neighbours b (|r_ab| < h, **b = a included**), V_b = m_b/ρ_b and
//! r_ab = r_a − r_b (paper Eq. 3, docs/conventions.md § 5; indices 0-based, i, j ∈ 0..d):
//!
//! ```text
//! M[0][0]     =  Σ_b V_b W_ab                 (Shepard sum)
//! M[0][1+j]   = −Σ_b V_b r_ab^j W_ab
//! M[1+i][0]   =  Σ_b V_b ∂_i W_ab
//! M[1+i][1+j] = −Σ_b V_b r_ab^j ∂_i W_ab      (ideal: M = I)
//! ```
//!
//! * `det_err = |det M − 1|` (Eq. 4);
//! * `sum_r = ‖Σ_{b≠a} r_ab‖₂` (Sec. II-D.1), `n_h = #{b ≠ a}` (Sec. II-D.2);
//! * `lambda_min`: smallest eigenvalue of the lower-right d×d block (Marrone et al. 2010);
//! * the cheap matrix (Eq. 13 with ∇W ≈ −c r W, c = c_K/h²):
//!   `M_con = Σ_b V_b W_ab [[1, −r_abᵀ], [−c r_ab, c r_ab r_abᵀ]]`, `det_err_con = |det M_con − 1|`.
//!
//! The self term b = a contributes V_a W(0) to `M[0][0]` only. An isolated particle therefore has
//! M = diag(V_a W(0), 0, …, 0): det M = 0, det_err = 1, sum_r = 0, n_h = 0, lambda_min = 0.
//!
//! Each particle's sums run sequentially over its neighbours in the cell list's fixed order, so
//! the result is bitwise identical for any number of threads.
//!
//! # Example
//! ```
//! use sphmoments_core::{kernel::{Kernel, KernelKind}, moments};
//! // a 21×21 square lattice, spacing 1/8, h = 3 dx: the centre particle has M ≈ I
//! let dx = 0.125;
//! let pos: Vec<[f64; 2]> = (0..441).map(|k| [(k % 21) as f64 * dx, (k / 21) as f64 * dx]).collect();
//! let vol = vec![dx * dx; pos.len()];
//! let k = Kernel::<2>::new(KernelKind::WendlandC2, 3.0 * dx).unwrap();
//! let d = moments::compute(&pos, &vol, &k, false).unwrap();
//! let c = 220;
//! assert!((d.m(c, 0, 0) - 1.0).abs() < 1e-2 && d.m(c, 0, 1).abs() < 1e-12);
//! assert_eq!(d.n_h[c], 24); // lattice points with i² + j² < 9
//! ```

pub mod boundary_where;
pub mod input;
pub mod interpolate;
mod pair_kernel;
mod search;
mod sums;
pub mod support;
mod table;
mod variable;

pub use input::MomentsInput;
use pair_kernel::{PairKernel, Uniform, Variable};
pub use search::{NeighborSearch, compute_subset};
pub use variable::{compute_variable, compute_variable_rows, compute_variable_rows_on_grid};

use crate::dim;
use crate::error::Error;
use crate::kernel::{Kernel, KernelVisitor, Shape, TypedKernel};
use crate::neighbors::CellList;
use rayon::prelude::*;

/// Per-particle diagnostics of a particle set, in input order (docs/conventions.md § 5–6).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// Spatial dimension d.
    pub dim: usize,
    /// M entries, (d+1)² per particle, row-major.
    pub m: Vec<f64>,
    /// |det M − 1| (Eq. 4).
    pub det_err: Vec<f64>,
    /// ‖Σ_{b≠a} r_ab‖₂ (length).
    pub sum_r: Vec<f64>,
    /// Number of neighbours b ≠ a with r < h.
    pub n_h: Vec<u32>,
    /// Smallest eigenvalue of the lower-right d×d block.
    pub lambda_min: Vec<f64>,
    /// |det M_con − 1| of the cheap matrix, when requested.
    pub det_err_con: Option<Vec<f64>>,
    /// ‖Σ_{b≠a} V_b r_ab‖ / Σ_{b≠a} V_b (length), the volume-weighted mean neighbour offset;
    /// computed only with a support radius per particle ([`compute_variable`] with unequal
    /// radii), where neighbours of another spacing bias the unweighted `sum_r` (a coarse
    /// particle beside a refined region has four times as many neighbours on that side). It is
    /// what the variable-resolution criterion measures uniformity with
    /// ([`crate::criterion::classify_variable`]); 0 without neighbours.
    pub mean_offset: Option<Vec<f64>>,
}

impl Diagnostics {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.det_err.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.det_err.is_empty()
    }

    /// Side n = d + 1 of M.
    pub fn side(&self) -> usize {
        self.dim + 1
    }

    /// Entry `M[i][j]` of particle a.
    pub fn m(&self, a: usize, i: usize, j: usize) -> f64 {
        let n = self.side();
        self.m[a * n * n + i * n + j]
    }

    /// The (d+1)² entries of particle a, row-major.
    pub fn matrix(&self, a: usize) -> &[f64] {
        let nn = self.side() * self.side();
        &self.m[a * nn..(a + 1) * nn]
    }

    /// Keep the first `n` particles' diagnostics (e.g. drop boundary particles appended after
    /// the particles of interest).
    pub fn truncate(&mut self, n: usize) {
        let nn = self.side() * self.side();
        self.m.truncate(n * nn);
        self.det_err.truncate(n);
        self.sum_r.truncate(n);
        self.n_h.truncate(n);
        self.lambda_min.truncate(n);
        if let Some(c) = &mut self.det_err_con {
            c.truncate(n);
        }
        if let Some(o) = &mut self.mean_offset {
            o.truncate(n);
        }
    }

    /// Names of the moments columns `m00, m01, …` in row-major order (docs/conventions.md § 5).
    pub fn matrix_column_names(&self) -> Vec<String> {
        let n = self.side();
        (0..n * n).map(|k| format!("m{}{}", k / n, k % n)).collect()
    }
}

/// Per-particle accumulator (fixed-size, no allocation).
#[derive(Clone, Copy)]
struct Acc<const D: usize> {
    m: [f64; 16],
    s2: [f64; 9],
    sum_r: [f64; D],
    n_h: u32,
    /// Σ V_b r_ab and Σ V_b (variable support only).
    vsum_r: [f64; D],
    vsum: f64,
}

/// Compute the diagnostics of every particle.
///
/// `positions` (length), `volumes` V = m/ρ (length^D), one per particle; `cheap` also computes
/// `det_err_con`. Errors on mismatched lengths, non-finite or negative volumes, non-finite
/// positions.
pub fn compute<const D: usize>(
    positions: &[[f64; D]],
    volumes: &[f64],
    kernel: &Kernel<D>,
    cheap: bool,
) -> Result<Diagnostics, Error> {
    let cells = CellList::new(positions, kernel.support_radius())?;
    compute_with(&cells, volumes, kernel, cheap)
}

/// As [`compute`], reusing a cell list built for the same positions with radius h.
pub fn compute_with<const D: usize>(
    cells: &CellList<D>,
    volumes: &[f64],
    kernel: &Kernel<D>,
    cheap: bool,
) -> Result<Diagnostics, Error> {
    let mut out = Diagnostics::default();
    compute_into(cells, volumes, kernel, cheap, &mut out)?;
    Ok(out)
}

/// As [`compute_with`], writing into `out` and reusing its buffers (no allocation when `out`
/// already holds diagnostics of as many particles, as in a simulation that evaluates the
/// moments at every output). Every entry of `out` is overwritten.
pub fn compute_into<const D: usize>(
    cells: &CellList<D>,
    volumes: &[f64],
    kernel: &Kernel<D>,
    cheap: bool,
    out: &mut Diagnostics,
) -> Result<(), Error> {
    compute_impl(cells, cells.rank(), volumes, None, kernel, cheap, out)
}

/// [`compute_into`] with an optional support radius per particle (input order; the cell list
/// and `kernel` then have the largest of them), for the particles at the sorted positions
/// `rank` (in output order).
fn compute_impl<const D: usize, S: NeighborSearch<D>>(
    cells: &S,
    rank: &[u32],
    volumes: &[f64],
    support: Option<&[f64]>,
    kernel: &Kernel<D>,
    cheap: bool,
    out: &mut Diagnostics,
) -> Result<(), Error> {
    let n = cells.len();
    if volumes.len() != n {
        return Err(Error::InvalidInput(format!(
            "{} volumes for {n} particles",
            volumes.len()
        )));
    }
    if let Some(a) = volumes.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        return Err(Error::InvalidInput(format!(
            "particle {a} has an invalid volume {}",
            volumes[a]
        )));
    }
    let order = cells.order();
    let vol_sorted: Vec<f64> = order.par_iter().map(|&a| volumes[a as usize]).collect();
    let support_sorted: Option<Vec<f64>> =
        support.map(|h| order.par_iter().map(|&a| h[a as usize]).collect());
    let nn = (D + 1) * (D + 1);
    let n = rank.len();
    out.dim = D;
    out.m.resize(n * nn, 0.0);
    out.det_err.resize(n, 0.0);
    out.sum_r.resize(n, 0.0);
    out.n_h.resize(n, 0);
    out.lambda_min.resize(n, 0.0);
    match (&mut out.det_err_con, cheap) {
        (Some(c), true) => c.resize(n, 0.0),
        (slot, true) => *slot = Some(vec![0.0; n]),
        (slot, false) => *slot = None,
    }
    match (&mut out.mean_offset, support.is_some()) {
        (Some(o), true) => o.resize(n, 0.0),
        (slot, true) => *slot = Some(vec![0.0; n]),
        (slot, false) => *slot = None,
    }
    let job = Job {
        cells,
        vol: &vol_sorted,
        rank,
        support: support_sorted.as_deref(),
        h0: kernel.support_radius(),
        c_k: kernel.kind().c_k(D),
        c: kernel.consistency_factor(),
        w0: kernel.value(0.0),
        out,
    };
    kernel.dispatch(job);
    Ok(())
}

/// The parallel per-particle loop, monomorphised per kernel shape.
struct Job<'a, const D: usize, N: NeighborSearch<D>> {
    cells: &'a N,
    vol: &'a [f64],
    rank: &'a [u32],
    support: Option<&'a [f64]>,
    h0: f64,
    c_k: f64,
    c: f64,
    w0: f64,
    out: &'a mut Diagnostics,
}

impl<const D: usize, N: NeighborSearch<D>> KernelVisitor<D> for Job<'_, D, N> {
    type Output = ();

    fn visit<S: Shape>(self, kernel: TypedKernel<D, S>) {
        match self.support {
            None => {
                let k = Uniform {
                    k: kernel,
                    w0: self.w0,
                    c: self.c,
                };
                run_job(self.cells, self.vol, self.rank, &k, self.out);
            }
            Some(h) => {
                let k = Variable {
                    k: kernel,
                    h,
                    h0: self.h0,
                    c_k: self.c_k,
                };
                run_job(self.cells, self.vol, self.rank, &k, self.out);
            }
        }
    }
}

fn run_job<const D: usize, N: NeighborSearch<D>, K: PairKernel>(
    cells: &N,
    vol: &[f64],
    rank: &[u32],
    kernel: &K,
    out: &mut Diagnostics,
) {
    let n = rank.len();
    let side = D + 1;
    let nn = side * side;
    let cheap = out.det_err_con.is_some();
    const CHUNK: usize = 1024;
    let con_chunks: Vec<&mut [f64]> = match &mut out.det_err_con {
        Some(con) => con.chunks_mut(CHUNK).collect(),
        None => (0..n.div_ceil(CHUNK)).map(|_| &mut [][..]).collect(),
    };
    let offsets = out.mean_offset.is_some();
    let offset_chunks: Vec<&mut [f64]> = match &mut out.mean_offset {
        Some(o) => o.chunks_mut(CHUNK).collect(),
        None => (0..n.div_ceil(CHUNK)).map(|_| &mut [][..]).collect(),
    };
    out.m
        .par_chunks_mut(nn * CHUNK)
        .zip(out.det_err.par_chunks_mut(CHUNK))
        .zip(out.sum_r.par_chunks_mut(CHUNK))
        .zip(out.n_h.par_chunks_mut(CHUNK))
        .zip(out.lambda_min.par_chunks_mut(CHUNK))
        .zip(con_chunks)
        .zip(offset_chunks)
        .enumerate()
        .for_each(
            |(chunk, ((((((m, det_err), sum_r), n_h), lambda_min), con), offset))| {
                let mut scratch = sums::Scratch::default();
                for k in 0..det_err.len() {
                    let s = rank[chunk * CHUNK + k] as usize;
                    let acc = sums::accumulate(cells, vol, kernel, s, cheap, &mut scratch);
                    let mm = &mut m[k * nn..(k + 1) * nn];
                    mm.copy_from_slice(&acc.m[..nn]);
                    det_err[k] = (dim::det(mm, side) - 1.0).abs();
                    sum_r[k] = acc.sum_r.iter().map(|x| x * x).sum::<f64>().sqrt();
                    n_h[k] = acc.n_h;
                    let mut block = [0.0; 9];
                    for i in 0..D {
                        for j in 0..D {
                            block[i * D + j] = mm[(1 + i) * side + 1 + j];
                        }
                    }
                    lambda_min[k] = dim::sym_eigenvalues(&block, D)[0];
                    if cheap {
                        con[k] =
                            (dim::det(&cheap_matrix::<D>(&acc, kernel.c(s)), side) - 1.0).abs();
                    }
                    if offsets {
                        offset[k] = if acc.vsum > 0.0 {
                            acc.vsum_r.iter().map(|x| x * x).sum::<f64>().sqrt() / acc.vsum
                        } else {
                            0.0
                        };
                    }
                }
            },
        );
}

/// M_con from the accumulated zeroth, first and second W-moments (row-major, (D+1)²).
fn cheap_matrix<const D: usize>(acc: &Acc<D>, c: f64) -> [f64; 16] {
    let side = D + 1;
    let mut mc = [0.0; 16];
    mc[0] = acc.m[0];
    for j in 0..D {
        mc[1 + j] = acc.m[1 + j];
        // row 1+j, column 0: −c Σ V W r^j = c · M[0][1+j]
        mc[(1 + j) * side] = c * acc.m[1 + j];
        for i in 0..D {
            mc[(1 + i) * side + 1 + j] = c * acc.s2[i * D + j];
        }
    }
    mc
}

/// The traversal-only baseline of the benchmark: the same cell-list loop over the same pairs,
/// summing only |r_ab|. Returns (Σ over particles of Σ_b |r_ab|, number of pairs).
pub fn traversal_baseline<const D: usize>(cells: &CellList<D>) -> (f64, u64) {
    (0..cells.len())
        .into_par_iter()
        .with_min_len(1024)
        .map(|s| {
            let mut sum = 0.0;
            let mut count = 0u64;
            cells.for_each_neighbor(s, |_, _, r2| {
                sum += r2.sqrt();
                count += 1;
            });
            (sum, count)
        })
        .reduce(|| (0.0, 0), |a, b| (a.0 + b.0, a.1 + b.1))
}
