//! Kernel properties checked against mathematics: normalisation, derivatives, compact support,
//! the continuum moment identities, and the closed-form second moments.

use sphmoments::kernel::quadrature::gauss_legendre;
use sphmoments::kernel::{GAUSSIAN_A, Kernel, KernelKind, ball_volume, sphere_area};
use std::f64::consts::PI;

/// Radial nodes/weights on [0, h], split at the kernel's breakpoints, 40 points per piece.
fn radial_rule(kind: KernelKind, h: f64) -> Vec<(f64, f64)> {
    let (x, w) = gauss_legendre(40);
    let mut edges = vec![0.0];
    edges.extend(kind.breakpoints_for_tests());
    edges.push(1.0);
    let mut out = Vec::new();
    for e in edges.windows(2) {
        let (m, s) = (0.5 * (e[0] + e[1]) * h, 0.5 * (e[1] - e[0]) * h);
        for (xi, wi) in x.iter().zip(&w) {
            out.push((m + s * xi, wi * s));
        }
    }
    out
}

trait Breaks {
    fn breakpoints_for_tests(self) -> Vec<f64>;
}
impl Breaks for KernelKind {
    fn breakpoints_for_tests(self) -> Vec<f64> {
        // Independent of the library's own list: the piece boundaries of the definitions.
        match self {
            KernelKind::CubicSpline => vec![0.5],
            KernelKind::QuinticSpline => vec![1.0 / 3.0, 2.0 / 3.0],
            _ => vec![],
        }
    }
}

/// Quadrature points (position, weight) covering the ball of radius h in D dimensions:
/// Gauss–Legendre in r; in 2D a 64-point trapezoid in θ (exact for trigonometric polynomials);
/// in 3D Gauss–Legendre in cos φ times the trapezoid in θ.
fn ball_rule<const D: usize>(kind: KernelKind, h: f64) -> Vec<([f64; D], f64)> {
    let radial = radial_rule(kind, h);
    let mut out = Vec::new();
    match D {
        1 => {
            for &(r, w) in &radial {
                let mut p = [0.0; D];
                p[0] = r;
                out.push((p, w));
                p[0] = -r;
                out.push((p, w));
            }
        }
        2 => {
            let nt = 64;
            for &(r, w) in &radial {
                for k in 0..nt {
                    let t = 2.0 * PI * (k as f64 + 0.37) / nt as f64;
                    let mut p = [0.0; D];
                    p[0] = r * t.cos();
                    p[1] = r * t.sin();
                    out.push((p, w * r * 2.0 * PI / nt as f64));
                }
            }
        }
        _ => {
            let nt = 32;
            let (cx, cw) = gauss_legendre(16);
            for &(r, w) in &radial {
                for (ci, wi) in cx.iter().zip(&cw) {
                    let s = (1.0 - ci * ci).sqrt();
                    for k in 0..nt {
                        let t = 2.0 * PI * (k as f64 + 0.37) / nt as f64;
                        let mut p = [0.0; D];
                        p[0] = r * s * t.cos();
                        p[1] = r * s * t.sin();
                        p[2] = r * ci;
                        out.push((p, w * r * r * wi * 2.0 * PI / nt as f64));
                    }
                }
            }
        }
    }
    out
}

