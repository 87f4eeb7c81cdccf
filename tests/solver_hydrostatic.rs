//! Hydrostatic tank (Adami et al. 2012 type test): after settling, the pressure must follow
//! ρ₀ g (H − y) within 2 %, a disc sensor on a side wall must read ρ₀ g (H − z) of its centre
//! within 1 %, no particle may drift more than 0.1 dx, mass is conserved exactly, and the result
//! is bitwise the same on 1 and 2 threads.

mod common;

use sphmoments::solver::Solver;

fn solver(resolution: f64) -> Solver<2> {
    common::shipped_solver::<2>("hydrostatic_tank_2d.toml", resolution).1
}

fn advance(s: &mut Solver<2>, t_end: f64) {
    while s.time < t_end {
        let dt = s.stable_dt().min(t_end - s.time);
        s.step(dt).unwrap();
    }
}

#[test]
fn hydrostatic_tank_settles_to_the_hydrostatic_profile() {
    let mut s = solver(20.0);
    let p0 = s.particles.clone();
    let mass0 = s.particles.fluid_mass();
    advance(&mut s, 1.0);
    let (h_col, rho0, g) = (0.5, 1000.0, 9.81);
    let dx = s.params.spacing;
    let h = s.params.support_radius;
    let p = &s.particles;
    let mut start = vec![[0.0; 2]; p.len()];
    for a in 0..p0.len() {
        start[p0.id[a] as usize] = p0.position[a];
    }
    let mut worst_rel: f64 = 0.0;
    let mut worst_abs: f64 = 0.0;
    let mut worst_drift: f64 = 0.0;
    for a in (0..p.len()).filter(|&a| !p.is_wall[a]) {
        let x = p.position[a];
        let depth = h_col - x[1];
        let exact = rho0 * g * depth;
        worst_abs = worst_abs.max((p.pressure[a] - exact).abs() / (rho0 * g * h_col));
        if depth >= h {
            worst_rel = worst_rel.max((p.pressure[a] - exact).abs() / exact);
        }
        let s0 = start[p.id[a] as usize];
        worst_drift =
            worst_drift.max(((x[0] - s0[0]).powi(2) + (x[1] - s0[1]).powi(2)).sqrt() / dx);
    }
    assert!(
        worst_rel < 0.02,
        "pressure deviates by {worst_rel} of rho g (H - y) at depth >= h"
    );
    assert!(worst_abs < 0.02, "pressure deviates by {worst_abs} rho g H");
    assert!(worst_drift < 0.1, "a particle drifted {worst_drift} dx");
    assert_eq!(
        s.particles.fluid_mass(),
        mass0,
        "fluid mass must be conserved exactly"
    );
    assert_eq!(s.particles.n_fluid(), p0.n_fluid());
    // a 0.2 m disc sensor (a segment in 2D) on the right wall, centred at z = 0.25 m: the
    // average of the linear field over it is the centre value
    let (case, _) = common::shipped_solver::<2>("hydrostatic_tank_2d.toml", 20.0);
    let mut case = case;
    case.file.probe.push(sphmoments::case::ProbeSpec {
        name: "disc".into(),
        position: vec![1.0, 0.25],
        diameter: Some(0.2),
        sample_rate: None,
    });
    let tank = sphmoments::solver::setup::geometry::<2>(&case).tank_size();
    let i = case.file.probe.len() - 1;
    let disc = sphmoments::solver::sensors::read(&case, i, &tank, &s.particles, s.kernel(), dx);
    let exact = rho0 * g * (h_col - 0.25);
    assert!(
        (disc - exact).abs() < 0.01 * exact,
        "disc sensor {disc} Pa vs {exact} Pa"
    );
}

#[test]
fn results_are_bitwise_identical_on_one_and_two_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut s = solver(16.0);
            for _ in 0..150 {
                let dt = s.stable_dt();
                s.step(dt).unwrap();
            }
            s.particles
        })
    };
    let one = run(1);
    let two = run(2);
    assert!(one == two, "1-thread and 2-thread runs differ");
}
