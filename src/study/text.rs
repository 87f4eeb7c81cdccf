//! The study's report text: tables and one paragraph per finding, numbers from the analysis.

use super::Analysis;
use super::cases::{CASE_NAMES, H_OVER_DX, spacing};
use super::figures::Figure;
use super::fit::gradient_relation;
use super::sweeps::{Sweep, sweep_table};
use super::tables::{
    det_summary, det_table, gradient_table, max_asymmetry, measured_delta, slope_table,
};
use crate::kernel::KernelKind;
use crate::report::Section;
use std::fmt::Write as _;

/// slope·h² of `case` in `dim` for `kernel`, and R².
fn slope(a: &Analysis, case: &str, dim: usize, kernel: KernelKind) -> (f64, f64) {
    a.slopes
        .iter()
        .find(|r| r.dim == dim && r.kernel == kernel)
        .and_then(|r| {
            r.per_case
                .iter()
                .find(|c| c.0 == case)
                .map(|c| (c.1.slope * r.h * r.h, c.1.r2))
        })
        .unwrap_or((f64::NAN, f64::NAN))
}

/// The report section.
pub fn section(a: &Analysis, figures: Vec<Figure>, plot_seconds: f64) -> Section {
    let start = std::time::Instant::now();
    let mut s = Section::new("Study: the moments matrix on generated particle sets");
    let mut md = String::new();
    let n_particles: usize = a
        .runs
        .iter()
        .filter(|r| r.kernel == KernelKind::WendlandC2)
        .map(|r| r.len())
        .sum();
    let _ = writeln!(
        md,
        "Built-in cases ({}), each in 2D (unit square, dx = {} m) and 3D (unit cube, dx = {} m), \
         support radius h = {H_OVER_DX} dx, all seven kernels: {} runs over {n_particles} particles \
         per kernel. `holes` removes 5 % of a Cartesian lattice at random, `free-surface` cuts a \
         round hole of radius 0.2 m out of it, `two-resolution` has its right half at 2 dx; every \
         set has free surfaces at the box faces. Interior particles are those farther than h from \
         the free boundary.\n",
        CASE_NAMES.join(", "),
        spacing(2),
        spacing(3),
        a.runs.len()
    );
    let intro_len = md.len();
    findings(a, &mut md);
    md.push_str("\n### Slope of M[1][0] against M[0][1] (x-parts) per kernel and dimension\n\n");
    md.push_str(
        "slope·h² of the least-squares line through (M[0][1], M[1][0]) of every particle, with \
         R², against the continuum-consistent c_K = d/μ̂₂ and the minimax constant c*.\n\n",
    );
    md.push_str(&slope_table(&a.slopes));
    md.push_str("\n### ∇W ≈ −(c/h²) r W: c(ζ) = −f′/(ζ f) and the error bound per kernel\n\n");
    md.push_str(
        "δ(c) = sup_ζ |f′(ζ) + c ζ f(ζ)| / sup_ζ |f′(ζ)| bounds the pointwise error relative to \
         the largest gradient; then every particle has |M[1+i][0] − (c*/h²) M[0][1+i]| ≤ δ* · \
         α_d sup|f′| Σ_{b≠a} V_b / h^(d+1). The last column is the largest measured value of the \
         left side over that scale, over every particle of every case (2D and 3D).\n\n",
    );
    md.push_str(&gradient_table(&a.runs));
    md.push_str("\n### det_err against det_err_con (the cheap matrix, Eq. 13)\n\n");
    md.push_str(&det_table(&a.runs));
    let _ = writeln!(
        md,
        "\n### Symmetry of the lower-right block\n\nLargest |B_ij − B_ji| over every particle, \
         case and kernel: {:.2e} (2D), {:.2e} (3D).",
        max_asymmetry(&a.runs, 2),
        max_asymmetry(&a.runs, 3)
    );
    for sw in &a.sweeps {
        let _ = writeln!(
            md,
            "\n### Sweep: {}\n\nMean det_err of interior particles (2D Cartesian lattice, \
             dx = 0.02 m{}).\n",
            sw.label,
            if sw.stem == "sweep_h_over_dx" {
                String::new()
            } else {
                format!(", h = {H_OVER_DX} dx")
            }
        );
        md.push_str(&sweep_table(sw));
    }
    let time = format!(
        "Time: moments of all cases and sweeps {:.2} s, tables and text {:.2} s, figures \
         (PNG + SVG) {:.2} s.\n\n",
        a.compute_seconds,
        start.elapsed().as_secs_f64(),
        plot_seconds
    );
    md.insert_str(intro_len, &time);
    s.markdown = md;
    s.figures = figures;
    s
}

