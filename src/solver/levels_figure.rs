//! `levels.{png,svg}`: the fluid particles of every resolution level over one state, coloured by
//! level, with the passive particles in grey and the zones' boxes outlined.
//!
//! In 2D the chart is the x–y plane. In 3D it is a slab one base spacing thick, centred on the
//! y-middle of the finest zone's first box (of the domain's fluid when there is no zone), seen
//! along y: x across, z up.

use crate::error::Error;
use crate::plot::{Chart, LegendPosition, Series, Style};
use crate::solver::levels::Levels;
use crate::solver::levels::zone::Aabb;
use std::path::Path;

/// Palette index of the passive particles (grey) and of the walls and zone outlines (black).
const PASSIVE: usize = 8;
const OUTLINE: usize = 7;

/// Write `<out>/levels.png` and `.svg` for the state `lv` at its time; `name` titles the chart.
pub fn write<const D: usize>(lv: &Levels<D>, name: &str, out: &Path) -> Result<(), Error> {
    let (ax, ay) = (0, D - 1);
    let slab = slab(lv);
    let keep = |x: &[f64; D]| slab.is_none_or(|(c, w)| (x[1] - c).abs() <= 0.5 * w);
    let plane = if D == 3 {
        let (c, w) = slab.unwrap_or_default();
        format!(", slab |y − {c:.3}| ≤ {:.4} m", 0.5 * w)
    } else {
        String::new()
    };
    let mut chart = Chart::new(
        format!("{name}: resolution levels at t = {:.3} s{plane}", lv.time()),
        "x (m)",
        if D == 3 { "z (m)" } else { "y (m)" },
    );
    chart.equal_aspect = true;
    chart.legend_position = LegendPosition::UpperLeft;
    let mut walls = Vec::new();
    let mut passive = Vec::new();
    let mut active: Vec<Vec<(f64, f64)>> = vec![Vec::new(); lv.levels.len()];
    for (l, level) in lv.levels.iter().enumerate() {
        let p = &level.solver.particles;
        for a in 0..p.len() {
            let x = &p.position[a];
            if !keep(x) {
                continue;
            }
            let point = (x[ax], x[ay]);
            if p.is_wall[a] {
                if l == 0 {
                    walls.push(point);
                }
            } else if lv.is_active(l, a) {
                active[l].push(point);
            } else {
                passive.push(point);
            }
        }
    }
    chart.series.push(
        Series::points("", walls)
            .with_color(OUTLINE)
            .with_style(Style::Points(1)),
    );
    chart.series.push(
        Series::points(format!("passive ({})", passive.len()), passive)
            .with_color(PASSIVE)
            .with_style(Style::Points(1)),
    );
    for (l, pts) in active.into_iter().enumerate() {
        let radius = [3, 2, 1][l.min(2)];
        chart.series.push(
            Series::points(format!("level {l} active ({})", pts.len()), pts)
                .with_color(l)
                .with_style(Style::Points(radius)),
        );
    }
    let bounds = chart.series.iter().flat_map(|s| s.points.iter()).fold(
        [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
        |[x0, x1, y0, y1], &(x, y)| [x0.min(x), x1.max(x), y0.min(y), y1.max(y)],
    );
    for zone in &lv.zones.zones {
        for b in &zone.boxes {
            chart.series.push(
                Series::line("", outline(b, ax, ay, bounds))
                    .with_color(OUTLINE)
                    .with_style(Style::ThinLine),
            );
        }
    }
    chart.save(&out.join("levels"))
}

/// In 3D, the slab (centre y, thickness) the chart shows; None in 2D.
fn slab<const D: usize>(lv: &Levels<D>) -> Option<(f64, f64)> {
    if D != 3 {
        return None;
    }
    let thickness = lv.levels[0].spacing;
    let centre = match lv.zones.zones.last().and_then(|z| z.boxes.first()) {
        Some(b) => 0.5 * (b.min[1] + b.max[1]),
        None => {
            let p = &lv.levels[0].solver.particles;
            let ys = (0..p.len())
                .filter(|&a| !p.is_wall[a])
                .map(|a| p.position[a][1]);
            let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                (lo.min(y), hi.max(y))
            });
            if lo.is_finite() { 0.5 * (lo + hi) } else { 0.0 }
        }
    };
    Some((centre, thickness))
}

/// The closed outline of a box's projection on the axes (ax, ay), clipped to `bounds`
/// (x min, x max, y min, y max: the particles drawn) so that a box reaching past the walls
/// does not widen the chart.
fn outline<const D: usize>(b: &Aabb<D>, ax: usize, ay: usize, bounds: [f64; 4]) -> Vec<(f64, f64)> {
    let clip = |v: f64, lo: f64, hi: f64| if lo <= hi { v.clamp(lo, hi) } else { v };
    let x0 = clip(b.min[ax], bounds[0], bounds[1]);
    let x1 = clip(b.max[ax], bounds[0], bounds[1]);
    let y0 = clip(b.min[ay], bounds[2], bounds[3]);
    let y1 = clip(b.max[ay], bounds[2], bounds[3]);
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
}
