//! Threshold sweeps: recall and FPR over many cases as one threshold varies.

use super::cases::{self, Arrangement};
use super::{Evaluated, Score};
use crate::criterion::{Params, SurfaceMethod, classify, marrone, paper};
use crate::error::Error;
use crate::kernel::Kernel;
use crate::moments;
use std::fmt::Write as _;
use std::path::Path;

/// Aggregate of one threshold value over a subset of cases.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow {
    /// Method (`paper`, `marrone`, `low_resolution`).
    pub method: String,
    /// Parameter swept.
    pub parameter: String,
    /// Its value.
    pub value: f64,
    /// Which cases.
    pub subset: String,
    /// Smallest recall over the cases.
    pub min_recall: f64,
    /// Mean recall over the cases.
    pub mean_recall: f64,
    /// Largest FPR over the cases.
    pub max_fpr: f64,
    /// Cases with recall ≥ 0.98 and FPR ≤ 1 %.
    pub met: usize,
    /// Cases.
    pub total: usize,
}

impl SweepRow {
    fn from_scores(method: &str, parameter: &str, value: f64, subset: &str, s: &[Score]) -> Self {
        let min_recall = s
            .iter()
            .map(|x| x.recall)
            .filter(|x| !x.is_nan())
            .fold(f64::INFINITY, f64::min);
        let max_fpr = s
            .iter()
            .map(|x| x.fpr)
            .filter(|x| !x.is_nan())
            .fold(0.0, f64::max);
        let valid: Vec<f64> = s.iter().map(|x| x.recall).filter(|x| !x.is_nan()).collect();
        let mean_recall = if valid.is_empty() {
            f64::NAN
        } else {
            valid.iter().sum::<f64>() / valid.len() as f64
        };
        let min_recall = if valid.is_empty() {
            f64::NAN
        } else {
            min_recall
        };
        Self {
            method: method.into(),
            parameter: parameter.into(),
            value,
            subset: subset.into(),
            min_recall,
            mean_recall,
            max_fpr,
            met: s.iter().filter(|x| x.meets_target()).count(),
            total: s.len(),
        }
    }
}

/// Lattice and jittered arrangements (the ones the targets apply to).
pub fn is_lattice_or_jitter(a: Arrangement) -> bool {
    a != Arrangement::PoissonDisk
}

/// The cases a sweep runs over, per subset (thin films score recall only: no interior).
fn subsets<const D: usize>(cases: &[Evaluated<D>]) -> Vec<(&'static str, Vec<&Evaluated<D>>)> {
    let keep = |_: &&Evaluated<D>| true;
    vec![
        (
            "lattice+jitter",
            cases
                .iter()
                .filter(keep)
                .filter(|e| is_lattice_or_jitter(e.arrangement))
                .collect(),
        ),
        (
            "poisson-disk",
            cases
                .iter()
                .filter(keep)
                .filter(|e| e.arrangement == Arrangement::PoissonDisk)
                .collect(),
        ),
    ]
}

/// Sweep the paper's `surface_drop` over 2D and 3D cases.
pub fn sweep_paper(c2: &[Evaluated<2>], c3: &[Evaluated<3>]) -> Vec<SweepRow> {
    let mut rows = Vec::new();
    let base = Params::default();
    let mut run = |drop: f64, imb: f64, parameter: &str, value: f64| {
        for (name, set2) in subsets(c2) {
            let set3 = subsets(c3)
                .into_iter()
                .find(|s| s.0 == name)
                .map(|s| s.1)
                .unwrap_or_default();
            let mut s: Vec<Score> = set2
                .iter()
                .map(|e| e.score(&paper::surface(&e.diag, e.h, drop, imb).0.flag))
                .collect();
            s.extend(
                set3.iter()
                    .map(|e| e.score(&paper::surface(&e.diag, e.h, drop, imb).0.flag)),
            );
            rows.push(SweepRow::from_scores("paper", parameter, value, name, &s));
        }
    };
    let _ = base;
    for e in [0.0, 0.1, 0.15, 0.2] {
        for t in [0.1, 0.15, 0.2, 0.25, 0.3] {
            run(t, e, &format!("surface_drop (surface_imbalance {e})"), t);
        }
    }
    rows
}

fn marrone_scores<const D: usize>(set: &[&Evaluated<D>], p: &Params) -> Result<Vec<Score>, Error> {
    set.iter()
        .map(|e| Ok(e.score(&marrone::surface(&e.case.positions, &e.diag, e.h, p)?.flag)))
        .collect()
}

