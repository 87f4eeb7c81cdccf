//! Support-radius relaxation: refined particles move their h_a towards κ Δx_a (κ = h₀/dx₀, the
//! base h/dx; Δx_a = (m_a/ρ₀)^{1/d}), while h stays a smooth field.
//!
//! A sharp jump of h between neighbours breaks the partition of unity of the pair kernels
//! W(r, h_ab): a coarse particle next to particles of half its h sees none of them beyond
//! h_ab = 3h₀/4, and its Shepard sum drops as at a free surface. So daughters start near their
//! parent's h (α = 0.9) and, at every adaptation,
//!
//! h_a ← clamp( max(κ Δx_a, max_b (h_b − s |r_ab|)), (1 − q) h_a, (1 + q) h_a ),
//!
//! with the grading slope s (dimensionless dh/dx, default 0.2: h halves over ≥ 2.5 h₀ … 7.5 dx₀)
//! and the rate q per adaptation (default 0.05), over the pair-list neighbours b (the Muta &
//! Ramachandran 2022 idea of a graded target spacing, in a simpler per-particle form).
//! Particles at the base mass have the goal h₀ and keep it exactly once there (so uniform runs
//! are untouched); walls keep h₀, and no particle exceeds h₀.
//!
//! [`from_spacing`] is the rule `support_rule = "spacing"`: at every adaptation each refined
//! particle takes h_a = κ (m_a/ρ_a)^{1/d} at once, graded as the least field with
//! h_a ≥ h_b − s |r_ab| over its neighbours (the target spacing of Muta & Ramachandran 2022,
//! Comput. Methods Appl. Mech. Engrg. 395:115019, with h ∝ the local spacing as in their
//! h_a = κ (m_a/ρ_a)^{1/d}), so a level-1 daughter of a 2^D split has half its parent's h
//! away from the transition. Wall particles (h₀) count as neighbours: next to a wall of the base
//! spacing the refined fluid's h rises to h₀ (measured on the refined tank: 4.1 % pressure error
//! with the walls counted, 5.9 % without). With `interface_support` = α_i the grading starts from
//! α_i h₀ at base and wall neighbours, held out to one base spacing: α_i = 0.9 keeps the
//! cancellation of the zeroth-moment error at the lattice interface that the parent rule's
//! α = 0.9 gives (measured on the wide-band tank: 1.1 % pressure error against 5.0 % with
//! α_i = 1).

use crate::solver::Solver;
use crate::solver::pair_loop::Pair;
use rayon::prelude::*;

/// Relaxation parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Grading slope s (dimensionless).
    pub slope: f64,
    /// Largest relative change of h per adaptation.
    pub rate: f64,
}

/// New support radii (current order) from the solver's particles and pair list; returns true
/// when one changed. `base_mass` (kg per m^{3−D}) marks the particles that keep h₀.
pub fn relax<const D: usize>(solver: &mut Solver<D>, rp: &Params, base_mass: f64) -> bool {
    let h0 = solver.params.support_radius;
    let kappa = h0 / solver.params.spacing;
    let rho0 = solver.params.eos.rest_density;
    let p = &solver.particles;
    let pairs = &solver.pairs;
    let new: Vec<f64> = (0..p.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|a| {
            let h = p.support_radius[a];
            if p.is_wall[a] || h == h0 && p.mass[a] >= base_mass * (1.0 - 1e-9) {
                return h;
            }
            let mut goal = if p.mass[a] >= base_mass * (1.0 - 1e-9) {
                h0
            } else {
                kappa * (p.mass[a] / rho0).powf(1.0 / D as f64)
            };
            goal = graded(goal, pairs.row(a), &p.support_radius, rp.slope);
            goal.clamp((1.0 - rp.rate) * h, (1.0 + rp.rate) * h).min(h0)
        })
        .collect();
    let changed = new != solver.particles.support_radius;
    solver.particles.support_radius = new;
    changed
}

/// Sets the support radii of the refined particles (current order) to the graded spacing rule
/// of the module docs, from the solver's full pair list ([`Solver::fill_full_pairs`] first);
/// returns true when one changed: the least field with
/// h_a = min(h₀, max(κ (m_a/ρ_a)^{1/d}, max_b g_b)) (Gauss–Seidel sweeps from the lower
/// bound upwards until no value changes, at most 100; one thread, so the result does not
/// depend on the thread count). g_b = h_b − s |r_ab|
/// for a refined neighbour; for a base or wall neighbour g_b = h₀ − s |r_ab|, or with
/// `anchor` = h_i (m) g_b = h_i − s max(0, |r_ab| − dx₀): the refined particles within one base
/// spacing of it take h_i, and the grading starts there.
pub fn from_spacing<const D: usize>(
    solver: &mut Solver<D>,
    slope: f64,
    anchor: Option<f64>,
    base_mass: f64,
) -> bool {
    let h0 = solver.params.support_radius;
    let dx0 = solver.params.spacing;
    let kappa = h0 / dx0;
    let p = &solver.particles;
    let pairs = &solver.pairs;
    let fixed = |a: usize| p.is_wall[a] || p.mass[a] >= base_mass * (1.0 - 1e-9);
    // a base or wall neighbour's g_b = h_fixed − s max(0, |r_ab| − reach): h₀ − s |r_ab| without
    // an anchor
    let (h_fixed, reach) = anchor.map_or((h0, 0.0), |h_i| (h_i, dx0));
    let floor: Vec<f64> = (0..p.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|a| {
            if fixed(a) {
                h0
            } else {
                (kappa * (p.mass[a] / p.density[a]).powf(1.0 / D as f64)).min(h0)
            }
        })
        .collect();
    // What does not change between sweeps, once per refined particle: its lower bound with the
    // base and wall neighbours' g_b folded in, and its refined neighbours b with s |r_ab|. The
    // maximum is exact, so folding in another grouping gives the same bits.
    let rows: Vec<(f64, Vec<(u32, f64)>)> = (0..p.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|a| {
            if fixed(a) {
                return (h0, Vec::new());
            }
            let mut lower = floor[a];
            let mut refined = Vec::new();
            for pair in pairs.row(a) {
                let r = pair.r.iter().map(|x| x * x).sum::<f64>().sqrt();
                let b = pair.b as usize;
                if fixed(b) {
                    // wall neighbours count: next to a wall of the base spacing h rises to h₀
                    // (or to the anchor)
                    lower = lower.max(h_fixed - slope * (r - reach).max(0.0));
                } else {
                    refined.push((pair.b, slope * r));
                }
            }
            (lower, refined)
        })
        .collect();
    let h = least_graded(&rows, floor, h0);
    let changed = h != solver.particles.support_radius;
    solver.particles.support_radius = h;
    changed
}

