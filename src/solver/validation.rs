//! The validation data and measures of a run: the experiments' series compiled in (copies of
//! `cases/data/*.csv`, sources in their headers), and the numbers a run is compared by (surge
//! front against Koshizuka & Oka 1996, wall pressure P1 against Buchner 2002, the Fig. 5 slope).
//! [`spheric`]: the data and measures of SPHERIC Benchmark Test 2 (Kleefsman et al. 2005).

pub mod spheric;

use crate::case::{Case, Experiment};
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

/// The data of an experiment a case names, (T, value) in the case's scalings.
pub fn experiment_data(experiment: Experiment) -> Vec<(f64, f64)> {
    match experiment {
        Experiment::KoshizukaOka1996 => parse_data(KOSHIZUKA_OKA),
    }
}

/// Buchner's P1 series, sorted by T.
pub fn buchner() -> Vec<(f64, f64)> {
    let mut exp = parse_data(BUCHNER);
    exp.sort_by(|a, b| a.0.total_cmp(&b.0));
    exp
}

/// The surge front (T, Z) of the probe rows.
pub fn front(header: &[String], rows: &[Vec<f64>]) -> Vec<(f64, f64)> {
    let t = column(header, rows, "T").unwrap_or_default();
    let z = column(header, rows, "front_scaled").unwrap_or_default();
    t.into_iter().zip(z).collect()
}

/// The pressure (T, P) at the probe `P1`, when the case has one.
pub fn p1(header: &[String], rows: &[Vec<f64>]) -> Option<Vec<(f64, f64)>> {
    let t = column(header, rows, "T").unwrap_or_default();
    let p1 = column(header, rows, "P_P1")?;
    Some(t.into_iter().zip(p1).collect())
}

/// Least-squares slope through the origin of (x, y) points (0 without spread in x).
pub fn slope_through_origin(points: &[(f64, f64)]) -> f64 {
    let (sxy, sxx) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 * p.1, b + p.0 * p.0));
    if sxx > 0.0 { sxy / sxx } else { 0.0 }
}

/// The validation numbers of a run from its probe rows (`header` names their columns): the
/// front at T = 2, the front against the case's experiment, the P1 impact and plateau against
/// Buchner (2002). The Fig. 5 slopes are left to the caller (they need the moments snapshot).
pub fn measure(case: &Case, header: &[String], rows: &[Vec<f64>]) -> Validation {
    let mut v = Validation::default();
    let front = front(header, rows);
    v.front_at_t2 = interpolate(&front, 2.0);
    match case.file.experiment {
        Some(e @ Experiment::KoshizukaOka1996) => {
            let errs: Vec<f64> = experiment_data(e)
                .iter()
                .filter(|p| p.0 >= 1.0)
                .filter_map(|p| interpolate(&front, p.0).map(|s| (s - p.1).abs() / p.1))
                .collect();
            v.front_max_relative_error = errs.iter().copied().reduce(f64::max);
        }
        None => {}
    }
    if let Some(sim) = p1(header, rows) {
        let exp = buchner();
        v.p1_impact_time = first_above(&sim, IMPACT_THRESHOLD);
        v.p1_impact_time_experiment = first_above(&exp, IMPACT_THRESHOLD);
        v.p1_plateau_mean = mean_over(&sim, PLATEAU);
        v.p1_plateau_mean_experiment = mean_over(&exp, PLATEAU);
    }
    v
}
