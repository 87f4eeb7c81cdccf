//! Figures of a run: surge front against Koshizuka & Oka (1996), wall pressure P1 against
//! Buchner (2002), the paper's Fig. 5 (`M[1][0]` against `M[0][1]` with a fit) and Fig. 6 (a
//! snapshot with the particles marked for refinement and the surface particles). The numbers
//! they show are computed in [`super::validation`].

use super::summary::RunSummary;
use super::validation::{self, Validation};
use crate::case::{Case, Experiment};
use crate::error::Error;
use crate::kernel::Kernel;
use crate::plot::{Chart, Series, Style};
use crate::report::Section;
use std::fmt::Write as _;
use std::path::Path;

/// Write the figures into `out` and return the validation numbers
/// ([`super::validation::measure`], with the Fig. 5 slopes).
pub fn write_all<const D: usize>(
    case: &Case,
    rows: &[Vec<f64>],
    _snapshots: &[(f64, String)],
    out: &Path,
    kernel: &Kernel<D>,
) -> Result<Validation, Error> {
    let header = super::probes::header(case);
    let mut v = validation::measure(case, &header, rows);
    let mut chart = Chart::new(
        format!("{}: surge front", case.file.name),
        format!("T = t·√({}g/L)", case.file.scaling.time_factor),
        "Z = x_front / L",
    );
    chart
        .series
        .push(Series::line("SPH", validation::front(&header, rows)).with_color(0));
    if let Some(e) = case.file.experiment {
        let label = match e {
            Experiment::KoshizukaOka1996 => "Koshizuka & Oka 1996",
        };
        chart.series.push(
            Series::points(label, validation::experiment_data(e))
                .with_color(1)
                .with_style(Style::Points(4)),
        );
    }
    chart.save(&out.join("front"))?;
    if let Some(sim) = validation::p1(&header, rows) {
        let mut chart = Chart::new(
            format!("{}: pressure at P1", case.file.name),
            "T = t·√(g/H)",
            "P = p / (ρ g H)",
        );
        chart.series.push(Series::line("SPH", sim).with_color(0));
        chart.series.push(
            Series::points("Buchner 2002", validation::buchner())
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
    let slope = validation::slope_through_origin(&pts);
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

/// Fluid rows x, y (first and last axis), M[1][0], M[0][1], surface, refine for Figs. 5–6.
pub(crate) fn write_moments_data<const D: usize>(
    p: &super::Particles<D>,
    diag: &crate::moments::Diagnostics,
    flags: &super::output::Flags,
    path: &Path,
) -> Result<(), Error> {
    crate::io::atomic_write(path, |w| {
        use std::io::Write;
        writeln!(w, "x,y,m10,m01,surface,refine")?;
        for a in (0..p.len()).filter(|&a| !p.is_wall[a]) {
            let x = p.position[a];
            writeln!(
                w,
                "{},{},{},{},{},{}",
                x[0],
                x[D - 1],
                diag.m(a, 1, 0),
                diag.m(a, 0, 1),
                flags.surface[a],
                flags.refine[a]
            )?;
        }
        Ok(())
    })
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
