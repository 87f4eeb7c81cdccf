//! Water height at a gauge: the free surface on a vertical line, from the kernel-interpolated
//! fluid fraction.
//!
//! The fluid fraction at a point x is the kernel sum of the fluid volumes,
//! φ(x) = Σ_b V_b W(x − x_b; h_b), over fluid particles b only (V_b = m_b/ρ_b, each particle
//! with its own support radius h_b; wall particles are left out). φ ≈ 1 inside the fluid, 0
//! in the air, and ½ on a flat free surface (half of the support is filled). The water height
//! at a gauge is the highest z on the vertical line through it where φ ≥ ½: the line is sampled
//! from above the highest fluid particle within reach down to the lowest one, in steps of
//! dx/4; the crossing is located by linear interpolation between the first sample with φ ≥ ½
//! and the one above it. A gauge where φ never reaches ½ is dry: height 0.
//!
//! The height is the z coordinate of the crossing (m above the tank floor z = 0), so a gauge
//! over an obstacle gives the surface's elevation, not the water depth above the obstacle.
//!
//! The wire reading ([`wetted_length`]) models a resistance or capacitance wave probe, which
//! measures how much of its wire is wet: L_w = ∫ φ dz along the whole vertical line,
//! = Σ_b V_b ∫ W(√(r_b² + s²); h_b) ds over the fluid particles within reach (r_b their
//! horizontal distance to the line), each chord integral taken by Gauss–Legendre quadrature
//! ([`CHORD_POINTS`] points on each half of the chord). For a layer of fluid the integral gives
//! its thickness: across a flat free surface φ(s) + φ(−s) = 1 about the level where φ = ½, and
//! the same holds at the floor, where the fluid half of the support lies above z = 0 and its
//! tail below, so L_w of a still tank is its depth; a sheet above a dry gap counts with its
//! own thickness, not its top (the crossing height's reading).

use super::particles::Particles;
use crate::error::Error;
use crate::kernel::Kernel;

/// One fluid particle within reach of the gauge's vertical line.
#[derive(Clone, Copy)]
struct Near {
    /// Vertical coordinate z_b (m).
    z: f64,
    /// Squared horizontal distance to the line (m²).
    r2: f64,
    /// Volume V_b = m_b/ρ_b (m^D).
    volume: f64,
    /// Index of the particle's kernel in the list of distinct support radii.
    kernel: usize,
}

/// Water height (m) on the vertical line through the horizontal position `at` (m, D − 1
/// values: x in 2D, (x, y) in 3D); `dx` (m) is the base particle spacing, which sets the
/// sampling step dx/4. Returns 0 for a dry gauge. See the module docs for the definition.
///
/// Errors when `at` does not hold D − 1 finite values or `dx` is not positive and finite.
pub fn water_height<const D: usize>(
    p: &Particles<D>,
    kernel: &Kernel<D>,
    at: &[f64],
    dx: f64,
) -> Result<f64, Error> {
    if at.len() + 1 != D || at.iter().any(|x| !x.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "a gauge position needs {} finite value(s) in {D}D, got {at:?}",
            D - 1
        )));
    }
    if !(dx.is_finite() && dx > 0.0) {
        return Err(Error::InvalidInput(format!(
            "the gauge sampling spacing must be positive and finite, got {dx}"
        )));
    }
    let (mut near, kernels) = select(p, kernel, at)?;
    if near.is_empty() {
        return Ok(0.0);
    }
    near.sort_by(|a, b| a.z.total_cmp(&b.z));
    let reach = kernels
        .iter()
        .map(|k| k.support_radius())
        .fold(0.0, f64::max);
    let top = near[near.len() - 1].z + reach;
    let bottom = near[0].z;
    let step = 0.25 * dx;
    let samples = ((top - bottom) / step).ceil() as usize;
    let mut above = (top, fraction(&near, &kernels, reach, top));
    for i in 1..=samples {
        let z = top - i as f64 * step;
        let phi = fraction(&near, &kernels, reach, z);
        if phi >= 0.5 {
            let (z_up, phi_up) = above;
            if phi_up >= 0.5 {
                return Ok(z_up);
            }
            return Ok(z_up + (0.5 - phi_up) / (phi - phi_up) * (z - z_up));
        }
        above = (z, phi);
    }
    Ok(0.0)
}

/// Gauss–Legendre points on each half of a particle's chord in [`wetted_length`].
pub const CHORD_POINTS: usize = 16;

/// Wetted length (m) of a vertical wire through the horizontal position `at` (m, D − 1 values):
/// L_w = ∫ φ dz over the whole line (see the module docs); 0 where no fluid particle is within
/// reach. Errors when `at` does not hold D − 1 finite values.
pub fn wetted_length<const D: usize>(
    p: &Particles<D>,
    kernel: &Kernel<D>,
    at: &[f64],
) -> Result<f64, Error> {
    if at.len() + 1 != D || at.iter().any(|x| !x.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "a gauge position needs {} finite value(s) in {D}D, got {at:?}",
            D - 1
        )));
    }
    let (near, kernels) = select(p, kernel, at)?;
    let (nodes, weights) = crate::kernel::quadrature::gauss_legendre(CHORD_POINTS);
    let mut total = 0.0;
    for n in &near {
        let k = &kernels[n.kernel];
        let h = k.support_radius();
        // ∫ over the chord |s| < c = 2 ∫_0^c, mapped onto [−1, 1]
        let half = 0.5 * (h * h - n.r2).max(0.0).sqrt();
        let chord: f64 = nodes
            .iter()
            .zip(&weights)
            .map(|(x, w)| {
                let s = half * (1.0 + x);
                let r = (n.r2 + s * s).sqrt();
                if r < h { w * k.value(r) } else { 0.0 }
            })
            .sum();
        total += n.volume * 2.0 * half * chord;
    }
    Ok(total)
}

