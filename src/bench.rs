//! Throughput benchmarks (`sphmoments bench`). Figures are reported as ratios against a
//! baseline measured in the same run, because wall-clock times on a shared machine are noisy.

use crate::error::Error;
use crate::generators::{cartesian, jitter};
use crate::kernel::{Kernel, KernelKind};
use crate::moments;
use crate::neighbors::CellList;
use std::time::Instant;

/// Result of [`moments_benchmark`].
#[derive(Clone, Debug)]
pub struct MomentsBench {
    /// Dimension.
    pub dim: usize,
    /// Particles.
    pub n: usize,
    /// Directed neighbour pairs (b ≠ a).
    pub pairs: u64,
    /// Cell-list build time (s), best of the repetitions.
    pub t_cells: f64,
    /// Moments time given the cell list (s), best of the repetitions.
    pub t_moments: f64,
    /// Traversal-only baseline time (s), best of the repetitions.
    pub t_baseline: f64,
    /// Peak resident memory of the process (bytes), if the OS reports it.
    pub peak_rss: Option<u64>,
}

impl MomentsBench {
    /// Particles per second of the full computation (cell build + moments).
    pub fn particles_per_s(&self) -> f64 {
        self.n as f64 / (self.t_cells + self.t_moments)
    }

    /// Neighbour pairs per second of the full computation.
    pub fn pairs_per_s(&self) -> f64 {
        self.pairs as f64 / (self.t_cells + self.t_moments)
    }

    /// Full computation (cells + moments) over the traversal-only baseline (cells + traversal);
    /// `t_moments / t_baseline` is the same ratio without the shared cell build.
    pub fn ratio(&self) -> f64 {
        (self.t_cells + self.t_moments) / (self.t_cells + self.t_baseline)
    }
}

/// Jittered Cartesian lattice in the unit box with about `n` particles, spacing dx, each
/// particle displaced by up to 0.1·dx per axis (seeded), h = 3·dx.
pub fn bench_lattice<const D: usize>(n: usize, seed: u64) -> Result<(Vec<[f64; D]>, f64), Error> {
    let per_axis = (n as f64).powf(1.0 / D as f64).round().max(1.0);
    let dx = 1.0 / per_axis;
    let mut pos = cartesian::<D>(dx, [1.0; D])?;
    jitter(&mut pos, 0.1 * dx, seed);
    Ok((pos, dx))
}

/// Time the moments of a jittered lattice (h = 3 dx) against the traversal-only baseline.
pub fn moments_benchmark<const D: usize>(
    n: usize,
    kind: KernelKind,
    repeat: usize,
) -> Result<MomentsBench, Error> {
    let (pos, dx) = bench_lattice::<D>(n, 1)?;
    let h = 3.0 * dx;
    let vol = vec![dx.powi(D as i32); pos.len()];
    let kernel = Kernel::<D>::new(kind, h)?;
    let (mut t_cells, mut t_moments, mut t_baseline) =
        (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut pairs = 0;
    // Output buffers are reused across repetitions (the steady state of a code that evaluates
    // the moments repeatedly); the best time is reported, so the first repetition's allocation
    // does not count.
    let mut d = moments::Diagnostics::default();
    for _ in 0..repeat.max(1) {
        let t = Instant::now();
        let cells = CellList::new(&pos, h)?;
        t_cells = t_cells.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let (sum, count) = moments::traversal_baseline(&cells);
        t_baseline = t_baseline.min(t.elapsed().as_secs_f64());
        std::hint::black_box(sum);
        pairs = count;
        let t = Instant::now();
        moments::compute_into(&cells, &vol, &kernel, false, &mut d)?;
        t_moments = t_moments.min(t.elapsed().as_secs_f64());
        std::hint::black_box(&d);
    }
    Ok(MomentsBench {
        dim: D,
        n: pos.len(),
        pairs,
        t_cells,
        t_moments,
        t_baseline,
        peak_rss: peak_rss(),
    })
}

/// Peak resident set size of this process (VmHWM), Linux only.
pub fn peak_rss() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
