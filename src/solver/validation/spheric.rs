//! SPHERIC Benchmark Test 2 (Kleefsman et al. 2005, J. Comput. Phys. 206:363–393): the
//! measured series (`cases/data/spheric_test2_kleefsman_2005.csv`: water heights H2, H4 and
//! pressures P1, P3 at about 1 kHz, 0–7.39 s, unfiltered) and the measures a run is compared by.
//!
//! Every measure takes series of (t in s, value) sorted by t, simulated and measured alike:
//! * [`arrival_time`]: the first t with value > a threshold ([`HEIGHT_ARRIVAL`] for H2,
//!   [`PRESSURE_ARRIVAL`] for P1 and P3);
//! * [`compare_windows`]: the mean absolute difference of the series' [`WINDOW`] window means,
//!   over [`HEIGHT_SPAN`] for heights and [`PRESSURE_SPAN`] for pressures (after the first
//!   impact), with the experiment's mean over the same windows (for a relative measure);
//! * [`peak`]: the maximum and its time, of the raw series or of its [`moving_average`];
//! * the impact ([`impact`]): the first impact's peak (the maximum within [`IMPACT_WINDOW`] of
//!   the arrival), its rise time ([`rise`], 10–90 % of that peak on its rising flank) and the
//!   impulse ∫ p dt over [`IMPULSE_SPAN`] ([`impulse`]).

use std::fmt;

/// The measured series, compiled in (comment lines start with #, then one header line).
pub const KLEEFSMAN: &str = include_str!("../../../cases/data/spheric_test2_kleefsman_2005.csv");

/// Water height (m) above which a gauge counts as wet (H2's arrival).
pub const HEIGHT_ARRIVAL: f64 = 0.01;
/// Pressure (Pa) above which a sensor counts as hit (P1's and P3's arrival; the measured
/// pressures read within about ±90 Pa before the impact).
pub const PRESSURE_ARRIVAL: f64 = 500.0;
/// Width (s) of the windows whose means are compared.
pub const WINDOW: f64 = 0.25;
/// Span (s) over which heights are compared.
pub const HEIGHT_SPAN: (f64, f64) = (0.0, 6.0);
/// Span (s) over which pressures are compared (from just after the first impact).
pub const PRESSURE_SPAN: (f64, f64) = (0.5, 6.0);

/// How long after the arrival (s) the first impact's peak is looked for.
pub const IMPACT_WINDOW: f64 = 0.05;
/// Span (s) of the impulse ∫ p dt: the first impact on the box face.
pub const IMPULSE_SPAN: (f64, f64) = (0.39, 0.50);

/// A malformed data text.
#[derive(Clone, Debug, PartialEq)]
pub struct DataError(pub String);

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "data file: {}", self.0)
    }
}

impl std::error::Error for DataError {}

/// A multi-column data text: the header's column names and the rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Columns {
    /// Column names (the header line after the comments).
    pub names: Vec<String>,
    /// One row per data line, as many values as names.
    pub rows: Vec<Vec<f64>>,
}

impl Columns {
    /// Parse comma-separated text: lines starting with # are comments, the first other line
    /// names the columns, every further non-empty line holds one number per column.
    pub fn parse(text: &str) -> Result<Self, DataError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| DataError("no header line".into()))?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        let mut rows = Vec::new();
        for (i, line) in lines {
            let row: Vec<f64> = line
                .split(',')
                .map(|s| s.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| DataError(format!("line {}: {e}", i + 1)))?;
            if row.len() != names.len() {
                return Err(DataError(format!(
                    "line {}: {} values for {} columns",
                    i + 1,
                    row.len(),
                    names.len()
                )));
            }
            rows.push(row);
        }
        Ok(Self { names, rows })
    }

    /// The series (first column, column `name`); `None` without such a column.
    pub fn series(&self, name: &str) -> Option<Vec<(f64, f64)>> {
        let k = self.names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|r| (r[0], r[k])).collect())
    }
}

