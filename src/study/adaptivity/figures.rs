//! Figures of `study adaptivity`: error against cost (one marker per run), the P1 and front
//! series of every run over each other, and snapshots of the adaptive run and the controls
//! coloured by refinement level (where did the criterion put resolution?).

use super::measures::{series, snapshot_near, snapshot_times};
use super::table::{label, mean_error};
use super::{Flow, Role, Study};
use crate::error::Error;
use crate::plot::{Chart, LegendPosition, Series, Style, save_grid};
use crate::solver::validation::{KOSHIZUKA_OKA, buchner, parse_data};
use std::path::{Path, PathBuf};

/// Write every figure into `out`; returns (PNG path, caption) pairs.
pub fn write_all(study: &Study, out: &Path) -> Result<Vec<(PathBuf, String)>, Error> {
    let mut figs = Vec::new();
    pareto(study, out, &mut figs)?;
    overlays(study, out, &mut figs)?;
    levels(study, out, &mut figs)?;
    Ok(figs)
}

/// Pareto: the mean gated error against particle-steps, one marker per run.
fn pareto(study: &Study, out: &Path, figs: &mut Vec<(PathBuf, String)>) -> Result<(), Error> {
    let reference = study.reference();
    let mut pareto = Chart::new(
        "Error against cost",
        "log₁₀ particle-steps",
        "mean error of the gated measures (%)",
    );
    for (k, run) in study.runs.iter().enumerate() {
        if std::ptr::eq(run, reference) {
            continue;
        }
        if let Some(e) = mean_error(run, reference) {
            pareto.series.push(
                Series::points(
                    label(run, study.base),
                    vec![(run.measures.particle_steps.log10(), 100.0 * e)],
                )
                .with_color(k)
                .with_style(Style::Points(6)),
            );
        }
    }
    let path = out.join("adaptivity_pareto");
    pareto.save(&path)?;
    figs.push((
        path.with_extension("png"),
        "Mean error of the gated measures (fronts, P1 impact) against the reference, against the cost in particle-steps".into(),
    ));
    Ok(())
}

/// The surge front and P1 of every run over each other, with the experiments.
fn overlays(study: &Study, out: &Path, figs: &mut Vec<(PathBuf, String)>) -> Result<(), Error> {
    let scale = match study.flow {
        Flow::Colagrossi => "T = t·√(g/H)",
        Flow::Koshizuka => "T = t·√(2g/L)",
    };
    let mut front = Chart::new("Surge front", scale, "Z = x_front / L");
    front.legend_position = LegendPosition::LowerRight;
    let mut p1 = Chart::new("Pressure at P1", scale, "P = p / (ρ g H)");
    p1.legend_position = LegendPosition::UpperLeft;
    for (k, run) in study.runs.iter().enumerate() {
        let style = if matches!(run.role, Role::Adaptive) {
            Style::Line
        } else {
            Style::ThinLine
        };
        let z = series(&run.dir, "front_scaled")?;
        front.series.push(
            Series::line(label(run, study.base), z)
                .with_color(k)
                .with_style(style),
        );
        let p = series(&run.dir, "P_P1")?;
        if !p.is_empty() {
            p1.series.push(
                Series::line(label(run, study.base), p)
                    .with_color(k)
                    .with_style(style),
            );
        }
    }
    if study.flow == Flow::Koshizuka {
        front.series.push(
            Series::points("Koshizuka & Oka 1996", parse_data(KOSHIZUKA_OKA))
                .with_color(9)
                .with_style(Style::Points(4)),
        );
    }
    let path = out.join("adaptivity_front");
    front.save(&path)?;
    figs.push((
        path.with_extension("png"),
        "Surge front of every run".into(),
    ));
    if !p1.series.is_empty() {
        p1.series.push(
            Series::points("Buchner 2002", buchner())
                .with_color(9)
                .with_style(Style::Points(2)),
        );
        let path = out.join("adaptivity_p1");
        p1.save(&path)?;
        figs.push((
            path.with_extension("png"),
            "Pressure at P1 of every run".into(),
        ));
    }
    Ok(())
}

/// Snapshots of the adaptive run and the controls coloured by refinement level.
fn levels(study: &Study, out: &Path, figs: &mut Vec<(PathBuf, String)>) -> Result<(), Error> {
    let mut charts = Vec::new();
    let times = snapshot_times(study.flow);
    for run in &study.runs {
        let shown = match run.role {
            Role::Adaptive => times.to_vec(),
            Role::Band(_) | Role::Random(_) | Role::Vorticity(_) => vec![times[0]],
            _ => vec![],
        };
        for t in shown {
            if let Some(c) = level_chart(&run.dir, t, &label(run, study.base))? {
                charts.push(c);
            }
        }
    }
    if !charts.is_empty() {
        let path = out.join("adaptivity_levels");
        save_grid(
            &charts,
            2,
            "Fluid particles by refinement level (0: base mass m₀, 1: m₀/4, 2: m₀/16)",
            &path,
            (900, 520),
        )?;
        figs.push((
            path.with_extension("png"),
            "Where the resolution went: the adaptive run at two times and the controls".into(),
        ));
    }
    Ok(())
}

/// The snapshot of `dir` nearest to T = `t` as a scatter chart by level; None without one.
fn level_chart(dir: &Path, t: f64, what: &str) -> Result<Option<Chart>, Error> {
    let Some((time, file)) = snapshot_near(dir, t)? else {
        return Ok(None);
    };
    let set = crate::io::vtk_xml::read(&file)?;
    let get = |name: &str| set.arrays.iter().find(|a| a.name == name);
    let (Some(wall), Some(level)) = (get("wall"), get("level")) else {
        return Ok(None);
    };
    let mut chart = Chart::new(format!("{what}, T = {time:.2}"), "x (m)", "y (m)");
    chart.equal_aspect = true;
    for l in 0..=2u32 {
        let pts: Vec<(f64, f64)> = (0..set.points.len())
            .filter(|&a| wall.values[a] == 0.0 && level.values[a] as u32 == l)
            .map(|a| (set.points[a][0], set.points[a][1]))
            .collect();
        chart.series.push(
            Series::points(format!("level {l} ({})", pts.len()), pts)
                .with_color(l as usize)
                .with_style(Style::Points(if l == 0 { 3 } else { 1 })),
        );
    }
    let walls: Vec<(f64, f64)> = (0..set.points.len())
        .filter(|&a| wall.values[a] != 0.0)
        .map(|a| (set.points[a][0], set.points[a][1]))
        .collect();
    chart.series.push(
        Series::points("", walls)
            .with_color(7)
            .with_style(Style::Points(1)),
    );
    Ok(Some(chart))
}
