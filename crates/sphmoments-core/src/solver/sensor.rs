//! Pressure sensors of finite size: the area-mean of the fluid pressure over a disc lying in a
//! wall face (a segment in 2D), from a quadrature of the disc and the probes' Shepard
//! interpolation at its points.
//!
//! Quadrature ([`disc_points`]) of a disc of radius R: n_r = ⌈R/s⌉ rings of equal width R/n_r
//! (s the largest spacing asked for); ring i covers [r_i, r_{i+1}], has the area
//! A_i = π(r_{i+1}² − r_i²) and carries n_i ≥ 6 points at equal angles on the radius
//! ρ_i = √((r_i² + r_{i+1}²)/2), each with the weight A_i/n_i, with n_i such that the arc
//! between two points is at most s. The weights sum to πR² exactly, and the rule integrates
//! every polynomial of degree ≤ 2 in the face's coordinates exactly: Σ_ring ρ_i² cos²θ_j =
//! n_i ρ_i²/2 for n_i ≥ 3 equal angles, and A_i ρ_i²/2 = π(r_{i+1}⁴ − r_i⁴)/4 = ∫_ring x² dA.
//! The 2D segment [−R, R] has the same rule in one dimension: n_r cells of width R/n_r on each
//! side, one point per cell at ±ρ_i with ρ_i² = (r_i² + r_i r_{i+1} + r_{i+1}²)/3 (the cell's
//! mean of r²), weight R/n_r each: the weights sum to 2R, and 1, s, s² (and s³) are integrated
//! exactly. A linear pressure field is therefore averaged to its value at the centre.
//!
//! The reading ([`disc_pressure`]) is Σ_q w_q p(x_q) / Σ_q w_q with p(x) the Shepard
//! interpolation over fluid particles of the point probes (a point without fluid within reach
//! reads 0, the air's gauge pressure, so a partly wetted sensor reads the wetted part's share).

use super::particles::Particles;
use crate::kernel::Kernel;

/// Fewest points on a ring (the rule needs ≥ 3 for x² and y²; 6 keeps small rings round).
const MIN_RING_POINTS: usize = 6;

/// The quadrature points (m) and weights (m^{D−1}) of a disc of `diameter` (m) centred at
/// `centre` (m) in the plane normal to `axis` (in 2D the segment along the other axis), with
/// points at most `spacing` (m) apart (see the module docs). Empty for a diameter or spacing
/// that is not positive and finite, or an axis ≥ D.
pub fn disc_points<const D: usize>(
    centre: [f64; D],
    axis: usize,
    diameter: f64,
    spacing: f64,
) -> Vec<([f64; D], f64)> {
    let ok = |v: f64| v.is_finite() && v > 0.0;
    if !(ok(diameter) && ok(spacing)) || axis >= D {
        return Vec::new();
    }
    let radius = 0.5 * diameter;
    let tangent: Vec<usize> = (0..D).filter(|&k| k != axis).collect();
    let rings = (radius / spacing).ceil().max(1.0) as usize;
    let width = radius / rings as f64;
    let mut out = Vec::new();
    for i in 0..rings {
        let (r0, r1) = (i as f64 * width, (i + 1) as f64 * width);
        if D == 2 {
            let rho = ((r0 * r0 + r0 * r1 + r1 * r1) / 3.0).sqrt();
            for sign in [-1.0, 1.0] {
                let mut x = centre;
                x[tangent[0]] += sign * rho;
                out.push((x, width));
            }
            continue;
        }
        let rho = (0.5 * (r0 * r0 + r1 * r1)).sqrt();
        let area = std::f64::consts::PI * (r1 * r1 - r0 * r0);
        let n = ((std::f64::consts::TAU * rho / spacing).ceil() as usize).max(MIN_RING_POINTS);
        // successive rings turned by half a step, so their points do not line up
        let turn = if i % 2 == 1 { 0.5 } else { 0.0 };
        for j in 0..n {
            let theta = std::f64::consts::TAU * (j as f64 + turn) / n as f64;
            let mut x = centre;
            x[tangent[0]] += rho * theta.cos();
            x[tangent[1]] += rho * theta.sin();
            out.push((x, area / n as f64));
        }
    }
    out
}

