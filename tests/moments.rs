//! The moments matrix (paper Eq. 3, docs/conventions.md § 5) against mathematics: lattice interiors give the
//! identity, a flat free surface gives the continuum half-space values, a brute-force
//! re-implementation of the formulas agrees, and the matrix transforms correctly.

mod common;
use common::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use sphmoments::kernel::quadrature::integrate_pieces;
use sphmoments::kernel::{Kernel, KernelKind};
use sphmoments::moments::{self, Diagnostics};

/// Tolerance on max_ij |M_ij − I_ij| for the centre of a lattice, by h/dx (all kernels;
/// Cartesian 2D/3D and hexagonal). The measured values are printed with `--nocapture`.
const LATTICE_TOL: [(f64, f64); 3] = [(2.0, 0.35), (3.0, 0.02), (4.0, 0.006)];

/// The ideal matrix of a full support: the identity, except the truncated Gaussian's lower
/// block, whose continuum value is δ_ij (1 − α_d e^{−9} |B_d|).
fn ideal(kind: KernelKind, d: usize) -> Vec<f64> {
    let side = d + 1;
    (0..side * side)
        .map(|k| match (k / side, k % side) {
            (0, 0) => 1.0,
            (i, j) if i == j => kind.gradient_moment(d),
            _ => 0.0,
        })
        .collect()
}

