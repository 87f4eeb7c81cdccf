//! Figures 1–4 of the paper, regenerated from the study's runs.

use super::cases::CaseRun;
use super::fit::{c_of_zeta, line_fit};
use crate::error::Error;
use crate::kernel::KernelKind;
use crate::plot::{Chart, LegendPosition, Series, Style, save_grid};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A written figure: PNG path relative to the output directory, and its caption.
pub type Figure = (PathBuf, String);

/// Unit of entry M[i][j] with lengths in m.
fn entry_unit(i: usize, j: usize) -> &'static str {
    match (i, j) {
        (0, 0) => "1",
        (0, _) => "m",
        (_, 0) => "1/m",
        _ => "1",
    }
}

/// Fig. 1: every entry of M against ‖Σr_ab‖/h and against N_h, laid out like M (Eq. 3).
pub fn fig1(run: &CaseRun, out: &Path) -> Result<Vec<Figure>, Error> {
    let n = run.dim + 1;
    let mut figs = Vec::new();
    for (stem, x_label, x_of) in [
        (
            "fig1_entries_vs_sum_r",
            "‖Σ r_ab‖ / h (1)",
            Box::new(|a: usize| run.diag.sum_r[a] / run.h) as Box<dyn Fn(usize) -> f64>,
        ),
        (
            "fig1_entries_vs_n_h",
            "N_h (1)",
            Box::new(|a: usize| run.diag.n_h[a] as f64),
        ),
    ] {
        let mut charts = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let pts = (0..run.len())
                    .map(|a| (x_of(a), run.diag.m(a, i, j)))
                    .collect();
                let mut c = Chart::new(
                    format!("M[{i}][{j}]"),
                    x_label,
                    format!("M[{i}][{j}] ({})", entry_unit(i, j)),
                );
                c.series
                    .push(Series::points("", pts).with_style(Style::Points(1)));
                charts.push(c);
            }
        }
        let what = if stem.ends_with("sum_r") {
            "‖Σr_ab‖/h"
        } else {
            "N_h"
        };
        let title = format!(
            "Fig. 1: entries of M vs {what} — {} {}D, {}, h = {} dx",
            run.case,
            run.dim,
            run.kernel.name(),
            super::cases::H_OVER_DX
        );
        save_grid(&charts, n, &title, &out.join(stem), (760, 540))?;
        figs.push((
            PathBuf::from(format!("{stem}.png")),
            format!(
                "Fig. 1: every entry of M against {what} ({} arrangement, {}D, {}), \
                 subplots laid out like M in Eq. 3.",
                run.case,
                run.dim,
                run.kernel.name()
            ),
        ));
    }
    Ok(figs)
}

/// Fig. 2: the set coloured by (N_h, ‖Σr‖) class beside the N_h–‖Σr‖ scatter.
pub fn fig2(run: &CaseRun, out: &Path) -> Result<Figure, Error> {
    // class key: N_h and ‖Σr‖/h rounded to 1e-3
    let key = |a: usize| {
        (
            run.diag.n_h[a],
            (run.diag.sum_r[a] / run.h * 1e3).round() as i64,
        )
    };
    let mut counts: BTreeMap<(u32, i64), usize> = BTreeMap::new();
    for a in 0..run.len() {
        *counts.entry(key(a)).or_default() += 1;
    }
    let mut classes: Vec<((u32, i64), usize)> = counts.into_iter().collect();
    classes.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let shown = classes.len().min(9);
    let mut map = Chart::new(
        format!("{} {}D: particles by class", run.case, run.dim),
        "x (m)",
        "y (m)",
    );
    map.equal_aspect = true;
    let mut scatter = Chart::new("N_h vs ‖Σ r_ab‖ by class", "N_h (1)", "‖Σ r_ab‖ / h (1)");
    scatter.legend_position = LegendPosition::UpperRight;
    let mut other_map = Vec::new();
    let mut other_sc = Vec::new();
    for a in 0..run.len() {
        if !classes[..shown].iter().any(|c| c.0 == key(a)) {
            other_map.push((run.xy[a][0], run.xy[a][1]));
            other_sc.push((run.diag.n_h[a] as f64, run.diag.sum_r[a] / run.h));
        }
    }
    let rest: usize = classes[shown..].iter().map(|c| c.1).sum();
    map.series.push(
        Series::points("", other_map)
            .with_color(8)
            .with_style(Style::Points(2)),
    );
    scatter.series.push(
        Series::points(
            format!("{} other classes ({rest})", classes.len() - shown),
            other_sc,
        )
        .with_color(8)
        .with_style(Style::Points(3)),
    );
    let colors = [0, 1, 2, 3, 4, 5, 7, 9, 6];
    for (k, (class, count)) in classes[..shown].iter().enumerate() {
        let members: Vec<usize> = (0..run.len()).filter(|&a| key(a) == *class).collect();
        let label = format!(
            "N_h={}, Σr={:.3}h ({count})",
            class.0,
            class.1 as f64 * 1e-3
        );
        map.series.push(
            Series::points(
                "",
                members
                    .iter()
                    .map(|&a| (run.xy[a][0], run.xy[a][1]))
                    .collect(),
            )
            .with_color(colors[k])
            .with_style(Style::Points(2)),
        );
        scatter.series.push(
            Series::points(
                label,
                members
                    .iter()
                    .map(|&a| (run.diag.n_h[a] as f64, run.diag.sum_r[a] / run.h))
                    .collect(),
            )
            .with_color(colors[k])
            .with_style(Style::Points(4)),
        );
    }
    let stem = "fig2_classes";
    let title = "Fig. 2: lattice with a free surface and a hole, by (N_h, ‖Σr_ab‖) class";
    save_grid(&[map, scatter], 2, title, &out.join(stem), (900, 800))?;
    Ok((
        PathBuf::from(format!("{stem}.png")),
        format!(
            "Fig. 2: the {} set ({}D, h = {} dx) coloured by its (N_h, ‖Σr_ab‖) class (left), \
             beside N_h against ‖Σr_ab‖/h in the same colours (right); the 9 largest classes \
             are coloured, the rest grey.",
            run.case,
            run.dim,
            super::cases::H_OVER_DX
        ),
    ))
}

