//! Robust statistics of a per-particle quantity: median and scaled median absolute deviation.

/// Median and spread of a quantity over a subset of particles.
///
/// `spread` = 1.4826 · median(|x − median|), the MAD scaled so that it equals the standard
/// deviation for normally distributed data; unlike the mean and standard deviation it is not
/// moved by the few particles (surface, splashes) that deviate strongly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustStat {
    /// Median over the subset (unit of the quantity).
    pub median: f64,
    /// 1.4826 × median absolute deviation (unit of the quantity).
    pub spread: f64,
    /// Number of particles in the subset.
    pub count: usize,
}

impl RobustStat {
    /// Statistics of the finite values of `values` where `include` is true; `fallback` is the
    /// median (with zero spread) when no value qualifies.
    pub fn of(values: &[f64], include: impl Fn(usize) -> bool, fallback: f64) -> Self {
        let mut v: Vec<f64> = values
            .iter()
            .enumerate()
            .filter(|&(a, x)| include(a) && x.is_finite())
            .map(|(_, &x)| x)
            .collect();
        if v.is_empty() {
            return Self {
                median: fallback,
                spread: 0.0,
                count: 0,
            };
        }
        let median = median_in_place(&mut v);
        let mut dev: Vec<f64> = v.iter().map(|x| (x - median).abs()).collect();
        let mad = median_in_place(&mut dev);
        Self {
            median,
            spread: 1.4826 * mad,
            count: v.len(),
        }
    }
}

/// Where the set statistics of the criterion come from: [`Local`] computes them over the
/// particles at hand; a distributed run computes the same numbers over every rank's particles
/// (an exact selection, so the flags are those of the serial run bit for bit).
pub trait StatSource {
    /// [`RobustStat::of`] over the whole set: `values` are this part's values, `include` picks
    /// the subset, `fallback` is the median when the subset is empty.
    fn robust(&self, values: &[f64], include: &dyn Fn(usize) -> bool, fallback: f64) -> RobustStat;
}

/// The statistics of the particles at hand ([`RobustStat::of`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Local;

impl StatSource for Local {
    fn robust(&self, values: &[f64], include: &dyn Fn(usize) -> bool, fallback: f64) -> RobustStat {
        RobustStat::of(values, include, fallback)
    }
}

/// Median of a non-empty slice (mean of the two middle values for even length); reorders it.
fn median_in_place(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_and_mad_of_known_values() {
        let s = RobustStat::of(&[1.0, 2.0, 3.0, 4.0, 100.0], |_| true, 0.0);
        assert_eq!(s.median, 3.0);
        // |x − 3| = 2, 1, 0, 1, 97 → MAD = 1
        assert!((s.spread - 1.4826).abs() < 1e-12);
        assert_eq!(s.count, 5);
        let e = RobustStat::of(&[1.0, 2.0], |_| false, 7.0);
        assert_eq!((e.median, e.count), (7.0, 0));
        let even = RobustStat::of(&[4.0, 1.0, 3.0, 2.0], |_| true, 0.0);
        assert_eq!(even.median, 2.5);
    }
}
