//! The study's tables, computed from the case runs: fitted slopes of `M[1][0]` against `M[0][1]`
//! versus c_K, det_err against det_err_con, the ∇W ≈ −c r W bound, and block symmetry.

use super::cases::CaseRun;
use super::fit::{GradientRelation, LineFit, gradient_relation, line_fit};
use crate::kernel::KernelKind;
use std::fmt::Write as _;

/// One row of the slope table.
#[derive(Clone, Debug)]
pub struct SlopeRow {
    /// Dimension.
    pub dim: usize,
    /// Kernel.
    pub kernel: KernelKind,
    /// Fit per case (in [`super::cases::CASE_NAMES`] order), slope in 1/m².
    pub per_case: Vec<(String, LineFit)>,
    /// Fit over all particles of all cases (the support radius is the same in every case).
    pub pooled: LineFit,
    /// h (m).
    pub h: f64,
}

/// The runs grouped by (dimension, kernel), in table order; empty groups are skipped.
fn groups(runs: &[CaseRun]) -> impl Iterator<Item = (usize, KernelKind, Vec<&CaseRun>)> {
    [2, 3].into_iter().flat_map(move |dim| {
        KernelKind::ALL.into_iter().filter_map(move |kernel| {
            let sel: Vec<&CaseRun> = runs
                .iter()
                .filter(|r| r.dim == dim && r.kernel == kernel)
                .collect();
            (!sel.is_empty()).then_some((dim, kernel, sel))
        })
    })
}

/// Fits of `M[1][0]` against `M[0][1]` (x-parts, paper Fig. 3) for each (dimension, kernel).
pub fn slope_rows(runs: &[CaseRun]) -> Vec<SlopeRow> {
    let mut rows = Vec::new();
    for (dim, kernel, sel) in groups(runs) {
        let per_case = sel
            .iter()
            .map(|r| (r.case.clone(), line_fit(&r.gradient_pairs(0))))
            .collect();
        let all: Vec<(f64, f64)> = sel.iter().flat_map(|r| r.gradient_pairs(0)).collect();
        rows.push(SlopeRow {
            dim,
            kernel,
            per_case,
            pooled: line_fit(&all),
            h: sel[0].h,
        });
    }
    rows
}

/// Markdown table of slope·h² and R² per case, against c_K and the minimax c*.
pub fn slope_table(rows: &[SlopeRow]) -> String {
    let Some(first) = rows.first() else {
        return String::new();
    };
    let mut s = String::from("| d | kernel | c_K | c* |");
    let mut sep = String::from("|---|---|---|---|");
    for (case, _) in &first.per_case {
        let _ = write!(s, " {case}: slope·h² (R²) |");
        sep.push_str("---|");
    }
    s.push_str(" all cases: slope·h² (R²) |\n");
    sep.push_str("---|\n");
    s.push_str(&sep);
    for r in rows {
        let rel = gradient_relation(r.kernel, r.dim);
        let _ = write!(
            s,
            "| {} | {} | {:.4} | {:.4} |",
            r.dim,
            r.kernel.name(),
            rel.c_k,
            rel.c_star
        );
        let h2 = r.h * r.h;
        for (_, f) in &r.per_case {
            let _ = write!(s, " {:.4} ({}) |", f.slope * h2, r2_text(f.r2));
        }
        let _ = writeln!(
            s,
            " {:.4} ({}) |",
            r.pooled.slope * h2,
            r2_text(r.pooled.r2)
        );
    }
    s
}

fn r2_text(r2: f64) -> String {
    if (1.0 - r2).abs() < 1e-10 {
        format!("1 − {:.0e}", 1.0 - r2)
    } else {
        format!("{r2:.5}")
    }
}

