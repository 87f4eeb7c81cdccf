//! The shipped criterion-driven cases (`cases/*_adaptive.toml`) and the controls of
//! `study adaptivity`: short runs conserve mass and momentum at every adaptation, resume bitwise,
//! and the controls refine what they promise.

mod common;

use sphmoments::case::{Case, Trigger};
use sphmoments::solver::adaptivity::{self, State, controls};
use sphmoments::solver::{Solver, setup};
use std::path::{Path, PathBuf};
use std::process::Command;

fn case_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(name)
}

fn load(name: &str, resolution: f64) -> Case {
    common::shipped_case(name, resolution)
}

/// Σ m and Σ m v of the fluid.
fn totals(s: &Solver<2>) -> (f64, [f64; 2], f64) {
    let p = &s.particles;
    let (mut m, mut mv, mut scale) = (0.0, [0.0; 2], 0.0);
    for a in 0..p.len() {
        if p.is_wall[a] {
            continue;
        }
        m += p.mass[a];
        for k in 0..2 {
            mv[k] += p.mass[a] * p.velocity[a][k];
            scale += (p.mass[a] * p.velocity[a][k]).abs();
        }
    }
    (m, mv, scale)
}

/// Run `case` to `t_end` with its adaptivity, checking conservation across every adaptation;
/// returns (splits, merges).
fn run_checked(case: &Case, t_end: f64) -> (u64, u64) {
    let mut s = setup::solver::<2>(case).unwrap();
    let params = setup::adaptivity_params::<2>(case).expect("an adaptive case");
    let mut state = State::new(s.particles.id.iter().copied().max().unwrap());
    while s.time < t_end {
        let dt = s.stable_dt().min(t_end - s.time);
        s.step(dt).unwrap();
        if s.steps.is_multiple_of(params.every) {
            let (m0, p0, scale) = totals(&s);
            let outcome = adaptivity::adapt(&mut s, &params, &mut state).unwrap();
            let (m1, p1, _) = totals(&s);
            if outcome.splits + outcome.merges > 0 {
                assert!(
                    (m1 - m0).abs() <= 1e-13 * m0,
                    "mass {m0} -> {m1} at step {}",
                    s.steps
                );
                for k in 0..2 {
                    assert!(
                        (p1[k] - p0[k]).abs() <= 1e-12 * scale.max(1e-30),
                        "momentum[{k}] {} -> {} at step {}",
                        p0[k],
                        p1[k],
                        s.steps
                    );
                }
            }
        }
    }
    (state.splits, state.merges)
}

#[test]
fn criterion_driven_colagrossi_conserves_mass_and_momentum_at_every_adaptation() {
    let case = load("dambreak_colagrossi_2d_adaptive.toml", 12.0);
    assert_eq!(
        case.file.adaptivity.as_ref().unwrap().trigger,
        Trigger::Criterion
    );
    let (splits, merges) = run_checked(&case, 0.6);
    eprintln!("colagrossi H/dx = 12 to 0.6 s: {splits} splits, {merges} merges");
    assert!(splits > 0, "the criterion refines during the collapse");
}

#[test]
fn criterion_driven_koshizuka_conserves_mass_and_momentum_at_every_adaptation() {
    let case = load("dambreak_koshizuka_2d_adaptive.toml", 16.0);
    let (splits, merges) = run_checked(&case, 0.12);
    eprintln!("koshizuka H/dx = 16 to 0.12 s: {splits} splits, {merges} merges");
    assert!(splits > 0);
}

#[test]
fn criterion_driven_run_resumes_bitwise() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let case = case_path("dambreak_colagrossi_2d_adaptive.toml");
    let run = |end: &str, out: &Path, resume: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_sphmoments"));
        c.args(["run", "--no-figures", "--end-time", end]);
        if resume {
            c.arg("--resume").arg(out);
        } else {
            c.arg(&case)
                .args(["--resolution", "10", "--output-interval", "0.1", "--out"])
                .arg(out);
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run("0.8", &a, false);
    run("0.4", &b, false);
    run("0.8", &b, true);
    for f in ["checkpoint.bin", "snapshot_0008.vtu", "probes.csv"] {
        assert!(
            std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(),
            "{f} differs between the resumed and the uninterrupted criterion-driven run"
        );
    }
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("summary.json")).unwrap()).unwrap();
    assert!(s["splits"].as_u64().unwrap() > 0, "{s}");
}

#[test]
fn band_control_refines_the_mass_nearest_to_the_surface() {
    let case = load("dambreak_colagrossi_2d.toml", 10.0);
    let s = setup::solver::<2>(&case).unwrap();
    let p = &s.particles;
    // surface: the column's top row
    let top = p
        .position
        .iter()
        .zip(&p.is_wall)
        .filter(|(_, w)| !**w)
        .map(|(x, _)| x[1])
        .fold(f64::NEG_INFINITY, f64::max);
    let surface: Vec<u32> = (0..p.len())
        .map(|a| u32::from(!p.is_wall[a] && p.position[a][1] == top))
        .collect();
    let chosen = controls::surface_band(p, &surface, 0.3, 0.18);
    let fluid: Vec<usize> = (0..p.len()).filter(|&a| !p.is_wall[a]).collect();
    let total: f64 = fluid.iter().map(|&a| p.mass[a]).sum();
    let m_chosen: f64 = fluid
        .iter()
        .filter(|&&a| chosen[a])
        .map(|&a| p.mass[a])
        .sum();
    assert!(m_chosen >= 0.3 * total && m_chosen < 0.3 * total + 2.0 * p.mass[fluid[0]]);
    // every chosen particle is at least as close to the top as every other one
    let lowest_chosen = fluid
        .iter()
        .filter(|&&a| chosen[a])
        .map(|&a| p.position[a][1])
        .fold(f64::INFINITY, f64::min);
    let highest_other = fluid
        .iter()
        .filter(|&&a| !chosen[a])
        .map(|&a| p.position[a][1])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(lowest_chosen >= highest_other);
    assert!(p.is_wall.iter().zip(&chosen).all(|(w, c)| !(*w && *c)));
}

#[test]
fn random_control_draws_its_fraction_and_keeps_descendants_drawn() {
    let case = load("dambreak_colagrossi_2d.toml", 40.0);
    let s = setup::solver::<2>(&case).unwrap();
    let state = State::new(s.particles.id.iter().copied().max().unwrap());
    let chosen = controls::random(&s.particles, &state, 0.2);
    let fluid = s.particles.n_fluid();
    let frac = chosen.iter().filter(|&&c| c).count() as f64 / fluid as f64;
    assert!((frac - 0.2).abs() < 0.02, "{frac} of {fluid}");
    // a daughter inherits its set-up ancestor's draw
    let mut p = s.particles.clone();
    let a = (0..p.len()).find(|&a| chosen[a]).unwrap();
    let parent = p.id[a];
    p.id[a] = 10_000_000;
    p.refinement[a].family = parent;
    let again = controls::random(&p, &state, 0.2);
    assert!(again[a]);
}
