//! The paper's criterion (Sec. III-C, III-D), made precise.
//!
//! * **Surface.** D_a = min_i `M_a[1+i][1+i]`, the smallest diagonal entry of the first-order block
//!   `M[1+i][1+j]` = −Σ_b V_b r_ab^j ∂_i W_ab (Eq. 3). With a full support D_a ≈ 1; a support cut by a
//!   plane through the particle removes the half of every diagonal entry (the integrand r_i² W'/r
//!   is even), D_a ≈ ½. The reference D_ref is the median of D over the *bulk*: a first pass flags
//!   D_a < (1 − t)·1 against the ideal value 1, the median is taken over the rest (the ideal 1
//!   when no particle is left, e.g. a film two layers thick), and the second pass flags
//!   D_a < (1 − t)·D_ref. A truncated support is also one-sided, so the particle must in addition
//!   have an imbalance e_a (below) above `surface_imbalance`; this separates a surface from a
//!   coarse but symmetric neighbourhood, whose D is low too (the paper combines the diagonal
//!   with ‖Σ r_ab‖, Sec. III-D). An isolated particle (n_h = 0, D = 0) is surface.
//!   Score: 1 − D_a/D_ref.
//! * **Low resolution** (not judged for surface particles): n_h and `M[0][0]` against their bulk
//!   medians. Truncation lowers both together, a coarser spacing (with consistent volumes
//!   V = m/ρ) lowers n_h only, so q_a = (n_h,a/n_h,ref)/(M00_a/M00_ref) separates them; flag
//!   q_a < 1 − `resolution_drop`, score 1 − q_a.
//! * **Non-uniformity**: the imbalance e_a = ‖Σ_b r_ab‖ (d+1)/(d h n_h) (Sec. II-D.1 divided by the
//!   value Σ_b |r_ab| ≈ n_h h d/(d+1) of a uniform neighbourhood, so e ∈ [0, 1]). A support
//!   cut by a plane is one-sided too: with the fraction f_a = 1 − n_h,a/n_h,ref of neighbours
//!   missing, a uniform neighbourhood cut by a plane has e_cut(f) (exact, [`cut_imbalance`]);
//!   the excess x_a = e_a − e_cut(f_a) is what the arrangement adds. Flag x_a > x_ref + k·spread
//!   and x_a > floor; score (x_a − x_ref)/max(spread, floor/k).
//! * **Coarsen**: neither of the above nor surface, with 1 − q_a < m·`resolution_drop` and
//!   x_a − x_ref < m·(x_cut − x_ref), x_cut = max(floor, x_ref + k·spread) the non-uniformity
//!   threshold and m = `coarsen_margin` (see the [criterion](super) docs).

use super::{Local, Params, RobustStat, Scale, StatSource, SurfaceResult};
use crate::moments::Diagnostics;

