//! Recursive coordinate bisection: the ranks are split in two groups of P/2 and P − P/2, the
//! group's particles at the matching quantile of their widest coordinate (an exact distributed
//! selection, [`super::select`]), and each half again, until one rank is left. Each rank's
//! region is a box lo ≤ x < hi (±∞ at the outside) holding about N/P particles (ties at the
//! split value go to the upper half).
//!
//! A particle is a halo particle of every other rank whose box lies closer than the largest
//! support radius (see [`Decomposition::halo_ranks`]).

use super::comm::Comm;
use super::select::{self, key};

/// A box lo ≤ x < hi (length; ±∞ where unbounded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region<const D: usize> {
    /// Lower corner (inclusive).
    pub lo: [f64; D],
    /// Upper corner (exclusive).
    pub hi: [f64; D],
}

impl<const D: usize> Region<D> {
    fn everything() -> Self {
        Self {
            lo: [f64::NEG_INFINITY; D],
            hi: [f64::INFINITY; D],
        }
    }

    /// True when `x` lies in the box.
    pub fn contains(&self, x: &[f64; D]) -> bool {
        (0..D).all(|k| self.lo[k] <= x[k] && x[k] < self.hi[k])
    }

    /// Squared distance from `x` to the closed box (0 inside), summed as the pair distances
    /// are, so that it is never above the computed distance to a point of the box.
    pub fn dist2(&self, x: &[f64; D]) -> f64 {
        let mut s = 0.0;
        for k in 0..D {
            let d = if x[k] < self.lo[k] {
                self.lo[k] - x[k]
            } else if x[k] > self.hi[k] {
                x[k] - self.hi[k]
            } else {
                0.0
            };
            s += d * d;
        }
        s
    }
}

/// The region of every rank.
#[derive(Clone, Debug, PartialEq)]
pub struct Decomposition<const D: usize> {
    /// Region of rank q at index q.
    pub regions: Vec<Region<D>>,
}

impl<const D: usize> Decomposition<D> {
    /// Bisect the particles of all ranks (`positions`: this rank's) into `comm.size()` regions.
    /// Collective: every rank takes the same steps.
    pub fn bisect(comm: &Comm, positions: &[[f64; D]]) -> Self {
        let p = comm.size();
        let mut regions = vec![Region::everything(); p];
        // each particle's group, named by its first rank; a group of ranks r0..r0 + size
        let mut group = vec![0u32; positions.len()];
        let mut stack = vec![(0usize, p)];
        while let Some((r0, size)) = stack.pop() {
            if size < 2 {
                continue;
            }
            let members: Vec<usize> = (0..positions.len())
                .filter(|&i| group[i] as usize == r0)
                .collect();
            let mut lo = [f64::INFINITY; D];
            let mut hi = [f64::NEG_INFINITY; D];
            for &i in &members {
                for k in 0..D {
                    lo[k] = lo[k].min(positions[i][k]);
                    hi[k] = hi[k].max(positions[i][k]);
                }
            }
            let lo = comm.min_f64(&lo);
            let hi = comm.max_f64(&hi);
            let axis = (0..D)
                .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])).then(b.cmp(&a)))
                .unwrap_or(0);
            let n = comm.sum_u64(&[members.len() as u64])[0];
            let low = size / 2;
            let k = (u128::from(n) * low as u128 / size as u128) as u64;
            let split = if n == 0 {
                0.0
            } else {
                let keys: Vec<u64> = members.iter().map(|&i| key(positions[i][axis])).collect();
                select::value(select::kth(comm, &keys, k.min(n - 1)))
            };
            let upper = (r0 + low) as u32;
            for &i in &members {
                if positions[i][axis] >= split {
                    group[i] = upper;
                }
            }
            let parent = regions[r0];
            for q in r0..r0 + size {
                if q < r0 + low {
                    regions[q].hi[axis] = split.min(parent.hi[axis]);
                } else {
                    regions[q].lo[axis] = split.max(parent.lo[axis]);
                }
            }
            stack.push((r0 + low, size - low));
            stack.push((r0, low));
        }
        Self { regions }
    }

    /// The rank whose region holds `x`.
    pub fn owner(&self, x: &[f64; D]) -> usize {
        self.regions
            .iter()
            .position(|r| r.contains(x))
            .unwrap_or(self.regions.len() - 1)
    }

    /// The ranks other than `owner` whose region lies closer to `x` than `reach` (length):
    /// where `x` is a halo particle. Slightly generous (10⁻⁹ relative), never short.
    pub fn halo_ranks(&self, x: &[f64; D], reach: f64, owner: usize, out: &mut Vec<usize>) {
        out.clear();
        let r = reach * (1.0 + 1e-9);
        let r2 = r * r;
        for (q, region) in self.regions.iter().enumerate() {
            if q != owner && region.dist2(x) < r2 {
                out.push(q);
            }
        }
    }
}
