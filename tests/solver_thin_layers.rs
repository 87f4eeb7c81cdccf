//! Thin layers at walls: a film two spacings thick resting on the floor or on a box that spans
//! the tank keeps its thickness for 5 s; a film spilling off a free-standing box, and a block
//! drifting into a wall at 1 cm/s, lose nothing and stay off the wall faces. Without the
//! no-penetration guard (`numerics.no_penetration = 0`) the spilling film and the drifting
//! block lose particles into the walls: the controls show that these tests see the guard.
//!
//! The films have dx = 0.01 m and c₀ = 10 m/s (weakly compressible for the speeds of a 2-dx
//! film: √(2 g · 0.1 m) = 1.4 m/s when it falls off a 0.1 m box).

mod common;

use sphmoments::case::Case;
use sphmoments::solver::{Solver, setup};

const DX: f64 = 0.01;
const T_END: f64 = 5.0;

/// A tank `tank` (m) with the fluid box [lo, hi] (m) at dx = 0.01 m, c₀ = 10 m/s, free-slip
/// walls, an optional obstacle (min, max in m), and the guard's reach `guard` (in dx; `None`:
/// the default).
fn case(
    tank: &[f64],
    box_: (&[f64], &[f64]),
    obstacle: Option<(&[f64], &[f64])>,
    guard: Option<f64>,
) -> Case {
    let mut extra = guard.map_or(String::new(), |g| {
        format!("[numerics]\nno_penetration = {g}\n")
    });
    if let Some((a, b)) = obstacle {
        extra += &common::obstacle(a, b);
    }
    common::box_case(tank, box_, 10.0, T_END, &extra)
}

/// What a run saw: particles excluded, and over all steps the least height of a fluid particle
/// above `base` (m) and the greatest (the film's top particle), and the least distance to the
/// faces x_0 = 0 and x_0 = `x_max` (m).
#[derive(Debug)]
struct Seen {
    lost: usize,
    lowest: f64,
    top: (f64, f64),
    nearest_side: f64,
}

/// Run `case` to 5 s from the velocity `v` (m/s); heights are taken above `base` (m) over the
/// horizontal box [`inner_lo`, `inner_hi`] (m), the film's top after the first 0.5 s.
fn run<const D: usize>(
    case: &Case,
    v: [f64; D],
    base: f64,
    (inner_lo, inner_hi): ([f64; D], [f64; D]),
    x_max: f64,
) -> Seen {
    let mut s: Solver<D> = setup::solver(case).unwrap();
    if v.iter().any(|&c| c != 0.0) {
        let (p, _) = s.state_mut();
        for a in 0..p.len() {
            if !p.is_wall[a] {
                p.velocity[a] = v;
            }
        }
        s.refresh().unwrap();
    }
    let mut seen = Seen {
        lost: 0,
        lowest: f64::INFINITY,
        top: (f64::INFINITY, f64::NEG_INFINITY),
        nearest_side: f64::INFINITY,
    };
    while s.time < T_END {
        let dt = s.stable_dt();
        s.step(dt).unwrap();
        seen.lost += s.exclude_lost().unwrap().len();
        let p = &s.particles;
        let mut top = f64::NEG_INFINITY;
        for a in (0..p.len()).filter(|&a| !p.is_wall[a]) {
            let x = p.position[a];
            seen.nearest_side = seen.nearest_side.min(x[0]).min(x_max - x[0]);
            if (0..D - 1).all(|k| x[k] > inner_lo[k] && x[k] < inner_hi[k]) {
                seen.lowest = seen.lowest.min(x[D - 1] - base);
                top = top.max(x[D - 1] - base);
            }
        }
        if s.time > 0.5 && top.is_finite() {
            seen.top = (seen.top.0.min(top), seen.top.1.max(top));
        }
    }
    seen
}

/// A film 2 dx thick on the floor, or on the top of a box that spans the tank (a raised
/// floor at `base`): nothing excluded, its top particle within 10 % of the film's thickness of
/// where it started (1.5 dx above the base), and no particle closer than 0.2 dx to the base
/// (the first layer rests at 0.5 dx).
fn resting_film<const D: usize>(raised: bool) {
    let side = 0.1;
    let base = if raised { 0.05 } else { 0.0 };
    let tank: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { 0.2 } else { side })
        .collect();
    let lo: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { base } else { 0.0 })
        .collect();
    let hi: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { base + 2.0 * DX } else { side })
        .collect();
    let box_hi: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { base } else { side })
        .collect();
    let zeros = vec![0.0; D];
    let obstacle = raised.then_some((zeros.as_slice(), box_hi.as_slice()));
    let c = case(&tank, (&lo, &hi), obstacle, None);
    let inner = ([0.0; D], [side; D]);
    let seen = run::<D>(&c, [0.0; D], base, inner, side);
    assert_eq!(seen.lost, 0, "{D}D film, raised {raised}: {seen:?}");
    let thickness = 2.0 * DX;
    for top in [seen.top.0, seen.top.1] {
        assert!(
            (top - 1.5 * DX).abs() <= 0.1 * thickness,
            "{D}D film, raised {raised}: the top moved to {top} m above the base: {seen:?}"
        );
    }
    assert!(
        seen.lowest >= 0.2 * DX,
        "{D}D film, raised {raised}: a particle came within {} dx of the base",
        seen.lowest / DX
    );
}

