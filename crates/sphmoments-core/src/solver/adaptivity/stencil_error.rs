//! Density error of a splitting stencil (Feldman & Bonet 2007, IJNME 72:295; Vacondio et al.
//! 2013, CMAME 256:132 and 2016, CMAME 300:442).
//!
//! Splitting a parent of mass m and support radius h at the origin into daughters of mass
//! λ_k m at ε h e_k with support α h changes the density field it contributes by
//! Δ(x) = m (Σ_k λ_k W(x − ε h e_k, α h) − W(x, h)). Feldman & Bonet take the L2 norm of Δ as
//! the global error of a split; here it is made relative and scale free (h = 1, m = 1):
//!
//! ```text
//! e(ε, α) = sqrt( ∫ Δ(x)² dx / ∫ W(x, h)² dx ),
//! ```
//!
//! which Vacondio et al. minimise over ε (and α) for their 2D hexagon and 3D icosahedron. The
//! discrete counterpart, [`lattice_error`], measures the change of the summation density
//! ρ_j = Σ_b m_b W(|x_j − x_b|, (h_j + h_b)/2) around one split in a regular lattice.
//!
//! ε is in units of the parent's *support radius* (the papers use smoothing lengths, half of
//! it), as everywhere in [`super::stencil`].

use super::stencil::{
    ICOSAHEDRON_SUPPORT_RATIO, Stencil, hexagon, icosahedron, lattice, rotation_for,
};
use crate::kernel::quadrature::{gauss_legendre, integrate_pieces};
use crate::kernel::{Kernel, KernelKind, sphere_area};
use std::fmt::Write as _;

/// Gauss–Legendre points per quadrature cell and axis.
const POINTS_PER_CELL: usize = 4;
/// Quadrature cells per parent support radius and axis (converged to < 1e-3 relative; see the
/// test `quadrature_is_converged`).
const CELLS_PER_H: usize = 12;

/// Relative Feldman–Bonet L2 density error e of splitting one particle with `stencil` and
/// kernel `kind` (module docs). Integrated with a composite tensor-product Gauss–Legendre rule
/// over the box [−L, L]^D, L = max(1, ε + α), halved along every axis in which the stencil is
/// mirror symmetric; ∫ W² is integrated radially (exact for the piecewise-polynomial kernels).
pub fn continuous_error<const D: usize>(stencil: &Stencil<D>, kind: KernelKind) -> f64 {
    continuous_error_with(stencil, kind, CELLS_PER_H)
}

/// [`continuous_error`] with `cells` quadrature cells per support radius.
fn continuous_error_with<const D: usize>(
    stencil: &Stencil<D>,
    kind: KernelKind,
    cells: usize,
) -> f64 {
    let parent = Kernel::<D>::new(kind, 1.0).expect("h = 1 is valid");
    let alpha = stencil.support_ratio;
    let daughter = Kernel::<D>::new(kind, alpha).expect("support ratio must be positive");
    let centres = stencil.offsets(1.0, &rotation_for(stencil, &[0.0; D]));
    let lambda = &stencil.mass_fractions;
    let reach = (stencil.epsilon + alpha).max(1.0);
    let axes: [(Vec<f64>, Vec<f64>); D] =
        std::array::from_fn(|i| axis_rule(reach, cells, mirror_symmetric(stencil, i)));
    let n: [usize; D] = std::array::from_fn(|i| axes[i].0.len());
    let total: usize = n.iter().product();
    let (a2, mut idx, mut sum) = (alpha * alpha, [0usize; D], 0.0);
    for _ in 0..total {
        let mut x = [0.0; D];
        let mut w = 1.0;
        for i in 0..D {
            x[i] = axes[i].0[idx[i]];
            w *= axes[i].1[idx[i]];
        }
        let r2: f64 = x.iter().map(|v| v * v).sum();
        let mut diff = if r2 < 1.0 {
            -parent.value(r2.sqrt())
        } else {
            0.0
        };
        for (c, l) in centres.iter().zip(lambda) {
            let d2: f64 = (0..D).map(|i| (x[i] - c[i]) * (x[i] - c[i])).sum();
            if d2 < a2 {
                diff += l * daughter.value(d2.sqrt());
            }
        }
        sum += w * diff * diff;
        for i in 0..D {
            idx[i] += 1;
            if idx[i] < n[i] {
                break;
            }
            idx[i] = 0;
        }
    }
    (sum / self_overlap::<D>(kind)).sqrt()
}

