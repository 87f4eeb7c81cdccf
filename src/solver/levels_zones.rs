//! The history of zones placed as the flow goes (`[adaptivity] trigger = "criterion"`, …):
//! `zones.csv`, one row per placement and level (time, level, flagged particles of the level
//! below, blocks, boxes, the blocks' measure in m^D), and `zones.{png,svg}`, each level's zone
//! measure against time.

use crate::error::Error;
use crate::plot::{Chart, Series, Style};
use crate::solver::levels::placement::ZoneRecord;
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
