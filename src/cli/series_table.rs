//! What a series run keeps of each snapshot ([`Summary`]), and `series.csv` and `series.png`
//! made of it.

use crate::io::{Column, Table};
use crate::plot::{Chart, LegendPosition, Series};
use std::path::Path;

/// The quantiles of det_err and λ_min in series.csv (as fractions, named q05, q50, q95).
pub const QUANTILES: [f64; 3] = [0.05, 0.5, 0.95];

/// Which command runs the series (what series.csv and the figure hold).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `moments`: counts and quantiles.
    Moments,
    /// `classify`: also the flags.
    Classify,
}

/// What series.csv keeps of one snapshot.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Particles of the snapshot (the output's rows).
    pub particles: usize,
    /// The criterion's flags (its column names) and how many particles have each; empty for
    /// `moments`.
    pub flags: Vec<(&'static str, usize)>,
    /// det_err at [`QUANTILES`].
    pub det_err: [f64; 3],
    /// λ_min at [`QUANTILES`].
    pub lambda_min: [f64; 3],
}

impl Summary {
    /// The count of a snapshot's particles and, with `stats` (a series), the quantiles of its
    /// diagnostics (NaN without); no flags.
    pub fn of(diag: &crate::moments::Diagnostics, stats: bool) -> Self {
        let q = |v: &[f64]| if stats { quantiles(v) } else { [f64::NAN; 3] };
        Self {
            particles: diag.len(),
            flags: Vec::new(),
            det_err: q(&diag.det_err),
            lambda_min: q(&diag.lambda_min),
        }
    }
}

/// The [`QUANTILES`] of the finite values (linear between order statistics, as NumPy's
/// default): q = v[(n − 1)·p] interpolated; NaN when no value is finite.
pub fn quantiles(values: &[f64]) -> [f64; 3] {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    QUANTILES.map(|p| {
        if v.is_empty() {
            return f64::NAN;
        }
        let pos = (v.len() - 1) as f64 * p;
        let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
        v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
    })
}

/// The quantile's column suffix: `q05`, `q50`, `q95`.
fn suffix(p: f64) -> String {
    format!("q{:02}", (p * 100.0).round() as u32)
}

/// Write `series.csv`: `time`, `particles`, per flag its count and `<flag>_fraction`
/// (classify), then det_err and λ_min at [`QUANTILES`]; one row per snapshot done.
pub fn write_csv(path: &Path, rows: &[(f64, Summary)], kind: Kind) -> anyhow::Result<()> {
    let mut table = Table::default();
    table.push("time", Column::F64(rows.iter().map(|r| r.0).collect()));
    let count = |n: usize| {
        u32::try_from(n)
            .map_err(|_| anyhow::anyhow!("{n} particles exceed the u32 columns of series.csv"))
    };
    table.push(
        "particles",
        Column::U32(
            rows.iter()
                .map(|r| count(r.1.particles))
                .collect::<anyhow::Result<_>>()?,
        ),
    );
    if kind == Kind::Classify
        && let Some((_, first)) = rows.first()
    {
        for (f, (name, _)) in first.flags.iter().enumerate() {
            let counts: Vec<usize> = rows.iter().map(|r| r.1.flags[f].1).collect();
            table.push(
                *name,
                Column::U32(
                    counts
                        .iter()
                        .map(|&c| count(c))
                        .collect::<anyhow::Result<_>>()?,
                ),
            );
            table.push(
                format!("{name}_fraction"),
                Column::F64(
                    rows.iter()
                        .map(|r| fraction(r.1.flags[f].1, r.1.particles))
                        .collect(),
                ),
            );
        }
    }
    for (k, &p) in QUANTILES.iter().enumerate() {
        let q = rows.iter().map(|r| r.1.det_err[k]).collect();
        table.push(format!("det_err_{}", suffix(p)), Column::F64(q));
    }
    for (k, &p) in QUANTILES.iter().enumerate() {
        let q = rows.iter().map(|r| r.1.lambda_min[k]).collect();
        table.push(format!("lambda_min_{}", suffix(p)), Column::F64(q));
    }
    crate::io::write_table(path, &table.view())?;
    Ok(())
}

fn fraction(count: usize, n: usize) -> f64 {
    if n == 0 { 0.0 } else { count as f64 / n as f64 }
}

/// The line printed for a snapshot done.
pub fn line(input: &Path, s: &Summary, output: &Path) -> String {
    let mut text = format!("{}: {} particles", input.display(), s.particles);
    for (name, count) in &s.flags {
        if matches!(*name, "refine" | "free_surface") {
            let percent = 100.0 * fraction(*count, s.particles);
            text.push_str(&format!(", {name} {count} ({percent:.2} %)"));
        }
    }
    format!("{text} -> {}", output.display())
}

/// `stem.png`/`.svg`: classify's flag fractions against time, or moments' det_err quantiles.
pub fn figure(stem: &Path, rows: &[(f64, Summary)], kind: Kind, index: bool) -> anyhow::Result<()> {
    let x = if index { "snapshot (index)" } else { "time" };
    let mut chart = match kind {
        Kind::Classify => {
            let mut c = Chart::new(
                "Flagged particles over the series",
                x,
                "fraction of particles",
            );
            c.y_range = Some((-0.02, 1.4)); // room for the legend above 1
            let names = rows.first().map(|r| r.1.flags.clone()).unwrap_or_default();
            for (f, (name, _)) in names.iter().enumerate() {
                let pts = rows
                    .iter()
                    .map(|(t, s)| (*t, fraction(s.flags[f].1, s.particles)))
                    .collect();
                c.series.push(Series::line(*name, pts).with_color(f));
            }
            c
        }
        Kind::Moments => {
            let mut c = Chart::new("det_err over the series", x, "det_err quantile");
            for (k, &p) in QUANTILES.iter().enumerate() {
                let pts = rows.iter().map(|(t, s)| (*t, s.det_err[k])).collect();
                c.series
                    .push(Series::line(format!("{:.0} %", 100.0 * p), pts).with_color(k));
            }
            c
        }
    };
    chart.legend_position = LegendPosition::UpperRight;
    chart.save(stem)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::quantiles;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        // 0..=100: the p-quantile is 100 p exactly
        let v: Vec<f64> = (0..=100).rev().map(f64::from).collect();
        assert_eq!(quantiles(&v), [5.0, 50.0, 95.0]);
        // NaN is left out; two values: 1 + 0.05, 1.5, 1.95
        let q = quantiles(&[2.0, f64::NAN, 1.0]);
        assert!((q[0] - 1.05).abs() < 1e-15 && q[1] == 1.5 && (q[2] - 1.95).abs() < 1e-15);
        assert!(quantiles(&[f64::NAN]).iter().all(|q| q.is_nan()));
    }
}
