//! The solver's physics against its formulas: the Tait EOS, continuity (velocity divergence
//! against the moments matrix, δ-SPH exact for linear densities and volume-conserving), the
//! Adami wall pressure against hydrostatics, the kick–drift–kick integrator and time-step limits.

use super::adami2012::{WallStage, WallState};
use super::eos::{GAMMA, Tait};
use super::setup::{self, Geometry};
use super::time_step::{self, Limits};
use super::{Params, Particles, Solver, integrator, momentum};
use crate::case::{COLAGROSSI, Case, WallCondition};
use crate::kernel::Kernel;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use std::path::Path;

pub(super) const RHO0: f64 = 1000.0;
pub(super) const G: f64 = 9.81;

/// The Colagrossi case's parameters with spacing `dx` and support radius 3 dx, without the
/// no-penetration guard (these blocks of particles lie at the tank's faces without walls).
pub(super) fn params(dx: f64) -> Params<2> {
    let case = Case::parse(COLAGROSSI, Path::new("dambreak_colagrossi_2d.toml")).unwrap();
    Params {
        spacing: dx,
        support_radius: 3.0 * dx,
        no_penetration: None,
        ..setup::params::<2>(&case)
    }
}

/// An nx × ny block of fluid particles on a lattice of spacing dx from (0, 0), jittered by up
/// to `jitter`·dx, with density ρ(x), mass ρ dx² and support radius h(x).
pub(super) fn block(
    (nx, ny): (usize, usize),
    dx: f64,
    jitter: f64,
    rho: impl Fn([f64; 2]) -> f64,
    h: impl Fn([f64; 2]) -> f64,
    rng: &mut Pcg64,
) -> Particles<2> {
    let mut p = Particles::default();
    for j in 0..ny {
        for i in 0..nx {
            let x = [i, j].map(|k| (k as f64 + jitter * rng.random_range(-1.0..1.0)) * dx);
            p.push(x, rho(x), rho(x) * dx * dx, h(x), false);
        }
    }
    p
}

/// |x − y|² (m²).
fn d2(x: [f64; 2], y: [f64; 2]) -> f64 {
    (x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)
}

pub(super) fn max_abs(x: impl IntoIterator<Item = f64>) -> f64 {
    x.into_iter().fold(0.0, |m, v| m.max(v.abs()))
}

// ----------------------------------------------------------------------------- eos

#[test]
fn tait_pressure_inverse_and_sound_speed() {
    let (rest_density, speed_of_sound) = (RHO0, 30.0);
    let eos = Tait {
        rest_density,
        speed_of_sound,
    };
    let b = eos.stiffness();
    assert_eq!(b, RHO0 * 900.0 / GAMMA);
    assert_eq!(eos.pressure(RHO0), 0.0);
    assert_eq!(eos.density(0.0), RHO0);
    for k in 0..=40 {
        let rho = RHO0 * (0.9 + 0.005 * k as f64);
        let p = eos.pressure(rho);
        assert!((p - b * ((rho / RHO0).powi(7) - 1.0)).abs() <= 1e-12 * b);
        assert!((eos.density(p) - rho).abs() <= 1e-12 * rho, "ρ = {rho}");
        assert!((eos.pressure(eos.density(p)) - p).abs() <= 1e-10 * b);
    }
    // dp/dρ = γ B ρ^{γ−1}/ρ₀^γ: c₀² at ρ₀, c₀² (ρ/ρ₀)^{γ−1} elsewhere
    for ratio in [1.0, 1.05, 0.97] {
        let (rho, e) = (RHO0 * ratio, 1e-4);
        let dp = (eos.pressure(rho + e) - eos.pressure(rho - e)) / (2.0 * e);
        let want = 900.0 * ratio.powf(GAMMA - 1.0);
        assert!((dp - want).abs() < 1e-6 * want, "{ratio}: {dp} vs {want}");
    }
    // below −B no density exists: clamped to 10⁻³ ρ₀ ((10⁻²¹)^{1/7})
    assert!((eos.density(-2.0 * b) - 1e-3 * RHO0).abs() < 1e-12 * RHO0);
    let (rho, mut p) = (vec![RHO0, 1.01 * RHO0], vec![0.0; 2]);
    super::eos::pressure(&eos, &rho, &mut p);
    assert_eq!(p, vec![0.0, eos.pressure(1.01 * RHO0)]);
}

