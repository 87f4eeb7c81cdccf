//! Figures and validation numbers of a run: surge front against Koshizuka & Oka (1996), wall
//! pressure P1 against Buchner (2002), the paper's Fig. 5 (`M[1][0]` against `M[0][1]` with a fit)
//! and Fig. 6 (a snapshot with the particles marked for refinement and the surface particles).
//!
//! Experimental data are compiled in (copies of `cases/data/*.csv`, sources in their headers).

use super::summary::RunSummary;
use crate::case::Case;
use crate::error::Error;
use crate::kernel::Kernel;
use crate::plot::{Chart, Series, Style};
use crate::report::Section;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Koshizuka & Oka (1996) surge front, T = t√(2g/L), Z = x/L.
pub const KOSHIZUKA_OKA: &str =
    include_str!("../../cases/data/dambreak_front_koshizuka_oka_1996.csv");
/// Buchner (2002) pressure at P1, T = t√(g/H), P = p/(ρgH).
pub const BUCHNER: &str = include_str!("../../cases/data/dambreak_pressure_p1_buchner_2002.csv");

/// Pressure threshold P = p/(ρgH) defining the first impact at P1 (above the ±0.163 sensor
/// noise of the experiment before the impact).
pub const IMPACT_THRESHOLD: f64 = 0.2;
/// The quasi-hydrostatic plateau of P1, 3.2 ≤ T ≤ 5.3.
pub const PLATEAU: (f64, f64) = (3.2, 5.3);

/// Validation numbers (dimensionless, in the data files' scalings); `None` where not applicable.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Validation {
    /// max over the Koshizuka–Oka points with T ≥ 1 of |Z_sim − Z_exp| / Z_exp.
    pub front_max_relative_error: Option<f64>,
    /// Z = x_front/L at T = 2 (for convergence studies).
    pub front_at_t2: Option<f64>,
    /// First T with P1 > [`IMPACT_THRESHOLD`], simulation.
    pub p1_impact_time: Option<f64>,
    /// Same, experiment.
    pub p1_impact_time_experiment: Option<f64>,
    /// Time-mean of P1 over [`PLATEAU`], simulation.
    pub p1_plateau_mean: Option<f64>,
    /// Same, experiment (mean of the linear interpolant).
    pub p1_plateau_mean_experiment: Option<f64>,
    /// Least-squares slope of `M[1][0]` against `M[0][1]` (1/m²), Fig. 5.
    pub fig5_slope: Option<f64>,
    /// c_K / h² (1/m²), the slope predicted by ∇W ≈ −c r W.
    pub fig5_expected_slope: Option<f64>,
}

/// Parse a two-column data file (comment lines start with #, one header line).
pub fn parse_data(text: &str) -> Vec<(f64, f64)> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .filter_map(|l| {
            let mut it = l.split(',').map(|s| s.trim().parse::<f64>());
            Some((it.next()?.ok()?, it.next()?.ok()?))
        })
        .collect()
}

/// Linear interpolation in points sorted by x; `None` outside the range.
pub fn interpolate(points: &[(f64, f64)], x: f64) -> Option<f64> {
    let i = points.iter().position(|p| p.0 >= x)?;
    if i == 0 {
        return (points[0].0 == x).then_some(points[0].1);
    }
    let (a, b) = (points[i - 1], points[i]);
    Some(a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0))
}

/// Mean of the linear interpolant of `points` (sorted by x) over [a, b] (1000 samples).
pub fn mean_over(points: &[(f64, f64)], (a, b): (f64, f64)) -> Option<f64> {
    let n = 1000;
    let mut s = 0.0;
    for i in 0..n {
        s += interpolate(points, a + (b - a) * (i as f64 + 0.5) / n as f64)?;
    }
    Some(s / n as f64)
}

/// First x with y > threshold.
pub fn first_above(points: &[(f64, f64)], threshold: f64) -> Option<f64> {
    points.iter().find(|p| p.1 > threshold).map(|p| p.0)
}

fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Option<Vec<f64>> {
    let i = header.iter().position(|h| h == name)?;
    Some(rows.iter().map(|r| r[i]).collect())
}

/// Write the figures into `out` and return the validation numbers.
pub fn write_all<const D: usize>(
    case: &Case,
    rows: &[Vec<f64>],
    _snapshots: &[(f64, String)],
    out: &Path,
    kernel: &Kernel<D>,
) -> Result<Validation, Error> {
    let header = super::probes::header(case);
    let mut v = Validation::default();
    let t = column(&header, rows, "T").unwrap_or_default();
    let z = column(&header, rows, "front_scaled").unwrap_or_default();
    let front: Vec<(f64, f64)> = t.iter().copied().zip(z.iter().copied()).collect();
    let mut chart = Chart::new(
        format!("{}: surge front", case.file.name),
        format!("T = t·√({}g/L)", case.file.scaling.time_factor),
        "Z = x_front / L",
    );
    chart
        .series
        .push(Series::line("SPH", front.clone()).with_color(0));
    v.front_at_t2 = interpolate(&front, 2.0);
    if case.file.scaling.time_factor == 2.0 {
        let exp = parse_data(KOSHIZUKA_OKA);
        let errs: Vec<f64> = exp
            .iter()
            .filter(|p| p.0 >= 1.0)
            .filter_map(|p| interpolate(&front, p.0).map(|s| (s - p.1).abs() / p.1))
            .collect();
        v.front_max_relative_error = errs.iter().copied().reduce(f64::max);
        chart.series.push(
            Series::points("Koshizuka & Oka 1996", exp)
                .with_color(1)
                .with_style(Style::Points(4)),
        );
    }
    chart.save(&out.join("front"))?;
    if let Some(p1) = column(&header, rows, "P_P1") {
        let sim: Vec<(f64, f64)> = t.iter().copied().zip(p1).collect();
        let mut exp = parse_data(BUCHNER);
        exp.sort_by(|a, b| a.0.total_cmp(&b.0));
        v.p1_impact_time = first_above(&sim, IMPACT_THRESHOLD);
        v.p1_impact_time_experiment = first_above(&exp, IMPACT_THRESHOLD);
        v.p1_plateau_mean = mean_over(&sim, PLATEAU);
        v.p1_plateau_mean_experiment = mean_over(&exp, PLATEAU);
        let mut chart = Chart::new(
            format!("{}: pressure at P1", case.file.name),
            "T = t·√(g/H)",
            "P = p / (ρ g H)",
        );
        chart.series.push(Series::line("SPH", sim).with_color(0));
        chart.series.push(
            Series::points("Buchner 2002", exp)
                .with_color(1)
                .with_style(Style::Points(3)),
        );
        chart.save(&out.join("pressure_p1"))?;
    }
    let fig = out.join("fig_moments.csv");
    if fig.exists() {
        let (slope, expected) = moments_figures(&fig, out, kernel)?;
        v.fig5_slope = Some(slope);
        v.fig5_expected_slope = Some(expected);
    }
    Ok(v)
}

