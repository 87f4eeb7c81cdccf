//! Evaluation of the criterion on generated sets with known geometry ([`cases`]).
//!
//! This is analysis, not part of the classifier: it generates sets, writes tables and figures and
//! returns a report section, while [`crate::criterion`] only classifies the diagnostics it is
//! given (and imports no file I/O).
//!
//! Ground truth: a particle is **surface** when its distance to the free boundary is below one
//! spacing dx (the outermost layer), **interior** when it exceeds h; particles in between form
//! a band that is counted but not scored. Recall = flagged surface / surface particles,
//! false-positive rate (FPR) = flagged interior / interior particles.
//!
//! [`run`] evaluates every dimension × arrangement × shape × h/dx ∈ {2, 3, 4} with the paper's
//! method and Marrone's, sweeps the thresholds, scores `low_resolution` on two-resolution sets,
//! writes the tables (CSV) and a Fig.-6-style figure, and returns a report section.

pub mod cases;
mod figure;
mod sweep;

use crate::criterion::{Params, SurfaceMethod, classify};
use crate::error::Error;
use crate::kernel::{Kernel, KernelKind};
use crate::moments::{self, Diagnostics};
use crate::report::Section;
use cases::{Arrangement, Case, Shape};
use std::fmt::Write as _;
use std::path::Path;

pub use sweep::{SweepRow, sweep_marrone, sweep_nonuniform, sweep_paper, sweep_resolution};

/// Sizes and ratios of an evaluation.
#[derive(Clone, Debug)]
pub struct Config {
    /// Block side / ball diameter in 2D (dx units).
    pub size_2d: f64,
    /// Block side / ball diameter in 3D (dx units).
    pub size_3d: f64,
    /// h/dx values.
    pub ratios: Vec<f64>,
    /// Seed of the random arrangements.
    pub seed: u64,
    /// Kernel.
    pub kernel: KernelKind,
}

impl Default for Config {
    /// The report's evaluation: 40 dx in 2D, 24 dx in 3D, h/dx ∈ {2, 3, 4}, Wendland C2.
    fn default() -> Self {
        Self {
            size_2d: 40.0,
            size_3d: 24.0,
            ratios: vec![2.0, 3.0, 4.0],
            seed: 1,
            kernel: KernelKind::WendlandC2,
        }
    }
}

/// Recall and false-positive rate of one flag against the ground truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    /// Particles that should be flagged.
    pub n_positive: usize,
    /// Particles that should not be flagged.
    pub n_negative: usize,
    /// Flagged positives / positives (NaN when none).
    pub recall: f64,
    /// Flagged negatives / negatives (NaN when none).
    pub fpr: f64,
}

impl Score {
    /// Score `flag` where `truth` is Some(true) (positive), Some(false) (negative) or None (not
    /// scored).
    pub fn of(flag: &[bool], truth: impl Fn(usize) -> Option<bool>) -> Self {
        let (mut tp, mut p, mut fp, mut n) = (0usize, 0usize, 0usize, 0usize);
        for (a, &f) in flag.iter().enumerate() {
            match truth(a) {
                Some(true) => {
                    p += 1;
                    tp += f as usize;
                }
                Some(false) => {
                    n += 1;
                    fp += f as usize;
                }
                None => {}
            }
        }
        let ratio = |k: usize, m: usize| {
            if m == 0 {
                f64::NAN
            } else {
                k as f64 / m as f64
            }
        };
        Self {
            n_positive: p,
            n_negative: n,
            recall: ratio(tp, p),
            fpr: ratio(fp, n),
        }
    }

    /// True when recall ≥ 0.98 and FPR ≤ 1 % (a missing class counts as met).
    pub fn meets_target(&self) -> bool {
        (self.recall.is_nan() || self.recall >= 0.98) && (self.fpr.is_nan() || self.fpr <= 0.01)
    }
}