/// Sweep Marrone's candidate threshold λ and the scan-region size h_M/h.
pub fn sweep_marrone(c2: &[Evaluated<2>], c3: &[Evaluated<3>]) -> Result<Vec<SweepRow>, Error> {
    let mut rows = Vec::new();
    let base = Params::default();
    let mut run = |p: Params, parameter: &str, value: f64| -> Result<(), Error> {
        for (name, set2) in subsets(c2) {
            let set3 = subsets(c3)
                .into_iter()
                .find(|s| s.0 == name)
                .map(|s| s.1)
                .unwrap_or_default();
            let mut s = marrone_scores(&set2, &p)?;
            s.extend(marrone_scores(&set3, &p)?);
            rows.push(SweepRow::from_scores("marrone", parameter, value, name, &s));
        }
        Ok(())
    };
    for lc in [0.6, 0.7, 0.75, 0.8, 0.85, 0.9] {
        run(
            Params {
                marrone_lambda_candidate: lc,
                ..base
            },
            "lambda_candidate",
            lc,
        )?;
    }
    for li in [0.1, 0.2, 0.3, 0.4] {
        run(
            Params {
                marrone_lambda_isolated: li,
                ..base
            },
            "lambda_isolated",
            li,
        )?;
    }
    for sr in [0.35, 0.5, 0.65] {
        run(
            Params {
                marrone_scan_ratio: sr,
                ..base
            },
            "scan_ratio",
            sr,
        )?;
    }
    Ok(rows)
}

fn resolution_scores<const D: usize>(
    size: f64,
    cfg: &super::Config,
    drop: f64,
) -> Result<Vec<(String, Score)>, Error> {
    let mut out = Vec::new();
    for jitter in [0.0, 0.1] {
        for &ratio in &cfg.ratios {
            let t = cases::two_resolution::<D>(size, jitter, cfg.seed)?;
            let h = ratio * t.case.dx;
            let kernel = Kernel::<D>::new(cfg.kernel, h)?;
            let diag = moments::compute(&t.case.positions, &t.case.volumes, &kernel, false)?;
            for method in [SurfaceMethod::Paper, SurfaceMethod::Marrone] {
                let p = Params {
                    resolution_drop: drop,
                    surface_method: method,
                    ..Params::default()
                };
                let c = classify(&t.case.positions, &diag, h, &p)?;
                let score = Score::of(&c.low_resolution, |a| {
                    (t.case.depth[a] > h && t.interface_distance[a] > h).then_some(t.coarse[a])
                });
                let name = format!(
                    "{D}D jitter {jitter} h/dx {ratio}, surface: {}",
                    method.name()
                );
                out.push((name, score));
            }
        }
    }
    Ok(out)
}

/// Sweep `resolution_drop` on two-resolution blocks (2D side 48, 3D side 28), and list every
/// case at the default.
pub fn sweep_resolution(cfg: &super::Config) -> Result<Vec<SweepRow>, Error> {
    let mut rows = Vec::new();
    let default = Params::default().resolution_drop;
    for drop in [0.2, 0.3, 0.4, 0.5, 0.6, 0.7] {
        let mut s = resolution_scores::<2>(48.0, cfg, drop)?;
        s.extend(resolution_scores::<3>(28.0, cfg, drop)?);
        let scores: Vec<Score> = s.iter().map(|x| x.1).collect();
        rows.push(SweepRow::from_scores(
            "low_resolution",
            "resolution_drop",
            drop,
            "all two-resolution",
            &scores,
        ));
        if drop == default {
            for (name, sc) in &s {
                rows.push(SweepRow::from_scores(
                    "low_resolution",
                    "resolution_drop",
                    drop,
                    name,
                    &[*sc],
                ));
            }
        }
    }
    Ok(rows)
}

/// Sweep rows as CSV.
pub fn write_csv(path: &Path, rows: &[SweepRow]) -> Result<(), Error> {
    crate::io::atomic_write(path, |w| {
        use std::io::Write;
        writeln!(
            w,
            "method,parameter,value,subset,min_recall,mean_recall,max_fpr,met,total"
        )?;
        for r in rows {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{}",
                r.method,
                r.parameter,
                r.value,
                r.subset,
                r.min_recall,
                r.mean_recall,
                r.max_fpr,
                r.met,
                r.total
            )?;
        }
        Ok(())
    })
}

/// Sweep rows as a Markdown table under a heading line.
pub fn markdown(rows: &[SweepRow], heading: &str) -> String {
    let mut s = format!(
        "\n**{heading}**\n\n| method | parameter | value | cases | min recall | mean recall | max FPR | target met |\n|---|---|---|---|---|---|---|---|\n"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.3} | {:.3} | {:.4} | {}/{} |",
            r.method,
            r.parameter,
            r.value,
            r.subset,
            r.min_recall,
            r.mean_recall,
            r.max_fpr,
            r.met,
            r.total
        );
    }
    s
}

