//! The block grid of the zones placed by the flow ([`super::placement`]): blocks of one side
//! anchored at the origin, the blocks near points, their hysteresis, and their union as
//! cell-aligned boxes.

use super::zone::Aabb;
use std::collections::{BTreeMap, BTreeSet};

/// A block of the block grid: its integer coordinates.
pub type Block<const D: usize> = [i64; D];

/// The centre (m) of block `c` of side `b` (m).
#[cfg(test)]
fn centre<const D: usize>(c: &Block<D>, b: f64) -> [f64; D] {
    std::array::from_fn(|k| (c[k] as f64 + 0.5) * b)
}

/// The box (m) of block `c` of side `b` (m).
pub(super) fn block_box<const D: usize>(c: &Block<D>, b: f64) -> Aabb<D> {
    Aabb {
        min: std::array::from_fn(|k| c[k] as f64 * b),
        max: std::array::from_fn(|k| (c[k] + 1) as f64 * b),
    }
}

/// Call `f` for every block of the inclusive range `lo ..= hi`, axis 0 fastest.
pub(super) fn for_each_block<const D: usize>(
    lo: Block<D>,
    hi: Block<D>,
    mut f: impl FnMut(Block<D>),
) {
    if (0..D).any(|k| lo[k] > hi[k]) {
        return;
    }
    let mut c = lo;
    loop {
        f(c);
        let mut k = 0;
        while k < D {
            if c[k] < hi[k] {
                c[k] += 1;
                break;
            }
            c[k] = lo[k];
            k += 1;
        }
        if k == D {
            return;
        }
    }
}

/// Euclidean distance (m) between two boxes (0 when they touch or overlap).
pub(super) fn box_distance<const D: usize>(a: &Aabb<D>, b: &Aabb<D>) -> f64 {
    let mut s = 0.0;
    for k in 0..D {
        let e = (a.min[k] - b.max[k]).max(b.min[k] - a.max[k]).max(0.0);
        s += e * e;
    }
    s.sqrt()
}

/// Every block of side `b` (m) whose box lies within `radius` (m) of one of `points`.
pub fn dilate<const D: usize>(points: &[[f64; D]], radius: f64, b: f64) -> BTreeSet<Block<D>> {
    let mut out = BTreeSet::new();
    for x in points {
        let lo: [i64; D] = std::array::from_fn(|k| ((x[k] - radius) / b).floor() as i64);
        let hi: [i64; D] = std::array::from_fn(|k| ((x[k] + radius) / b).floor() as i64);
        for_each_block(lo, hi, |c| {
            if block_box(&c, b).distance(x) <= radius {
                out.insert(c);
            }
        });
    }
    out
}

/// The hysteresis of the blocks: flagged blocks (`now`) restart at 0, the others count their
/// unflagged placements and leave once they reach `release_after`.
pub fn hysteresis<const D: usize>(
    map: &mut BTreeMap<Block<D>, u32>,
    now: &BTreeSet<Block<D>>,
    release_after: u32,
) {
    map.retain(|c, count| {
        if now.contains(c) {
            return true;
        }
        *count += 1;
        *count < release_after
    });
    for c in now {
        map.insert(*c, 0);
    }
}

/// Boxes (m) whose union is exactly the blocks `cells` of side `b` (m): runs along axis 0,
/// then runs of equal runs along axis 1, then axis 2.
pub fn boxes_of<const D: usize>(cells: &BTreeSet<Block<D>>, b: f64) -> Vec<Aabb<D>> {
    // boxes as inclusive block ranges (lo, hi)
    let mut boxes: Vec<(Block<D>, Block<D>)> = cells.iter().map(|c| (*c, *c)).collect();
    for axis in 0..D {
        // order by the other axes' ranges, then along `axis`
        let key = |e: &(Block<D>, Block<D>)| {
            let mut k: Vec<i64> = Vec::with_capacity(2 * D);
            for j in (0..D).rev().filter(|&j| j != axis) {
                k.push(e.0[j]);
                k.push(e.1[j]);
            }
            k.push(e.0[axis]);
            k
        };
        boxes.sort_by_key(key);
        let mut merged: Vec<(Block<D>, Block<D>)> = Vec::with_capacity(boxes.len());
        for e in boxes {
            if let Some(last) = merged.last_mut() {
                let same = (0..D)
                    .filter(|&j| j != axis)
                    .all(|j| last.0[j] == e.0[j] && last.1[j] == e.1[j]);
                if same && last.1[axis] + 1 == e.0[axis] {
                    last.1[axis] = e.1[axis];
                    continue;
                }
            }
            merged.push(e);
        }
        boxes = merged;
    }
    boxes.sort();
    boxes
        .iter()
        .map(|(lo, hi)| Aabb {
            min: std::array::from_fn(|k| lo[k] as f64 * b),
            max: std::array::from_fn(|k| (hi[k] + 1) as f64 * b),
        })
        .collect()
}