// ----------------------------------------------------------------------------- continuity

/// v = ε r and uniform ρ: dρ_a/dt = ρ Σ_b ε r_ab·∇_a W_ab V_b = −ρ ε tr(M_a's first-order
/// block), exactly (the diffusion vanishes for a uniform density), on a jittered lattice and a
/// perfect one; inside the perfect one, where each diagonal entry is within 0.02 of 1
/// (tests/moments.rs), it is −ρ ∇·v = −2 ρ ε within 2 %.
#[test]
fn continuity_of_a_linear_velocity_field_is_the_trace_of_the_moments_block() {
    let (dx, eps) = (0.01, 0.3);
    let mut rng = Pcg64::seed_from_u64(1);
    for jitter in [0.1, 0.0] {
        let mut p = block((14, 14), dx, jitter, |_| RHO0, |_| 3.0 * dx, &mut rng);
        for a in 0..p.len() {
            p.velocity[a] = p.position[a].map(|x| eps * x);
        }
        let mut s = Solver::new(params(dx), p).unwrap();
        s.half_kick(0.0);
        s.continuity();
        let p = &s.particles;
        let vol: Vec<f64> = (0..p.len()).map(|a| p.mass[a] / p.density[a]).collect();
        let kernel = Kernel::<2>::new(s.params.kernel, 3.0 * dx).unwrap();
        let m = crate::moments::compute(&p.position, &vol, &kernel, false).unwrap();
        for a in 0..p.len() {
            let (rate, trace) = (s.density_rate[a], m.m(a, 1, 1) + m.m(a, 2, 2));
            let want = -RHO0 * eps * trace;
            assert!((rate - want).abs() <= 1e-12 * RHO0 * eps, "{a}: {rate}");
            let inside = p.position[a].iter().all(|&x| x > 3.5 * dx && x < 9.5 * dx);
            if jitter == 0.0 && inside {
                assert!(
                    (rate + 2.0 * RHO0 * eps).abs() < 0.04 * RHO0 * eps,
                    "{a}: {rate}"
                );
            }
        }
    }
}

/// At rest with ρ linear in position the renormalised gradient is exact, so every pair's
/// ψ_ab·∇W = [2 G·r_ab − 2 G·r_ab] s_ab vanishes: dρ/dt = 0 to rounding, at the free boundary
/// too, where the uncorrected term 2 Σ (ρ_a − ρ_b) s_ab V_b is not small.
#[test]
fn delta_sph_vanishes_for_a_linear_density() {
    let dx = 0.01;
    let grad = [0.7 * RHO0, -0.4 * RHO0]; // kg/m^3 per m
    let rho = |x: [f64; 2]| RHO0 + grad[0] * x[0] + grad[1] * x[1];
    let mut rng = Pcg64::seed_from_u64(2);
    let p = block((12, 10), dx, 0.15, rho, |_| 3.0 * dx, &mut rng);
    let mut s = Solver::new(params(dx), p).unwrap();
    s.half_kick(0.0);
    s.continuity();
    let prm = s.params;
    let scale = prm.delta * prm.smoothing_length() * prm.eos.speed_of_sound;
    let p = &s.particles;
    let uncorrected = |a: usize| {
        let (nb, sv) = s.step_pairs.row(a);
        let term = |(&b, &sab): (&u32, &f64)| {
            let (rb, mb) = (p.density[b as usize], p.mass[b as usize]);
            2.0 * (p.density[a] - rb) * sab * mb / rb
        };
        scale * nb.iter().zip(sv).map(term).sum::<f64>()
    };
    let (worst, largest) = (
        max_abs(s.density_rate.iter().copied()),
        max_abs((0..p.len()).map(uncorrected)),
    );
    assert!(
        worst < 1e-9 * largest && largest > 1.0,
        "{worst} vs {largest}"
    );
}