fn dev(m: &[f64], ideal: &[f64]) -> f64 {
    m.iter()
        .zip(ideal)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn lattice_interior_is_identity() {
    let dx = 0.01;
    for kind in KernelKind::ALL {
        for (hdx, tol) in LATTICE_TOL {
            let k2 = Kernel::<2>::new(kind, hdx * dx).unwrap();
            let sq = square(21, dx);
            let d = moments::compute(&sq, &vec![dx * dx; sq.len()], &k2, false).unwrap();
            let e_sq = dev(d.matrix(closest(&sq, [0.0; 2])), &ideal(kind, 2));
            let hx = hexagonal(25, dx);
            let d = moments::compute(
                &hx,
                &vec![dx * dx * 3f64.sqrt() / 2.0; hx.len()],
                &k2,
                false,
            )
            .unwrap();
            let e_hex = dev(d.matrix(closest(&hx, [0.0; 2])), &ideal(kind, 2));
            let k3 = Kernel::<3>::new(kind, hdx * dx).unwrap();
            let cb = cube(11, dx);
            let d = moments::compute(&cb, &vec![dx.powi(3); cb.len()], &k3, false).unwrap();
            let e_cb = dev(d.matrix(closest(&cb, [0.0; 3])), &ideal(kind, 3));
            println!(
                "{:15} h/dx = {hdx}: square {e_sq:.2e}, hexagonal {e_hex:.2e}, cubic {e_cb:.2e} (tol {tol})",
                kind.name()
            );
            for (e, what) in [(e_sq, "square"), (e_hex, "hexagonal"), (e_cb, "cubic")] {
                assert!(
                    e < tol,
                    "{} {what} h/dx = {hdx}: max|M − I| = {e}",
                    kind.name()
                );
            }
        }
    }
}

/// Top row of a lattice filling y ≤ 0: the continuum half-space whose boundary lies dx/2 above
/// the particle gives M00 = 1/2 + (dx/h) α₂ ∫₀¹ f dζ + O((dx/h)³) (midpoint rule in y) and the
/// normal diagonal entry 1/2 + O((dx/h)²) (its integrand vanishes on the particle's row).
#[test]
fn flat_free_surface_tends_to_half_space_values() {
    let dx = 1.0;
    for kind in KernelKind::ALL {
        let f_int = integrate_pieces(|z| kind.shape(z), kind.breakpoints(), 16);
        let mut prev_m00_err = f64::INFINITY;
        for hdx in [4.0, 8.0, 16.0] {
            let n = (4.0 * hdx) as usize + 1;
            let pos: Vec<[f64; 2]> = square(n, dx).into_iter().filter(|p| p[1] <= 0.0).collect();
            let top = closest(&pos, [0.0, 0.0]);
            let k = Kernel::<2>::new(kind, hdx * dx).unwrap();
            let d = moments::compute(&pos, &vec![1.0; pos.len()], &k, false).unwrap();
            let e = 1.0 / hdx;
            let m00_pred = 0.5 + e * kind.alpha(2) * f_int;
            let m00_err = (d.m(top, 0, 0) - 0.5).abs();
            println!(
                "{:15} h/dx = {hdx:>2}: M00 {:.5} (first-order {:.5}), M_yy {:.5}",
                kind.name(),
                d.m(top, 0, 0),
                m00_pred,
                d.m(top, 2, 2)
            );
            assert!(
                (d.m(top, 0, 0) - m00_pred).abs() < 0.5 * e * e,
                "{} h/dx {hdx}: M00",
                kind.name()
            );
            assert!(
                (d.m(top, 2, 2) - 0.5).abs() < 1.5 * e * e,
                "{} h/dx {hdx}: M_yy = {}",
                kind.name(),
                d.m(top, 2, 2)
            );
            assert!(
                m00_err < prev_m00_err,
                "M00 must approach 1/2 as h/dx grows"
            );
            prev_m00_err = m00_err;
            // the tangential first moment and sum_r's tangential part vanish by symmetry
            assert!(d.m(top, 0, 1).abs() < 1e-12);
            assert!(d.lambda_min[top] < 0.51 && d.lambda_min[top] > 0.45);
        }
    }
}

#[test]
fn sum_r_vanishes_for_symmetric_neighbourhoods() {
    let dx = 0.125; // exact in binary: the pairs at exactly h = 3 dx are excluded (W(h) = 0)
    let sq = square(15, dx);
    let k = Kernel::<2>::new(KernelKind::WendlandC2, 3.0 * dx).unwrap();
    let d = moments::compute(&sq, &vec![dx * dx; sq.len()], &k, false).unwrap();
    let c = closest(&sq, [0.0; 2]);
    assert!(d.sum_r[c] < 1e-14, "{}", d.sum_r[c]);
    assert_eq!(d.n_h[c], 24, "lattice points with i² + j² < 9");
    // a corner particle has a one-sided neighbourhood
    assert!(d.sum_r[0] > dx);
    let cb = cube(9, dx);
    let k3 = Kernel::<3>::new(KernelKind::WendlandC2, 2.0 * dx).unwrap();
    let d3 = moments::compute(&cb, &vec![dx.powi(3); cb.len()], &k3, false).unwrap();
    assert!(d3.sum_r[closest(&cb, [0.0; 3])] < 1e-14);
}

/// Direct re-implementation of docs/conventions.md § 5 over a brute-force neighbour loop.
fn reference<const D: usize>(
    pos: &[[f64; D]],
    vol: &[f64],
    k: &Kernel<D>,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let side = D + 1;
    let c = k.consistency_factor();
    let mut full = Vec::new();
    let mut cheap = Vec::new();
    for a in 0..pos.len() {
        let mut m = vec![0.0; side * side];
        let mut mc = vec![0.0; side * side];
        for b in 0..pos.len() {
            let r: [f64; D] = std::array::from_fn(|i| pos[a][i] - pos[b][i]);
            let rn = r.iter().map(|x| x * x).sum::<f64>().sqrt();
            if rn >= k.support_radius() {
                continue;
            }
            let (w, g) = (k.value(rn), k.gradient(r));
            m[0] += vol[b] * w;
            mc[0] += vol[b] * w;
            for j in 0..D {
                m[1 + j] -= vol[b] * r[j] * w;
                mc[1 + j] -= vol[b] * r[j] * w;
                m[(1 + j) * side] += vol[b] * g[j];
                mc[(1 + j) * side] -= c * vol[b] * w * r[j];
                for i in 0..D {
                    m[(1 + i) * side + 1 + j] -= vol[b] * r[j] * g[i];
                    mc[(1 + i) * side + 1 + j] += c * vol[b] * w * r[i] * r[j];
                }
            }
        }
        full.push(m);
        cheap.push(mc);
    }
    (full, cheap)
}

fn jittered<const D: usize>(n_axis: usize, dx: f64, amp: f64, seed: u64) -> Vec<[f64; D]> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let total = n_axis.pow(D as u32);
    (0..total)
        .map(|idx| {
            let mut rest = idx;
            std::array::from_fn(|_| {
                let i = rest % n_axis;
                rest /= n_axis;
                (i as f64 + amp * (2.0 * rng.random::<f64>() - 1.0)) * dx
            })
        })
        .collect()
}

