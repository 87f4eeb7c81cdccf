//! The adaptivity criterion: which particles lie at a free surface, which are under-resolved,
//! which have badly arranged neighbours, and so which to refine (paper Sec. III-C, III-D).
//!
//! Input: the per-particle [`Diagnostics`] of a particle set, its
//! positions and the kernel support radius h (Marrone's scan region needs the positions). No
//! solver type appears here, so any SPH code can call [`classify`].
//!
//! Two free-surface detectors:
//! * **paper** ([`paper`]): the diagonal entries `M[1+i][1+i]` of the first-order block (the ones
//!   "that take the distance into account", Sec. III-D) compared with their robust average over
//!   the set; a truncated support removes the outer neighbours and lowers them;
//! * **marrone** ([`marrone`]): Marrone et al. (2010), λ_min of the same block with the
//!   thresholds 0.2 / 0.75 and the scan-region ("umbrella") test along the normal
//!   n = −B·Σ_b V_b ∇W_ab / |…|.
//!
//! Then, with surface particles excluded (Sec. III-D): `low_resolution` from n_h and `M[0][0]`,
//! `nonuniform` from ‖Σ r_ab‖, each against its robust average over the non-surface particles
//! ([`RobustStat`]: median and 1.4826·MAD), and `refine = (low_resolution ∨ nonuniform) ∧ ¬surface`.
//!
//! The other direction, the paper's areas "to be refined or coarsened": `coarsen` marks a particle
//! that is not surface, not low resolution, not non-uniform **and** whose two diagnostics lie well
//! inside the bulk band. Measured from the bulk median, each must stay below the fraction
//! m = [`Params::coarsen_margin`] (default 0.5) of the distance at which its flag sets in:
//! * resolution: 1 − q_a < m·`resolution_drop` (q_a as above; q_a > 1, more neighbours than the
//!   bulk, passes: an over-resolved particle is what coarsening is for);
//! * uniformity: x_a − x_ref < m·(x_cut − x_ref), with x_ref the bulk median of the excess
//!   imbalance x and x_cut = max(`nonuniform_floor`, x_ref + `nonuniform_sigmas`·spread) the
//!   value above which `nonuniform` is set.
//!
//! For m ≤ 1 these two conditions already exclude `low_resolution` and `nonuniform`; with the
//! explicit exclusions `coarsen` ⊆ ¬refine ∧ ¬free_surface for every m, and for m < 1 the
//! particles between the margin and a threshold are neither refined nor coarsened (the dead band
//! that keeps a particle from flipping between the two). Hysteresis in time is left to the caller
//! (the solver). On a perfect lattice every particle with a full support is `coarsen`.
//!
//! Every default of [`Params`] is justified by the measurements in `docs/criterion.md`
//! (produced by the analysis layer's `study::criterion_evaluation`; this module imports no
//! file I/O).

mod input;
pub mod marrone;
pub mod paper;
mod scale;
mod stats;
mod table;

pub use scale::Scale;
pub use stats::{Local, RobustStat, StatSource};
pub use table::ColumnValues;

use crate::error::Error;
use crate::moments::Diagnostics;

/// Which free-surface detector sets `free_surface`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurfaceMethod {
    /// The diagonal of the first-order block against its set average ([`paper`]).
    Paper,
    /// Marrone et al. 2010 ([`marrone`]).
    Marrone,
    /// Both are computed; a particle is surface when both methods agree (intersection).
    Both,
}

impl SurfaceMethod {
    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceMethod::Paper => "paper",
            SurfaceMethod::Marrone => "marrone",
            SurfaceMethod::Both => "both",
        }
    }

    /// Parse `paper`, `marrone` or `both`.
    pub fn from_name(s: &str) -> Result<Self, Error> {
        match s {
            "paper" => Ok(SurfaceMethod::Paper),
            "marrone" => Ok(SurfaceMethod::Marrone),
            "both" => Ok(SurfaceMethod::Both),
            _ => Err(Error::InvalidInput(format!(
                "unknown surface method `{s}` (paper, marrone, both)"
            ))),
        }
    }
}