/// At rest with random densities the diffusion moves density between particles only:
/// ψ_ab = ψ_ba and ∇_a W_ab = −∇_b W_ba, so Σ_a V_a dρ_a/dt = 0 to rounding; a single denser
/// particle loses density to its neighbours.
#[test]
fn delta_sph_conserves_volume_weighted_density_and_smooths_a_bump() {
    let dx = 0.01;
    let mut rng = Pcg64::seed_from_u64(3);
    let mut p = block((12, 12), dx, 0.1, |_| RHO0, |_| 3.0 * dx, &mut rng);
    for a in 0..p.len() {
        p.density[a] = RHO0 * (1.0 + 0.01 * rng.random_range(-1.0..1.0));
    }
    let mut s = Solver::new(params(dx), p).unwrap();
    s.half_kick(0.0);
    s.continuity();
    let p = &s.particles;
    let terms = (0..p.len()).map(|a| p.mass[a] / p.density[a] * s.density_rate[a]);
    let (total, largest) = (terms.clone().sum::<f64>(), max_abs(terms));
    assert!(
        total.abs() < 1e-12 * largest * p.len() as f64,
        "{total} vs {largest}"
    );

    let mut p = block((13, 13), dx, 0.0, |_| RHO0, |_| 3.0 * dx, &mut rng);
    let bump = 6 * 13 + 6;
    p.density[bump] *= 1.001;
    let id = p.id[bump];
    let mut s = Solver::new(params(dx), p).unwrap();
    s.half_kick(0.0);
    s.continuity();
    let p = &s.particles;
    let a = (0..p.len()).find(|&a| p.id[a] == id).unwrap();
    assert!(s.density_rate[a] < 0.0, "{}", s.density_rate[a]);
    for b in 0..p.len() {
        if b != a && d2(p.position[a], p.position[b]) < 1.01 * dx * dx {
            assert!(s.density_rate[b] > 0.0, "{b}: {}", s.density_rate[b]);
        }
    }
}

// ----------------------------------------------------------------------------- adami2012

/// A water column at rest, H = 0.2 m, in a tank with three wall layers (dx = 0.02 m).
fn tank(wall: WallCondition) -> Solver<2> {
    let dx = 0.02;
    let geometry = Geometry {
        tank: [0.3, 0.3],
        column_min: [0.0, 0.0],
        column_max: [0.3, 0.2],
        spacing: dx,
        wall_layers: 3,
        support_radius: 3.0 * dx,
        obstacles: Vec::new(),
    };
    let prm = Params { wall, ..params(dx) };
    let particles = setup::build(&geometry, &prm.eos, G).unwrap();
    Solver::new(prm, particles).unwrap()
}

/// The wall particles with some fluid particle closer than h (brute force).
fn walls_next_to_fluid(s: &Solver<2>) -> Vec<usize> {
    let (p, h) = (&s.particles, s.params.support_radius);
    let close = |w: usize, f: usize| d2(p.position[w], p.position[f]) < h * h;
    (0..p.len())
        .filter(|&w| p.is_wall[w] && (0..p.len()).any(|f| !p.is_wall[f] && close(w, f)))
        .collect()
}

/// Eq. 27 at rest: p_w = Σ_f [p_f + ρ_f g·r_wf] W_wf / Σ_f W_wf. With the fluid at hydrostatic
/// pressure ρ₀ g (H − y) every wall particle gets the hydrostatic pressure extrapolated to its
/// own depth: exactly when ρ_f = ρ₀ (the fluid's pressure gradient and the head term cancel pair
/// by pair), to O(p/(γB)) with the hydrostatic densities of the set-up.
#[test]
fn wall_pressure_is_the_hydrostatic_pressure_at_the_wall_depth() {
    let height = 0.2;
    let hydrostatic = |y: f64| RHO0 * G * (height - y);
    let mut s = tank(WallCondition::FreeSlip);
    let walls = walls_next_to_fluid(&s);
    let mut checked = 0;
    let p = &s.particles;
    for &w in &walls {
        let y = p.position[w][1];
        let (pw, want) = (p.pressure[w], hydrostatic(y));
        assert!(
            (pw - want).abs() < 2e-3 * hydrostatic(0.0),
            "y {y}: {pw} vs {want}"
        );
        assert_eq!(p.density[w], s.params.eos.density(p.pressure[w]));
        checked += 1;
    }
    assert!(checked > 50, "{checked} wall particles next to the fluid");

    // exact: fluid at ρ₀ with the linear pressure, and moving at U (extrapolated velocity)
    let u = [0.3, -0.1];
    for a in (0..s.particles.len()).filter(|&a| !s.particles.is_wall[a]) {
        let y = s.particles.position[a][1];
        s.particles.density[a] = RHO0;
        s.particles.pressure[a] = hydrostatic(y);
        s.particles.velocity[a] = u;
    }
    for wall in [WallCondition::FreeSlip, WallCondition::NoSlip] {
        let stage = WallStage {
            particles: &s.particles,
            gravity: s.params.gravity,
            eos: s.params.eos,
        };
        let (mut states, mut records) = (Vec::<WallState<2>>::new(), Vec::new());
        momentum::pack_with_walls(
            &stage,
            &s.verlet,
            &s.kernel,
            None,
            wall,
            &mut states,
            &mut records,
        );
        let p = &s.particles;
        for &w in &walls {
            let exact = hydrostatic(p.position[w][1]);
            assert!((states[w].pressure - exact).abs() < 1e-11 * hydrostatic(0.0));
            assert!((0..2).all(|k| (states[w].velocity[k] - u[k]).abs() < 1e-14));
            let no_slip = wall == WallCondition::NoSlip;
            let dummy = u.map(|v| if no_slip { -v } else { 0.0 });
            assert!((0..2).all(|k| (records[w].v[k] - dummy[k]).abs() < 1e-14));
        }
    }
}