fn check_against_reference<const D: usize>(kind: KernelKind) {
    let dx = 0.05;
    let pos = jittered::<D>(if D == 2 { 16 } else { 7 }, dx, 0.3, 11);
    let mut rng = Pcg64::seed_from_u64(5);
    let vol: Vec<f64> = (0..pos.len())
        .map(|_| dx.powi(D as i32) * (0.5 + rng.random::<f64>()))
        .collect();
    let k = Kernel::<D>::new(kind, 2.7 * dx).unwrap();
    let d = moments::compute(&pos, &vol, &k, true).unwrap();
    let (full, cheap) = reference(&pos, &vol, &k);
    let side = D + 1;
    for a in 0..pos.len() {
        let scale = full[a].iter().map(|x| x.abs()).fold(1.0, f64::max);
        for e in 0..side * side {
            assert!(
                (d.matrix(a)[e] - full[a][e]).abs() < 1e-13 * scale,
                "{} {D}D particle {a} entry {e}",
                kind.name()
            );
        }
        let det = sphmoments::dim::det(&full[a], side);
        assert!((d.det_err[a] - (det - 1.0).abs()).abs() < 1e-12 * scale.powi(side as i32));
        let det_con = sphmoments::dim::det(&cheap[a], side);
        let con = d.det_err_con.as_ref().unwrap()[a];
        assert!(
            (con - (det_con - 1.0).abs()).abs() < 1e-12 * scale.powi(side as i32),
            "{} cheap {a}",
            kind.name()
        );
    }
}

#[test]
fn agrees_with_brute_force_reference() {
    for kind in KernelKind::ALL {
        check_against_reference::<2>(kind);
        check_against_reference::<3>(kind);
    }
}

/// Rotation R and translation t of the whole set: M' = diag(1, R) M diag(1, Rᵀ), scalars unchanged.
#[test]
fn invariant_under_translation_and_rotation() {
    let dx = 0.1;
    let pos = jittered::<2>(20, dx, 0.4, 3);
    let vol = vec![dx * dx; pos.len()];
    let k = Kernel::<2>::new(KernelKind::WendlandC4, 3.1 * dx).unwrap();
    let d = moments::compute(&pos, &vol, &k, true).unwrap();
    let (s, c) = 0.7f64.sin_cos();
    let moved: Vec<[f64; 2]> = pos
        .iter()
        .map(|p| [c * p[0] - s * p[1] + 13.25, s * p[0] + c * p[1] - 7.5])
        .collect();
    let e = moments::compute(&moved, &vol, &k, true).unwrap();
    let rot = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]];
    for a in 0..pos.len() {
        assert_eq!(d.n_h[a], e.n_h[a]);
        for i in 0..3 {
            for j in 0..3 {
                let mut want = 0.0;
                for p in 0..3 {
                    for q in 0..3 {
                        want += rot[i][p] * d.m(a, p, q) * rot[j][q];
                    }
                }
                assert!(
                    (e.m(a, i, j) - want).abs() < 1e-9 * (1.0 + want.abs()),
                    "particle {a} M[{i}][{j}]"
                );
            }
        }
        assert!((d.det_err[a] - e.det_err[a]).abs() < 1e-9);
        assert!((d.lambda_min[a] - e.lambda_min[a]).abs() < 1e-9);
        assert!((d.sum_r[a] - e.sum_r[a]).abs() < 1e-9 * dx);
        assert!(
            (d.det_err_con.as_ref().unwrap()[a] - e.det_err_con.as_ref().unwrap()[a]).abs() < 1e-9
        );
    }
}

