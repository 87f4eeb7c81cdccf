//! Resolution levels: each level a uniform SPH problem, coupled through overlapping buffers.
//! A tank at rest stays hydrostatic on every level; the mass books close; a run without
//! zones is the uniform run.

use sphmoments::case::Case;
use sphmoments::solver::levels::{Levels, build};
use std::path::Path;

fn case(name: &str, resolution: Option<f64>, extra: &str) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap() + extra;
    Case::parse(&text, &path)
        .unwrap()
        .with_overrides(resolution, None, None)
        .unwrap()
}

/// Per level: the RMS and largest relative pressure error of the active fluid at depth ≥ h_ℓ.
fn pressure_errors<const D: usize>(lv: &Levels<D>, h_col: f64) -> Vec<(f64, f64, usize)> {
    let (rho0, g) = (1000.0, 9.81);
    (0..lv.levels.len())
        .map(|l| {
            let s = &lv.levels[l].solver;
            let p = &s.particles;
            let h = s.params.support_radius;
            let (mut sum, mut worst, mut n) = (0.0, 0.0f64, 0usize);
            for a in 0..p.len() {
                let depth = h_col - p.position[a][D - 1];
                if lv.is_active(l, a) && depth >= h {
                    let e = (p.pressure[a] - rho0 * g * depth) / (rho0 * g * depth);
                    sum += e * e;
                    worst = worst.max(e.abs());
                    n += 1;
                }
            }
            ((sum / n.max(1) as f64).sqrt(), worst, n)
        })
        .collect()
}

fn positions_by_id<const D: usize>(lv: &Levels<D>, l: usize) -> Vec<(u32, [f64; D])> {
    let p = &lv.levels[l].solver.particles;
    let mut v: Vec<(u32, [f64; D])> = (0..p.len())
        .filter(|&a| !p.is_wall[a])
        .map(|a| (p.id[a], p.position[a]))
        .collect();
    v.sort_unstable_by_key(|e| e.0);
    v
}

/// Largest displacement (in the level's spacing) of the active particles of each level
/// between `before` and now.
fn drifts<const D: usize>(lv: &Levels<D>, before: &[Vec<(u32, [f64; D])>]) -> Vec<f64> {
    (0..lv.levels.len())
        .map(|l| {
            let s = &lv.levels[l];
            let p = &s.solver.particles;
            let mut worst = 0.0f64;
            for a in 0..p.len() {
                if !lv.is_active(l, a) {
                    continue;
                }
                if let Ok(k) = before[l].binary_search_by_key(&p.id[a], |e| e.0) {
                    let x0 = before[l][k].1;
                    let d: f64 = (0..D)
                        .map(|k| (p.position[a][k] - x0[k]).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    worst = worst.max(d / s.spacing);
                }
            }
            worst
        })
        .collect()
}

fn v_max<const D: usize>(lv: &Levels<D>) -> f64 {
    let mut v = 0.0f64;
    for l in 0..lv.levels.len() {
        let p = &lv.levels[l].solver.particles;
        for a in 0..p.len() {
            if lv.is_active(l, a) {
                v = v.max(p.velocity[a].iter().map(|x| x * x).sum::<f64>().sqrt());
            }
        }
    }
    v
}

fn advance<const D: usize>(lv: &mut Levels<D>, t_end: f64) -> usize {
    let mut lost = 0;
    while lv.time() < t_end - 1e-12 {
        let dt = lv.stable_dt().min(t_end - lv.time());
        lost += lv.step(dt).unwrap().len();
    }
    lost
}

#[test]
#[ignore = "exploration"]
fn tank_levels_explore() {
    let c = case("hydrostatic_tank_2d_levels.toml", None, "");
    let mut lv = build::levels::<2>(&c).unwrap();
    for l in 0..lv.levels.len() {
        let p = &lv.levels[l].solver.particles;
        println!(
            "level {l}: {} fluid, {} walls, {} active",
            p.n_fluid(),
            p.len() - p.n_fluid(),
            lv.n_active(l)
        );
    }
    let h_col = 0.5;
    println!("t=0 errors {:?}", pressure_errors(&lv, h_col));
    let t_end: f64 = std::env::var("T_END")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2.0);
    let mut before = Vec::new();
    let mut t = 0.0;
    while t < t_end - 1e-9 {
        t += 0.25;
        let lost = advance(&mut lv, t);
        if (t - 1.0).abs() < 1e-9 {
            before = (0..lv.levels.len())
                .map(|l| positions_by_id(&lv, l))
                .collect();
        }
        let res = lv.books.residual(lv.active_mass());
        println!(
            "t={t:.2} steps {} errors {:?} v_max/sqrt(gH) {:.2e} lost {lost} books residual {res:.2e} drift {:?} {:?} {:?}",
            lv.steps(),
            pressure_errors(&lv, h_col),
            v_max(&lv) / (9.81f64 * h_col).sqrt(),
            if before.is_empty() {
                vec![]
            } else {
                drifts(&lv, &before)
            },
            lv.books,
            lv.coupling,
        );
    }
}
