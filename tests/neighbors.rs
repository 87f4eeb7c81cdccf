//! The cell-list search against the brute-force reference, on random, clustered and degenerate
//! sets in 2D and 3D.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use sphmoments::neighbors::{CellList, brute_force};

fn check<const D: usize>(pos: &[[f64; D]], h: f64, what: &str) {
    let fast = CellList::new(pos, h).unwrap().neighbor_list();
    let slow = brute_force(pos, h);
    assert_eq!(fast.len(), pos.len(), "{what}");
    for a in 0..pos.len() {
        assert_eq!(fast.neighbors(a), slow.neighbors(a), "{what}: particle {a}");
    }
}

fn random<const D: usize>(n: usize, scale: f64, seed: u64) -> Vec<[f64; D]> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| std::array::from_fn(|_| scale * rng.random::<f64>()))
        .collect()
}

#[test]
fn random_sets() {
    for seed in 0..4 {
        check::<2>(&random::<2>(2000, 1.0, seed), 0.05, "2D uniform");
        check::<3>(&random::<3>(2000, 1.0, seed), 0.12, "3D uniform");
    }
    // h larger than the whole set: everyone is everyone's neighbour
    let p = random::<2>(50, 1.0, 9);
    check::<2>(&p, 10.0, "2D h ≫ extent");
    let nl = CellList::new(&p, 10.0).unwrap().neighbor_list();
    assert!((0..50).all(|a| nl.neighbors(a).len() == 49));
}

#[test]
fn clustered_sets() {
    let mut rng = Pcg64::seed_from_u64(3);
    let mut p: Vec<[f64; 2]> = Vec::new();
    // dense clusters far apart (forces the cell-count cap), plus a sprinkle of isolated points
    for c in 0..5 {
        let centre = [c as f64 * 1e4, (c * c) as f64 * 3e3];
        for _ in 0..300 {
            p.push([
                centre[0] + 0.01 * rng.random::<f64>(),
                centre[1] + 0.01 * rng.random::<f64>(),
            ]);
        }
    }
    for _ in 0..50 {
        p.push([2e4 * rng.random::<f64>(), 5e4 * rng.random::<f64>()]);
    }
    check::<2>(&p, 0.002, "2D clusters");
    let p3: Vec<[f64; 3]> = p.iter().map(|q| [q[0], q[1], q[0] * 0.5]).collect();
    check::<3>(&p3, 0.002, "3D clusters");
}

#[test]
fn degenerate_sets() {
    let h = 0.1;
    // duplicates: r = 0 is a neighbour (b ≠ a)
    let dup = vec![[0.3, 0.3]; 5];
    check::<2>(&dup, h, "duplicates");
    let nl = CellList::new(&dup, h).unwrap().neighbor_list();
    assert_eq!(nl.neighbors(0), &[1, 2, 3, 4]);
    // exactly at h (not a neighbour: W(h) = 0), and h·(1 ± 1e−12)
    let edge = vec![
        [0.0, 0.0],
        [h, 0.0],
        [0.0, h * (1.0 - 1e-12)],
        [-h * (1.0 + 1e-12), 0.0],
        [0.0, -h],
    ];
    check::<2>(&edge, h, "distances at h");
    let nl = CellList::new(&edge, h).unwrap().neighbor_list();
    assert_eq!(
        nl.neighbors(0),
        &[2],
        "only the pair at h(1 − 1e−12) is inside"
    );
    // points on cell faces: multiples of h
    let faces: Vec<[f64; 2]> = (0..100)
        .map(|k| [(k % 10) as f64 * h, (k / 10) as f64 * h])
        .collect();
    check::<2>(&faces, h, "cell faces 2D");
    check::<2>(
        &faces,
        h * (1.0 + 1e-12),
        "cell faces 2D, h slightly larger",
    );
    let faces3: Vec<[f64; 3]> = (0..125)
        .map(|k| {
            [
                (k % 5) as f64 * h,
                ((k / 5) % 5) as f64 * h,
                (k / 25) as f64 * h,
            ]
        })
        .collect();
    check::<3>(&faces3, h, "cell faces 3D");
    check::<3>(
        &faces3,
        h * (1.0 + 1e-12),
        "cell faces 3D, h slightly larger",
    );
    // one particle; a line of particles; an empty set
    check::<2>(&[[1.0, 2.0]], h, "one particle");
    assert!(
        CellList::new(&[[1.0, 2.0, 3.0]], h)
            .unwrap()
            .neighbor_list()
            .neighbors(0)
            .is_empty()
    );
    let line: Vec<[f64; 3]> = (0..500).map(|k| [k as f64 * 0.03, 1.0, 1.0]).collect();
    check::<3>(&line, h, "line 3D");
    let line2: Vec<[f64; 2]> = (0..500).map(|k| [0.5, k as f64 * 0.05]).collect();
    check::<2>(&line2, h, "line 2D");
    check::<2>(&[], h, "empty");
}

#[test]
fn invalid_input_is_an_error() {
    assert!(CellList::new(&[[0.0, 0.0]], 0.0).is_err());
    assert!(CellList::new(&[[0.0, 0.0]], f64::NAN).is_err());
    assert!(CellList::new(&[[0.0, f64::INFINITY]], 1.0).is_err());
    assert!(CellList::new(&[[f64::NAN, 0.0, 0.0]], 1.0).is_err());
}