/// Fig. 5 and Fig. 6 from the moments snapshot `fig_moments.csv` (columns x, y, m10, m01,
/// surface, refine; fluid particles, 2D projection x–y for 3D). Returns (fitted, expected) slope.
fn moments_figures<const D: usize>(
    path: &Path,
    out: &Path,
    kernel: &Kernel<D>,
) -> Result<(f64, f64), Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .filter_map(|s| s.parse().ok())
                .collect::<Vec<f64>>()
        })
        .filter(|r| r.len() == 6)
        .collect();
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r[3], r[2])).collect();
    let (sxy, sxx) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 * p.1, b + p.0 * p.0));
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let expected = kernel.consistency_factor();
    let (lo, hi) = pts
        .iter()
        .fold((0.0f64, 0.0f64), |(l, h), p| (l.min(p.0), h.max(p.0)));
    let mut chart = Chart::new(
        "Fig. 5: M[1][0] = Σ V ∂ₓW against M[0][1] = −Σ V rˣ W",
        "M[0][1] (m)",
        "M[1][0] (1/m)",
    );
    chart
        .series
        .push(Series::points("fluid particles", pts).with_color(0));
    chart.series.push(
        Series::line(
            format!("fit, slope {slope:.4e} 1/m²"),
            vec![(lo, slope * lo), (hi, slope * hi)],
        )
        .with_color(1),
    );
    chart.series.push(
        Series::line(
            format!("c_K/h² = {expected:.4e} 1/m²"),
            vec![(lo, expected * lo), (hi, expected * hi)],
        )
        .with_color(2)
        .with_style(Style::ThinLine),
    );
    chart.save(&out.join("fig5_m10_vs_m01"))?;
    let select = |f: &dyn Fn(&Vec<f64>) -> bool| -> Vec<(f64, f64)> {
        rows.iter().filter(|r| f(r)).map(|r| (r[0], r[1])).collect()
    };
    let mut chart = Chart::new("Fig. 6: particles marked for refinement", "x (m)", "y (m)");
    chart.series.push(
        Series::points("interior", select(&|r| r[4] == 0.0 && r[5] == 0.0))
            .with_color(7)
            .with_style(Style::Points(1)),
    );
    chart.series.push(
        Series::points("free surface", select(&|r| r[4] != 0.0))
            .with_color(0)
            .with_style(Style::Points(2)),
    );
    chart.series.push(
        Series::points("marked for refinement", select(&|r| r[5] != 0.0))
            .with_color(3)
            .with_style(Style::Points(3)),
    );
    chart.equal_aspect = true;
    chart.save(&out.join("fig6_refinement"))?;
    Ok((slope, expected))
}

/// The `reproduce` report section of a finished run.
pub fn section(case: &Case, s: &RunSummary, out: &Path) -> Result<Section, Error> {
    let mut sec = Section::new(format!("WCSPH run: {}", case.file.name));
    let v = &s.validation;
    let f = |x: Option<f64>| x.map_or("–".to_string(), |x| format!("{x:.4}"));
    let mut md = String::new();
    let _ = writeln!(
        md,
        "H/dx = {}, dx = {:.4e} m, h = {:.4e} m ({}), {} fluid + {} wall particles, {} steps to t = {:.4} s in {:.1} s ({:.3e} particle-steps/s).\n",
        case.file.discretization.resolution,
        s.spacing,
        s.support_radius,
        s.kernel,
        s.n_fluid,
        s.n_wall,
        s.steps,
        s.time,
        s.wall_time,
        s.particle_steps_per_second
    );
    let _ = writeln!(md, "| quantity | simulation | experiment |\n|---|---|---|");
    let _ = writeln!(
        md,
        "| front: max rel. error vs Koshizuka–Oka (T ≥ 1) | {} | – |",
        f(v.front_max_relative_error)
    );
    let _ = writeln!(md, "| front Z at T = 2 | {} | – |", f(v.front_at_t2));
    let _ = writeln!(
        md,
        "| P1 first impact T | {} | {} |",
        f(v.p1_impact_time),
        f(v.p1_impact_time_experiment)
    );
    let _ = writeln!(
        md,
        "| P1 plateau mean (3.2 ≤ T ≤ 5.3) | {} | {} |",
        f(v.p1_plateau_mean),
        f(v.p1_plateau_mean_experiment)
    );
    let _ = writeln!(
        md,
        "| Fig. 5 slope (1/m²) | {} | c_K/h² = {} |",
        f(v.fig5_slope),
        f(v.fig5_expected_slope)
    );
    sec.markdown = md;
    for (file, caption) in [
        ("front.png", "Surge front"),
        ("pressure_p1.png", "Pressure at P1 against Buchner (2002)"),
        ("fig5_m10_vs_m01.png", "Fig. 5: M[1][0] against M[0][1]"),
        (
            "fig6_refinement.png",
            "Fig. 6: particles marked for refinement (surface particles in their own colour)",
        ),
    ] {
        if out.join(file).exists() {
            sec.figures.push((out.join(file), caption.to_string()));
        }
    }
    Ok(sec)
}