/// The measured series of one column of [`KLEEFSMAN`] (`H2_m`, `H4_m` in m; `P1_Pa`, `P3_Pa`
/// in Pa), t in s.
pub fn kleefsman(column: &str) -> Result<Vec<(f64, f64)>, DataError> {
    Columns::parse(KLEEFSMAN)?
        .series(column)
        .ok_or_else(|| DataError(format!("no column `{column}`")))
}

/// The first t with value > `threshold`; `None` when the series never exceeds it.
pub fn arrival_time(series: &[(f64, f64)], threshold: f64) -> Option<f64> {
    series.iter().find(|p| p.1 > threshold).map(|p| p.0)
}

/// The means of the samples in consecutive windows [a + k·w, a + (k+1)·w) of `span` = (a, b),
/// k = 0 … round((b − a)/w) − 1; `None` for a window without samples.
pub fn window_means(series: &[(f64, f64)], (a, b): (f64, f64), width: f64) -> Vec<Option<f64>> {
    let n = ((b - a) / width).round().max(0.0) as usize;
    let mut sums = vec![(0.0, 0usize); n];
    for &(t, v) in series {
        let k = ((t - a) / width).floor();
        if k >= 0.0 && (k as usize) < n {
            let s = &mut sums[k as usize];
            s.0 += v;
            s.1 += 1;
        }
    }
    sums.into_iter()
        .map(|(s, c)| (c > 0).then(|| s / c as f64))
        .collect()
}

/// Window means of a simulated series against the experiment's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowComparison {
    /// Mean over the compared windows of |mean_sim − mean_exp| (the series' unit).
    pub mean_abs_difference: f64,
    /// Mean over the compared windows of the experiment's window means (the series' unit).
    pub experiment_mean: f64,
    /// Windows with samples in both series (the others are skipped).
    pub windows: usize,
}

/// Compare the [`window_means`] of `sim` and `exp` over `span` (s) with windows of `width`
/// (s); `None` when no window has samples in both.
pub fn compare_windows(
    sim: &[(f64, f64)],
    exp: &[(f64, f64)],
    span: (f64, f64),
    width: f64,
) -> Option<WindowComparison> {
    let pairs: Vec<(f64, f64)> = window_means(sim, span, width)
        .into_iter()
        .zip(window_means(exp, span, width))
        .filter_map(|(s, e)| Some((s?, e?)))
        .collect();
    if pairs.is_empty() {
        return None;
    }
    let n = pairs.len() as f64;
    Some(WindowComparison {
        mean_abs_difference: pairs.iter().map(|(s, e)| (s - e).abs()).sum::<f64>() / n,
        experiment_mean: pairs.iter().map(|p| p.1).sum::<f64>() / n,
        windows: pairs.len(),
    })
}

/// Centred moving average: each sample replaced by the mean of the samples with
/// |t_j − t_i| ≤ `width`/2 (s); the times are kept.
pub fn moving_average(series: &[(f64, f64)], width: f64) -> Vec<(f64, f64)> {
    let half = 0.5 * width;
    let (mut lo, mut hi, mut sum) = (0, 0, 0.0);
    let mut out = Vec::with_capacity(series.len());
    for &(t, _) in series {
        while hi < series.len() && series[hi].0 <= t + half {
            sum += series[hi].1;
            hi += 1;
        }
        while series[lo].0 < t - half {
            sum -= series[lo].1;
            lo += 1;
        }
        out.push((t, sum / (hi - lo) as f64));
    }
    out
}

/// The peak of a series: (t at the maximum, maximum), the first one on ties; `None` for an
/// empty series.
pub fn peak(series: &[(f64, f64)]) -> Option<(f64, f64)> {
    series
        .iter()
        .copied()
        .reduce(|best, p| if p.1 > best.1 { p } else { best })
}