/// ∫ W(x, 1)² dx = S_D ∫₀¹ W(r)² r^{D−1} dr, split at the spline knots.
fn self_overlap<const D: usize>(kind: KernelKind) -> f64 {
    let k = Kernel::<D>::new(kind, 1.0).expect("h = 1 is valid");
    let g = |r: f64| k.value(r).powi(2) * r.powi(D as i32 - 1);
    sphere_area(D) * integrate_pieces(g, &[1.0 / 3.0, 0.5, 2.0 / 3.0], 16)
}

/// Nodes and weights along one axis: `cells`·L Gauss–Legendre cells on [−L, L], or on [0, L]
/// with doubled weights when the integrand is even in this axis.
fn axis_rule(reach: f64, cells: usize, half: bool) -> (Vec<f64>, Vec<f64>) {
    let (gx, gw) = gauss_legendre(POINTS_PER_CELL);
    let m = (reach * cells as f64).ceil() as usize;
    let (lo, count, scale) = if half {
        (0.0, m, 2.0)
    } else {
        (-reach, 2 * m, 1.0)
    };
    let width = reach / m as f64;
    let (mut x, mut w) = (Vec::new(), Vec::new());
    for c in 0..count {
        let mid = lo + (c as f64 + 0.5) * width;
        for (xi, wi) in gx.iter().zip(&gw) {
            x.push(mid + 0.5 * width * xi);
            w.push(0.5 * width * wi * scale);
        }
    }
    (x, w)
}

/// True if reflecting every direction in axis `i` maps the stencil onto itself (same masses).
fn mirror_symmetric<const D: usize>(s: &Stencil<D>, i: usize) -> bool {
    s.directions.iter().zip(&s.mass_fractions).all(|(d, l)| {
        let mut r = *d;
        r[i] = -r[i];
        s.directions
            .iter()
            .zip(&s.mass_fractions)
            .any(|(e, m)| (l - m).abs() <= 1e-14 && (0..D).all(|k| (r[k] - e[k]).abs() <= 1e-12))
    })
}

/// Relative summation-density errors around one split in a regular lattice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatticeError {
    /// max_j |ρ_split,j − ρ_ref,j| / ρ_ref,j.
    pub max_rel: f64,
    /// Root mean square of the same relative errors.
    pub rms_rel: f64,
}

