//! The 3D dam break runs: the column collapses (front advances, the water height at the left
//! wall drops), no particle leaves the tank, the total energy (kinetic, potential and the
//! elastic energy of the weakly compressible fluid) never grows while the released potential
//! energy turns into motion, and the bottom-wall pressure starts hydrostatic.

mod common;

use sphmoments::solver::{Particles, Solver, probes, setup};

#[test]
fn dam_break_3d_collapses() {
    let case = common::shipped_case("dambreak_3d.toml", 8.0);
    let prm = setup::params::<3>(&case);
    let geometry = setup::geometry::<3>(&case);
    let particles = setup::build(&geometry, &prm.eos, case.file.fluid.gravity).unwrap();
    let mut s = Solver::new(prm.clone(), particles).unwrap();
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
    let front0 = probes::front(&s.particles, dx);
    let height0 = probes::height_at_left_wall(&s.particles, dx);
    let e0 = energies(&s.particles, &prm);
    // The walls are at rest and the viscosity and the δ-SPH diffusion dissipate, so the total
    // energy can only fall; the margin allows for the time integration's error and the walls'
    // extrapolated pressure, one per mille of the column's potential energy.
    let margin = 1e-3 * e0.potential;
    while s.time < 0.2 {
        let dt = s.stable_dt();
        s.step(dt).unwrap();
        let e = energies(&s.particles, &prm);
        assert!(
            e.total() <= e0.total() + margin,
            "t = {}: energy {e:?} above the initial {e0:?}",
            s.time
        );
    }
    let e = energies(&s.particles, &prm);
    let released = e0.potential - e.potential;
    assert!(
        released > 0.02 * e0.potential,
        "the column released {released} J"
    );
    // early in the collapse most of it is still kinetic energy
    assert!(
        e.kinetic > 0.5 * released,
        "{e:?} after releasing {released} J"
    );
    assert!(
        probes::front(&s.particles, dx) > front0 + 0.1,
        "front did not advance"
    );
    assert!(
        probes::height_at_left_wall(&s.particles, dx) < height0 - 0.01,
        "column did not drop"
    );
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

/// Energies of the fluid (J): ½ Σ m |v|², Σ m g z, and the elastic energy of the Tait fluid
/// Σ m e(ρ), e(ρ) = ∫_{ρ₀}^{ρ} p/ρ'² dρ' = B [(ρ⁶ − ρ₀⁶)/(6 ρ₀⁷) + 1/ρ − 1/ρ₀] ≥ 0.
#[derive(Clone, Copy, Debug)]
struct Energies {
    kinetic: f64,
    potential: f64,
    elastic: f64,
}

impl Energies {
    fn total(&self) -> f64 {
        self.kinetic + self.potential + self.elastic
    }
}

fn energies(p: &Particles<3>, prm: &sphmoments::solver::Params<3>) -> Energies {
    let (rho0, b) = (prm.eos.rest_density, prm.eos.stiffness());
    let g = -prm.gravity[2];
    let mut e = Energies {
        kinetic: 0.0,
        potential: 0.0,
        elastic: 0.0,
    };
    for a in (0..p.len()).filter(|&a| !p.is_wall[a]) {
        let (m, v, rho) = (p.mass[a], p.velocity[a], p.density[a]);
        e.kinetic += 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        e.potential += m * g * p.position[a][2];
        e.elastic +=
            m * b * ((rho.powi(6) - rho0.powi(6)) / (6.0 * rho0.powi(7)) + 1.0 / rho - 1.0 / rho0);
    }
    e
}
