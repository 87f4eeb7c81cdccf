//! Poisson-disk sampling (Bridson 2007, "Fast Poisson disk sampling in arbitrary dimensions",
//! SIGGRAPH sketches): random positions with a guaranteed minimum distance, in O(N).

use super::lattice::MAX_PARTICLES;
use super::{ParticleSet, Region, positive};
use crate::error::Error;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Candidates tried around each active sample before it is retired (Bridson's k).
const CANDIDATES: usize = 30;

/// A uniform grid of cell size r over a box, holding points, that answers "is any point closer
/// than r to x?" by looking at the 3^D cells around x. Points outside the box are clamped into
/// the edge cells (clamping keeps neighbouring cells neighbouring, so the answer stays exact).
pub(crate) struct DartGrid<const D: usize> {
    lo: [f64; D],
    cell: f64,
    dims: [usize; D],
    cells: Vec<Vec<u32>>,
    points: Vec<[f64; D]>,
}

impl<const D: usize> DartGrid<D> {
    /// An empty grid over lo..hi with cell size r (length).
    pub(crate) fn new(lo: [f64; D], hi: [f64; D], r: f64) -> Result<Self, Error> {
        let mut dims = [1usize; D];
        let mut total = 1.0f64;
        for k in 0..D {
            let n = ((hi[k] - lo[k]) / r).ceil().max(1.0);
            total *= n;
            dims[k] = n as usize;
        }
        if total > 4.0 * MAX_PARTICLES as f64 {
            return Err(Error::InvalidInput(format!(
                "minimum distance {r} is too small for the box: {total:.3e} grid cells"
            )));
        }
        Ok(Self {
            lo,
            cell: r,
            dims,
            cells: vec![Vec::new(); total as usize],
            points: Vec::new(),
        })
    }

    fn cell_of(&self, x: &[f64; D]) -> [usize; D] {
        std::array::from_fn(|k| {
            let c = ((x[k] - self.lo[k]) / self.cell).floor();
            c.clamp(0.0, (self.dims[k] - 1) as f64) as usize
        })
    }

    fn flat(&self, c: &[usize; D]) -> usize {
        (0..D).rev().fold(0, |acc, k| acc * self.dims[k] + c[k])
    }

    /// True when no stored point is closer than the cell size r to x.
    pub(crate) fn is_free(&self, x: &[f64; D]) -> bool {
        let c = self.cell_of(x);
        let r2 = self.cell * self.cell;
        for off in 0..3usize.pow(D as u32) {
            let mut n = [0usize; D];
            let mut rest = off;
            let mut inside = true;
            for k in 0..D {
                let v = c[k] as i64 + (rest % 3) as i64 - 1;
                rest /= 3;
                inside &= v >= 0 && v < self.dims[k] as i64;
                n[k] = v.max(0) as usize;
            }
            if !inside {
                continue;
            }
            for &p in &self.cells[self.flat(&n)] {
                let q = &self.points[p as usize];
                let d2: f64 = (0..D).map(|k| (q[k] - x[k]).powi(2)).sum();
                if d2 < r2 {
                    return false;
                }
            }
        }
        true
    }

    /// Store x; returns its index.
    pub(crate) fn insert(&mut self, x: [f64; D]) -> usize {
        let c = self.cell_of(&x);
        let f = self.flat(&c);
        self.cells[f].push(self.points.len() as u32);
        self.points.push(x);
        self.points.len() - 1
    }

    /// The stored points, in insertion order.
    pub(crate) fn into_points(self) -> Vec<[f64; D]> {
        self.points
    }
}

/// A uniformly random point of the box lo..hi.
pub(crate) fn random_in_box<const D: usize>(
    rng: &mut Pcg64,
    lo: &[f64; D],
    hi: &[f64; D],
) -> [f64; D] {
    std::array::from_fn(|k| lo[k] + (hi[k] - lo[k]) * rng.random::<f64>())
}

/// A uniformly random point of the spherical shell r ≤ |y − x| < 2r around x.
fn random_in_shell<const D: usize>(rng: &mut Pcg64, x: &[f64; D], r: f64) -> [f64; D] {
    let dir = loop {
        let v: [f64; D] = std::array::from_fn(|_| 2.0 * rng.random::<f64>() - 1.0);
        let n2: f64 = v.iter().map(|a| a * a).sum();
        if n2 > 1e-12 && n2 <= 1.0 {
            let n = n2.sqrt();
            break v.map(|a| a / n);
        }
    };
    let ratio = 2f64.powi(D as i32) - 1.0;
    let rho = r * (1.0 + ratio * rng.random::<f64>()).powf(1.0 / D as f64);
    std::array::from_fn(|k| x[k] + rho * dir[k])
}

/// Poisson-disk set in the box lo..hi with minimum distance `min_dist` (length): every pair of
/// particles is at least `min_dist` apart, and the set is maximal in Bridson's sense (30
/// candidates per sample). Volumes are box volume / N; spacing is (box volume / N)^(1/D).
/// Seeded PCG-64, so the same seed gives the same set.
pub fn poisson_disk<const D: usize>(
    lo: [f64; D],
    hi: [f64; D],
    min_dist: f64,
    seed: u64,
) -> Result<ParticleSet<D>, Error> {
    positive("minimum distance", min_dist)?;
    super::Shape::Block { lo, hi }.validate()?;
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut grid = DartGrid::new(lo, hi, min_dist)?;
    let inside = |y: &[f64; D]| (0..D).all(|k| y[k] >= lo[k] && y[k] < hi[k]);
    let mut active = vec![grid.insert(random_in_box(&mut rng, &lo, &hi))];
    let mut points_so_far = 1usize;
    while !active.is_empty() {
        let slot = rng.random_range(0..active.len());
        let x = grid.points[active[slot]];
        let mut placed = false;
        for _ in 0..CANDIDATES {
            let y = random_in_shell(&mut rng, &x, min_dist);
            if inside(&y) && grid.is_free(&y) {
                active.push(grid.insert(y));
                points_so_far += 1;
                placed = true;
                break;
            }
        }
        if !placed {
            active.swap_remove(slot);
        }
        if points_so_far > MAX_PARTICLES {
            return Err(Error::InvalidInput(format!(
                "more than {MAX_PARTICLES} particles: minimum distance {min_dist} too small"
            )));
        }
    }
    let positions = grid.into_points();
    let n = positions.len();
    let box_volume: f64 = (0..D).map(|k| hi[k] - lo[k]).product();
    let v = box_volume / n as f64;
    Ok(ParticleSet::in_region(
        positions,
        vec![v; n],
        vec![v.powf(1.0 / D as f64); n],
        Region::block(lo, hi),
    ))
}