/// Thresholds of the criterion (all dimensionless).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Free-surface detector.
    pub surface_method: SurfaceMethod,
    /// Paper's method: a particle is surface when its first-order diagonal D_a = min_i
    /// `M[1+i][1+i]` lies below (1 − `surface_drop`)·D_ref, D_ref the median over the bulk.
    pub surface_drop: f64,
    /// Paper's method: a surface particle must also be one-sided, imbalance e_a above this
    /// (0 disables the condition).
    pub surface_imbalance: f64,
    /// Marrone: λ_min ≤ this is a free-surface (isolated or splash) particle without further test.
    pub marrone_lambda_isolated: f64,
    /// Marrone: λ_min ≤ this (and above the isolated value) makes a candidate for the scan test.
    pub marrone_lambda_candidate: f64,
    /// Marrone's smoothing length as a fraction of the support radius, h_M = ratio·h; his scan
    /// region reaches 2h_M from the particle, the edge of a kernel of support 2h_M.
    pub marrone_scan_ratio: f64,
    /// Low resolution when the truncation-corrected neighbour ratio
    /// q_a = (n_h,a / n_h,ref) / (M00_a / M00_ref) lies below 1 − `resolution_drop`.
    pub resolution_drop: f64,
    /// Non-uniform when the excess imbalance e_a − e_cut(f_a) (see [`paper::excess_imbalance`])
    /// exceeds the bulk median by
    /// more than `nonuniform_sigmas` robust spreads …
    pub nonuniform_sigmas: f64,
    /// … and also exceeds this absolute floor (so that round-off on a perfect lattice, where the
    /// spread is 0, flags nothing).
    pub nonuniform_floor: f64,
    /// Coarsen only particles whose low-resolution score 1 − q_a and excess imbalance (both
    /// measured from the bulk median) stay below this fraction of the distance to their flag's
    /// threshold (see the module docs), in [0, 1]: 1 coarsens every particle that is neither
    /// surface nor refined, smaller values leave a dead band between coarsen and refine.
    pub coarsen_margin: f64,
}

impl Default for Params {
    /// Defaults measured in `docs/criterion.md` (§ "Choice of the defaults").
    fn default() -> Self {
        Self {
            surface_method: SurfaceMethod::Paper,
            surface_drop: 0.2,
            surface_imbalance: 0.0,
            marrone_lambda_isolated: 0.2,
            marrone_lambda_candidate: 0.8,
            marrone_scan_ratio: 0.5,
            resolution_drop: 0.5,
            nonuniform_sigmas: 3.0,
            nonuniform_floor: 0.03,
            coarsen_margin: 0.5,
        }
    }
}

impl Params {
    /// Check that every threshold is finite and in its meaningful range.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |name: &str, v: f64| {
            Err(Error::InvalidInput(format!(
                "criterion parameter {name} = {v} is out of range"
            )))
        };
        let unit = |v: f64| v.is_finite() && (0.0..=1.0).contains(&v);
        if !unit(self.surface_drop) {
            return bad("surface_drop", self.surface_drop);
        }
        if !unit(self.resolution_drop) {
            return bad("resolution_drop", self.resolution_drop);
        }
        if !(self.marrone_lambda_isolated.is_finite()
            && self.marrone_lambda_candidate.is_finite()
            && self.marrone_lambda_isolated <= self.marrone_lambda_candidate)
        {
            return bad("marrone_lambda_isolated", self.marrone_lambda_isolated);
        }
        if !(self.marrone_scan_ratio.is_finite() && self.marrone_scan_ratio > 0.0) {
            return bad("marrone_scan_ratio", self.marrone_scan_ratio);
        }
        if !(self.nonuniform_sigmas.is_finite() && self.nonuniform_sigmas >= 0.0) {
            return bad("nonuniform_sigmas", self.nonuniform_sigmas);
        }
        if !(self.nonuniform_floor.is_finite() && self.nonuniform_floor >= 0.0) {
            return bad("nonuniform_floor", self.nonuniform_floor);
        }
        if !unit(self.coarsen_margin) {
            return bad("coarsen_margin", self.coarsen_margin);
        }
        Ok(())
    }
}

