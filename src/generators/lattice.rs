//! Regular lattices filling a box, and seeded perturbations of them.

use crate::error::Error;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Cartesian lattice of spacing `dx` (length) filling the box [0, extent_k) on each axis, with
/// particles at cell centres (dx/2, 3dx/2, …). Rows are ordered x fastest.
pub fn cartesian<const D: usize>(dx: f64, extent: [f64; D]) -> Result<Vec<[f64; D]>, Error> {
    if !(dx.is_finite() && dx > 0.0) {
        return Err(Error::InvalidInput(format!(
            "spacing dx must be positive, got {dx}"
        )));
    }
    let mut counts = [0usize; D];
    for k in 0..D {
        if !(extent[k].is_finite() && extent[k] > 0.0) {
            return Err(Error::InvalidInput(format!(
                "extent must be positive, got {}",
                extent[k]
            )));
        }
        counts[k] = ((extent[k] / dx) + 1e-9).floor() as usize;
        if counts[k] == 0 {
            return Err(Error::InvalidInput(format!(
                "extent {} is smaller than dx {dx}",
                extent[k]
            )));
        }
    }
    let total: usize = counts.iter().product();
    let mut out = Vec::with_capacity(total);
    for idx in 0..total {
        let mut p = [0.0; D];
        let mut rest = idx;
        for k in 0..D {
            p[k] = (((rest % counts[k]) as f64) + 0.5) * dx;
            rest /= counts[k];
        }
        out.push(p);
    }
    Ok(out)
}

/// Displace every particle uniformly in the cube [−amplitude, amplitude]^D (length), seeded
/// with a PCG-64 generator (`seed_from_u64`), independently of thread count.
pub fn jitter<const D: usize>(positions: &mut [[f64; D]], amplitude: f64, seed: u64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    for p in positions.iter_mut() {
        for x in p.iter_mut() {
            *x += amplitude * (2.0 * rng.random::<f64>() - 1.0);
        }
    }
}
