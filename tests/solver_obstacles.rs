//! Obstacles: `[[obstacle]]` boxes are filled with wall particles whose lattice tiles the box
//! exactly, a blob shot at a box's side and top at 20 m/s does not reach its wall particles (2D
//! and 3D), and a fluid particle that ends inside a box is excluded.

mod common;

use sphmoments::case::Case;
use sphmoments::solver::{Solver, setup};

const SPEED: f64 = 20.0; // m/s
const DX: f64 = 0.01; // m

/// A tank 0.6 m long (0.3 m wide in 3D) and 1 m high with a box on the floor
/// x ∈ [0.35, 0.45], z ∈ [0, 0.1] (y ∈ [0.1, 0.2] in 3D), and a 3^D block of fluid whose lower
/// corner is `corner` (m); c₀ = 200 m/s (10 × the shot's speed).
fn case<const D: usize>(corner: [f64; D]) -> Case {
    let top: Vec<f64> = corner.iter().map(|c| c + 3.0 * DX).collect();
    let (tank, min, max) = if D == 2 {
        (vec![0.6, 1.0], vec![0.35, 0.0], vec![0.45, 0.1])
    } else {
        (
            vec![0.6, 0.3, 1.0],
            vec![0.35, 0.1, 0.0],
            vec![0.45, 0.2, 0.1],
        )
    };
    common::box_case(
        &tank,
        (&corner, &top),
        200.0,
        0.1,
        &common::obstacle(&min, &max),
    )
}

#[test]
fn obstacle_particles_tile_the_box() {
    let c = case::<3>([0.1, 0.1, 0.3]);
    let s: Solver<3> = setup::solver(&c).unwrap();
    let tank = s.params.tank.as_ref().unwrap();
    let o = tank.obstacles[0];
    let p = &s.particles;
    // the wall particles whose centres lie inside the box are the box's own: 10 × 10 × 10
    let inside: Vec<usize> = (0..p.len())
        .filter(|&a| (0..3).all(|k| p.position[a][k] > o.min[k] && p.position[a][k] < o.max[k]))
        .collect();
    assert_eq!(inside.len(), 1000);
    assert!(inside.iter().all(|&a| p.is_wall[a]));
    let volume: f64 = inside.iter().map(|&a| p.mass[a] / p.density[a]).sum();
    let exact: f64 = (0..3).map(|k| o.max[k] - o.min[k]).product();
    assert!(
        (volume - exact).abs() <= 1e-12 * exact,
        "{volume} vs {exact}"
    );
    for k in 0..3 {
        let lo = inside
            .iter()
            .map(|&a| p.position[a][k])
            .fold(f64::MAX, f64::min);
        let hi = inside
            .iter()
            .map(|&a| p.position[a][k])
            .fold(f64::MIN, f64::max);
        assert!((lo - (o.min[k] + 0.5 * DX)).abs() < 1e-12, "axis {k}: {lo}");
        assert!((hi - (o.max[k] - 0.5 * DX)).abs() < 1e-12, "axis {k}: {hi}");
    }
}

/// Shoot the block of `case` with velocity `v` (m/s) for `t_end` (s); the largest depth (m) any
/// fluid particle reached inside the box (0 when none entered) and the largest |ρ/ρ₀ − 1|.
fn shoot<const D: usize>(case: &Case, v: [f64; D], t_end: f64) -> (f64, f64) {
    let mut s: Solver<D> = setup::solver(case).unwrap();
    common::launch(&mut s, v);
    let o = s.params.tank.as_ref().unwrap().obstacles[0];
    let (mut depth, mut dev) = (0.0f64, 0.0f64);
    while s.time < t_end {
        let dt = s.stable_dt();
        s.step(dt).unwrap();
        assert!(
            s.exclude_lost().unwrap().is_empty(),
            "a particle ended in the box"
        );
        let p = &s.particles;
        for a in (0..p.len()).filter(|&a| !p.is_wall[a]) {
            // inside the box by the distance to its nearest face, the floor face included
            let x = p.position[a];
            let inside = (0..D).all(|k| x[k] > o.min[k] && x[k] < o.max[k]);
            if inside {
                let d = (0..D)
                    .map(|k| (x[k] - o.min[k]).min(o.max[k] - x[k]))
                    .fold(f64::MAX, f64::min);
                depth = depth.max(d);
            }
            dev = dev.max((p.density[a] / 1000.0 - 1.0).abs());
        }
    }
    (depth, dev)
}

fn shots<const D: usize>() {
    let mid = |x: f64, y: f64, z: f64| -> [f64; D] {
        if D == 2 {
            std::array::from_fn(|k| [x, z][k])
        } else {
            std::array::from_fn(|k| [x, y, z][k])
        }
    };
    // at the side face x = 0.35 (from 0.2 m away), and down onto the top face z = 0.1
    let mut right = [0.0; D];
    right[0] = SPEED;
    let mut down = [0.0; D];
    down[D - 1] = -SPEED;
    // Along the floor into the face's foot, at the face's middle, and down onto the top face.
    // Where the splash wraps round the box's convex corners, a blob at 20 m/s dips up to about
    // 0.47 dx (3D; 0.18 dx in 2D) below the surface before the walls push it out (a tank, with
    // only concave corners, keeps it out entirely: tests/solver_walls.rs). The bound is the
    // exclusion depth dx/2: no particle reaches the box's wall particles.
    for (corner, v) in [
        (mid(0.12, 0.135, 0.005), right),
        (mid(0.12, 0.135, 0.035), right),
        (mid(0.385, 0.135, 0.3), down),
    ] {
        let (depth, dev) = shoot(&case::<D>(corner), v, 3.0 * 0.2 / SPEED);
        eprintln!("{D}D, shot {v:?} from {corner:?}: {depth:.3e} m inside the box");
        assert!(
            depth < 0.5 * DX,
            "{D}D, shot {v:?}: {depth:e} m inside the box"
        );
        assert!(dev < 0.3, "{D}D, shot {v:?}: density deviation {dev}");
    }
}

#[test]
fn blobs_shot_at_a_box_do_not_enter_it_2d() {
    shots::<2>();
}

#[test]
fn blobs_shot_at_a_box_do_not_enter_it_3d() {
    shots::<3>();
}

#[test]
fn a_particle_inside_a_box_is_excluded() {
    let c = case::<2>([0.1, 0.3]);
    let mut s: Solver<2> = setup::solver(&c).unwrap();
    let n0 = s.particles.n_fluid();
    {
        let (p, _) = s.state_mut();
        let a = (0..p.len()).find(|&a| !p.is_wall[a]).unwrap();
        // 2 dx deep below the box's top face, between its particles' centres
        p.position[a] = [0.40, 0.08];
    }
    s.refresh().unwrap();
    let lost = s.exclude_lost().unwrap();
    assert_eq!(lost.len(), 1);
    assert_eq!(s.particles.n_fluid(), n0 - 1);
    // one half a spacing deep is still at the surface: kept
    {
        let (p, _) = s.state_mut();
        let a = (0..p.len()).find(|&a| !p.is_wall[a]).unwrap();
        p.position[a] = [0.40, 0.1 - 0.4 * DX];
    }
    s.refresh().unwrap();
    assert!(s.exclude_lost().unwrap().is_empty());
}