/// Summation-density error of one split in a square (2D) / cubic (3D) lattice, dx = 1, unit
/// density (m = dx^D), every particle of support h = `h_over_dx`·dx, the lattice reaching at
/// least 2h beyond the split particle at its centre. The centre particle is replaced by the
/// daughters of `stencil` (mass λ_k m, support α h); at every lattice particle within h of the
/// split and at every daughter, ρ_j = Σ_b m_b W(|x_j − x_b|, (h_j + h_b)/2) is compared with the
/// unsplit lattice's Σ_b m W(|x_j − x_b|, h) at the same point.
pub fn lattice_error<const D: usize>(
    stencil: &Stencil<D>,
    kind: KernelKind,
    h_over_dx: f64,
) -> LatticeError {
    let h = h_over_dx;
    let alpha = stencil.support_ratio;
    let k_lat = Kernel::<D>::new(kind, h).expect("h/dx must be positive");
    let k_dau = Kernel::<D>::new(kind, alpha * h).expect("support ratio must be positive");
    let k_mix = Kernel::<D>::new(kind, 0.5 * (1.0 + alpha) * h).expect("positive");
    let n = (2.0 * h).ceil() as i64 + 1;
    let side = (2 * n + 1) as usize;
    let lattice: Vec<[f64; D]> = (0..side.pow(D as u32))
        .map(|mut c| {
            std::array::from_fn(|_| {
                let v = (c % side) as i64 - n;
                c /= side;
                v as f64
            })
        })
        .collect();
    let dist = |a: &[f64; D], b: &[f64; D]| -> f64 {
        (0..D).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
    };
    let origin = [0.0; D];
    let others: Vec<&[f64; D]> = lattice.iter().filter(|x| dist(x, &origin) > 0.0).collect();
    let daughters = stencil.offsets(h, &rotation_for(stencil, &[0.0; D]));
    let masses = stencil.masses(1.0);
    let reference = |x: &[f64; D]| -> f64 { lattice.iter().map(|b| k_lat.value(dist(x, b))).sum() };
    // ρ at x of a lattice particle (own = k_lat) or a daughter (own = k_dau) after the split.
    let split = |x: &[f64; D], is_daughter: bool| -> f64 {
        let (to_lat, to_dau) = if is_daughter {
            (&k_mix, &k_dau)
        } else {
            (&k_lat, &k_mix)
        };
        let lat: f64 = others.iter().map(|b| to_lat.value(dist(x, b))).sum();
        let dau: f64 = daughters
            .iter()
            .zip(&masses)
            .map(|(d, m)| m * to_dau.value(dist(x, d)))
            .sum();
        lat + dau
    };
    let mut errors: Vec<f64> = others
        .iter()
        .filter(|x| dist(x, &origin) < h)
        .map(|x| (split(x, false) - reference(x)).abs() / reference(x))
        .collect();
    for d in &daughters {
        errors.push((split(d, true) - reference(d)).abs() / reference(d));
    }
    LatticeError {
        max_rel: errors.iter().copied().fold(0.0, f64::max),
        rms_rel: (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt(),
    }
}

/// `stencil` with ε replaced.
fn with_epsilon<const D: usize>(stencil: &Stencil<D>, epsilon: f64) -> Stencil<D> {
    Stencil {
        epsilon,
        ..stencil.clone()
    }
}

/// ε in [lo, hi] minimising [`continuous_error`] (α and masses of `stencil` kept), and the
/// error there: a 13-point scan, then golden-section search in the bracket of the best point
/// down to |Δε| < 1e−5.
pub fn optimal_epsilon<const D: usize>(
    stencil: &Stencil<D>,
    kind: KernelKind,
    lo: f64,
    hi: f64,
) -> (f64, f64) {
    let e = |eps: f64| continuous_error(&with_epsilon(stencil, eps), kind);
    const SCAN: usize = 13;
    let xs: Vec<f64> = (0..SCAN)
        .map(|i| lo + (hi - lo) * i as f64 / (SCAN - 1) as f64)
        .collect();
    let ys: Vec<f64> = xs.iter().map(|&x| e(x)).collect();
    let best = (0..SCAN)
        .min_by(|&a, &b| ys[a].total_cmp(&ys[b]))
        .unwrap_or(0);
    let (mut a, mut b) = (xs[best.saturating_sub(1)], xs[(best + 1).min(SCAN - 1)]);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (e(c), e(d));
    while b - a > 1e-5 {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = e(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = e(d);
        }
    }
    let x = 0.5 * (a + b);
    let fx = e(x);
    if fx <= ys[best] {
        (x, fx)
    } else {
        (xs[best], ys[best])
    }
}

/// The kernels of [`error_table`].
pub const TABLE_KERNELS: [KernelKind; 4] = [
    KernelKind::WendlandC2,
    KernelKind::CubicSpline,
    KernelKind::QuinticSpline,
    KernelKind::WendlandC4,
];

/// One Markdown row of [`error_table`].
fn row<const D: usize>(out: &mut String, name: &str, s: &Stencil<D>, kind: KernelKind) {
    let l = lattice_error(s, kind, 3.0);
    let _ = writeln!(
        out,
        "| {name} | {} | {:.3} | {:.2} | {:.4} | {:.3e} | {:.3e} |",
        kind.name(),
        s.epsilon,
        s.support_ratio,
        continuous_error(s, kind),
        l.max_rel,
        l.rms_rel
    );
}

/// Markdown table of the continuous error e and the lattice errors (h/dx = 3) for the 2D
/// hexagon (published ε = 0.2, α = 0.9, and ε optimal per kernel at α = 0.9) and the 3D
/// icosahedron (default ε = [`super::stencil::ICOSAHEDRON_EPSILON`], ε optimal per kernel, and ε = 0.325 of one
/// public GPU code, 0.65 smoothing lengths; all at α = 0.7), for Wendland C2, cubic and quintic
/// spline and Wendland C4.
pub fn error_table() -> String {
    let mut out = String::from(
        "| stencil | kernel | ε (support radii) | α | e | lattice max rel | lattice rms rel |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for kind in TABLE_KERNELS {
        row(
            &mut out,
            "2D lattice 2×2 (default)",
            &lattice::<2>(3.0),
            kind,
        );
        row(
            &mut out,
            "3D lattice 2×2×2 (default)",
            &lattice::<3>(3.0),
            kind,
        );
        row(&mut out, "2D hexagon (published)", &hexagon(), kind);
        let (eps, _) = optimal_epsilon(&hexagon(), kind, 0.05, 0.45);
        row(
            &mut out,
            "2D hexagon (ε optimal)",
            &with_epsilon(&hexagon(), eps),
            kind,
        );
        row(&mut out, "3D icosahedron (default)", &icosahedron(), kind);
        let (eps, _) = optimal_epsilon(&icosahedron(), kind, 0.05, 0.6);
        row(
            &mut out,
            "3D icosahedron (ε optimal)",
            &with_epsilon(&icosahedron(), eps),
            kind,
        );
        let gpu = Stencil {
            epsilon: 0.325,
            support_ratio: ICOSAHEDRON_SUPPORT_RATIO,
            ..icosahedron()
        };
        row(&mut out, "3D icosahedron (GPU code)", &gpu, kind);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::adaptivity::stencil::ICOSAHEDRON_EPSILON;

    fn collapsed<const D: usize>(s: Stencil<D>) -> Stencil<D> {
        Stencil {
            epsilon: 0.0,
            support_ratio: 1.0,
            ..s
        }
    }

    #[test]
    fn collapsed_stencil_has_zero_error() {
        for kind in TABLE_KERNELS {
            let e2 = continuous_error(&collapsed(hexagon()), kind);
            let e3 = continuous_error(&collapsed(icosahedron()), kind);
            assert!(e2 < 1e-12 && e3 < 1e-12, "{kind:?}: {e2} {e3}");
        }
        // and a real split is not zero
        assert!(continuous_error(&hexagon(), KernelKind::WendlandC2) > 1e-3);
    }

    #[test]
    fn quadrature_is_converged() {
        for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
            let s = hexagon();
            let (a, b) = (
                continuous_error_with(&s, kind, CELLS_PER_H),
                continuous_error_with(&s, kind, 2 * CELLS_PER_H),
            );
            assert!((a - b).abs() < 1e-3 * b, "2D {kind:?}: {a} vs {b}");
        }
        let s = icosahedron();
        let k = KernelKind::WendlandC2;
        let (a, b) = (
            continuous_error_with(&s, k, CELLS_PER_H),
            continuous_error_with(&s, k, 2 * CELLS_PER_H),
        );
        assert!((a - b).abs() < 1e-3 * b, "3D: {a} vs {b}");
    }

    #[test]
    fn icosahedron_epsilon_is_a_local_minimum() {
        let s = icosahedron();
        let k = KernelKind::WendlandC2;
        let e0 = continuous_error(&s, k);
        // ±0.005 also rejects the GPU code's 0.325, since e(0.32) < e(0.325)
        for d in [-0.02, -0.005, 0.005, 0.02] {
            let e = continuous_error(&with_epsilon(&s, ICOSAHEDRON_EPSILON + d), k);
            assert!(
                e > e0,
                "e({}) = {e} <= e({ICOSAHEDRON_EPSILON}) = {e0}",
                ICOSAHEDRON_EPSILON + d
            );
        }
    }

    #[test]
    fn collapsed_stencil_leaves_the_lattice_density_unchanged() {
        for kind in [KernelKind::WendlandC2, KernelKind::CubicSpline] {
            let l2 = lattice_error(&collapsed(hexagon()), kind, 3.0);
            let l3 = lattice_error(&collapsed(icosahedron()), kind, 3.0);
            assert!(l2.max_rel < 1e-12 && l3.max_rel < 1e-12, "{l2:?} {l3:?}");
        }
        let l = lattice_error(&hexagon(), KernelKind::WendlandC2, 3.0);
        assert!(l.max_rel > 1e-4 && l.rms_rel <= l.max_rel, "{l:?}");
    }

    #[test]
    fn the_measure_discriminates_a_poor_stencil() {
        let k = KernelKind::WendlandC2;
        let good = continuous_error(&hexagon(), k);
        let poor = continuous_error(&with_epsilon(&hexagon(), 0.45), k);
        assert!(good < 0.5 * poor, "{good} vs {poor}");
        let lg = lattice_error(&hexagon(), k, 3.0);
        let lp = lattice_error(&with_epsilon(&hexagon(), 0.45), k, 3.0);
        assert!(lg.rms_rel < lp.rms_rel, "{lg:?} vs {lp:?}");
    }

    #[test]
    #[ignore = "prints the stencil error table (slow in debug)"]
    fn print_error_table() {
        let k = KernelKind::WendlandC2;
        let (eps, e) = optimal_epsilon(&icosahedron(), k, 0.05, 0.6);
        println!("optimal icosahedron ε (Wendland C2, α = 0.7): {eps:.5}, e = {e:.5}\n");
        let (eps2, e2) = optimal_epsilon(&hexagon(), k, 0.05, 0.45);
        println!("optimal hexagon ε (Wendland C2, α = 0.9): {eps2:.5}, e = {e2:.5}\n");
        println!("| ε | e hexagon (α 0.9) | e icosahedron (α 0.7) |\n|---|---|---|");
        for eps in [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.325, 0.35, 0.4, 0.45, 0.5] {
            println!(
                "| {eps:.3} | {:.4} | {:.4} |",
                continuous_error(&with_epsilon(&hexagon(), eps), k),
                continuous_error(&with_epsilon(&icosahedron(), eps), k)
            );
        }
        println!("\n{}", error_table());
    }
}