/// One free-surface detector's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceResult {
    /// Per-particle flag.
    pub flag: Vec<bool>,
    /// Continuous score: paper 1 − D_a/D_ref, Marrone 1 − λ_min (0 in the bulk, larger = more
    /// truncated).
    pub score: Vec<f64>,
}

/// The statistics the criterion compared each particle with (over non-surface particles).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Statistics {
    /// D = min_i `M[1+i][1+i]` (paper's surface reference, over the bulk of the first pass).
    pub diagonal: RobustStat,
    /// `M[0][0]` (Shepard sum).
    pub m00: RobustStat,
    /// n_h (as f64).
    pub n_h: RobustStat,
    /// Excess imbalance x = e − e_cut(f) (see [`paper::excess_imbalance`]).
    pub imbalance: RobustStat,
}

/// Per-particle flags and scores, in input order.
#[derive(Clone, Debug, PartialEq)]
pub struct Classification {
    /// Kernel support truncated by a free surface (by [`Params::surface_method`]).
    pub free_surface: Vec<bool>,
    /// Fewer neighbours than the set's bulk, beyond what truncation explains (false for surface
    /// particles, which are not judged).
    pub low_resolution: Vec<bool>,
    /// Neighbours arranged unevenly (‖Σ r_ab‖ an outlier; judged like `low_resolution`).
    pub nonuniform: Vec<bool>,
    /// (low_resolution ∨ nonuniform) ∧ ¬free_surface.
    pub refine: Vec<bool>,
    /// Well inside the bulk band in both resolution and uniformity, by the margin
    /// [`Params::coarsen_margin`] (see the module docs); never set where `free_surface`,
    /// `low_resolution`, `nonuniform` or `refine` is.
    pub coarsen: Vec<bool>,
    /// Surface score of the method that set `free_surface` (paper's for `Both`).
    pub surface_score: Vec<f64>,
    /// 1 − q_a (see [`Params::resolution_drop`]); 0 for surface particles.
    pub low_resolution_score: Vec<f64>,
    /// (e_a − e_ref) / max(spread, floor/σ): robust z-score of the imbalance.
    pub nonuniform_score: Vec<f64>,
    /// The paper's detector, when computed.
    pub paper: Option<SurfaceResult>,
    /// Marrone's detector, when computed.
    pub marrone: Option<SurfaceResult>,
    /// References used.
    pub stats: Statistics,
}

/// Classify every particle of a set.
///
/// `positions` (length) and `diag` must describe the same particles; `h` is the kernel support
/// radius (length) the diagnostics were computed with. Errors on mismatched lengths, a bad h or
/// out-of-range parameters.
pub fn classify<const D: usize>(
    positions: &[[f64; D]],
    diag: &Diagnostics,
    h: f64,
    params: &Params,
) -> Result<Classification, Error> {
    check_rows(positions.len(), diag)?;
    classify_scaled(positions, diag, Scale::Uniform(h), params, &Local)
}

fn check_rows(n: usize, diag: &Diagnostics) -> Result<(), Error> {
    if diag.len() == n {
        return Ok(());
    }
    Err(Error::InvalidInput(format!(
        "diagnostics of {} particles for {n} positions",
        diag.len()
    )))
}

/// [`classify`] of a part of a set: the first `diag.len()` particles of `positions` are
/// classified, the others (a distributed run's halo) are only neighbours in Marrone's scan
/// test, and the set statistics (medians, spreads) come from `stats`, which sees the whole set.
/// With [`Local`] and no extra positions this is [`classify`].
pub fn classify_part<const D: usize>(
    positions: &[[f64; D]],
    diag: &Diagnostics,
    h: f64,
    params: &Params,
    stats: &dyn StatSource,
) -> Result<Classification, Error> {
    classify_scaled(positions, diag, Scale::Uniform(h), params, stats)
}

