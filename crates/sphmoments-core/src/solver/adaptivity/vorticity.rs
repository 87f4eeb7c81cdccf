//! The physical peer of the moments criterion (`trigger = "vorticity"`): the solution-based
//! refinement indicator most adaptive SPH codes use, the vorticity magnitude. At an adaptation
//! the fraction f (`refined_fraction`) of the fluid mass with the largest |ω_a| is refined, so the
//! peer runs at the same budget as the controls of `sphmoments study adaptivity`; this is
//! |ω| above the fraction of its maximum that selects that mass.
//!
//! ω_a = Σ_b V_b (v_b − v_a) × ∇_a W_ab over the fluid neighbours (Monaghan 1992, Annu. Rev.
//! Astron. Astrophys. 30:543, Eq. 4.8 with V_b = m_b/ρ_b; the difference form is exact for a
//! uniform velocity). In 2D ω is the scalar ∂v_y/∂x − ∂v_x/∂y.

use crate::solver::Solver;
use rayon::prelude::*;

/// |ω_a| (1/s) of every particle (0 on walls) from the solver's full pair list
/// ([`Solver::fill_full_pairs`] first).
pub fn magnitude<const D: usize>(solver: &Solver<D>) -> Vec<f64> {
    let p = &solver.particles;
    (0..p.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|a| {
            if p.is_wall[a] {
                return 0.0;
            }
            let mut w = [0.0; 3];
            for pair in solver.pairs.row(a) {
                let b = pair.b as usize;
                if p.is_wall[b] {
                    continue;
                }
                let vol = p.mass[b] / p.density[b];
                let dv: [f64; D] = std::array::from_fn(|k| p.velocity[b][k] - p.velocity[a][k]);
                let g: [f64; D] = std::array::from_fn(|k| pair.s * pair.r[k]);
                let c = cross(&dv, &g);
                for k in 0..3 {
                    w[k] += vol * c[k];
                }
            }
            w.iter().map(|x| x * x).sum::<f64>().sqrt()
        })
        .collect()
}

/// u × v; in 2D the z component only.
fn cross<const D: usize>(u: &[f64; D], v: &[f64; D]) -> [f64; 3] {
    if D == 2 {
        [0.0, 0.0, u[0] * v[1] - u[1] * v[0]]
    } else {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    }
}

/// The fluid particles that hold the fraction `fraction` of the fluid mass with the largest
/// `omega` (ties broken by id, so the choice is deterministic).
pub fn largest<const D: usize>(
    p: &crate::solver::Particles<D>,
    omega: &[f64],
    fraction: f64,
) -> Vec<bool> {
    let mut fluid: Vec<(f64, u32, usize)> = (0..p.len())
        .filter(|&a| !p.is_wall[a])
        .map(|a| (omega[a], p.id[a], a))
        .collect();
    fluid.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let order: Vec<usize> = fluid.iter().map(|e| e.2).collect();
    super::controls::leading_mass_fraction(p, &order, fraction)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{Params, Particles};

    /// A lattice block in solid-body rotation v = Ω (−y, x) has ω = 2Ω inside, to the
    /// lattice's kernel-sum normalisation (Σ_b V_b r_ab ⊗ ∇W_ab = −I within 0.3 % at h = 3 dx for
    /// Wendland C2, the only error of the unrenormalised curl for a linear field); in uniform
    /// translation ω = 0 to rounding.
    #[test]
    fn vorticity_of_solid_body_rotation_is_twice_the_rate() {
        let dx = 0.01;
        let omega = 3.0;
        for (rotate, expected) in [(true, 2.0 * omega), (false, 0.0)] {
            let mut p = Particles::<2>::default();
            for j in 0..30 {
                for i in 0..30 {
                    let x = [i as f64 * dx, j as f64 * dx];
                    p.push(x, 1000.0, 1000.0 * dx * dx, 3.0 * dx, false);
                }
            }
            for a in 0..p.len() {
                let x = p.position[a];
                p.velocity[a] = if rotate {
                    [-omega * x[1], omega * x[0]]
                } else {
                    [1.5, -0.7]
                };
            }
            let prm = Params {
                eos: crate::solver::eos::Tait {
                    rest_density: 1000.0,
                    speed_of_sound: 20.0,
                },
                gravity: [0.0, 0.0],
                kernel: crate::kernel::KernelKind::WendlandC2,
                spacing: dx,
                support_radius: 3.0 * dx,
                delta: 0.1,
                alpha: 0.1,
                wall: crate::case::WallCondition::FreeSlip,
                cfl: 1.0,
                max_density_deviation: 0.3,
                no_penetration: None,
                tank: None,
                pressure_gradient: Default::default(),
            };
            let mut s = Solver::new(prm, p).unwrap();
            s.fill_full_pairs();
            let w = magnitude(&s);
            let p = &s.particles;
            let mut checked = 0;
            for a in 0..p.len() {
                let x = p.position[a];
                // at least one support inside the block
                if x.iter().all(|c| (0.03..=0.26).contains(c)) {
                    let tol = if rotate { 5e-3 * expected } else { 1e-9 };
                    assert!((w[a] - expected).abs() < tol, "{} vs {expected}", w[a]);
                    checked += 1;
                }
            }
            assert!(checked > 300);
        }
    }

    #[test]
    fn the_largest_fraction_is_chosen_by_mass() {
        let mut p = Particles::<2>::default();
        for k in 0..10 {
            p.push([k as f64, 0.0], 1000.0, 1.0, 1.0, false);
        }
        p.push([20.0, 0.0], 1000.0, 1.0, 1.0, true);
        let omega: Vec<f64> = (0..11).map(|k| k as f64).collect();
        let chosen = largest(&p, &omega, 0.3);
        assert_eq!(chosen.iter().filter(|&&c| c).count(), 3);
        assert!(chosen[7] && chosen[8] && chosen[9] && !chosen[10]);
    }
}