/// Fig. 3: `M[1][0]` against `M[0][1]` with the fitted line, one panel per given run.
pub fn fig3(runs: &[&CaseRun], out: &Path) -> Result<Figure, Error> {
    let mut charts = Vec::new();
    for run in runs {
        let pts = run.gradient_pairs(0);
        let fit = line_fit(&pts);
        let (lo, hi) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p.0), h.max(p.0))
            });
        let line = vec![
            (lo, fit.intercept + fit.slope * lo),
            (hi, fit.intercept + fit.slope * hi),
        ];
        let mut c = Chart::new(
            format!(
                "{} {}, {}D: slope·h² = {:.3}, R² = {:.5}",
                run.kernel.name(),
                run.case,
                run.dim,
                fit.slope * run.h * run.h,
                fit.r2
            ),
            "M[0][1] = −Σ V r_x W (m)",
            "M[1][0] = Σ V ∂_x W (1/m)",
        );
        c.legend_position = LegendPosition::UpperLeft;
        c.series
            .push(Series::points("particles", pts).with_style(Style::Points(2)));
        c.series.push(
            Series::line("least-squares line", line)
                .with_color(1)
                .with_style(Style::ThinLine),
        );
        charts.push(c);
    }
    let stem = "fig3_gradient_vs_position";
    let title = "Fig. 3: x-parts of M, ∂_x W against r_x·W, with the fitted line";
    save_grid(&charts, 2, title, &out.join(stem), (860, 620))?;
    Ok((
        PathBuf::from(format!("{stem}.png")),
        "Fig. 3: M[1][0] = Σ V ∂_x W against M[0][1] = −Σ V r_x W for every particle, with the \
         least-squares line, its slope·h² and R² (homogeneous and random arrangements)."
            .to_string(),
    ))
}

/// Fig. 4: W and −(dW/dr)/(c_K r) against r/h for every kernel, and c(ζ) of all kernels.
pub fn fig4(out: &Path) -> Result<Figure, Error> {
    let zs: Vec<f64> = (1..400).map(|i| i as f64 / 400.0).collect();
    let mut charts = Vec::new();
    // colours without the pale yellow, one per kernel
    let colors = [0, 1, 2, 3, 4, 5, 7];
    for kind in KernelKind::ALL {
        let ck = kind.c_k(2);
        let f0 = kind.shape(0.0);
        let mut c = Chart::new(
            format!("{} (c_K = {ck:.2}, 2D)", kind.name()),
            "r / h (1)",
            "value / W(0) (1)",
        );
        c.series.push(Series::line(
            "W / W(0)",
            zs.iter().map(|&z| (z, kind.shape(z) / f0)).collect(),
        ));
        c.series.push(
            Series::line(
                "−(h²/c_K)·(dW/dr)/r / W(0)",
                zs.iter()
                    .map(|&z| (z, -kind.shape_derivative(z) / (z * ck * f0)))
                    .collect(),
            )
            .with_color(1),
        );
        c.y_range = Some((0.0, 1.6));
        charts.push(c);
    }
    let mut cz = Chart::new("c(ζ) = −f′(ζ)/(ζ f(ζ))", "r / h (1)", "c(ζ) (1)");
    for (k, kind) in KernelKind::ALL.iter().enumerate() {
        let pts = zs
            .iter()
            .map(|&z| (z, c_of_zeta(*kind, z)))
            .filter(|p| p.1 < 60.0)
            .collect();
        cz.series
            .push(Series::line(kind.name(), pts).with_color(colors[k]));
    }
    cz.y_range = Some((0.0, 60.0));
    cz.legend_position = LegendPosition::UpperLeft;
    charts.push(cz);
    let stem = "fig4_kernels";
    let title = "Fig. 4: W and (dW/dr)/r against r/h; ∇W ≈ −(c/h²) r W holds where they overlap";
    save_grid(&charts, 4, title, &out.join(stem), (720, 520))?;
    Ok((
        PathBuf::from(format!("{stem}.png")),
        "Fig. 4: W and −(h²/c_K)·(dW/dr)/r, both over W(0), against r/h for every kernel (the \
         curves coincide where ∇W = −(c_K/h²) r W holds; c_K of 2D), and c(ζ) of all kernels \
         (constant only for the Gaussian)."
            .to_string(),
    ))
}