/// Markdown table of det_err against det_err_con over all particles of all cases.
pub fn det_table(runs: &[CaseRun]) -> String {
    let mut s = String::from(
        "| d | kernel | mean det_err | mean det_err_con | max det_err | max det_err_con | \
         interior mean det_err | interior mean det_err_con | Pearson r |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for (dim, kernel, sel) in groups(runs) {
        let pairs: Vec<(f64, f64)> = sel.iter().flat_map(|r| det_pairs(r, false)).collect();
        let inner: Vec<(f64, f64)> = sel.iter().flat_map(|r| det_pairs(r, true)).collect();
        let mean = |v: &[(f64, f64)], f: fn(&(f64, f64)) -> f64| {
            v.iter().map(f).sum::<f64>() / v.len().max(1) as f64
        };
        let max = |f: fn(&(f64, f64)) -> f64| pairs.iter().map(f).fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "| {dim} | {} | {:.3e} | {:.3e} | {:.3} | {:.3} | {:.3e} | {:.3e} | {:.4} |",
            kernel.name(),
            mean(&pairs, |p| p.0),
            mean(&pairs, |p| p.1),
            max(|p| p.0),
            max(|p| p.1),
            mean(&inner, |p| p.0),
            mean(&inner, |p| p.1),
            line_fit(&pairs).r2.max(0.0).sqrt()
        );
    }
    s
}

/// Over interior particles of every case with `kernel` in `dim`: (mean det_err,
/// mean det_err_con, Pearson r between them).
pub fn det_summary(runs: &[CaseRun], dim: usize, kernel: KernelKind) -> (f64, f64, f64) {
    let pairs: Vec<(f64, f64)> = runs
        .iter()
        .filter(|r| r.dim == dim && r.kernel == kernel)
        .flat_map(|r| det_pairs(r, true))
        .collect();
    let n = pairs.len().max(1) as f64;
    (
        pairs.iter().map(|p| p.0).sum::<f64>() / n,
        pairs.iter().map(|p| p.1).sum::<f64>() / n,
        line_fit(&pairs).r2.max(0.0).sqrt(),
    )
}

/// (det_err, det_err_con) of every (interior, if asked) particle.
fn det_pairs(r: &CaseRun, interior_only: bool) -> Vec<(f64, f64)> {
    let con = r.diag.det_err_con.as_deref().unwrap_or(&[]);
    (0..r.len())
        .filter(|&a| !interior_only || r.boundary_distance[a] > r.h)
        .filter_map(|a| con.get(a).map(|&c| (r.diag.det_err[a], c)))
        .collect()
}

/// Largest measured relative error of `M[1+i][0]` ≈ (c*/h²) `M[0][1+i]` over all particles of
/// `runs` with `kernel`: max_a max_i |`M[1+i][0]` − (c*/h²) `M[0][1+i]`| /
/// (α_d sup|f′| Σ_{b≠a} V_b / h^{d+1}), to compare with δ* (see [`super::fit`]).
pub fn measured_delta(runs: &[CaseRun], kernel: KernelKind, rel: &GradientRelation) -> f64 {
    let mut worst: f64 = 0.0;
    for r in runs.iter().filter(|r| r.kernel == kernel) {
        let d = r.dim;
        let scale = kernel.alpha(d) * rel.max_df / r.h.powi(d as i32 + 1);
        let c = rel.c_star / (r.h * r.h);
        for a in 0..r.len() {
            let denom = scale * r.neighbor_volume[a];
            if denom == 0.0 {
                continue;
            }
            for i in 0..d {
                let err = (r.diag.m(a, 1 + i, 0) - c * r.diag.m(a, 0, 1 + i)).abs();
                worst = worst.max(err / denom);
            }
        }
    }
    worst
}

/// Markdown table of the ∇W ≈ −c r W constants and bound per kernel.
pub fn gradient_table(runs: &[CaseRun]) -> String {
    let mut s = String::from(
        "| kernel | c(0) | min c(ζ) | c(½) | c_K (2D) | c_K (3D) | c* | δ* = δ(c*) | δ(c_K, 2D) | \
         measured max (all particles) |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for kernel in KernelKind::ALL {
        let rel = gradient_relation(kernel, 2);
        let _ = writeln!(
            s,
            "| {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.3e} | {:.3e} | {:.3e} |",
            kernel.name(),
            rel.c_at_0,
            rel.c_min,
            rel.c_half,
            rel.c_k,
            kernel.c_k(3),
            rel.c_star,
            rel.delta_star,
            rel.delta_ck,
            measured_delta(runs, kernel, &rel)
        );
    }
    s
}

/// Largest lower-right block asymmetry per dimension over all runs.
pub fn max_asymmetry(runs: &[CaseRun], dim: usize) -> f64 {
    runs.iter()
        .filter(|r| r.dim == dim)
        .map(CaseRun::max_asymmetry)
        .fold(0.0, f64::max)
}