/// The least field h ≥ `start` with h_a = min(`cap`, max(l_a, max_b (h_b − d_ab))) for every a,
/// from each particle's row (l_a, [(b, d_ab)]), d_ab ≥ 0 (m), `start` ≤ min(l, cap): Gauss–Seidel
/// sweeps from `start`, forwards and backwards in turn, at most 100. The update F is monotone
/// and every value stays between `start` and F's least fixed point above it, so the sweeps end
/// on that fixed point: the limit of the Jacobi iteration h ← F(h) from `start`, bit for bit
/// (it is the same set of floating-point values), in fewer sweeps and on one thread.
fn least_graded(rows: &[(f64, Vec<(u32, f64)>)], start: Vec<f64>, cap: f64) -> Vec<f64> {
    let mut h = start;
    for sweep in 0..100 {
        let mut changed = false;
        let mut update = |a: usize| {
            let (lower, row) = &rows[a];
            let v = row
                .iter()
                .fold(*lower, |g, &(b, d)| g.max(h[b as usize] - d))
                .min(cap);
            if v != h[a] {
                h[a] = v;
                changed = true;
            }
        };
        if sweep % 2 == 0 {
            (0..rows.len()).for_each(&mut update);
        } else {
            (0..rows.len()).rev().for_each(&mut update);
        }
        if !changed {
            break;
        }
    }
    h
}

/// max(`goal`, max_b (h_b − s |r_ab|)) over the pairs `row` (support radii `h`, m; slope s).
fn graded<const D: usize>(goal: f64, row: &[Pair<D>], h: &[f64], slope: f64) -> f64 {
    row.iter().fold(goal, |g, pair| {
        let r = pair.r.iter().map(|x| x * x).sum::<f64>().sqrt();
        g.max(h[pair.b as usize] - slope * r)
    })
}

#[cfg(test)]
mod tests {
    use super::least_graded;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64;

    /// The Gauss–Seidel field is the Jacobi iteration's limit bit for bit, a fixed point, and
    /// below every other fixed point above the start (here: the one reached from the cap).
    #[test]
    fn the_sweeps_end_on_the_jacobi_fixed_point() {
        let mut rng = Pcg64::seed_from_u64(7);
        for case in 0..20 {
            let n = 400;
            let cap = 1.0;
            // a chain with random extra links, as a graded band's neighbours
            let rows: Vec<(f64, Vec<(u32, f64)>)> = (0..n)
                .map(|a| {
                    let lower = if rng.random_range(0.0..1.0) < 0.05 {
                        rng.random_range(0.5..1.0)
                    } else {
                        0.5
                    };
                    let mut row = Vec::new();
                    for b in 0..n as u32 {
                        let gap = (b as i64 - a as i64).unsigned_abs();
                        if gap > 0 && (gap <= 3 || rng.random_range(0.0..1.0) < 0.002) {
                            // some links of length zero (coincident particles): cycles of them
                            // hold any value, so fixed points above the least one exist
                            let d = if rng.random_range(0.0..1.0) < 0.1 {
                                0.0
                            } else {
                                rng.random_range(0.0..0.02)
                            };
                            row.push((b, d));
                        }
                    }
                    (lower, row)
                })
                .collect();
            let start: Vec<f64> = rows.iter().map(|r| r.0.min(0.5)).collect();
            let update = |h: &[f64], a: usize| {
                let (lower, row) = &rows[a];
                row.iter()
                    .fold(*lower, |g: f64, &(b, d)| g.max(h[b as usize] - d))
                    .min(cap)
            };
            let jacobi = |mut h: Vec<f64>| loop {
                let next: Vec<f64> = (0..n).map(|a| update(&h, a)).collect();
                if next == h {
                    return h;
                }
                h = next;
            };
            let reference = jacobi(start.clone());
            let swept = least_graded(&rows, start, cap);
            assert!(
                swept
                    .iter()
                    .zip(&reference)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "case {case}"
            );
            assert!((0..n).all(|a| update(&swept, a) == swept[a]));
            let from_above = jacobi(vec![cap; n]);
            assert!(swept.iter().zip(&from_above).all(|(a, b)| a <= b));
            assert!(swept.iter().zip(&from_above).any(|(a, b)| a < b));
        }
    }
}
