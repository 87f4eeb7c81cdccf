//! The two controls that a criterion-driven refinement is measured against
//! (`sphmoments study adaptivity`, docs/adaptivity.md), both at a fixed budget: the fraction f
//! of the fluid mass that is refined.
//! * [`surface_band`]: the fluid mass nearest to the free surface detected by the criterion,
//!   the geometric band a user would choose first (no physics);
//! * [`random`]: a random fraction f of the fluid mass, drawn once per set-up particle (its
//!   descendants inherit the draw), so the refined set does not churn.

use super::State;
use crate::solver::particles::{NO_FAMILY, Particles};

/// Triggers of the band control: the fluid particles whose distance to the nearest
/// `surface`-flagged particle is at most the mass-weighted `fraction`-quantile of those
/// distances (ties broken by id, so the choice is deterministic). No surface particle: none.
pub fn surface_band<const D: usize>(
    p: &Particles<D>,
    surface: &[u32],
    fraction: f64,
    cell: f64,
) -> Vec<bool> {
    let n = p.len();
    let fluid: Vec<usize> = (0..n).filter(|&a| !p.is_wall[a]).collect();
    let targets: Vec<[f64; D]> = fluid
        .iter()
        .filter(|&&a| surface[a] != 0)
        .map(|&a| p.position[a])
        .collect();
    if targets.is_empty() {
        return vec![false; n];
    }
    let grid = Grid::new(&targets, cell);
    let mut by_distance: Vec<(f64, u32, usize)> = fluid
        .iter()
        .map(|&a| (grid.nearest(&p.position[a]), p.id[a], a))
        .collect();
    by_distance.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let order: Vec<usize> = by_distance.iter().map(|e| e.2).collect();
    leading_mass_fraction(p, &order, fraction)
}

/// Flags of the leading fluid particles of `order` (all fluid particles, in the order of
/// choice) up to the fraction `fraction` of their total mass: the particle that crosses the
/// fraction is the last one chosen.
pub fn leading_mass_fraction<const D: usize>(
    p: &Particles<D>,
    order: &[usize],
    fraction: f64,
) -> Vec<bool> {
    let total: f64 = order.iter().map(|&a| p.mass[a]).sum();
    let mut out = vec![false; p.len()];
    let mut acc = 0.0;
    for &a in order {
        if acc >= fraction * total {
            break;
        }
        out[a] = true;
        acc += p.mass[a];
    }
    out
}

/// Triggers of the random control: a fluid particle is drawn when the hash of its set-up
/// ancestor's id (followed through `state.lineage`) falls below `fraction`.
pub fn random<const D: usize>(p: &Particles<D>, state: &State, fraction: f64) -> Vec<bool> {
    (0..p.len())
        .map(|a| {
            if p.is_wall[a] {
                return false;
            }
            let mut root = p.id[a];
            let mut family = p.refinement[a].family;
            while family != NO_FAMILY {
                root = family;
                family = state.lineage.get(&family).copied().unwrap_or(NO_FAMILY);
            }
            unit_hash(root) < fraction
        })
        .collect()
}

/// splitmix64 of `id`, mapped to [0, 1).
pub fn unit_hash(id: u32) -> f64 {
    let mut z = (id as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// Uniform grid of points for nearest-point queries (rings of cells searched outwards).
struct Grid<const D: usize> {
    lo: [f64; D],
    cell: f64,
    dims: [usize; D],
    start: Vec<usize>,
    points: Vec<[f64; D]>,
}

impl<const D: usize> Grid<D> {
    fn new(points: &[[f64; D]], cell: f64) -> Self {
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for x in points {
            for k in 0..D {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        let dims: [usize; D] =
            std::array::from_fn(|k| (((hi[k] - lo[k]) / cell).floor() as usize + 1).min(1 << 20));
        let mut g = Self {
            lo,
            cell,
            dims,
            start: vec![],
            points: vec![],
        };
        let total: usize = dims.iter().product();
        let mut keyed: Vec<(usize, [f64; D])> = points.iter().map(|x| (g.key(x), *x)).collect();
        keyed.sort_by_key(|e| e.0);
        g.start = vec![0; total + 1];
        for (k, _) in &keyed {
            g.start[k + 1] += 1;
        }
        for c in 0..total {
            g.start[c + 1] += g.start[c];
        }
        g.points = keyed.into_iter().map(|e| e.1).collect();
        g
    }

    fn coord(&self, x: &[f64; D], k: usize) -> i64 {
        ((x[k] - self.lo[k]) / self.cell).floor() as i64
    }

    fn key(&self, x: &[f64; D]) -> usize {
        let mut key = 0;
        for k in (0..D).rev() {
            let c = self.coord(x, k).clamp(0, self.dims[k] as i64 - 1) as usize;
            key = key * self.dims[k] + c;
        }
        key
    }

    /// Distance from `x` to the nearest point.
    fn nearest(&self, x: &[f64; D]) -> f64 {
        let c: [i64; D] = std::array::from_fn(|k| self.coord(x, k));
        let max_ring = (0..D)
            .map(|k| (c[k].abs()).max((c[k] - self.dims[k] as i64).abs()))
            .max()
            .unwrap_or(0)
            + 1;
        let mut best = f64::INFINITY;
        for ring in 0..=max_ring {
            // every point in ring r lies at least (r − 1)·cell away
            if ring > 0 && best <= ((ring - 1) as f64) * self.cell {
                break;
            }
            self.for_ring(&c, ring, &mut |cell| {
                for y in &self.points[self.start[cell]..self.start[cell + 1]] {
                    let d2: f64 = (0..D).map(|k| (x[k] - y[k]).powi(2)).sum();
                    best = best.min(d2.sqrt());
                }
            });
        }
        best
    }

    /// Visit the cells at Chebyshev distance exactly `ring` from cell `c` (inside the grid).
    fn for_ring(&self, c: &[i64; D], ring: i64, f: &mut impl FnMut(usize)) {
        let side = 2 * ring + 1;
        let count = side.pow(D as u32);
        for idx in 0..count {
            let mut rem = idx;
            let mut off = [0i64; D];
            for o in off.iter_mut() {
                *o = rem % side - ring;
                rem /= side;
            }
            if off.iter().map(|o| o.abs()).max().unwrap_or(0) != ring {
                continue;
            }
            let mut key = 0usize;
            let mut inside = true;
            for k in (0..D).rev() {
                let q = c[k] + off[k];
                if q < 0 || q >= self.dims[k] as i64 {
                    inside = false;
                    break;
                }
                key = key * self.dims[k] + q as usize;
            }
            if inside {
                f(key);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_nearest_equals_brute_force() {
        let pts: Vec<[f64; 2]> = (0..200)
            .map(|i| [unit_hash(i) * 3.0, unit_hash(i + 1000) * 1.5])
            .collect();
        let g = Grid::new(&pts, 0.1);
        for q in 0..300u32 {
            let x = [
                unit_hash(q + 5000) * 4.0 - 0.5,
                unit_hash(q + 9000) * 2.0 - 0.25,
            ];
            let brute = pts
                .iter()
                .map(|y| ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min);
            assert_eq!(g.nearest(&x), brute, "query {q}");
        }
    }

    #[test]
    fn unit_hash_is_uniform_enough() {
        let n = 100_000;
        let below = (0..n).filter(|&i| unit_hash(i) < 0.25).count();
        assert!((below as f64 / n as f64 - 0.25).abs() < 0.01);
    }
}