/// One paragraph per finding.
fn findings(a: &Analysis, md: &mut String) {
    let wc2 = KernelKind::WendlandC2;
    let (sc, rc) = slope(a, "cartesian", 2, wc2);
    let (sr, rr) = slope(a, "random", 2, wc2);
    let (gc, grc) = slope(a, "random", 3, KernelKind::Gaussian);
    let rel = gradient_relation(wc2, 2);
    md.push_str("### Findings\n\n");
    let _ = writeln!(
        md,
        "**Off-diagonal entries are scaled mirrors (Fig. 1, Fig. 3).** M[1][0] and M[0][1] are \
         linearly related: for Wendland C2 in 2D the fitted slope·h² is {sc:.3} (R² = {rc:.5}) on \
         the Cartesian lattice and {sr:.3} (R² = {rr:.5}) on the random set, against \
         c_K = {:.3}. The slope is not 1 as the paper's Eq. 9 reads, but c/h² with c ≈ c_K: \
         Eq. 9 needs the factor c/h² to be dimensionally consistent.\n",
        rel.c_k
    );
    let _ = writeln!(
        md,
        "**Exact for the Gaussian.** ∇W = −(18/h²) r W holds pointwise inside the support, so \
         every particle lies on the line: slope·h² = {gc:.10} with 1 − R² = {:.1e} (3D random \
         set); the same holds on every case (table below).\n",
        1.0 - grc
    );
    let worst = KernelKind::ALL
        .iter()
        .map(|&k| (k, gradient_relation(k, 2).delta_star))
        .fold((wc2, 0.0), |m, x| if x.1 > m.1 { x } else { m });
    let all_hold = KernelKind::ALL.iter().all(|&k| {
        let r = gradient_relation(k, 2);
        measured_delta(&a.runs, k, &r) <= r.delta_star + 1e-12
    });
    let _ = writeln!(
        md,
        "**The error of ∇W ≈ −c r W is bounded by the spread of c(ζ) (Fig. 4).** c(ζ) is \
         constant only for the Gaussian; for Wendland C2 it falls from {:.1} at ζ → 0 to {:.2} \
         and grows without bound towards ζ = 1, where W vanishes. The relative pointwise error \
         bound δ* ranges from {:.1e} (Gaussian) to {:.3} ({}); the bound held for every particle \
         of every case: {}.\n",
        rel.c_at_0,
        rel.c_min,
        gradient_relation(KernelKind::Gaussian, 2).delta_star,
        worst.1,
        worst.0.name(),
        if all_hold { "yes" } else { "no" }
    );
    structure_findings(a, md);
    sweep_findings(&a.sweeps, md);
}

/// Block symmetry, the cheap matrix and the (N_h, ‖Σr‖) classes.
fn structure_findings(a: &Analysis, md: &mut String) {
    let wc2 = KernelKind::WendlandC2;
    let _ = writeln!(
        md,
        "**The lower-right block is symmetric for radial kernels.** ∂_iW r^j = W′(r) r^i r^j / r \
         is symmetric in i, j; the largest measured asymmetry is {:.1e} (2D) and {:.1e} (3D), \
         rounding only.\n",
        max_asymmetry(&a.runs, 2),
        max_asymmetry(&a.runs, 3)
    );
    let (e, ec, r) = det_summary(&a.runs, 2, wc2);
    let r_min = [2, 3]
        .iter()
        .flat_map(|&d| KernelKind::ALL.iter().map(move |&k| (d, k)))
        .map(|(d, k)| det_summary(&a.runs, d, k).2)
        .fold(1.0, f64::min);
    let _ = writeln!(
        md,
        "**The cheap matrix tracks det_err (table below).** With c = c_K/h², on interior \
         particles of all 2D cases the mean det_err_con is {ec:.3e} against {e:.3e} for det_err \
         (Wendland C2), Pearson r = {r:.4}; over every kernel and dimension r ≥ {r_min:.4}. The \
         largest differences are at free surfaces, where the truncated support breaks the \
         continuum argument behind c_K.\n"
    );
    if let Some(fs) = a.get("free-surface", 2, wc2) {
        let full = fs.diag.n_h.iter().copied().max().unwrap_or(0);
        let bulk = (0..fs.len())
            .filter(|&i| fs.diag.n_h[i] == full && fs.diag.sum_r[i] < 1e-9 * fs.h)
            .count();
        let _ = writeln!(
            md,
            "**(N_h, ‖Σr_ab‖) classes locate the surface (Fig. 2).** On the lattice with a hole \
             the bulk forms one class ({bulk} of {} particles with N_h = {full}, ‖Σr_ab‖ = 0); \
             layers parallel to the box faces and the rim of the hole form classes of lower N_h \
             and larger ‖Σr_ab‖, so the pair separates surface from bulk without the matrix.\n",
            fs.len()
        );
    }
}

fn sweep_findings(sweeps: &[Sweep], md: &mut String) {
    let wc2 = 0; // index of Wendland C2 in KernelKind::ALL
    for s in sweeps {
        let first = &s.means[0][wc2];
        let last = &s.means[s.means.len() - 1][wc2];
        let (vmin, emin) = s
            .values
            .iter()
            .zip(&s.means)
            .map(|(&v, m)| (v, m[wc2].0))
            .fold(
                (f64::NAN, f64::INFINITY),
                |b, x| if x.1 < b.1 { x } else { b },
            );
        let _ = writeln!(
            md,
            "**Sweep of the {} (figure `{}`).** Wendland C2, interior: mean det_err goes from {:.2e} \
             at {} = {:.2} to {:.2e} at {:.2} (smallest {:.2e} at {:.2}); mean N_h from {:.1} to \
             {:.1}, mean ‖Σr‖/h from {:.3} to {:.3}.\n",
            s.name,
            s.stem,
            first.0,
            s.label.trim_end_matches(" (1)"),
            s.values[0],
            last.0,
            s.values[s.values.len() - 1],
            emin,
            vmin,
            first.2,
            last.2,
            first.1,
            last.1
        );
    }
}
