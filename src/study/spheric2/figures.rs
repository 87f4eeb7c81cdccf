//! The study's figures: the compared series over the experiment's, and side views of the
//! finest run coloured by the paper's criterion.

use super::{Quantities, Run, SNAPSHOT_TIMES};
use crate::error::Error;
use crate::plot::{Chart, Series, Style, save_grid};
use std::path::{Path, PathBuf};

/// H2, H4, P1 and P3 of every run over the experiment's, one panel each.
pub(super) fn series_figure(
    out: &Path,
    runs: &[Run],
    exp: &Quantities,
) -> Result<(PathBuf, String), Error> {
    let mut charts = Vec::new();
    for k in 0..4 {
        let unit = if k < 2 { "height (m)" } else { "pressure (Pa)" };
        let mut c = Chart::new(super::LABELS[k], "t (s)", unit);
        c.series.push(
            Series::line("Kleefsman et al. 2005", exp[k].clone())
                .with_color(7)
                .with_style(Style::Points(1)),
        );
        for (i, (_, m, sim)) in runs.iter().enumerate() {
            c.series.push(
                Series::line(format!("SPH, H/dx = {}", m.resolution), sim[k].clone()).with_color(i),
            );
        }
        charts.push(c);
    }
    let stem = out.join("spheric2_series");
    save_grid(
        &charts,
        2,
        "SPHERIC Test 2 against the experiment",
        &stem,
        (1400, 1000),
    )?;
    Ok((
        stem.with_extension("png"),
        "H2, H4 (water heights) and P1, P3 (box pressures) against Kleefsman et al. (2005)".into(),
    ))
}

/// Side views (x–z) of the fluid at [`SNAPSHOT_TIMES`], coloured by the criterion's flags
/// (surface, refine, neither); `None` without snapshots.
pub(super) fn snapshot_figure(out: &Path, dir: &Path) -> Result<Option<(PathBuf, String)>, Error> {
    let mut charts = Vec::new();
    for t in SNAPSHOT_TIMES {
        let Some(path) = snapshot_at(dir, t)? else {
            continue;
        };
        let set = crate::io::vtk_xml::read(&path)?;
        let get = |name: &str| set.arrays.iter().find(|a| a.name == name);
        let (Some(wall), Some(surface), Some(refine)) =
            (get("wall"), get("surface"), get("refine"))
        else {
            continue;
        };
        let mut groups: [Vec<(f64, f64)>; 3] = Default::default();
        for a in 0..set.points.len() {
            if wall.values[a] != 0.0 {
                continue;
            }
            let g = if surface.values[a] != 0.0 {
                0
            } else if refine.values[a] != 0.0 {
                1
            } else {
                2
            };
            groups[g].push((set.points[a][0], set.points[a][2]));
        }
        let mut c = Chart::new(format!("t = {t} s"), "x (m)", "z (m)");
        c.equal_aspect = true;
        c.x_range = Some((0.0, 3.22));
        c.y_range = Some((0.0, 1.0));
        for (g, label) in [(2, "neither"), (0, "free surface"), (1, "refine")] {
            c.series.push(
                Series::points(
                    format!("{label} ({})", groups[g].len()),
                    std::mem::take(&mut groups[g]),
                )
                .with_color(g)
                .with_style(Style::Points(1)),
            );
        }
        charts.push(c);
    }
    if charts.is_empty() {
        return Ok(None);
    }
    let stem = out.join("spheric2_criterion");
    save_grid(
        &charts,
        1,
        "The paper's criterion in 3D (side view)",
        &stem,
        (1800, 650),
    )?;
    Ok(Some((
        stem.with_extension("png"),
        "Side view of the finest run, fluid particles coloured by the criterion's flags".into(),
    )))
}

/// The snapshot file of `dir` at time `t` (s) by its `snapshots.pvd` entry; `None` without one
/// within half a millisecond.
fn snapshot_at(dir: &Path, t: f64) -> Result<Option<PathBuf>, Error> {
    let Ok(text) = std::fs::read_to_string(dir.join("snapshots.pvd")) else {
        return Ok(None);
    };
    for l in text.lines() {
        let attr = |name: &str| {
            let start = l.find(&format!("{name}=\""))? + name.len() + 2;
            let end = start + l[start..].find('"')?;
            Some(l[start..end].to_string())
        };
        if let (Some(ts), Some(file)) = (attr("timestep"), attr("file"))
            && ts.parse::<f64>().is_ok_and(|x| (x - t).abs() < 5e-4)
        {
            return Ok(Some(dir.join(file)));
        }
    }
    Ok(None)
}
