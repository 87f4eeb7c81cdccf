//! Free-surface detection of Marrone et al. (2010), "Fast free-surface detection and level-set
//! function definition in SPH solvers", J. Comput. Phys. 229:3652–3663 (the algorithm as
//! reconstructed from public implementations, docs/criterion.md § The method, precisely).
//!
//! 1. λ_a = smallest eigenvalue of B_a⁻¹ = −Σ_b V_b r_ab ⊗ ∇_a W_ab (the lower-right block of M,
//!    `Diagnostics::lambda_min`); λ ≈ 1 in the bulk, ≈ ½ at a flat surface, → 0 when isolated.
//! 2. λ ≤ λ_iso (0.2): surface; λ_iso < λ ≤ λ_cand (0.75): candidate; else interior.
//! 3. Normal of a candidate: ν = −B·Σ_b V_b ∇_a W_ab (B the inverse of the block, the sum the
//!    column `M[1+i][0]`); n = ν/|ν| points out of the fluid (∇_a W_ab points from a to b).
//! 4. Scan region with T = r_a + h_M n: a is **not** surface if some neighbour b has
//!    |r_ba| ≥ √2 h_M and |r_b − T| < h_M, or |r_ba| < √2 h_M and |n·(r_b − T)| + |(r_b − T)_⊥| < h_M,
//!    where (·)_⊥ is the part tangential to the surface (in 2D |τ·x|, in 3D the norm of the
//!    projection onto the tangent plane: the 2D square "umbrella" becomes a double cone).
//!
//! Marrone's h_M is a smoothing length: his kernel has support 2h_M and the scan region reaches
//! 2h_M from the particle. Here the support radius is h, so h_M = `marrone_scan_ratio`·h with
//! default ½, which makes the scan region end exactly at the edge of the support.

use super::{Params, SurfaceResult};
use crate::dim;
use crate::error::Error;
use crate::moments::Diagnostics;
use crate::neighbors::CellList;
use rayon::prelude::*;

/// Marrone's detector for every particle (score 1 − λ_min).
pub fn surface<const D: usize>(
    positions: &[[f64; D]],
    diag: &Diagnostics,
    h: f64,
    p: &Params,
) -> Result<SurfaceResult, Error> {
    surface_of_first(positions, diag, h, p)
}

/// [`surface`] of the first `diag.len()` particles of `positions`; the others only take part
/// in the scan test as neighbours (a distributed run's halo). The flag of a particle does not
/// depend on the order its neighbours are visited in.
pub fn surface_of_first<const D: usize>(
    positions: &[[f64; D]],
    diag: &Diagnostics,
    h: f64,
    p: &Params,
) -> Result<SurfaceResult, Error> {
    let n = diag.len();
    if n > positions.len() {
        return Err(Error::InvalidInput(format!(
            "diagnostics of {n} particles for {} positions",
            positions.len()
        )));
    }
    let cells = CellList::new(positions, h)?;
    let rank = cells.rank();
    let h_m = p.marrone_scan_ratio * h;
    let mut flag = vec![false; n];
    let sorted_flags: Vec<(usize, bool)> = (0..n)
        .into_par_iter()
        .map(|a| {
            let s = rank[a] as usize;
            let lambda = diag.lambda_min[a];
            let f = if lambda.is_nan() || lambda <= p.marrone_lambda_isolated {
                true
            } else if lambda <= p.marrone_lambda_candidate {
                match normal::<D>(diag, a, h) {
                    Some(n) => !umbrella_occupied(&cells, s, &n, h_m),
                    None => false,
                }
            } else {
                false
            };
            (a, f)
        })
        .collect();
    for (a, f) in sorted_flags {
        flag[a] = f;
    }
    let score = diag.lambda_min.iter().map(|l| 1.0 - l).collect();
    Ok(SurfaceResult { flag, score })
}

/// Unit normal n = −B·Σ V ∇W / |…| of particle a (support radius `h`), `None` when the block
/// is singular or |ν| < 1e-9/h, the round-off of a symmetric neighbourhood, which has no
/// outward direction.
pub fn normal<const D: usize>(diag: &Diagnostics, a: usize, h: f64) -> Option<[f64; D]> {
    let mut block = [0.0; 9];
    let mut g = [0.0; D];
    for i in 0..D {
        g[i] = diag.m(a, 1 + i, 0);
        for j in 0..D {
            block[i * D + j] = diag.m(a, 1 + i, 1 + j);
        }
    }
    let b = dim::inverse(&block, D)?;
    let mut nu = [0.0; D];
    for i in 0..D {
        nu[i] = -(0..D).map(|j| b[i * D + j] * g[j]).sum::<f64>();
    }
    let len = nu.iter().map(|x| x * x).sum::<f64>().sqrt();
    // |ν| ~ 1/h at a surface; below 1e-9/h it is the round-off of a symmetric sum
    if !(len.is_finite() && len * h > 1e-9) {
        return None;
    }
    Some(nu.map(|x| x / len))
}

/// True when a neighbour of sorted particle `s` lies in the scan region of normal `n`.
fn umbrella_occupied<const D: usize>(
    cells: &CellList<D>,
    s: usize,
    n: &[f64; D],
    h_m: f64,
) -> bool {
    let mut found = false;
    let sqrt2_h = std::f64::consts::SQRT_2 * h_m;
    cells.for_each_neighbor(s, |_, r_ab, r2| {
        if found {
            return;
        }
        // x = r_b − T = −r_ab − h_M n
        let mut x = [0.0; D];
        for k in 0..D {
            x[k] = -r_ab[k] - h_m * n[k];
        }
        let xn: f64 = (0..D).map(|k| x[k] * n[k]).sum();
        let x2: f64 = x.iter().map(|v| v * v).sum();
        found = if r2.sqrt() >= sqrt2_h {
            x2 < h_m * h_m
        } else {
            let tangential = (x2 - xn * xn).max(0.0).sqrt();
            xn.abs() + tangential < h_m
        };
    });
    found
}