fn norm<const D: usize>(p: &[f64; D]) -> f64 {
    p.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn check_normalisation<const D: usize>() {
    let h = 0.7;
    for kind in KernelKind::ALL {
        let k = Kernel::<D>::new(kind, h).unwrap();
        // radial: |S^{d-1}| ∫ W(r) r^{d-1} dr
        let radial: f64 = radial_rule(kind, h)
            .iter()
            .map(|&(r, w)| w * k.value(r) * r.powi(D as i32 - 1))
            .sum();
        let total = sphere_area(D) * radial;
        assert!(
            (total - 1.0).abs() < 1e-12,
            "{} {D}D: ∫W dV = {total}",
            kind.name()
        );
    }
}

#[test]
fn integral_of_w_is_one_in_1d_2d_3d() {
    check_normalisation::<1>();
    check_normalisation::<2>();
    check_normalisation::<3>();
}

fn check_moment_identities<const D: usize>() {
    let h = 1.3;
    for kind in KernelKind::ALL {
        let k = Kernel::<D>::new(kind, h).unwrap();
        let rule = ball_rule::<D>(kind, h);
        let mut grad = [0.0; D];
        let mut second = [[0.0; D]; D];
        let mut w_total = 0.0;
        for (p, w) in &rule {
            // r_ab = p (particle a at p, b at the origin)
            let g = k.gradient(*p);
            w_total += w * k.value(norm(p));
            for i in 0..D {
                grad[i] += w * g[i];
                for j in 0..D {
                    second[i][j] -= w * p[j] * g[i];
                }
            }
        }
        assert!(
            (w_total - 1.0).abs() < 1e-12,
            "{} {D}D: ∫W = {w_total}",
            kind.name()
        );
        let expected = kind.gradient_moment(D);
        for i in 0..D {
            assert!(
                grad[i].abs() < 1e-12 / h,
                "{} {D}D: ∫∂{i}W dV = {}",
                kind.name(),
                grad[i]
            );
            for j in 0..D {
                let want = if i == j { expected } else { 0.0 };
                assert!(
                    (second[i][j] - want).abs() < 1e-12,
                    "{} {D}D: −∫ r_{j} ∂_{i}W dV = {} (want {want})",
                    kind.name(),
                    second[i][j]
                );
            }
        }
    }
}

#[test]
fn continuum_gradient_identities() {
    check_moment_identities::<1>();
    check_moment_identities::<2>();
    check_moment_identities::<3>();
}

#[test]
fn truncated_gaussian_deficit_matches_closed_form() {
    // 1 − α_d e^{−a} |B_d|, with the 2D value 0.99889 in docs/conventions.md § 4.
    let g = KernelKind::Gaussian;
    for d in 1..=3 {
        let closed = 1.0 - g.alpha(d) * (-GAUSSIAN_A).exp() * ball_volume(d);
        assert!((g.gradient_moment(d) - closed).abs() < 1e-15);
    }
    assert!(
        (g.gradient_moment(2) - 0.99889).abs() < 5e-6,
        "{}",
        g.gradient_moment(2)
    );
    // and the quadrature test above checks −∫ r_j ∂_i W against this value.
}

#[test]
fn dwdr_matches_central_differences() {
    for kind in KernelKind::ALL {
        let k = Kernel::<2>::new(kind, 0.9).unwrap();
        for i in 1..200 {
            let r = 0.9 * i as f64 / 200.0;
            let z = r / 0.9;
            if [1.0 / 3.0, 0.5, 2.0 / 3.0]
                .iter()
                .any(|b| (z - b).abs() < 1e-3)
            {
                continue;
            }
            let e = 1e-6;
            let fd = (k.value(r + e) - k.value(r - e)) / (2.0 * e);
            let scale = k.value(0.0) / 0.9;
            assert!(
                (fd - k.dwdr(r)).abs() < 1e-7 * scale,
                "{} r={r}: fd {fd} vs {}",
                kind.name(),
                k.dwdr(r)
            );
            // the combined evaluation agrees with the separate one
            let (f, fdz) = kind.shape_and_derivative_over_z(z);
            assert!((f - kind.shape(z)).abs() < 1e-15);
            assert!(
                (fdz * z - kind.shape_derivative(z)).abs() < 1e-13,
                "{} z={z}",
                kind.name()
            );
        }
    }
}

#[test]
fn compact_support() {
    for kind in KernelKind::ALL {
        let k = Kernel::<3>::new(kind, 0.5).unwrap();
        for r in [0.5, 0.5 * (1.0 + 1e-15), 0.6, 1.0, 1e300] {
            assert_eq!(k.value(r), 0.0, "{} at r = {r}", kind.name());
            assert_eq!(k.dwdr(r), 0.0, "{} at r = {r}", kind.name());
        }
        assert!(k.value(0.5 * (1.0 - 1e-3)) > 0.0);
        assert_eq!(k.gradient([0.0; 3]), [0.0; 3]);
    }
}

#[test]
fn second_moments_match_exact_rationals() {
    // c_K = d / μ̂₂ in closed form (docs/conventions.md § 2)
    let exact: &[(KernelKind, [f64; 3])] = &[
        (KernelKind::WendlandC2, [14.0, 72.0 / 5.0, 15.0]),
        (
            KernelKind::WendlandC4,
            [55.0 / 3.0, 132.0 / 7.0, 39.0 / 2.0],
        ),
        (KernelKind::WendlandC6, [91.0 / 4.0, 70.0 / 3.0, 24.0]),
        (KernelKind::Poly6, [9.0, 10.0, 11.0]),
        (KernelKind::CubicSpline, [12.0, 392.0 / 31.0, 40.0 / 3.0]),
        (
            KernelKind::QuinticSpline,
            [18.0, 51624.0 / 2771.0, 135.0 / 7.0],
        ),
    ];
    for (kind, c) in exact {
        for d in 1..=3 {
            let got = kind.c_k(d);
            assert!(
                (got - c[d - 1]).abs() < 1e-12 * c[d - 1],
                "{} {d}D: c_K = {got}, want {}",
                kind.name(),
                c[d - 1]
            );
        }
    }
    // Gaussian: the decimals of docs/conventions.md § 2 (closed form with erf)
    let quoted: &[(KernelKind, [f64; 3], f64)] =
        &[(KernelKind::Gaussian, [18.00752, 18.02002, 18.04525], 1e-5)];
    for (kind, c, tol) in quoted {
        for d in 1..=3 {
            assert!(
                (kind.c_k(d) - c[d - 1]).abs() < *tol,
                "{} {d}D: {}",
                kind.name(),
                kind.c_k(d)
            );
        }
    }
    // Continuum: μ̂₂ by independent radial quadrature of r² W
    for kind in KernelKind::ALL {
        let k = Kernel::<2>::new(kind, 1.0).unwrap();
        let mu: f64 = sphere_area(2)
            * radial_rule(kind, 1.0)
                .iter()
                .map(|&(r, w)| w * r * r * k.value(r) * r)
                .sum::<f64>();
        assert!(
            (mu - kind.mu2(2)).abs() < 1e-13,
            "{}: {mu} vs {}",
            kind.name(),
            kind.mu2(2)
        );
    }
}

#[test]
fn alpha_closed_forms_match_reference_table() {
    // docs/conventions.md § 2 (decimal values of the closed forms)
    let table: &[(KernelKind, f64, f64)] = &[
        (KernelKind::WendlandC2, 2.228169203, 3.342253805),
        (KernelKind::WendlandC4, 2.864788976, 4.923856052),
        (KernelKind::WendlandC6, 3.546881589, 6.788953041),
        (KernelKind::Poly6, 1.273239545, 1.566681471),
        (KernelKind::CubicSpline, 1.818913635, 2.546479089),
        (KernelKind::QuinticSpline, 10.19457332, 17.40359303),
        (KernelKind::Gaussian, 2.865142562336, 4.850986001888),
    ];
    for &(kind, a2, a3) in table {
        assert!((kind.alpha(2) - a2).abs() < 1e-8, "{}", kind.name());
        assert!((kind.alpha(3) - a3).abs() < 1e-8, "{}", kind.name());
    }
    assert!((KernelKind::Gaussian.alpha(1) - 1.692606141154).abs() < 1e-11);
}

#[test]
fn invalid_support_radius_is_an_error() {
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(Kernel::<2>::new(KernelKind::WendlandC2, h).is_err());
    }
    assert!(KernelKind::from_name("wendland-c3").is_err());
    for k in KernelKind::ALL {
        assert_eq!(KernelKind::from_name(k.name()).unwrap(), k);
    }
}
