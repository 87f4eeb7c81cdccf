//! A cheap estimate of the particle spacing and of the neighbour count a support radius gives,
//! to catch unit mistakes (h in mm with positions in m) before the O(N·n) work.

use super::CellList;
use crate::error::Error;

/// Estimated resolution of a particle set for a support radius h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolution {
    /// Typical particle spacing (length): the median nearest-neighbour distance of up to 1000
    /// sampled particles.
    pub spacing: f64,
    /// h / spacing.
    pub spacings_per_support: f64,
    /// Neighbours per particle of a lattice with that spacing, |B_d| (h/spacing)^d − 1.
    pub neighbours: f64,
}

/// Estimate the spacing of `positions` (length) and the neighbour count for support radius `h`
/// (length); `None` for fewer than two distinct particles. Costs one cell list at about twice
/// the mean spacing and a nearest-neighbour search for at most 1000 particles, independent of h.
pub fn estimate<const D: usize>(
    positions: &[[f64; D]],
    h: f64,
) -> Result<Option<Resolution>, Error> {
    let n = positions.len();
    if n < 2 {
        return Ok(None);
    }
    let mut lo = [f64::INFINITY; D];
    let mut hi = [f64::NEG_INFINITY; D];
    for p in positions {
        for k in 0..D {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let widest = (0..D).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    if !(widest > 0.0 && widest.is_finite()) {
        return Ok(None);
    }
    // mean spacing of the bounding box; flat axes (a 2D set stored in 3D) count as one spacing
    let mut flat = 0;
    let mut volume = 1.0;
    for k in 0..D {
        let e = hi[k] - lo[k];
        if e > 1e-9 * widest {
            volume *= e;
        } else {
            flat += 1;
        }
    }
    let s0 = (volume / n as f64).powf(1.0 / (D - flat) as f64);
    let cells = CellList::new(positions, 2.0 * s0)?;
    let step = n.div_ceil(1000);
    let mut nearest: Vec<f64> = (0..n)
        .step_by(step)
        .filter_map(|s| {
            let mut best = f64::INFINITY;
            cells.for_each_neighbor(s, |_, _, r2| {
                if r2 > 0.0 {
                    best = best.min(r2);
                }
            });
            best.is_finite().then(|| best.sqrt())
        })
        .collect();
    let spacing = if nearest.is_empty() {
        s0
    } else {
        nearest.sort_by(f64::total_cmp);
        nearest[nearest.len() / 2]
    };
    let ratio = h / spacing;
    Ok(Some(Resolution {
        spacing,
        spacings_per_support: ratio,
        neighbours: crate::kernel::ball_volume(D) * ratio.powi(D as i32) - 1.0,
    }))
}

/// Largest estimated neighbour count per particle accepted without forcing, per dimension
/// (10³ in 2D, 10⁴ in 3D: more usually means h or the positions are in the wrong unit).
pub fn neighbour_limit(dim: usize) -> f64 {
    if dim == 2 { 1e3 } else { 1e4 }
}

/// What [`check`] found about a support radius.
#[derive(Clone, Debug, PartialEq)]
pub enum Check {
    /// Far more neighbours than SPH uses (above [`neighbour_limit`]): usually a unit mistake.
    TooMany(String),
    /// Fewer than 4 neighbours: the moments will be far from the identity.
    TooFew(String),
}

impl Check {
    /// The message, one line.
    pub fn message(&self) -> &str {
        match self {
            Check::TooMany(m) | Check::TooFew(m) => m,
        }
    }
}

/// Compare the support radius `h` (length) with the estimated spacing of `positions` (length):
/// `None` when h gives between 4 and [`neighbour_limit`] neighbours per particle (or the set has
/// fewer than two distinct particles).
pub fn check<const D: usize>(positions: &[[f64; D]], h: f64) -> Result<Option<Check>, Error> {
    let Some(r) = estimate(positions, h)? else {
        return Ok(None);
    };
    let what = format!(
        "h = {h} with a particle spacing of about {:.4}: {:.0} spacings per support, about \
         {:.2e} neighbours per particle (SPH uses 2–4 spacings, 10–300 neighbours)",
        r.spacing, r.spacings_per_support, r.neighbours
    );
    if r.neighbours > neighbour_limit(D) {
        let hint = if r.spacings_per_support > 300.0 {
            "; is h in mm (or the positions in m)?"
        } else {
            "; is h in the unit of the positions?"
        };
        return Ok(Some(Check::TooMany(format!("{what}{hint}"))));
    }
    if r.neighbours < 4.0 {
        return Ok(Some(Check::TooFew(format!(
            "{what}; the moments will be far from the identity"
        ))));
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lattice_gives_its_spacing_and_about_its_neighbour_count() {
        let dx = 0.01;
        let pos: Vec<[f64; 2]> = (0..10_000)
            .map(|k| [(k % 100) as f64 * dx, (k / 100) as f64 * dx])
            .collect();
        let r = estimate(&pos, 3.0 * dx).unwrap().unwrap();
        assert!((r.spacing - dx).abs() < 1e-12);
        assert!((r.spacings_per_support - 3.0).abs() < 1e-9);
        // |B_2| (h/dx)² − 1 = 9π − 1 (the lattice itself has 28 points with i² + j² < 9)
        assert!((r.neighbours - 27.27).abs() < 0.01);
        let pos3: Vec<[f64; 3]> = (0..8000)
            .map(|k| {
                [
                    (k % 20) as f64 * dx,
                    ((k / 20) % 20) as f64 * dx,
                    (k / 400) as f64 * dx,
                ]
            })
            .collect();
        let r = estimate(&pos3, 30.0).unwrap().unwrap();
        assert!((r.spacing - dx).abs() < 1e-12);
        assert!(r.neighbours > 1e10);
        // a 2D set stored with z = 0 in 3D
        let flat: Vec<[f64; 3]> = pos.iter().map(|p| [p[0], p[1], 0.0]).collect();
        let r = estimate(&flat, 3.0 * dx).unwrap().unwrap();
        assert!((r.spacing - dx).abs() < 1e-12);
        assert!(estimate::<2>(&[[0.0, 0.0]], 1.0).unwrap().is_none());
    }
}
