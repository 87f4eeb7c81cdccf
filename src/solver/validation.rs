//! The validation data and measures of a run: the experiments' series compiled in (copies of
//! `cases/data/*.csv`, sources in their headers), and the numbers a run is compared by (surge
//! front against Koshizuka & Oka 1996, wall pressure P1 against Buchner 2002, the Fig. 5 slope).

use serde::Serialize;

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

pub(crate) fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Option<Vec<f64>> {
    let i = header.iter().position(|h| h == name)?;
    Some(rows.iter().map(|r| r[i]).collect())
}