#[test]
fn lower_right_block_is_symmetric() {
    for kind in KernelKind::ALL {
        let pos = jittered::<3>(8, 0.1, 0.45, 8);
        let k = Kernel::<3>::new(kind, 0.27).unwrap();
        let d = moments::compute(&pos, &vec![1e-3; pos.len()], &k, false).unwrap();
        let mut worst: f64 = 0.0;
        for a in 0..pos.len() {
            for i in 1..4 {
                for j in 1..4 {
                    let scale = d.m(a, i, i).abs().max(d.m(a, j, j).abs()).max(1e-300);
                    worst = worst.max((d.m(a, i, j) - d.m(a, j, i)).abs() / scale);
                }
            }
        }
        assert!(worst < 1e-14, "{}: relative asymmetry {worst}", kind.name());
    }
}

/// ∇W = −(2a/h²) r W holds pointwise inside the Gaussian's support, so over the same pairs
/// M[1+i][0] = (18/h²) M[0][1+i] with no truncation term.
#[test]
fn gaussian_gradient_column_is_proportional_to_first_moment() {
    let h = 0.3;
    let pos = jittered::<2>(15, 0.1, 0.45, 1);
    let k = Kernel::<2>::new(KernelKind::Gaussian, h).unwrap();
    let d = moments::compute(&pos, &vec![0.01; pos.len()], &k, false).unwrap();
    let c = 2.0 * sphmoments::kernel::GAUSSIAN_A / (h * h);
    for a in 0..pos.len() {
        for i in 0..2 {
            let (lhs, rhs) = (d.m(a, 1 + i, 0), c * d.m(a, 0, 1 + i));
            assert!(
                (lhs - rhs).abs() < 1e-12 * (1.0 + rhs.abs()),
                "particle {a}: {lhs} vs {rhs}"
            );
        }
    }
}

#[test]
fn isolated_particle_has_documented_values() {
    let k = Kernel::<3>::new(KernelKind::CubicSpline, 0.5).unwrap();
    let d = moments::compute(&[[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]], &[2.0, 2.0], &k, true).unwrap();
    for a in 0..2 {
        assert_eq!(d.m(a, 0, 0), 2.0 * k.value(0.0));
        assert!(d.matrix(a)[1..].iter().all(|&x| x == 0.0));
        assert_eq!(d.det_err[a], 1.0);
        assert_eq!(d.det_err_con.as_ref().unwrap()[a], 1.0);
        assert_eq!(d.n_h[a], 0);
        assert_eq!(d.sum_r[a], 0.0);
        assert_eq!(d.lambda_min[a], 0.0);
    }
}

