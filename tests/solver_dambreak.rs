//! Dam-break validation against experiments at small resolution: the surge front of Koshizuka &
//! Oka (1996) within 10 % for T ≥ 1, and the wall pressure P1 of Buchner (2002): first impact
//! time within 5 %, mean of the quasi-hydrostatic plateau (3.2 ≤ T ≤ 5.3) within 15 %.

mod common;

use common::shipped_solver;
use sphmoments::solver::validation::{self, BUCHNER, IMPACT_THRESHOLD, KOSHIZUKA_OKA, PLATEAU};
use sphmoments::solver::{Solver, probes, setup};

/// Advance to `t_end`, calling `sample` every `every` seconds of simulated time.
fn advance(s: &mut Solver<2>, t_end: f64, every: f64, mut sample: impl FnMut(&Solver<2>)) {
    let mut next = 0.0;
    while s.time < t_end {
        if s.time >= next {
            sample(s);
            next += every;
        }
        let dt = s.stable_dt().min(t_end - s.time);
        s.step(dt).unwrap();
    }
}

#[test]
fn koshizuka_oka_front_within_ten_percent() {
    let (case, mut s) = shipped_solver::<2>("dambreak_koshizuka_2d.toml", 40.0);
    let l = case.file.scaling.length;
    let t_scale = (2.0 * 9.81 / l).sqrt();
    let dx = s.params.spacing;
    let mut front = Vec::new();
    advance(&mut s, 3.15 / t_scale, 0.001, |s| {
        front.push((s.time * t_scale, probes::front(&s.particles, dx) / l))
    });
    let exp = validation::parse_data(KOSHIZUKA_OKA);
    let mut checked = 0;
    for &(t, z) in exp.iter().filter(|p| p.0 >= 1.0) {
        let sim = validation::interpolate(&front, t).unwrap();
        let err = (sim - z).abs() / z;
        assert!(
            err < 0.10,
            "front at T = {t}: simulated Z = {sim:.3}, experiment {z}, error {err:.3}"
        );
        checked += 1;
    }
    assert_eq!(checked, 6);
}

#[test]
fn buchner_p1_impact_time_and_plateau() {
    let (case, mut s) = shipped_solver::<2>("dambreak_colagrossi_2d.toml", 20.0);
    let (hh, g, rho0): (f64, f64, f64) = (0.6, 9.81, 1000.0);
    let t_scale = (g / hh).sqrt();
    let probe = case.file.probe[0].position.clone();
    let tank = setup::geometry::<2>(&case).tank_size();
    let x = [probe[0].min(tank[0]), probe[1]];
    let mut p1 = Vec::new();
    advance(&mut s, 5.4 / t_scale, 0.001, |s| {
        p1.push((
            s.time * t_scale,
            probes::pressure_at(&s.particles, s.kernel(), x) / (rho0 * g * hh),
        ))
    });
    let mut exp = validation::parse_data(BUCHNER);
    exp.sort_by(|a, b| a.0.total_cmp(&b.0));
    let t_sim = validation::first_above(&p1, IMPACT_THRESHOLD).unwrap();
    let t_exp = validation::first_above(&exp, IMPACT_THRESHOLD).unwrap();
    assert!(
        (t_sim - t_exp).abs() / t_exp < 0.05,
        "impact at T = {t_sim}, experiment {t_exp}"
    );
    let m_sim = validation::mean_over(&p1, PLATEAU).unwrap();
    let m_exp = validation::mean_over(&exp, PLATEAU).unwrap();
    assert!(
        (m_sim - m_exp).abs() / m_exp < 0.15,
        "plateau mean {m_sim}, experiment {m_exp}"
    );
}