#[test]
fn a_film_on_the_floor_keeps_its_thickness_2d() {
    resting_film::<2>(false);
}

#[test]
fn a_film_on_the_floor_keeps_its_thickness_3d() {
    resting_film::<3>(false);
}

#[test]
fn a_film_on_a_box_top_keeps_its_thickness_2d() {
    resting_film::<2>(true);
}

#[test]
fn a_film_on_a_box_top_keeps_its_thickness_3d() {
    resting_film::<3>(true);
}

/// A film 2 dx thick covering the top of a box 0.1 m high in the middle of the tank spills
/// over the box's edges onto the floor: with the guard nothing is excluded and no particle
/// over the box's top (one spacing in from its edges) comes within 0.1 dx of it; without it (the control) particles sink into
/// the box at its edges and are excluded.
fn spilling_film<const D: usize>() {
    let (tank_side, lo_side, hi_side) = if D == 2 {
        (0.5, 0.1, 0.4)
    } else {
        (0.2, 0.05, 0.15)
    };
    let tank: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { 0.3 } else { tank_side })
        .collect();
    let lo: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { 0.1 } else { lo_side })
        .collect();
    let hi: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { 0.1 + 2.0 * DX } else { hi_side })
        .collect();
    let box_lo: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { 0.0 } else { lo_side })
        .collect();
    let box_hi: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { 0.1 } else { hi_side })
        .collect();
    // the box's top, one spacing in from its edges (over which the film turns down the faces)
    let inner = ([lo_side + DX; D], [hi_side - DX; D]);
    let guarded = run::<D>(
        &case(&tank, (&lo, &hi), Some((&box_lo, &box_hi)), None),
        [0.0; D],
        0.1,
        inner,
        tank_side,
    );
    assert_eq!(guarded.lost, 0, "{D}D spilling film: {guarded:?}");
    assert!(
        guarded.lowest >= 0.1 * DX,
        "{D}D spilling film: a particle came within {} dx of the box top",
        guarded.lowest / DX
    );
    let control = run::<D>(
        &case(&tank, (&lo, &hi), Some((&box_lo, &box_hi)), Some(0.0)),
        [0.0; D],
        0.1,
        inner,
        tank_side,
    );
    assert!(
        control.lost > 0,
        "{D}D spilling film without the guard: {control:?}"
    );
}

#[test]
fn a_film_spilling_off_a_box_loses_nothing_2d() {
    spilling_film::<2>();
}

#[test]
fn a_film_spilling_off_a_box_loses_nothing_3d() {
    spilling_film::<3>();
}

/// A block 5 × 3 (× 5) spacings resting in the corner of the floor and the wall x = L drifts
/// into the wall at 1 cm/s: with the guard no particle is excluded and none comes within
/// 0.2 dx of the wall face; without it (the control) particles cross the face (and in 3D end
/// in the wall and are excluded).
fn slow_block<const D: usize>() {
    let side = 0.1;
    let tank: Vec<f64> = (0..D)
        .map(|k| if k == D - 1 { 0.1 } else { side })
        .collect();
    let lo: Vec<f64> = (0..D)
        .map(|k| match k {
            0 => side - 5.0 * DX,
            k if k == D - 1 => 0.0,
            _ => 0.5 * side - 2.5 * DX,
        })
        .collect();
    let hi: Vec<f64> = (0..D)
        .map(|k| match k {
            0 => side,
            k if k == D - 1 => 3.0 * DX,
            _ => 0.5 * side + 2.5 * DX,
        })
        .collect();
    let mut v = [0.0; D];
    v[0] = 0.01;
    let all = ([f64::NEG_INFINITY; D], [f64::INFINITY; D]);
    let guarded = run::<D>(&case(&tank, (&lo, &hi), None, None), v, 0.0, all, side);
    assert_eq!(guarded.lost, 0, "{D}D slow block: {guarded:?}");
    assert!(
        guarded.nearest_side >= 0.2 * DX,
        "{D}D slow block: a particle came within {} dx of the wall face",
        guarded.nearest_side / DX
    );
    let control = run::<D>(&case(&tank, (&lo, &hi), None, Some(0.0)), v, 0.0, all, side);
    assert!(
        control.lost > 0 || control.nearest_side < 0.0,
        "{D}D slow block without the guard: {control:?}"
    );
}

#[test]
fn a_slow_block_is_held_off_the_wall_2d() {
    slow_block::<2>();
}

#[test]
fn a_slow_block_is_held_off_the_wall_3d() {
    slow_block::<3>();
}