// ----------------------------------------------------------------------------- integrator

#[test]
fn kick_drift_and_closing_kick_follow_their_formulas() {
    let mut v = [1.0, -2.0];
    integrator::kick(&mut v, &[0.5, 4.0], 0.25);
    assert_eq!(v, [1.125, -1.0]);

    let mut s = tank(WallCondition::FreeSlip);
    let n = s.particles.len();
    let mut rng = Pcg64::seed_from_u64(6);
    for a in (0..n).filter(|&a| !s.particles.is_wall[a]) {
        s.particles.velocity[a] = [0, 1].map(|_| rng.random_range(-1.0..1.0));
    }
    let rate: Vec<f64> = (0..n).map(|_| rng.random_range(-50.0..50.0)).collect();
    let before = s.particles.clone();
    let eos = s.params.eos;
    let skin = super::SKIN * s.params.support_radius;
    for (dt, far) in [(1e-4, false), (0.5 * skin, true)] {
        s.particles.clone_from(&before);
        let moved = integrator::drift(&mut s.particles, &rate, dt, &eos, s.verlet.displacement());
        assert_eq!(moved, far, "dt = {dt}");
        let (p, q) = (&s.particles, &before);
        for a in 0..n {
            let fluid = !q.is_wall[a];
            for k in 0..2 {
                let x = q.position[a][k] + if fluid { dt * q.velocity[a][k] } else { 0.0 };
                assert_eq!(p.position[a][k], x);
            }
            let rho = q.density[a] + if fluid { dt * rate[a] } else { 0.0 };
            assert_eq!(p.density[a], rho);
            assert_eq!(p.pressure[a], eos.pressure(rho));
        }
    }

    // the closing kick: v += τ a on fluid only, maxima of the fluid, lowest unhealthy index
    s.particles.clone_from(&before);
    let acc: Vec<[f64; 2]> = (0..n)
        .map(|a| [a as f64, if before.is_wall[a] { 1e9 } else { -1.0 }])
        .collect();
    let healthy = |x: &[f64; 2], _: &[f64; 2], _: f64| x[0] < 0.1;
    let report = integrator::kick_and_report(&mut s.particles, &acc, 0.01, healthy);
    let fluid: Vec<usize> = (0..n).filter(|&a| !before.is_wall[a]).collect();
    let norm = |x: &[f64; 2]| (x[0] * x[0] + x[1] * x[1]).sqrt();
    for a in 0..n {
        let mut v = before.velocity[a];
        if !before.is_wall[a] {
            integrator::kick(&mut v, &acc[a], 0.01);
        }
        assert_eq!(s.particles.velocity[a], v);
    }
    let largest = |x: &[[f64; 2]]| fluid.iter().map(|&a| norm(&x[a])).fold(0.0, f64::max);
    let v_max = largest(&s.particles.velocity);
    assert_eq!((report.v_max, report.a_max), (v_max, largest(&acc)));
    let first = fluid.iter().find(|&&a| before.position[a][0] >= 0.1);
    assert_eq!(report.first_unhealthy, first.copied());
}