/// The rising flank of a peak: the times (s) where it crosses 10 % and 90 % of the peak value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rise {
    /// The last crossing of 10 % of the peak before the peak (s), linearly interpolated.
    pub t10: f64,
    /// The first crossing of 90 % of the peak after `t10` (s), linearly interpolated.
    pub t90: f64,
}

impl Rise {
    /// The rise time t90 − t10 (s).
    pub fn time(&self) -> f64 {
        self.t90 - self.t10
    }
}

/// The rise of `series` to its sample `at` (the peak, value > 0): from the last sample before
/// it below 10 % of the peak, the crossing of 10 %, then the first crossing of 90 % after it,
/// each placed by linear interpolation between two samples; `None` when no sample before
/// the peak lies below 10 % or `at` is out of range or not positive.
pub fn rise(series: &[(f64, f64)], at: usize) -> Option<Rise> {
    let peak = series.get(at)?.1;
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let (low, high) = (0.1 * peak, 0.9 * peak);
    let below = (0..at).rev().find(|&i| series[i].1 < low)?;
    let cross = |i: usize, level: f64| {
        let ((t0, v0), (t1, v1)) = (series[i], series[i + 1]);
        t0 + (level - v0) / (v1 - v0) * (t1 - t0)
    };
    let t10 = cross(below, low);
    let up = (below..at).find(|&i| series[i + 1].1 >= high)?;
    Some(Rise {
        t10,
        t90: cross(up, high),
    })
}

/// ∫ value dt (the series' unit × s) over `span` = (a, b) by the trapezoidal rule on the
/// samples, the series linearly interpolated at a and b; `None` when the samples do not cover
/// the span.
pub fn impulse(series: &[(f64, f64)], (a, b): (f64, f64)) -> Option<f64> {
    let first = series.first()?;
    let last = series.last()?;
    if first.0 > a || last.0 < b || b <= a {
        return None;
    }
    let at = |t: f64| {
        let i = series
            .partition_point(|p| p.0 <= t)
            .clamp(1, series.len() - 1);
        let ((t0, v0), (t1, v1)) = (series[i - 1], series[i]);
        if t1 == t0 {
            v1
        } else {
            v0 + (t - t0) / (t1 - t0) * (v1 - v0)
        }
    };
    let mut points = vec![(a, at(a))];
    points.extend(series.iter().copied().filter(|p| p.0 > a && p.0 < b));
    points.push((b, at(b)));
    Some(
        points
            .windows(2)
            .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
            .sum(),
    )
}

/// The first impact of a pressure series (Pa over s) as the experiment's sensors show it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Impact {
    /// First t with p > [`PRESSURE_ARRIVAL`] (s).
    pub arrival: Option<f64>,
    /// The first impact's peak (t s, p Pa): the maximum within [`IMPACT_WINDOW`] of the
    /// arrival.
    pub peak: Option<(f64, f64)>,
    /// Rise time (s) of that peak, 10–90 % ([`rise`]).
    pub rise_time: Option<f64>,
    /// ∫ p dt over [`IMPULSE_SPAN`] (Pa s).
    pub impulse: Option<f64>,
}

/// The [`Impact`] measures of a pressure series (t s, p Pa).
pub fn impact(series: &[(f64, f64)]) -> Impact {
    let arrival = arrival_time(series, PRESSURE_ARRIVAL);
    let at = arrival.and_then(|a| {
        (0..series.len())
            .filter(|&i| series[i].0 >= a && series[i].0 <= a + IMPACT_WINDOW)
            .reduce(|best, i| {
                if series[i].1 > series[best].1 {
                    i
                } else {
                    best
                }
            })
    });
    Impact {
        arrival,
        peak: at.map(|i| series[i]),
        rise_time: at.and_then(|i| rise(series, i)).map(|r| r.time()),
        impulse: impulse(series, IMPULSE_SPAN),
    }
}

#[cfg(test)]
mod tests;