/// Surface ground truth of a particle: Some(true) depth < dx, Some(false) depth > h, None in
/// the band between.
pub fn surface_truth(depth: f64, dx: f64, h: f64) -> Option<bool> {
    if depth < dx {
        Some(true)
    } else if depth > h {
        Some(false)
    } else {
        None
    }
}

/// Particles closer than dx to the boundary that are nevertheless *behind* another particle:
/// some b with |r_b − r_a| < 1.5 dx lies at least 0.7 dx further out along the outward normal.
/// On a lattice cut by a curved boundary (the staircase of a disk) these particles are not in
/// the outermost particle layer; with jitter ≤ 0.25 dx no outermost-layer particle has such a
/// neighbour (the depth of that layer varies by at most 0.5 dx).
pub fn shadowed<const D: usize>(case: &Case<D>) -> Result<Vec<bool>, Error> {
    let nl = crate::neighbors::search(&case.positions, 1.5 * case.dx)?;
    Ok((0..case.positions.len())
        .map(|a| {
            case.depth[a] < case.dx
                && nl.neighbors(a).iter().any(|&b| {
                    let (pa, pb, n) = (
                        &case.positions[a],
                        &case.positions[b as usize],
                        &case.outward[a],
                    );
                    (0..D).map(|k| (pb[k] - pa[k]) * n[k]).sum::<f64>() >= 0.7 * case.dx
                })
        })
        .collect())
}

/// A generated case with its diagnostics.
pub struct Evaluated<const D: usize> {
    /// Arrangement.
    pub arrangement: Arrangement,
    /// Shape.
    pub shape: Shape,
    /// h/dx.
    pub ratio: f64,
    /// Support radius h (dx units).
    pub h: f64,
    /// The set.
    pub case: Case<D>,
    /// Its diagnostics.
    pub diag: Diagnostics,
    /// [`shadowed`] particles (not scored as surface).
    pub shadowed: Vec<bool>,
}

impl<const D: usize> Evaluated<D> {
    /// Generate and compute the diagnostics.
    pub fn new(
        arrangement: Arrangement,
        shape: Shape,
        ratio: f64,
        cfg: &Config,
    ) -> Result<Self, Error> {
        let size = if D == 2 { cfg.size_2d } else { cfg.size_3d };
        let case = cases::generate::<D>(arrangement, shape, size, cfg.seed)?;
        let h = ratio * case.dx;
        let kernel = Kernel::<D>::new(cfg.kernel, h)?;
        let diag = moments::compute(&case.positions, &case.volumes, &kernel, false)?;
        let shadowed = shadowed(&case)?;
        Ok(Self {
            shadowed,
            arrangement,
            shape,
            ratio,
            h,
            case,
            diag,
        })
    }

    /// Score a surface flag vector against the outermost layer (shadowed particles not scored).
    pub fn score(&self, flag: &[bool]) -> Score {
        Score::of(flag, |a| {
            surface_truth(self.case.depth[a], self.case.dx, self.h).filter(|_| !self.shadowed[a])
        })
    }

    /// Score against the plain distance criterion (depth < dx, shadowed included).
    pub fn score_by_distance(&self, flag: &[bool]) -> Score {
        Score::of(flag, |a| {
            surface_truth(self.case.depth[a], self.case.dx, self.h)
        })
    }

    /// Surface scores of the paper's method, Marrone's and both (intersection), with `params`,
    /// and the recalls of the first two by the plain distance criterion.
    pub fn surface_scores(&self, params: &Params) -> Result<([Score; 3], [f64; 2]), Error> {
        let p = Params {
            surface_method: SurfaceMethod::Both,
            ..*params
        };
        let c = classify(&self.case.positions, &self.diag, self.h, &p)?;
        let paper = c.paper.as_ref().map(|r| self.score(&r.flag));
        let marrone = c.marrone.as_ref().map(|r| self.score(&r.flag));
        match (paper, marrone) {
            (Some(a), Some(b)) => {
                let raw = [
                    self.score_by_distance(&c.paper.as_ref().map_or(vec![], |r| r.flag.clone()))
                        .recall,
                    self.score_by_distance(&c.marrone.as_ref().map_or(vec![], |r| r.flag.clone()))
                        .recall,
                ];
                Ok(([a, b, self.score(&c.free_surface)], raw))
            }
            _ => Err(Error::InvalidInput("both methods must run".into())),
        }
    }
}