/// D_a = min_i `M_a[1+i][1+i]` of every particle.
pub fn min_diagonal(diag: &Diagnostics) -> Vec<f64> {
    (0..diag.len())
        .map(|a| {
            (0..diag.dim)
                .map(|i| diag.m(a, 1 + i, 1 + i))
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// The paper's surface detector with relative threshold `drop` on D and the one-sidedness
/// condition e_a > `min_imbalance` (support radius `h`); returns the flags/scores and the bulk
/// statistics of D.
pub fn surface<'a>(
    diag: &Diagnostics,
    h: impl Into<Scale<'a>>,
    drop: f64,
    min_imbalance: f64,
) -> (SurfaceResult, RobustStat) {
    surface_with(diag, h.into(), drop, min_imbalance, &Local)
}

/// [`surface`] with the set statistics from `stats`.
pub(super) fn surface_with(
    diag: &Diagnostics,
    h: Scale,
    drop: f64,
    min_imbalance: f64,
    stats: &dyn StatSource,
) -> (SurfaceResult, RobustStat) {
    let d = min_diagonal(diag);
    let e = imbalance(diag, h);
    let first: Vec<bool> = d.iter().map(|&x| x.is_nan() || x < 1.0 - drop).collect();
    let stat = stats.robust(&d, &|a| !first[a], 1.0);
    let flag = d
        .iter()
        .zip(&e)
        .map(|(&x, &ea)| {
            (x.is_nan() || x < (1.0 - drop) * stat.median) && (ea.is_nan() || ea > min_imbalance)
        })
        .collect();
    let score = d.iter().map(|&x| 1.0 - x / stat.median).collect();
    (SurfaceResult { flag, score }, stat)
}

/// Statistics of D over the particles not flagged in `surface` (for reporting when another
/// method chose the surface).
pub fn diagonal_stat(diag: &Diagnostics, surface: &[bool]) -> RobustStat {
    diagonal_stat_with(diag, surface, &Local)
}

/// [`diagonal_stat`] with the set statistics from `stats`.
pub(super) fn diagonal_stat_with(
    diag: &Diagnostics,
    surface: &[bool],
    stats: &dyn StatSource,
) -> RobustStat {
    stats.robust(&min_diagonal(diag), &|a| !surface[a], 1.0)
}

/// e_a = ‖Σ r_ab‖ (d+1)/(d h n_h) (1, fully one-sided, for a particle without neighbours).
/// With per-particle scales, e_a from the volume-weighted mean offset ([`Scale`]).
pub fn imbalance<'a>(diag: &Diagnostics, h: impl Into<Scale<'a>>) -> Vec<f64> {
    let scale = h.into();
    (0..diag.len()).map(|a| scale.imbalance(diag, a)).collect()
}

/// Imbalance e of a uniform ball neighbourhood cut by a plane that removes the fraction `f` of
/// it (dimension `dim`). With the plane at distance s·h from the centre, 2D: removed fraction
/// A(s)/π, A = acos s − s√(1−s²), first moment of the removed segment (2/3)(1−s²)^{3/2}h;
/// 3D: removed V(s) = π(1−s)²(2+s)/3 of 4π/3, first moment π(1−s²)²h/4. Then
/// e_cut = moment/(remaining measure) · (d+1)/d. f ≤ 0 gives 0; s is found by bisection.
pub fn cut_imbalance(f: f64, dim: usize) -> f64 {
    if f.is_nan() || f <= 0.0 {
        return 0.0;
    }
    let f = f.min(0.999);
    let pi = std::f64::consts::PI;
    let removed = |s: f64| -> (f64, f64, f64) {
        if dim == 2 {
            let a = s.acos() - s * (1.0 - s * s).sqrt();
            (a / pi, (2.0 / 3.0) * (1.0 - s * s).powf(1.5), pi - a)
        } else {
            let v = pi * (1.0 - s).powi(2) * (2.0 + s) / 3.0;
            (
                v / (4.0 * pi / 3.0),
                pi * (1.0 - s * s).powi(2) / 4.0,
                4.0 * pi / 3.0 - v,
            )
        }
    };
    // removed fraction decreases from 1 at s = −1 to 0 at s = 1
    let (mut lo, mut hi) = (-1.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if removed(mid).0 > f {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (_, moment, remaining) = removed(0.5 * (lo + hi));
    let d = dim as f64;
    moment / remaining * (d + 1.0) / d
}

/// x_a = e_a − e_cut(1 − n_h,a/n_ref): the imbalance not explained by a planar cut (with
/// per-particle scales n̂_a for n_h,a, [`Scale`]).
pub fn excess_imbalance<'a>(diag: &Diagnostics, h: impl Into<Scale<'a>>, n_ref: f64) -> Vec<f64> {
    let scale = h.into();
    let e = imbalance(diag, scale);
    (0..diag.len())
        .map(|a| {
            let f = if n_ref > 0.0 {
                1.0 - scale.count(diag, a) / n_ref
            } else {
                0.0
            };
            e[a] - cut_imbalance(f, diag.dim)
        })
        .collect()
}

/// Resolution and uniformity flags of the non-surface particles.
pub(super) struct Bulk {
    pub low_resolution: Vec<bool>,
    pub nonuniform: Vec<bool>,
    pub low_resolution_score: Vec<f64>,
    pub nonuniform_score: Vec<f64>,
    pub coarsen: Vec<bool>,
    pub m00: RobustStat,
    pub n_h: RobustStat,
    pub imbalance: RobustStat,
}

/// Judge resolution and uniformity of the particles with `surface` false, against their
/// statistics.
pub(super) fn bulk(
    diag: &Diagnostics,
    h: Scale,
    surface: &[bool],
    p: &Params,
    stats: &dyn StatSource,
) -> Bulk {
    let n = diag.len();
    let m00: Vec<f64> = (0..n).map(|a| diag.m(a, 0, 0)).collect();
    let n_h: Vec<f64> = (0..n).map(|a| h.count(diag, a)).collect();
    let inside = |a: usize| !surface[a];
    let m00_ref = stats.robust(&m00, &inside, 1.0);
    let nh_ref = stats.robust(&n_h, &inside, 0.0);
    let e = excess_imbalance(diag, h, nh_ref.median);
    let e_ref = stats.robust(&e, &inside, 0.0);
    let low_resolution_score: Vec<f64> = (0..n)
        .map(|a| {
            if surface[a] || nh_ref.median <= 0.0 || m00[a] <= 0.0 {
                return 0.0;
            }
            let q = (n_h[a] / nh_ref.median) / (m00[a] / m00_ref.median);
            1.0 - q
        })
        .collect();
    let low_resolution: Vec<bool> = low_resolution_score
        .iter()
        .zip(surface)
        .map(|(&s, &f)| !f && s > p.resolution_drop)
        .collect();
    let scale = e_ref
        .spread
        .max(p.nonuniform_floor / p.nonuniform_sigmas.max(1.0));
    let nonuniform_score: Vec<f64> = e
        .iter()
        .map(|&x| {
            if scale > 0.0 {
                (x - e_ref.median) / scale
            } else {
                0.0
            }
        })
        .collect();
    let nonuniform: Vec<bool> = (0..n)
        .map(|a| {
            !surface[a]
                && e[a] > p.nonuniform_floor
                && e[a] > e_ref.median + p.nonuniform_sigmas * e_ref.spread
        })
        .collect();
    // nonuniform ⇔ x > x_cut; coarsen keeps both distances from the median below the margin
    let x_cut = p
        .nonuniform_floor
        .max(e_ref.median + p.nonuniform_sigmas * e_ref.spread);
    let m = p.coarsen_margin;
    let coarsen = (0..n)
        .map(|a| {
            !surface[a]
                && !low_resolution[a]
                && !nonuniform[a]
                && low_resolution_score[a] < m * p.resolution_drop
                && e[a] - e_ref.median < m * (x_cut - e_ref.median)
        })
        .collect();
    Bulk {
        low_resolution,
        nonuniform,
        low_resolution_score,
        nonuniform_score,
        coarsen,
        m00: m00_ref,
        n_h: nh_ref,
        imbalance: e_ref,
    }
}
