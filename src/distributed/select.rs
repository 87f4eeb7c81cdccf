//! Exact order statistics over every rank's values: a radix selection on the 64-bit patterns
//! of the floats, 16 bits per round, each round one all-reduce of a 2¹⁶-bin histogram of the
//! candidates that still match the digits chosen so far. After four rounds the pattern, and so
//! the value, is the one a sort of all values would put at that place; no value moves.
//!
//! The criterion's set statistics ([`GlobalStats`], medians and MADs of the bulk) are computed
//! this way, so they, and every flag, are those of the serial run bit for bit.

use super::comm::Comm;
use crate::criterion::{RobustStat, StatSource};

/// Bits of one selection round.
const DIGIT: u32 = 16;
const BINS: usize = 1 << DIGIT;

/// A key whose unsigned order is `f64::total_cmp`'s order of the floats.
pub fn key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | (1 << 63) }
}

/// The float of a [`key`].
pub fn value(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// The `k`-th smallest (0-based) of the keys of all ranks; `k` must be below their total count.
pub fn kth(comm: &Comm, keys: &[u64], mut k: u64) -> u64 {
    let mut candidates: Vec<u64> = keys.to_vec();
    let mut prefix = 0u64;
    for round in 0..64 / DIGIT {
        let shift = 64 - DIGIT * (round + 1);
        let mut hist = vec![0u64; BINS];
        for &x in &candidates {
            hist[((x >> shift) as usize) & (BINS - 1)] += 1;
        }
        let global = comm.sum_u64(&hist);
        let mut bin = 0;
        while bin + 1 < BINS && global[bin] <= k {
            k -= global[bin];
            bin += 1;
        }
        prefix |= (bin as u64) << shift;
        candidates.retain(|&x| ((x >> shift) as usize) & (BINS - 1) == bin);
    }
    prefix
}

/// The median of the keys of all ranks (`n` of them, n ≥ 1): the middle value, or the mean of
/// the two middle values, as `RobustStat` takes it.
pub fn median(comm: &Comm, keys: &[u64], n: u64) -> f64 {
    if n % 2 == 1 {
        value(kth(comm, keys, n / 2))
    } else {
        0.5 * (value(kth(comm, keys, n / 2 - 1)) + value(kth(comm, keys, n / 2)))
    }
}

/// The criterion's set statistics over the particles of every rank.
pub struct GlobalStats<'a> {
    /// The ranks.
    pub comm: &'a Comm,
}

impl StatSource for GlobalStats<'_> {
    fn robust(&self, values: &[f64], include: &dyn Fn(usize) -> bool, fallback: f64) -> RobustStat {
        let keys: Vec<u64> = values
            .iter()
            .enumerate()
            .filter(|&(a, x)| include(a) && x.is_finite())
            .map(|(_, &x)| key(x))
            .collect();
        let n = self.comm.sum_u64(&[keys.len() as u64])[0];
        if n == 0 {
            return RobustStat {
                median: fallback,
                spread: 0.0,
                count: 0,
            };
        }
        let m = median(self.comm, &keys, n);
        let dev: Vec<u64> = keys.iter().map(|&k| key((value(k) - m).abs())).collect();
        let mad = median(self.comm, &dev, n);
        RobustStat {
            median: m,
            spread: 1.4826 * mad,
            count: n as usize,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_sort_like_total_cmp() {
        let mut v = vec![
            3.5,
            -0.0,
            0.0,
            -1e300,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            1.0,
            -2.5,
            f64::MAX,
            5e-324,
        ];
        for &x in &v {
            assert_eq!(value(key(x)).to_bits(), x.to_bits());
        }
        let mut by_key = v.clone();
        by_key.sort_by_key(|&x| key(x));
        v.sort_by(f64::total_cmp);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&by_key), bits(&v));
    }
}