/// The fluid particles within their own support radius of the vertical line through `at`,
/// with the distinct kernels they use (the run's kernel first).
fn select<const D: usize>(
    p: &Particles<D>,
    kernel: &Kernel<D>,
    at: &[f64],
) -> Result<(Vec<Near>, Vec<Kernel<D>>), Error> {
    let mut kernels = vec![*kernel];
    let mut near = Vec::new();
    for b in (0..p.len()).filter(|&b| !p.is_wall[b]) {
        let x = &p.position[b];
        let r2: f64 = (0..D - 1).map(|k| (at[k] - x[k]).powi(2)).sum();
        let h = p.support_radius[b];
        if r2 >= h * h {
            continue;
        }
        let k = match kernels.iter().position(|k| k.support_radius() == h) {
            Some(k) => k,
            None => {
                kernels.push(Kernel::new(kernel.kind(), h)?);
                kernels.len() - 1
            }
        };
        near.push(Near {
            z: x[D - 1],
            r2,
            volume: p.mass[b] / p.density[b],
            kernel: k,
        });
    }
    Ok((near, kernels))
}

/// φ(z) = Σ_b V_b W on the line at height `z`, over `near` sorted by z (`reach` = the largest
/// support radius among them).
fn fraction<const D: usize>(near: &[Near], kernels: &[Kernel<D>], reach: f64, z: f64) -> f64 {
    let lo = near.partition_point(|n| n.z <= z - reach);
    let hi = near.partition_point(|n| n.z < z + reach);
    near[lo..hi]
        .iter()
        .map(|n| {
            let k = &kernels[n.kernel];
            let h = k.support_radius();
            let r2 = n.r2 + (z - n.z).powi(2);
            if r2 < h * h {
                n.volume * k.value(r2.sqrt())
            } else {
                0.0
            }
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::KernelKind;

    /// A 2D lattice block [0, w] × [0, depth] of spacing dx (unit density, volume dx²).
    fn block(w: f64, depth: f64, dx: f64, h: f64) -> Particles<2> {
        let mut p = Particles::default();
        for i in 0..(w / dx).round() as usize {
            for j in 0..(depth / dx).round() as usize {
                let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
                p.push(x, 1.0, dx * dx, h, false);
            }
        }
        p
    }

    #[test]
    fn a_flat_surface_is_found_within_a_quarter_spacing_and_a_dry_gauge_reads_zero() {
        let (dx, h) = (0.01, 0.03);
        let p = block(1.0, 0.4, dx, h);
        let k = Kernel::new(KernelKind::WendlandC2, h).unwrap();
        let z = water_height(&p, &k, &[0.5], dx).unwrap();
        assert!((z - 0.4).abs() < 0.25 * dx, "height {z}");
        assert_eq!(water_height(&p, &k, &[1.5], dx).unwrap(), 0.0);
    }

    /// A still layer of depth 0.4 m reads 0.4 m on the wire within 0.5 %, the bound of the
    /// lattice's partition-of-unity deficit (Σ V_b W = 0.997 inside a lattice of Wendland C2
    /// at h = 3 dx; the line sums to 0.998); a 0.1 m sheet over a 0.3 m dry gap reads 0.1 m on
    /// the wire and its top (0.4 m) as the crossing height.
    #[test]
    fn the_wire_reads_the_layer_thickness_and_the_crossing_its_top() {
        let (dx, h) = (0.01, 0.03);
        let k = Kernel::new(KernelKind::WendlandC2, h).unwrap();
        let p = block(1.0, 0.4, dx, h);
        let w = wetted_length(&p, &k, &[0.5]).unwrap();
        assert!((w - 0.4).abs() < 0.005 * 0.4, "wire {w}");
        let mut sheet = Particles::default();
        for i in 0..100 {
            for j in 0..10 {
                let x = [(i as f64 + 0.5) * dx, 0.3 + (j as f64 + 0.5) * dx];
                sheet.push(x, 1.0, dx * dx, h, false);
            }
        }
        let w = wetted_length(&sheet, &k, &[0.5]).unwrap();
        assert!((w - 0.1).abs() < 0.005 * 0.1, "wire {w}");
        let top = water_height(&sheet, &k, &[0.5], dx).unwrap();
        assert!((top - 0.4).abs() < 0.25 * dx, "crossing {top}");
        assert_eq!(wetted_length(&sheet, &k, &[1.5]).unwrap(), 0.0);
        assert!(wetted_length(&sheet, &k, &[0.5, 0.5]).is_err());
    }

    #[test]
    fn a_wrong_position_length_is_an_error() {
        let p = block(0.1, 0.1, 0.01, 0.03);
        let k = Kernel::new(KernelKind::WendlandC2, 0.03).unwrap();
        assert!(water_height(&p, &k, &[0.5, 0.5], 0.01).is_err());
        assert!(water_height(&p, &k, &[0.5], 0.0).is_err());
    }
}