/// Sweep the non-uniformity thresholds on a 2D and a 3D Cartesian block whose central ball
/// (radius size/4) is jittered by 0.25 dx: recall on patch particles deeper than h inside the
/// patch, FPR on lattice particles farther than h from the patch and the boundary.
pub fn sweep_nonuniform(
    cfg: &super::Config,
    lattices2: &[Evaluated<2>],
    lattices3: &[Evaluated<3>],
) -> Result<Vec<SweepRow>, Error> {
    let mut cases2 = Vec::new();
    let mut cases3 = Vec::new();
    for &ratio in &cfg.ratios {
        cases2.push(patch_case::<2>(cfg.size_2d, ratio, cfg)?);
        cases3.push(patch_case::<3>(cfg.size_3d, ratio, cfg)?);
    }
    let mut rows = Vec::new();
    for k in [2.0, 3.0, 4.0] {
        for floor in [0.01, 0.02, 0.03, 0.05, 0.1] {
            let p = Params {
                nonuniform_sigmas: k,
                nonuniform_floor: floor,
                ..Params::default()
            };
            let mut s = Vec::new();
            for c in &cases2 {
                s.push(c.score(&p)?);
            }
            for c in &cases3 {
                s.push(c.score(&p)?);
            }
            let parameter = format!("nonuniform_floor (sigmas {k})");
            rows.push(SweepRow::from_scores(
                "nonuniform",
                &parameter,
                floor,
                "jittered patch, 2D+3D",
                &s,
            ));
            let l = lattice_nonuniform(lattices2, lattices3, &p)?;
            rows.push(SweepRow::from_scores(
                "nonuniform",
                &parameter,
                floor,
                "perfect lattices (FPR on depth ≥ dx)",
                &l,
            ));
        }
    }
    Ok(rows)
}

/// FPR of `nonuniform` on the Cartesian and hexagonal/fcc sets (every particle with depth ≥ dx
/// is a negative: a perfect lattice has nothing to refine).
fn lattice_nonuniform(
    c2: &[Evaluated<2>],
    c3: &[Evaluated<3>],
    p: &Params,
) -> Result<Vec<Score>, Error> {
    fn one<const D: usize>(e: &Evaluated<D>, p: &Params) -> Result<Score, Error> {
        let c = classify(&e.case.positions, &e.diag, e.h, p)?;
        Ok(Score::of(&c.nonuniform, |a| {
            (e.case.depth[a] >= e.case.dx).then_some(false)
        }))
    }
    let lattice = |a: Arrangement| matches!(a, Arrangement::Cartesian | Arrangement::Hexagonal);
    let mut out = Vec::new();
    for e in c2.iter().filter(|e| lattice(e.arrangement)) {
        out.push(one(e, p)?);
    }
    for e in c3.iter().filter(|e| lattice(e.arrangement)) {
        out.push(one(e, p)?);
    }
    Ok(out)
}

struct Patch<const D: usize> {
    positions: Vec<[f64; D]>,
    diag: moments::Diagnostics,
    h: f64,
    truth: Vec<Option<bool>>,
}

impl<const D: usize> Patch<D> {
    fn score(&self, p: &Params) -> Result<Score, Error> {
        let c = classify(&self.positions, &self.diag, self.h, p)?;
        Ok(Score::of(&c.nonuniform, |a| self.truth[a]))
    }
}

fn patch_case<const D: usize>(
    size: f64,
    ratio: f64,
    cfg: &super::Config,
) -> Result<Patch<D>, Error> {
    let mut positions = crate::generators::cartesian(1.0, [size; D])?;
    let centre = 0.5 * size;
    let radius = 0.25 * size;
    let dist = |p: &[f64; D]| (0..D).map(|k| (p[k] - centre).powi(2)).sum::<f64>().sqrt();
    let inside: Vec<usize> = (0..positions.len())
        .filter(|&a| dist(&positions[a]) < radius)
        .collect();
    let mut moved: Vec<[f64; D]> = inside.iter().map(|&a| positions[a]).collect();
    crate::generators::jitter(&mut moved, 0.25, cfg.seed);
    for (&a, p) in inside.iter().zip(moved) {
        positions[a] = p;
    }
    let h = ratio;
    let kernel = Kernel::<D>::new(cfg.kernel, h)?;
    let volumes = vec![1.0; positions.len()];
    let diag = moments::compute(&positions, &volumes, &kernel, false)?;
    let truth = positions
        .iter()
        .map(|p| {
            let depth = (0..D)
                .map(|k| p[k].min(size - p[k]))
                .fold(f64::INFINITY, f64::min);
            let r = dist(p);
            if depth <= h {
                None
            } else if r < radius - h {
                Some(true)
            } else if r > radius + h {
                Some(false)
            } else {
                None
            }
        })
        .collect();
    Ok(Patch {
        positions,
        diag,
        h,
        truth,
    })
}