/// One row of the surface table.
#[derive(Clone, Debug)]
pub struct SurfaceRow {
    /// Dimension.
    pub dim: usize,
    /// Arrangement name.
    pub arrangement: &'static str,
    /// Shape name.
    pub shape: &'static str,
    /// h/dx.
    pub ratio: f64,
    /// Particles.
    pub n: usize,
    /// Band particles (not scored).
    pub n_band: usize,
    /// Shadowed particles closer than dx to the boundary (not scored, see [`shadowed`]).
    pub n_shadowed: usize,
    /// Recall of the paper's method and Marrone's by the plain distance criterion (shadowed
    /// particles counted as surface).
    pub distance_recall: [f64; 2],
    /// Paper's method, Marrone's, both (intersection).
    pub scores: [Score; 3],
}

/// Every arrangement × shape × ratio case of dimension D, with diagnostics.
/// A progress bar on stderr (hidden when stderr is not a terminal).
pub fn all_cases<const D: usize>(cfg: &Config) -> Result<Vec<Evaluated<D>>, Error> {
    let total = Arrangement::ALL.len() * Shape::ALL.len() * cfg.ratios.len();
    let bar = indicatif::ProgressBar::new(total as u64)
        .with_message(format!("criterion evaluation, {D}D sets"));
    let mut out = Vec::new();
    for arrangement in Arrangement::ALL {
        for shape in Shape::ALL {
            for &ratio in &cfg.ratios {
                out.push(Evaluated::<D>::new(arrangement, shape, ratio, cfg)?);
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();
    Ok(out)
}

/// The surface table rows of `cases` with `params`.
pub fn surface_table<const D: usize>(
    cases: &[Evaluated<D>],
    params: &Params,
) -> Result<Vec<SurfaceRow>, Error> {
    cases
        .iter()
        .map(|e| {
            let (scores, distance_recall) = e.surface_scores(params)?;
            let n = e.case.positions.len();
            let n_shadowed = e.shadowed.iter().filter(|&&s| s).count();
            Ok(SurfaceRow {
                dim: D,
                arrangement: e.arrangement.name(D),
                shape: e.shape.name(D),
                ratio: e.ratio,
                n,
                n_band: n - scores[0].n_positive - scores[0].n_negative - n_shadowed,
                n_shadowed,
                distance_recall,
                scores,
            })
        })
        .collect()
}

/// Run the whole evaluation into `out_dir` (tables `criterion_surface.csv`,
/// `criterion_sweep.csv`, `criterion_resolution.csv`, figure `criterion_flags.png/svg`) and
/// return the report section.
pub fn run(out_dir: &Path) -> Result<Section, Error> {
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let cfg = Config::default();
    let params = Params::default();
    let c2 = all_cases::<2>(&cfg)?;
    let c3 = all_cases::<3>(&cfg)?;
    let mut rows = surface_table(&c2, &params)?;
    rows.extend(surface_table(&c3, &params)?);
    let mut sweeps = sweep_paper(&c2, &c3);
    sweeps.extend(sweep_marrone(&c2, &c3)?);
    let mut resolution = sweep_resolution(&cfg)?;
    resolution.extend(sweep_nonuniform(&cfg, &c2, &c3)?);
    write_surface_csv(&out_dir.join("criterion_surface.csv"), &rows)?;
    sweep::write_csv(&out_dir.join("criterion_sweep.csv"), &sweeps)?;
    sweep::write_csv(&out_dir.join("criterion_resolution.csv"), &resolution)?;
    let fig = figure::flags(out_dir, &cfg, &params)?;
    let mut section = Section::new("Adaptivity criterion: free surface, resolution, uniformity");
    section.markdown = markdown(&rows, &sweeps, &resolution, &params);
    section.figures.push((
        fig,
        "Particles coloured by flag (Wendland C2, h/dx = 3): surface by the paper's method and \
         by Marrone's (top, middle); all flags on a two-resolution block (bottom), where the \
         paper's detector takes the coarse half (h = 1.5 of its spacing) for surface and \
         Marrone's scan test does not"
            .into(),
    ));
    Ok(section)
}

fn fmt(x: f64) -> String {
    if x.is_nan() {
        "–".into()
    } else {
        format!("{x:.3}")
    }
}

fn write_surface_csv(path: &Path, rows: &[SurfaceRow]) -> Result<(), Error> {
    crate::io::atomic_write(path, |w| {
        use std::io::Write;
        writeln!(
            w,
            "dim,arrangement,shape,h_over_dx,n,n_surface,n_interior,n_band,n_shadowed,\
             recall_paper,fpr_paper,recall_marrone,fpr_marrone,recall_both,fpr_both,\
             distance_recall_paper,distance_recall_marrone"
        )?;
        for r in rows {
            let [p, m, b] = r.scores;
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                r.dim,
                r.arrangement,
                r.shape,
                r.ratio,
                r.n,
                p.n_positive,
                p.n_negative,
                r.n_band,
                r.n_shadowed,
                p.recall,
                p.fpr,
                m.recall,
                m.fpr,
                b.recall,
                b.fpr,
                r.distance_recall[0],
                r.distance_recall[1]
            )?;
        }
        Ok(())
    })
}

/// The report text: the surface table, the target check and the sweeps.
pub fn markdown(
    rows: &[SurfaceRow],
    sweeps: &[SweepRow],
    resolution: &[SweepRow],
    params: &Params,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Ground truth: surface = distance to the free boundary < dx, interior = distance > h \
         (the band between is not scored). Kernel Wendland C2. Defaults: paper surface_drop = {}, \
         Marrone λ = {}/{}, h_M = {}·h, resolution_drop = {}.\n",
        params.surface_drop,
        params.marrone_lambda_isolated,
        params.marrone_lambda_candidate,
        params.marrone_scan_ratio,
        params.resolution_drop
    );
    let _ = writeln!(
        s,
        "| d | arrangement | shape | h/dx | N | surface | shadowed | interior | recall paper | FPR paper | recall Marrone | FPR Marrone | target met by | recall by distance (paper / Marrone) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in rows {
        let [p, m, _] = r.scores;
        let met = match (p.meets_target(), m.meets_target()) {
            (true, true) => "both",
            (true, false) => "paper",
            (false, true) => "Marrone",
            (false, false) => "**none**",
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} / {} |",
            r.dim,
            r.arrangement,
            r.shape,
            r.ratio,
            r.n,
            p.n_positive,
            r.n_shadowed,
            p.n_negative,
            fmt(p.recall),
            fmt(p.fpr),
            fmt(m.recall),
            fmt(m.fpr),
            met,
            fmt(r.distance_recall[0]),
            fmt(r.distance_recall[1])
        );
    }
    s.push_str(&sweep::markdown(sweeps, "Threshold sweeps (all shapes, h/dx ∈ {2, 3, 4}, 2D and 3D; lattice+jitter = 96 cases, poisson-disk = 24; thin films score recall only)"));
    s.push_str(&sweep::markdown(resolution, "low_resolution on two-resolution blocks (coarse half spacing 2 dx; recall on the coarse half, FPR on the fine half, both farther than h from the free boundary and from the interface) and nonuniform on a Cartesian block with a jittered (0.25 dx) central ball (recall deeper than h inside the ball, FPR farther than h outside it)"));
    s
}
