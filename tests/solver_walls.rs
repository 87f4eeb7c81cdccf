//! Walls in violent flow: a fluid particle (and a small blob) shot at a wall, a corner and the
//! floor at 20 m/s must not cross the wall surface, in 2D and 3D; particles that leave the tank
//! are excluded with exact mass accounting; a tank at rest excludes nothing.

mod common;

use sphmoments::case::Case;
use sphmoments::solver::lost::{Cause, Face, place};
use sphmoments::solver::{Solver, setup};
use std::path::Path;

const SPEED: f64 = 20.0; // m/s

/// A tank 0.3 m wide (and deep in 3D) and 1 m high (a splash up a wall stays inside it) with
/// a `n`^D block of particles at spacing 0.01 m whose lower
/// corner is `corner` (m), speed of sound `c0` (m/s).
fn case<const D: usize>(corner: [f64; D], n: usize, c0: f64) -> Case {
    let dx = 0.01;
    let top: [f64; D] = std::array::from_fn(|k| corner[k] + n as f64 * dx);
    let tank: [f64; D] = std::array::from_fn(|k| if k == D - 1 { 1.0 } else { 0.3 });
    common::box_case(&tank, (&corner, &top), c0, 0.1, "")
}

/// Shoot the block of `case` with velocity `v` (m/s) for `t_end` (s) and return the largest
/// distance (m) any fluid particle reached beyond the wall surfaces (≤ 0 when none crossed),
/// with the largest |ρ/ρ₀ − 1|; the run must not fail and must exclude nothing.
fn shoot<const D: usize>(case: &Case, v: [f64; D], t_end: f64) -> (f64, f64) {
    let mut s: Solver<D> = setup::solver(case).unwrap();
    let size = setup::geometry::<D>(case).tank_size();
    common::launch(&mut s, v);
    let n0 = s.particles.n_fluid();
    let (mut beyond, mut dev) = (f64::NEG_INFINITY, 0.0f64);
    while s.time < t_end {
        let dt = s.stable_dt();
        s.step(dt).unwrap();
        let lost = s.exclude_lost().unwrap();
        assert!(lost.is_empty(), "particles lost in a wall: {lost:?}");
        let p = &s.particles;
        for a in (0..p.len()).filter(|&a| !p.is_wall[a]) {
            let x = p.position[a];
            let mut b = -x[D - 1];
            for k in 0..D - 1 {
                b = b.max(-x[k]).max(x[k] - size[k]);
            }
            beyond = beyond.max(b);
            dev = dev.max((p.density[a] / 1000.0 - 1.0).abs());
        }
    }
    assert_eq!(s.particles.n_fluid(), n0);
    (beyond, dev)
}

/// The targets: the right wall, the bottom-right corner, the floor (unit directions).
fn directions<const D: usize>() -> Vec<[f64; D]> {
    let mut right = [0.0; D];
    right[0] = 1.0;
    let mut down = [0.0; D];
    down[D - 1] = -1.0;
    let corner: [f64; D] = std::array::from_fn(|k| (right[k] + down[k]) / 2f64.sqrt());
    vec![right, corner, down]
}

fn shots<const D: usize>() {
    // one particle with the dam break's c₀ = 48.52 m/s, then a 3^D blob with c₀ = 10 × 20 m/s
    // (the weak-compressibility rule: at Mach 0.4 the blob's rebound would expand it beyond the
    // density check), from the middle of the tank, each for three times the time it needs to
    // reach the wall
    for (n, c0) in [(1, 48.52), (3, 200.0)] {
        let corner = [0.15 - 0.005 * n as f64; D];
        let c = case::<D>(corner, n, c0);
        for dir in directions::<D>() {
            let v = dir.map(|d| SPEED * d);
            let (beyond, dev) = shoot(&c, v, 3.0 * 0.15 / SPEED);
            assert!(
                beyond <= 0.0,
                "{D}D, {n}^{D} particles towards {dir:?}: {beyond:e} m beyond the wall surface"
            );
            assert!(dev < 0.3, "{D}D towards {dir:?}: density deviation {dev}");
        }
    }
}

#[test]
fn particles_shot_at_walls_do_not_cross_2d() {
    shots::<2>();
}

#[test]
fn particles_shot_at_walls_do_not_cross_3d() {
    shots::<3>();
}

#[test]
fn particles_leaving_the_tank_are_excluded_with_their_mass() {
    // a 3×3 block near the top of the right wall, thrown up and out over it
    let c = case::<2>([0.25, 0.96], 3, 48.52);
    let mut s: Solver<2> = setup::solver(&c).unwrap();
    let masses0 = {
        let p = &s.particles;
        let mut m: Vec<u64> = (0..p.len())
            .filter(|&a| !p.is_wall[a])
            .map(|a| p.mass[a].to_bits())
            .collect();
        m.sort_unstable();
        m
    };
    let mass0 = s.particles.fluid_mass();
    common::launch(&mut s, [2.0, 5.0]);
    let mut lost = Vec::new();
    while s.time < 0.5 {
        let dt = s.stable_dt();
        s.step(dt).unwrap();
        lost.extend(s.exclude_lost().unwrap());
    }
    assert_eq!(lost.len(), 9, "all nine particles leave over the wall");
    assert_eq!(s.particles.n_fluid(), 0);
    let size = setup::geometry::<2>(&c).tank_size();
    let walls = setup::geometry::<2>(&c).walls();
    for l in &lost {
        assert!(l.position[0] > size[0], "{l:?} left through the right side");
        // summary.json's `excluded_by`: out of the tank over the right wall
        assert_eq!(
            place(&walls, &l.position),
            (
                Cause::OutOfTank,
                Face::Side {
                    axis: 0,
                    high: true
                }
            ),
            "{l:?}"
        );
    }
    // exact accounting: the masses left and the masses excluded are the masses at the start
    let p = &s.particles;
    let mut masses: Vec<u64> = (0..p.len())
        .filter(|&a| !p.is_wall[a])
        .map(|a| p.mass[a].to_bits())
        .chain(lost.iter().map(|l| l.mass.to_bits()))
        .collect();
    masses.sort_unstable();
    assert_eq!(masses, masses0);
    let excluded: f64 = lost.iter().map(|l| l.mass).sum();
    assert!((p.fluid_mass() + excluded - mass0).abs() <= 1e-15 * mass0);
}

#[test]
fn hydrostatic_tank_excludes_nothing() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cases/hydrostatic_tank_2d.toml"
    ));
    let case = Case::load(path)
        .unwrap()
        .with_overrides(Some(10.0), Some(0.5), Some(0.5))
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let s = sphmoments::solver::run_case(
        &case,
        &sphmoments::solver::RunOptions {
            out: dir.path().to_path_buf(),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(s.excluded, 0);
    assert_eq!(s.excluded_mass, 0.0);
    assert!(
        s.excluded_by.cause.values().all(|&n| n == 0),
        "{:?}",
        s.excluded_by
    );
    assert!(s.excluded_by.face.is_empty());
    assert_eq!(s.mass[0], s.mass[1]);
}