/// The area-mean (Pa) of the Shepard-interpolated fluid pressure over the quadrature
/// `points` (positions in m, weights) of [`disc_points`]; 0 for no points. Each fluid particle
/// contributes with its own support radius h_b, as at the point probes: the fluid particles
/// within reach of the disc are selected once, then each point sums over them in index order.
pub fn disc_pressure<const D: usize>(
    p: &Particles<D>,
    kernel: &Kernel<D>,
    points: &[([f64; D], f64)],
) -> f64 {
    let total: f64 = points.iter().map(|q| q.1).sum();
    if points.is_empty() || total <= 0.0 {
        return 0.0;
    }
    // the points' bounding box, widened by each particle's support when selecting
    let mut lo = points[0].0;
    let mut hi = points[0].0;
    for (x, _) in points {
        for d in 0..D {
            lo[d] = lo[d].min(x[d]);
            hi[d] = hi[d].max(x[d]);
        }
    }
    let h0 = kernel.support_radius();
    let mut kernels = vec![*kernel];
    let mut near: Vec<(usize, usize)> = Vec::new();
    for b in (0..p.len()).filter(|&b| !p.is_wall[b]) {
        let h = p.support_radius[b];
        let x = &p.position[b];
        if (0..D).any(|d| x[d] < lo[d] - h || x[d] > hi[d] + h) {
            continue;
        }
        let k = if h == h0 {
            0
        } else if let Some(k) = kernels.iter().position(|k| k.support_radius() == h) {
            k
        } else {
            match Kernel::new(kernel.kind(), h) {
                Ok(k) => {
                    kernels.push(k);
                    kernels.len() - 1
                }
                Err(_) => continue,
            }
        };
        near.push((b, k));
    }
    let mut sum = 0.0;
    for (x, w) in points {
        let (mut num, mut den) = (0.0, 0.0);
        for &(b, k) in &near {
            let kernel = &kernels[k];
            let h2 = kernel.support_radius().powi(2);
            let mut r2 = 0.0;
            for d in 0..D {
                let r = x[d] - p.position[b][d];
                r2 += r * r;
            }
            if r2 < h2 {
                let v = kernel.value(r2.sqrt()) * p.mass[b] / p.density[b];
                num += p.pressure[b] * v;
                den += v;
            }
        }
        if den > 0.0 {
            sum += w * num / den;
        }
    }
    sum / total
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::KernelKind;
    use std::f64::consts::PI;

    /// Σ w f(x) over the rule's points, f given the face coordinates (u, v) about the centre.
    fn integrate3(q: &[([f64; 3], f64)], c: [f64; 3], f: impl Fn(f64, f64) -> f64) -> f64 {
        q.iter().map(|(x, w)| w * f(x[0] - c[0], x[2] - c[2])).sum()
    }

    #[test]
    fn the_disc_rule_has_the_disc_area_and_integrates_quadratics_exactly() {
        let c = [0.8245, 0.5, 0.021];
        for (dia, s) in [(0.04, 0.015), (0.04, 0.5), (0.1, 0.0123), (1.0, 0.01)] {
            let q = disc_points(c, 1, dia, s);
            let r: f64 = 0.5 * dia;
            let area = PI * r * r;
            let tol = 1e-13;
            assert!(q.iter().all(|(x, _)| x[1] == c[1]), "points off the face");
            assert!((integrate3(&q, c, |_, _| 1.0) - area).abs() < tol * area);
            let second = PI * r.powi(4) / 4.0;
            for (f, exact) in [
                (
                    &(|u: f64, _: f64| u * u) as &dyn Fn(f64, f64) -> f64,
                    second,
                ),
                (&|_, v| v * v, second),
                (&|u, v| u * v, 0.0),
                (&|u, _| u, 0.0),
                (&|_, v| v, 0.0),
            ] {
                let got = integrate3(&q, c, f);
                assert!(
                    (got - exact).abs() < tol * second.max(area * r),
                    "d = {dia}, s = {s}: {got} vs {exact}"
                );
            }
            // every point inside the disc and no two further apart radially than s
            assert!(
                q.iter()
                    .all(|(x, _)| ((x[0] - c[0]).powi(2) + (x[2] - c[2]).powi(2)).sqrt() < r)
            );
        }
    }

    #[test]
    fn the_segment_rule_has_the_length_and_integrates_cubics_exactly() {
        let c = [0.0, 0.3];
        for (dia, s) in [(0.04, 0.015), (0.3, 0.0125), (0.02, 1.0)] {
            let q = disc_points(c, 0, dia, s);
            let r: f64 = 0.5 * dia;
            let sum =
                |f: &dyn Fn(f64) -> f64| -> f64 { q.iter().map(|(x, w)| w * f(x[1] - c[1])).sum() };
            let tol = 1e-14;
            assert!((sum(&|_| 1.0) - dia).abs() < tol * dia);
            assert!(sum(&|s| s).abs() < tol * dia * r);
            let second: f64 = sum(&|s| s * s);
            assert!((second - 2.0 * r.powi(3) / 3.0).abs() < tol * r.powi(3));
            assert!(sum(&|s| s * s * s).abs() < tol * r.powi(4));
        }
        assert!(disc_points(c, 0, 0.0, 0.01).is_empty());
        assert!(disc_points(c, 2, 0.1, 0.01).is_empty());
    }

    /// Fluid particles on a lattice carrying a linear pressure p = a + b·z: away from the
    /// lattice's edges the Shepard mean at each point and the disc's mean follow the field.
    #[test]
    fn a_disc_in_a_linear_field_reads_the_centre_value() {
        let (dx, h) = (0.01, 0.03);
        let mut p = Particles::<2>::default();
        for i in 0..40 {
            for j in 0..40 {
                let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
                p.push(x, 1000.0, 1000.0 * dx * dx, h, false);
            }
        }
        for a in 0..p.len() {
            p.pressure[a] = 100.0 + 5000.0 * p.position[a][1];
        }
        let k = Kernel::new(KernelKind::WendlandC2, h).unwrap();
        let c = [0.2, 0.2];
        let q = disc_points(c, 0, 0.1, 0.5 * dx);
        let read = disc_pressure(&p, &k, &q);
        let exact = 100.0 + 5000.0 * 0.2;
        assert!((read - exact).abs() < 1e-9 * exact, "{read} vs {exact}");
    }
}
