//! The 3D dam break runs: the column collapses (front advances, the water height at the left
//! wall drops), no particle leaves the tank, mass is conserved exactly, and the bottom-wall
//! pressure starts hydrostatic.

use sphmoments::case::Case;
use sphmoments::solver::{Solver, probes, setup};
use std::path::Path;

#[test]
fn dam_break_3d_collapses() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cases/dambreak_3d.toml"
    ));
    let case = Case::load(path)
        .unwrap()
        .with_overrides(Some(8.0), None, None)
        .unwrap();
    let prm = setup::params::<3>(&case);
    let geometry = setup::geometry::<3>(&case);
    let particles = setup::build(&geometry, &prm.eos, case.file.fluid.gravity).unwrap();
    let mut s = Solver::new(prm, particles).unwrap();
    let dx = prm.spacing;
    let (rho0, g, hh) = (1000.0, 9.81, 0.6);
    // Bottom-wall pressure under the column, first wall layer, from the Adami extrapolation.
    let p = &s.particles;
    let bottom: Vec<f64> = (0..p.len())
        .filter(|&a| {
            p.is_wall[a]
                && (p.position[a][2] + 0.5 * dx).abs() < 1e-9
                && p.position[a][0] > 0.2
                && p.position[a][0] < 1.0
                && p.position[a][1] > 0.0
                && p.position[a][1] < 0.3
        })
        .map(|a| p.pressure[a])
        .collect();
    assert!(!bottom.is_empty());
    for &pw in &bottom {
        let exact = rho0 * g * (hh + 0.5 * dx);
        assert!(
            (pw - exact).abs() / exact < 0.1,
            "bottom wall pressure {pw}, hydrostatic {exact}"
        );
    }
    let mass0 = s.particles.fluid_mass();
    let front0 = probes::front(&s.particles, dx);
    let height0 = probes::height_at_left_wall(&s.particles, dx);
    while s.time < 0.2 {
        let dt = s.stable_dt();
        s.step(dt).unwrap();
    }
    assert!(
        probes::front(&s.particles, dx) > front0 + 0.1,
        "front did not advance"
    );
    assert!(
        probes::height_at_left_wall(&s.particles, dx) < height0 - 0.01,
        "column did not drop"
    );
    assert_eq!(s.particles.fluid_mass(), mass0);
    let tank = geometry.tank_size();
    let p = &s.particles;
    for a in (0..p.len()).filter(|&a| !p.is_wall[a]) {
        let x = p.position[a];
        assert!(
            (0..3).all(|k| x[k] > 0.0) && x[0] < tank[0] && x[1] < tank[1],
            "particle {} left the tank: {x:?}",
            p.id[a]
        );
    }
}
