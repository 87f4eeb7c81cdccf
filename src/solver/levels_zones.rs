//! The history of zones placed as the flow goes (`[adaptivity] trigger = "criterion"`, …):
//! `zones.csv`, one row per placement and level (time, level, flagged particles of the level
//! below, blocks, boxes, the blocks' measure in m^D), and `zones.{png,svg}`, each level's zone
//! measure against time; and the placer of a resumed run.

use super::levels_checkpoint::SavedPlacement;
use crate::case::Case;
use crate::error::Error;
use crate::plot::{Chart, Series, Style};
use crate::solver::levels::placement::{Placer, ZoneRecord};
use crate::solver::levels::zone::Zones;
use crate::solver::levels::{Level, build};
use std::io::Write;
use std::path::Path;

/// The header of `zones.csv`.
pub const HEADER: &str = "time,level,flagged,blocks,boxes,measure";

/// Write `<out>/zones.csv` from `history` (atomically).
pub fn write_csv(history: &[ZoneRecord], out: &Path) -> Result<(), Error> {
    crate::io::atomic_write(&out.join("zones.csv"), |w| {
        writeln!(w, "{HEADER}")?;
        for r in history {
            writeln!(
                w,
                "{},{},{},{},{},{}",
                r.time, r.level, r.flagged, r.blocks, r.boxes, r.measure
            )?;
        }
        Ok(())
    })
}

/// Write `<out>/zones.png` and `.svg`: the measure (m^D) of each level's zone against time;
/// `name` titles the chart, `dim` names the unit.
pub fn write_figure(
    history: &[ZoneRecord],
    name: &str,
    dim: usize,
    out: &Path,
) -> Result<(), Error> {
    let unit = if dim == 2 {
        "zone area (m²)"
    } else {
        "zone volume (m³)"
    };
    let mut chart = Chart::new(format!("{name}: zones placed by the flow"), "t (s)", unit);
    let finest = history.iter().map(|r| r.level).max().unwrap_or(0);
    for level in 1..=finest {
        let points: Vec<(f64, f64)> = history
            .iter()
            .filter(|r| r.level == level)
            .map(|r| (r.time, r.measure))
            .collect();
        chart.series.push(
            Series::line(format!("level {level}"), points)
                .with_color(usize::from(level))
                .with_style(Style::Line),
        );
    }
    chart.save(&out.join("zones"))
}

/// The placer of `case` continuing from the checkpoint's `saved` placement (at `path`), with
/// each fine level's zone in `zones` rebuilt from its saved blocks; `None` for fixed boxes.
/// Fails when the checkpoint and the case disagree on whether or how many levels are placed.
pub(super) fn restored_placer<const D: usize>(
    case: &Case,
    saved: Option<SavedPlacement<'_, D>>,
    levels: &[Level<D>],
    zones: &mut Zones<D>,
    path: &Path,
) -> Result<Option<Placer<D>>, Error> {
    let Some(mut p) = build::placer::<D>(case, zones.n_levels())? else {
        return Ok(None);
    };
    let saved = saved.ok_or_else(|| {
        Error::InvalidInput(format!(
            "{}: the checkpoint has fixed zones, the case places them; resume with the case it was written for",
            path.display()
        ))
    })?;
    if saved.blocks.len() != p.blocks.len() {
        return Err(Error::InvalidInput(format!(
            "{}: the checkpoint places {} levels, the case {}",
            path.display(),
            saved.blocks.len(),
            p.blocks.len()
        )));
    }
    p.next_update = saved.next_update;
    p.blocks = saved.blocks.into_owned();
    p.history = saved.history.into_owned();
    for l in 1..zones.n_levels() {
        let (h, dx) = (
            levels[l].solver.params.support_radius,
            levels[l - 1].spacing,
        );
        zones.zones[l - 1] = p.zone(l, h, dx).0;
    }
    Ok(Some(p))
}