/// [`classify`] for a set of mixed resolution: a support radius h_a (length) and a volume V_a
/// (length^d) per particle, diagnostics from [`crate::moments::compute_variable`]. Neighbour
/// counts are compared per support volume and uniformity by the volume-weighted mean offset
/// ([`Scale`]), so that the edge between two resolutions is not itself flagged. With every h_a
/// equal and no [`Diagnostics::mean_offset`] this is [`classify`] with that h, bit for bit.
/// The paper's surface detector only: Marrone's scan region takes one h (an error otherwise).
pub fn classify_variable<const D: usize>(
    positions: &[[f64; D]],
    diag: &Diagnostics,
    support: &[f64],
    volume: &[f64],
    params: &Params,
) -> Result<Classification, Error> {
    let scale = Scale::Variable { support, volume };
    scale.validate(positions.len())?;
    if diag.mean_offset.is_none()
        && support.windows(2).all(|w| w[0] == w[1])
        && let Some(&h) = support.first()
    {
        return classify(positions, diag, h, params);
    }
    if params.surface_method != SurfaceMethod::Paper {
        return Err(Error::InvalidInput(format!(
            "the {} surface detector takes one support radius; with per-particle radii use `paper`",
            params.surface_method.name()
        )));
    }
    check_rows(positions.len(), diag)?;
    classify_scaled(positions, diag, scale, params, &Local)
}

fn classify_scaled<const D: usize>(
    positions: &[[f64; D]],
    diag: &Diagnostics,
    scale: Scale,
    params: &Params,
    stats: &dyn StatSource,
) -> Result<Classification, Error> {
    params.validate()?;
    if diag.dim != D || diag.len() > positions.len() {
        return Err(Error::InvalidInput(format!(
            "diagnostics of {} particles in {}D for {} positions in {D}D",
            diag.len(),
            diag.dim,
            positions.len()
        )));
    }
    scale.validate(diag.len())?;
    // Marrone's detector runs on uniform sets only (classify_variable refuses it otherwise)
    let h = match scale {
        Scale::Uniform(h) => h,
        Scale::Variable { .. } => f64::NAN,
    };
    let (paper, diagonal) = match params.surface_method {
        SurfaceMethod::Marrone => (None, None),
        _ => {
            let (r, s) = paper::surface_with(
                diag,
                scale,
                params.surface_drop,
                params.surface_imbalance,
                stats,
            );
            (Some(r), Some(s))
        }
    };
    let marrone = match params.surface_method {
        SurfaceMethod::Paper => None,
        _ => Some(marrone::surface_of_first(positions, diag, h, params)?),
    };
    let (free_surface, surface_score) = match (&paper, &marrone) {
        (Some(p), Some(m)) => (
            p.flag.iter().zip(&m.flag).map(|(a, b)| *a && *b).collect(),
            p.score.clone(),
        ),
        (Some(p), None) => (p.flag.clone(), p.score.clone()),
        (None, Some(m)) => (m.flag.clone(), m.score.clone()),
        (None, None) => unreachable!("at least one method runs"),
    };
    let diagonal =
        diagonal.unwrap_or_else(|| paper::diagonal_stat_with(diag, &free_surface, stats));
    let bulk = paper::bulk(diag, scale, &free_surface, params, stats);
    let refine = (0..diag.len())
        .map(|a| (bulk.low_resolution[a] || bulk.nonuniform[a]) && !free_surface[a])
        .collect();
    Ok(Classification {
        free_surface,
        low_resolution: bulk.low_resolution,
        nonuniform: bulk.nonuniform,
        refine,
        coarsen: bulk.coarsen,
        surface_score,
        low_resolution_score: bulk.low_resolution_score,
        nonuniform_score: bulk.nonuniform_score,
        paper,
        marrone,
        stats: Statistics {
            diagonal,
            m00: bulk.m00,
            n_h: bulk.n_h,
            imbalance: bulk.imbalance,
        },
    })
}