/// Grow `bx` about its centre to at least `side` (m) along every axis.
pub fn grow_to<const D: usize>(bx: &mut Aabb<D>, side: f64) {
    for k in 0..D {
        let w = bx.max[k] - bx.min[k];
        if w < side {
            let e = 0.5 * (side - w);
            bx.min[k] -= e;
            bx.max[k] += e;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn random_cells(seed: u64, n: usize) -> BTreeSet<Block<3>> {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        (0..n)
            .map(|_| std::array::from_fn(|_| rng.random_range(-3..4)))
            .collect()
    }

    #[test]
    fn the_boxes_cover_exactly_the_blocks() {
        for seed in 0..20 {
            let cells = random_cells(seed, 60);
            let b = 0.25;
            let boxes = boxes_of(&cells, b);
            assert!(boxes.len() <= cells.len());
            for x in -4..5 {
                for y in -4..5 {
                    for z in -4..5 {
                        let c = [x, y, z];
                        let inside = boxes
                            .iter()
                            .filter(|bx| bx.contains(&centre(&c, b)))
                            .count();
                        assert_eq!(inside, usize::from(cells.contains(&c)), "{c:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_full_slab_of_blocks_is_one_box() {
        let cells: BTreeSet<Block<2>> = (0..5).flat_map(|x| (2..4).map(move |y| [x, y])).collect();
        let boxes = boxes_of(&cells, 0.5);
        assert_eq!(boxes.len(), 1);
        assert_eq!(boxes[0].min, [0.0, 1.0]);
        assert_eq!(boxes[0].max, [2.5, 2.0]);
    }

    #[test]
    fn dilation_takes_the_blocks_within_the_radius_and_no_other() {
        let points = [[0.3, 0.7], [2.05, -1.1]];
        let (r, b) = (0.45, 0.2);
        let got = dilate(&points, r, b);
        for x in -20..20 {
            for y in -20..20 {
                let c = [x, y];
                let near = points.iter().any(|p| block_box(&c, b).distance(p) <= r);
                assert_eq!(got.contains(&c), near, "{c:?}");
            }
        }
    }

    #[test]
    fn a_block_leaves_after_release_after_unflagged_placements() {
        let mut map = BTreeMap::new();
        let flagged: BTreeSet<Block<2>> = [[0, 0]].into();
        let none = BTreeSet::new();
        hysteresis(&mut map, &flagged, 2);
        hysteresis(&mut map, &none, 2);
        assert!(map.contains_key(&[0, 0]), "one unflagged placement: kept");
        hysteresis(&mut map, &flagged, 2);
        hysteresis(&mut map, &none, 2);
        assert!(map.contains_key(&[0, 0]), "a flag restarts the count");
        hysteresis(&mut map, &none, 2);
        assert!(
            map.is_empty(),
            "two unflagged placements in a row: released"
        );
    }

    #[test]
    fn small_boxes_grow_about_their_centre() {
        let mut bx = Aabb {
            min: [0.0, 0.0],
            max: [0.1, 1.0],
        };
        grow_to(&mut bx, 0.5);
        assert!((bx.min[0] + 0.2).abs() < 1e-15 && (bx.max[0] - 0.3).abs() < 1e-15);
        assert_eq!((bx.min[1], bx.max[1]), (0.0, 1.0));
    }
}
