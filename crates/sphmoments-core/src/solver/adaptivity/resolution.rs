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
/// returns true when one changed. Jacobi sweeps of
/// h_a ← min(h₀, max(κ (m_a/ρ_a)^{1/d}, max_b g_b)) from the lower bound upwards (each sweep
/// from the last one's values, in parallel: the result does not depend on the thread count)
/// until no value changes: the least graded field, at most 100 sweeps. g_b = h_b − s |r_ab|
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
    let mut h = floor.clone();
    for _ in 0..100 {
        let next: Vec<f64> = (0..p.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|a| {
                if fixed(a) {
                    return h0;
                }
                // wall neighbours count: next to a wall of the base spacing h rises to h₀ (or
                // to the anchor)
                pairs
                    .row(a)
                    .iter()
                    .fold(floor[a], |g, pair| {
                        let r = pair.r.iter().map(|x| x * x).sum::<f64>().sqrt();
                        let b = pair.b as usize;
                        g.max(if fixed(b) {
                            h_fixed - slope * (r - reach).max(0.0)
                        } else {
                            h[b] - slope * r
                        })
                    })
                    .min(h0)
            })
            .collect();
        let done = next == h;
        h = next;
        if done {
            break;
        }
    }
    let changed = h != solver.particles.support_radius;
    solver.particles.support_radius = h;
    changed
}

/// max(`goal`, max_b (h_b − s |r_ab|)) over the pairs `row` (support radii `h`, m; slope s).
fn graded<const D: usize>(goal: f64, row: &[Pair<D>], h: &[f64], slope: f64) -> f64 {
    row.iter().fold(goal, |g, pair| {
        let r = pair.r.iter().map(|x| x * x).sum::<f64>().sqrt();
        g.max(h[pair.b as usize] - slope * r)
    })
}