fn in_pool(threads: usize, f: impl FnOnce() -> Diagnostics + Send) -> Diagnostics {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn bitwise_identical_for_one_and_two_threads() {
    let pos = jittered::<2>(120, 0.01, 0.3, 4);
    let vol = vec![1e-4; pos.len()];
    let k = Kernel::<2>::new(KernelKind::QuinticSpline, 0.031).unwrap();
    let one = in_pool(1, || moments::compute(&pos, &vol, &k, true).unwrap());
    let two = in_pool(2, || moments::compute(&pos, &vol, &k, true).unwrap());
    let bits = |d: &Diagnostics| -> Vec<u64> {
        d.m.iter()
            .chain(&d.det_err)
            .chain(&d.sum_r)
            .chain(&d.lambda_min)
            .chain(d.det_err_con.as_ref().unwrap())
            .map(|x| x.to_bits())
            .collect()
    };
    assert_eq!(bits(&one), bits(&two));
    assert_eq!(one.n_h, two.n_h);
}

#[test]
fn invalid_volumes_are_errors() {
    let k = Kernel::<2>::new(KernelKind::WendlandC2, 0.1).unwrap();
    let p = [[0.0, 0.0], [0.05, 0.0]];
    assert!(moments::compute(&p, &[1.0], &k, false).is_err());
    assert!(moments::compute(&p, &[1.0, f64::NAN], &k, false).is_err());
    assert!(moments::compute(&p, &[1.0, -1.0], &k, false).is_err());
}

/// Coincident particles (r_ab = 0, b ≠ a) are neighbours with W(0) and zero gradient: every
/// kernel gives finite diagnostics (f′(ζ)/ζ is finite at ζ = 0).
#[test]
fn coincident_particles_give_finite_values() {
    for kind in KernelKind::ALL {
        let k = Kernel::<2>::new(kind, 0.3).unwrap();
        let pos = [[0.0, 0.0], [0.0, 0.0], [0.1, 0.05]];
        let d = moments::compute(&pos, &[0.01; 3], &k, true).unwrap();
        assert!(
            d.m.iter()
                .chain(&d.det_err)
                .chain(&d.lambda_min)
                .all(|x| x.is_finite()),
            "{}",
            kind.name()
        );
        assert_eq!(d.n_h[0], 2);
        assert_eq!(d.m(0, 0, 0), d.m(1, 0, 0));
        let (f0, fdz0) = kind.shape_and_derivative_over_z(0.0);
        assert!(
            f0.is_finite() && fdz0.is_finite() && fdz0 <= 0.0,
            "{}",
            kind.name()
        );
    }
}

/// Reusing the buffers of an earlier, larger result (with the cheap matrix) gives exactly the
/// result of a fresh computation.
#[test]
fn compute_into_reuses_buffers_without_changing_results() {
    let k = Kernel::<2>::new(KernelKind::WendlandC2, 0.3).unwrap();
    let big = jittered::<2>(20, 0.1, 0.3, 1);
    let small = jittered::<2>(12, 0.1, 0.3, 2);
    let mut reused = moments::compute(&big, &vec![0.01; big.len()], &k, true).unwrap();
    let cells = sphmoments::neighbors::CellList::new(&small, 0.3).unwrap();
    moments::compute_into(&cells, &vec![0.01; small.len()], &k, false, &mut reused).unwrap();
    let fresh = moments::compute(&small, &vec![0.01; small.len()], &k, false).unwrap();
    assert_eq!(reused, fresh);
}

/// Brute-force docs/conventions.md § 5 with a support radius per particle: pair kernel W(r, (h_a + h_b)/2),
/// self term V_a W(0, h_a).
fn reference_variable<const D: usize>(
    pos: &[[f64; D]],
    vol: &[f64],
    h: &[f64],
    kind: KernelKind,
) -> Vec<Vec<f64>> {
    let side = D + 1;
    (0..pos.len())
        .map(|a| {
            let mut m = vec![0.0; side * side];
            for b in 0..pos.len() {
                let k = Kernel::<D>::new(kind, if a == b { h[a] } else { 0.5 * (h[a] + h[b]) })
                    .unwrap();
                let r: [f64; D] = std::array::from_fn(|i| pos[a][i] - pos[b][i]);
                let rn = r.iter().map(|x| x * x).sum::<f64>().sqrt();
                if rn >= k.support_radius() {
                    continue;
                }
                let (w, g) = (k.value(rn), k.gradient(r));
                m[0] += vol[b] * w;
                for j in 0..D {
                    m[1 + j] -= vol[b] * r[j] * w;
                    m[(1 + j) * side] += vol[b] * g[j];
                    for i in 0..D {
                        m[(1 + i) * side + 1 + j] -= vol[b] * r[j] * g[i];
                    }
                }
            }
            m
        })
        .collect()
}

fn check_variable<const D: usize>(kind: KernelKind) {
    let dx = 0.05;
    let pos = jittered::<D>(if D == 2 { 14 } else { 6 }, dx, 0.3, 21);
    let mut rng = Pcg64::seed_from_u64(8);
    let vol: Vec<f64> = (0..pos.len()).map(|_| dx.powi(D as i32)).collect();
    // two resolutions side by side and a random spread
    let h: Vec<f64> = pos
        .iter()
        .map(|x| if x[0] < 0.3 { 3.0 } else { 2.0 } * dx * (0.9 + 0.2 * rng.random::<f64>()))
        .collect();
    let d = moments::compute_variable(&pos, &vol, &h, kind, false).unwrap();
    let full = reference_variable(&pos, &vol, &h, kind);
    for a in 0..pos.len() {
        let scale = full[a].iter().map(|x| x.abs()).fold(1.0, f64::max);
        for e in 0..(D + 1) * (D + 1) {
            assert!(
                (d.matrix(a)[e] - full[a][e]).abs() < 1e-13 * scale,
                "{} {D}D particle {a} entry {e}: {} vs {}",
                kind.name(),
                d.matrix(a)[e],
                full[a][e]
            );
        }
    }
    // some rows only, in any order: those rows of the whole set's result, bit for bit
    let rows: Vec<usize> = (0..pos.len()).rev().filter(|a| a % 3 != 1).collect();
    let some = moments::compute_variable_rows(&pos, &vol, &h, kind, true, &rows).unwrap();
    let all = moments::compute_variable(&pos, &vol, &h, kind, true).unwrap();
    assert_eq!(some.len(), rows.len());
    let con = (
        some.det_err_con.as_ref().unwrap(),
        all.det_err_con.as_ref().unwrap(),
    );
    let offset = (
        some.mean_offset.as_ref().unwrap(),
        all.mean_offset.as_ref().unwrap(),
    );
    for (k, &a) in rows.iter().enumerate() {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(some.matrix(k)), bits(all.matrix(a)), "row {a}");
        for (x, y) in [
            (some.det_err[k], all.det_err[a]),
            (some.sum_r[k], all.sum_r[a]),
            (some.lambda_min[k], all.lambda_min[a]),
            (con.0[k], con.1[a]),
            (offset.0[k], offset.1[a]),
        ] {
            assert_eq!(x.to_bits(), y.to_bits(), "row {a}");
        }
        assert_eq!(some.n_h[k], all.n_h[a]);
    }
    let outside = [pos.len()];
    assert!(moments::compute_variable_rows(&pos, &vol, &h, kind, false, &outside).is_err());
}

#[test]
fn variable_support_agrees_with_brute_force_and_reduces_to_uniform() {
    for kind in [
        KernelKind::WendlandC2,
        KernelKind::CubicSpline,
        KernelKind::Gaussian,
    ] {
        check_variable::<2>(kind);
        check_variable::<3>(kind);
    }
    // with every h equal the result is compute()'s, bit for bit
    let dx = 0.05;
    let pos = jittered::<2>(12, dx, 0.3, 3);
    let vol = vec![dx * dx; pos.len()];
    let h = vec![3.0 * dx; pos.len()];
    let k = Kernel::<2>::new(KernelKind::WendlandC2, 3.0 * dx).unwrap();
    let a = moments::compute(&pos, &vol, &k, true).unwrap();
    let b = moments::compute_variable(&pos, &vol, &h, KernelKind::WendlandC2, true).unwrap();
    assert!(a == b);
    assert!(moments::compute_variable(&pos, &vol, &h[1..], KernelKind::WendlandC2, false).is_err());
    let mut bad = h.clone();
    bad[3] = -1.0;
    assert!(moments::compute_variable(&pos, &vol, &bad, KernelKind::WendlandC2, false).is_err());
}