/// A particle alone under gravity: kick–drift–kick is exact for a constant acceleration,
/// x = x₀ + v₀ t + ½ g t², v = v₀ + g t, and its density stays (no neighbours).
#[test]
fn a_lone_particle_falls_on_the_parabola() {
    let mut p = Particles::default();
    p.push([0.0, 0.0], RHO0, 0.1, 0.03, false);
    p.velocity[0] = [0.5, 2.0];
    let mut s = Solver::new(params(0.01), p).unwrap();
    let dt = 1e-3;
    for _ in 0..200 {
        s.step(dt).unwrap();
    }
    let (t, g, p) = (s.time, s.params.gravity, &s.particles);
    let x = [0, 1].map(|k| [0.5, 2.0][k] * t + 0.5 * g[k] * t * t);
    let v = [0, 1].map(|k| [0.5, 2.0][k] + g[k] * t);
    assert!(
        max_abs((0..2).map(|k| p.position[0][k] - x[k])) < 1e-12,
        "{:?}",
        p.position[0]
    );
    assert!(max_abs((0..2).map(|k| p.velocity[0][k] - v[k])) < 1e-12);
    assert_eq!(p.density[0], RHO0);
}

// ----------------------------------------------------------------------------- time_step

#[test]
fn time_step_limits_and_which_binds() {
    let limits = |smoothing_length, speed_of_sound, alpha, cfl| Limits {
        smoothing_length,
        speed_of_sound,
        alpha,
        dim: 2,
        cfl,
    };
    let (hs, c0) = (0.015, 20.0);
    let acoustic = |v: f64| 0.25 * hs / (c0 + v);
    let force = |a: f64| 0.25 * (hs / a).sqrt();
    let viscous = |alpha: f64| 0.125 * hs * hs / (alpha * hs * c0 / 8.0); // ν = α h_s c₀/(2(d+2))
    // acoustic binds at small a with α = 0.1 (viscous 0.25 (d+2) h_s/(α c₀) = 40× acoustic)
    assert_eq!(limits(hs, c0, 0.1, 1.0).dt(2.0, 1.0), acoustic(2.0));
    assert!(viscous(0.1) > 30.0 * acoustic(0.0));
    // force binds when |a| > (c₀ + v)²/h_s
    let a = 4.0 * (c0 + 2.0f64).powi(2) / hs;
    assert_eq!(limits(hs, c0, 0.1, 1.0).dt(2.0, a), force(a));
    assert!(force(a) < acoustic(2.0));
    // viscous binds for α > d + 2
    let dt = limits(hs, c0, 10.0, 1.0).dt(0.0, 1.0);
    assert!((dt - viscous(10.0)).abs() < 1e-15 * dt && viscous(10.0) < acoustic(0.0));
    // no acceleration and no viscosity: no limit from either; cfl scales the result
    assert_eq!(limits(hs, c0, 0.0, 1.0).dt(0.0, 0.0), acoustic(0.0));
    assert_eq!(limits(hs, c0, 0.1, 0.5).dt(2.0, a), 0.5 * force(a));

    // maxima over fluid particles only
    let (v, acc) = (
        [[3.0, 4.0], [0.0, 1.0], [30.0, 0.0]],
        [[0.0, -9.0], [12.0, 5.0], [1e3, 0.0]],
    );
    assert_eq!(
        time_step::maxima(&v, &acc, &[false, false, true]),
        (5.0, 13.0)
    );

    // a solver uses the smallest support radius of a mixed set (h_s = h_min/2)
    let (dx, mut rng) = (0.01, Pcg64::seed_from_u64(7));
    let h = |x: [f64; 2]| if x[0] > 0.04 { 2.0 * dx } else { 3.0 * dx };
    let s = Solver::new(params(dx), block((8, 8), dx, 0.0, |_| RHO0, h, &mut rng)).unwrap();
    let (p, prm) = (&s.particles, s.params.clone());
    let (vm, am) = time_step::maxima(&p.velocity, s.acceleration(), &p.is_wall);
    let want = limits(dx, prm.eos.speed_of_sound, prm.alpha, prm.cfl).dt(vm, am);
    assert_eq!(s.stable_dt(), want);
}
