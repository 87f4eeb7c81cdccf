//! The momentum equation against its formula: pairwise antisymmetry (Σ m_a a_a = Σ m_a g
//! exactly) and a brute-force re-implementation, with uniform and mixed h and both pressure
//! forms of mixed pairs.

use super::Solver;
use super::physics_tests::{G, RHO0, block, max_abs, params};
use crate::kernel::Kernel;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Random fluid particles (no walls) with random densities, masses, velocities and, when
/// `mixed`, support radii: the pressure and viscous pair forces are antisymmetric, so
/// Σ_a m_a a_a = Σ_a m_a g to rounding; and every a_a equals a direct evaluation of
/// −Σ_b m_b (p_a/ρ_a² + p_b/ρ_b² + Π_ab) ∇_a W(r_ab, h_ab) + g over all particles, or with
/// `own`, −Σ_b m_b [p_a/ρ_a² ∇_a W(h_a) + p_b/ρ_b² ∇_a W(h_b) + Π_ab ∇_a W(h_ab)] + g.
fn check_momentum(mixed: bool, own: bool, seed: u64) {
    let dx = 0.01;
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut p = block((11, 9), dx, 0.2, |_| RHO0, |_| 3.0 * dx, &mut rng);
    for a in 0..p.len() {
        p.density[a] = RHO0 * (1.0 + 0.02 * rng.random_range(-1.0..1.0));
        p.mass[a] = p.density[a] * dx * dx * (1.0 + 0.2 * rng.random_range(-1.0..1.0));
        p.velocity[a] = [0, 1].map(|_| rng.random_range(-1.0..1.0));
        if mixed {
            p.support_radius[a] = 3.0 * dx * (1.0 + 0.4 * rng.random_range(0.0..1.0));
        }
    }
    let mut prm = params(dx);
    if own {
        prm.pressure_gradient = super::PressureGradient::OwnSupport;
    }
    let s = Solver::new(prm.clone(), p).unwrap();
    assert_eq!(s.is_mixed(), mixed);
    let (p, acc) = (&s.particles, s.acceleration());
    let (mut total, mut scale) = ([0.0; 2], 0.0);
    for a in 0..p.len() {
        for k in 0..2 {
            total[k] += p.mass[a] * (acc[a][k] - prm.gravity[k]);
            scale += p.mass[a] * (acc[a][k] - prm.gravity[k]).abs();
        }
    }
    assert!(scale > 0.0);
    assert!(
        total.iter().all(|t| t.abs() < 1e-13 * scale),
        "{total:?} of {scale}"
    );
    // brute force, every pair within h_ab
    let c0 = prm.eos.speed_of_sound;
    for a in 0..p.len() {
        let (mut want, mut size) = (prm.gravity, G);
        for b in (0..p.len()).filter(|&b| b != a) {
            let (ha, hb) = (p.support_radius[a], p.support_radius[b]);
            let h_ab = 0.5 * (ha + hb);
            let r: [f64; 2] = std::array::from_fn(|k| p.position[a][k] - p.position[b][k]);
            let r2 = r[0] * r[0] + r[1] * r[1];
            let reach = if own { ha.max(hb) } else { h_ab };
            if r2 >= reach * reach {
                continue;
            }
            let gradient = |h: f64| {
                if r2 < h * h {
                    Kernel::<2>::new(prm.kernel, h).unwrap().gradient(r)
                } else {
                    [0.0; 2]
                }
            };
            let (grad, grad_a, grad_b) = (gradient(h_ab), gradient(ha), gradient(hb));
            let (pa, pb) = (p.pressure[a], p.pressure[b]);
            let (ra, rb) = (p.density[a], p.density[b]);
            let vr: f64 = (0..2)
                .map(|k| (p.velocity[a][k] - p.velocity[b][k]) * r[k])
                .sum();
            let hs_ab = 0.5 * h_ab;
            let mu = hs_ab * vr / (r2 + 0.01 * hs_ab * hs_ab);
            let pi = if vr < 0.0 {
                -prm.alpha * c0 * mu / (0.5 * (ra + rb))
            } else {
                0.0
            };
            for k in 0..2 {
                let pressure = if own {
                    pa / (ra * ra) * grad_a[k] + pb / (rb * rb) * grad_b[k]
                } else {
                    (pa / (ra * ra) + pb / (rb * rb)) * grad[k]
                };
                let term = p.mass[b] * (pressure + pi * grad[k]);
                want[k] -= term;
                size += term.abs();
            }
        }
        let err = max_abs((0..2).map(|k| acc[a][k] - want[k]));
        assert!(err < 1e-12 * size, "{a}: {:?} vs {want:?}", acc[a]);
    }
}

#[test]
fn momentum_is_conserved_and_matches_brute_force_with_uniform_h() {
    check_momentum(false, false, 4);
    // the own-support form is the same as the pair form when every h is h₀
    check_momentum(false, true, 4);
}

#[test]
fn momentum_is_conserved_and_matches_brute_force_with_mixed_h() {
    check_momentum(true, false, 5);
    check_momentum(true, true, 5);
}
