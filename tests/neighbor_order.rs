//! The cell list's storage order (a Morton curve of tiles of cells) and its neighbour visiting
//! order (neighbour cells by their coordinates, inside a cell by input index or key), against
//! references computed here from the grid and a brute-force search.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use sphmoments::neighbors::curve::TILE;
use sphmoments::neighbors::grid::GridShape;
use sphmoments::neighbors::{CellList, brute_force};

fn random<const D: usize>(n: usize, seed: u64) -> Vec<[f64; D]> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| std::array::from_fn(|_| rng.random::<f64>()))
        .collect()
}

/// The grid the cell list takes (same bounding box, count and radius).
fn grid<const D: usize>(pos: &[[f64; D]], h: f64) -> GridShape<D> {
    let mut lo = [f64::INFINITY; D];
    let mut hi = [f64::NEG_INFINITY; D];
    for p in pos {
        for k in 0..D {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    GridShape::new(lo, hi, pos.len(), h).unwrap()
}

/// The curve's key of cell coordinates: the Morton key (bit interleaving, x in the lowest bit)
/// of the tile of `TILE` cells along x, then x inside the tile.
fn morton<const D: usize>(c: [usize; D]) -> (u64, usize) {
    let mut t = c;
    t[0] /= TILE;
    let mut key = 0;
    for bit in 0..16 {
        for (k, &tk) in t.iter().enumerate() {
            key |= (((tk >> bit) & 1) as u64) << (bit * D + k);
        }
    }
    (key, c[0] % TILE)
}

/// The input indices of the neighbours of input particle `a`, as the cell list visits them.
fn visits<const D: usize>(cells: &CellList<D>, a: usize) -> Vec<u32> {
    let mut v = Vec::new();
    cells.for_each_neighbor(cells.rank()[a] as usize, |t, _, _| v.push(cells.order()[t]));
    v
}

fn check<const D: usize>(pos: &[[f64; D]], h: f64) {
    let cells = CellList::new(pos, h).unwrap();
    let g = grid(pos, h);
    assert_eq!(cells.dims(), g.dims);
    // the order is a permutation, the rank its inverse
    let mut seen = vec![false; pos.len()];
    for (s, &a) in cells.order().iter().enumerate() {
        assert!(!seen[a as usize], "particle {a} twice");
        seen[a as usize] = true;
        assert_eq!(cells.rank()[a as usize] as usize, s);
        assert_eq!(cells.sorted_positions()[s], pos[a as usize]);
    }
    assert!(seen.iter().all(|&s| s));
    // storage: ascending curve key of the cell, then ascending input index
    let key = |a: u32| (morton(g.cell_of(&pos[a as usize])), a);
    assert!(cells.order().windows(2).all(|w| key(w[0]) < key(w[1])));
    // visits: the brute-force neighbours by row-major cell index, then input index
    let slow = brute_force(pos, h);
    for a in 0..pos.len() {
        let mut expected = slow.neighbors(a).to_vec();
        expected.sort_by_key(|&b| (g.index_of(&pos[b as usize]), b));
        assert_eq!(visits(&cells, a), expected, "particle {a}");
    }
}

#[test]
fn storage_follows_the_morton_curve_and_visits_the_cells_by_coordinates() {
    for seed in 0..3 {
        check::<2>(&random::<2>(1500, seed), 0.06);
        check::<3>(&random::<3>(1500, seed), 0.15);
    }
    // a lattice with particles on the cell bounds, and a long thin set
    let lattice: Vec<[f64; 2]> = (0..900)
        .map(|k| [(k % 30) as f64 * 0.1, (k / 30) as f64 * 0.1])
        .collect();
    check::<2>(&lattice, 0.3);
    let line: Vec<[f64; 3]> = (0..500)
        .map(|k| [k as f64 * 0.01, 0.001 * (k % 3) as f64, 0.0])
        .collect();
    check::<3>(&line, 0.025);
}

#[test]
fn with_keys_the_visits_do_not_depend_on_the_input_order() {
    let pos = random::<3>(1200, 7);
    let h = 0.15;
    let reference = CellList::new(&pos, h).unwrap();
    // the same particles in a shuffled order, keyed by their original index
    let mut rng = Pcg64::seed_from_u64(11);
    let mut perm: Vec<u32> = (0..pos.len() as u32).collect();
    for i in (1..perm.len()).rev() {
        perm.swap(i, rng.random_range(0..=i));
    }
    let shuffled: Vec<[f64; 3]> = perm.iter().map(|&i| pos[i as usize]).collect();
    let keyed = CellList::with_keys(&shuffled, h, &perm).unwrap();
    let plain = CellList::new(&shuffled, h).unwrap();
    let mut differs = false;
    for (j, &i) in perm.iter().enumerate() {
        let by_key: Vec<u32> = visits(&keyed, j)
            .iter()
            .map(|&b| perm[b as usize])
            .collect();
        assert_eq!(by_key, visits(&reference, i as usize), "particle {i}");
        let by_input: Vec<u32> = visits(&plain, j)
            .iter()
            .map(|&b| perm[b as usize])
            .collect();
        differs |= by_input != by_key;
    }
    // without the keys the shuffled order shows through
    assert!(differs);
    // the stored order: curve key of the cell, then key
    let g = grid(&shuffled, h);
    let order = keyed.order();
    let k = |s: usize| {
        let a = order[s] as usize;
        (morton(g.cell_of(&shuffled[a])), perm[a])
    };
    assert!((1..order.len()).all(|s| k(s - 1) < k(s)));
    assert!(CellList::with_keys(&shuffled, h, &perm[1..]).is_err());
}

/// A part of a set on the grid of the whole set (a distributed run's rank): every particle of
/// the part whose neighbours all lie in it visits them in the whole set's order, and the part's
/// storage order is the whole set's restricted to the part.
fn part_on_the_whole_grid<const D: usize>(n: usize, h: f64) {
    let pos = random::<D>(n, 7 + D as u64);
    let keys: Vec<u32> = (0..n as u32)
        .map(|i| i.wrapping_mul(2_654_435_761) % 1_000_003)
        .collect();
    let whole = CellList::with_keys(&pos, h, &keys).unwrap();
    // the part: x < 0.6; its inner particles: x < 0.6 − h
    let part: Vec<usize> = (0..n).filter(|&i| pos[i][0] < 0.6).collect();
    let ppos: Vec<[f64; D]> = part.iter().map(|&i| pos[i]).collect();
    let pkeys: Vec<u32> = part.iter().map(|&i| keys[i]).collect();
    let local = CellList::on_grid(&ppos, h, &pkeys, grid(&pos, h)).unwrap();
    let mut inner = 0;
    for (j, &i) in part.iter().enumerate() {
        if pos[i][0] >= 0.6 - h {
            continue;
        }
        inner += 1;
        let got: Vec<u32> = visits(&local, j)
            .iter()
            .map(|&k| part[k as usize] as u32)
            .collect();
        assert_eq!(got, visits(&whole, i), "particle {i}");
    }
    assert!(inner > n / 4, "{inner} inner particles");
    let whole_order: Vec<usize> = (whole.order().iter())
        .map(|&i| i as usize)
        .filter(|&i| pos[i][0] < 0.6)
        .collect();
    let local_order: Vec<usize> = local.order().iter().map(|&j| part[j as usize]).collect();
    assert_eq!(local_order, whole_order);
    // a grid that does not hold the part is refused
    let left: Vec<[f64; D]> = ppos.iter().copied().filter(|x| x[0] < 0.3).collect();
    let small = grid(&left, h);
    assert!(CellList::on_grid(&ppos, h, &pkeys, small).is_err());
}

#[test]
fn a_part_on_the_whole_sets_grid_visits_as_the_whole_set() {
    part_on_the_whole_grid::<2>(4000, 0.05);
    part_on_the_whole_grid::<3>(6000, 0.12);
}
