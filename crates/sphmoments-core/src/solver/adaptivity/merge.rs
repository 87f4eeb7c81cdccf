//! Merging (coalescing) refined particles back to coarser ones.
//!
//! Candidates are fluid particles lighter than the coarsest allowed mass, not triggered, calm
//! for `merge_after` adaptations and older than `min_age` steps. Two kinds of group coalesce:
//! * a **family**: all daughters of one split, when every one is a candidate and all lie within
//!   h_p/2 of their centre of mass (h_p = h_daughter/α, the parent's support radius). It
//!   becomes its parent again (its id, family and level), the inverse of the split;
//! * a **pair**: two candidates that are each other's nearest candidate within the smoothing
//!   length h_ab/2 (Vacondio et al. 2013, as pysph `FindMergeable`), when neither belongs to a
//!   complete family still waiting for its members, and their mass sum ≤ the coarsest mass.
//!
//! A group G becomes one particle with m = Σ m_k, x = Σ m_k x_k / m, v = Σ m_k v_k / m (so mass
//! and linear momentum are conserved to rounding), the mass-weighted acceleration, the density
//! of the summed volume ρ = m / Σ (m_k/ρ_k), and the support radius of the splitting law
//! continued to any mass ratio:
//!
//! h = h̄ (m / m̄)^e,  e = ln(1/α) / ln n,
//!
//! with h̄ the members' mass-weighted mean h, m̄ = m/k their mean mass (k members), α and n the
//! stencil's support ratio and daughter count, capped at h₀ (no particle coarser than the base
//! resolution, whose h the walls keep). A split multiplies h by α = (1/n)^e as it divides the
//! mass by n, so along any history of splits and merges h stays h₀ (m/m_base)^e: a family gets
//! its parent's h back (h̄/α), and no cycle of splits and merges ratchets h down. (Density
//! matching, m W(0, h) = Σ_k m_k W(|x − x_k|, h_k) clamped to [min_k h_k, h₀], was used before:
//! it returns about min_k h_k, and repeated split–merge cycles shrank h by α each time, down to
//! supports of a few neighbours and a collapse of the density.)

use super::{NewParticle, Params, State, mass_level};
use crate::error::Error;
use crate::solver::Solver;
use crate::solver::particles::{NO_FAMILY, Particles, Refinement};
use std::collections::BTreeMap;

/// A group of particles (current indices, ascending) coalescing into one.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// Members.
    pub members: Vec<usize>,
    /// `Some(parent id)` for a family merging back into its parent.
    pub family: Option<u32>,
}

/// The merges of one adaptation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// Groups, in a deterministic order.
    pub groups: Vec<Group>,
    /// Per particle: true when it is a member of a group.
    pub removed: Vec<bool>,
}

/// Decide the merges on the current particles and pair list.
pub fn plan<const D: usize>(
    solver: &Solver<D>,
    params: &Params<D>,
    triggered: &[bool],
) -> Result<Plan, Error> {
    let p = &solver.particles;
    let n = p.len();
    let steps = solver.steps;
    let limit = params.coarsest_mass * (1.0 + 1e-12);
    let candidate: Vec<bool> = (0..n)
        .map(|a| {
            let r = &p.refinement[a];
            !p.is_wall[a]
                && !triggered[a]
                && p.mass[a] < params.coarsest_mass * (1.0 - 1e-9)
                && r.calm >= params.merge_after
                && (r.born == 0 || steps.saturating_sub(r.born) >= params.min_age)
        })
        .collect();
    let mut families: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for a in 0..n {
        if !p.is_wall[a] && p.refinement[a].family != NO_FAMILY {
            families.entry(p.refinement[a].family).or_default().push(a);
        }
    }
    let size = params.stencil.len();
    let alpha = params.stencil.support_ratio;
    let mut plan = Plan {
        groups: Vec::new(),
        removed: vec![false; n],
    };
    // a family is waiting (its members may not pair) while it is complete and compact
    let mut waiting = vec![false; n];
    for (&fam, members) in &families {
        if members.len() != size || !compact(p, members, alpha) {
            continue;
        }
        let mass: f64 = members.iter().map(|&a| p.mass[a]).sum();
        if members.iter().all(|&a| candidate[a]) && mass <= limit {
            for &a in members {
                plan.removed[a] = true;
            }
            plan.groups.push(Group {
                members: members.clone(),
                family: Some(fam),
            });
        } else {
            for &a in members {
                waiting[a] = true;
            }
        }
    }
    // mutual-nearest pairs among the remaining candidates
    let pairable: Vec<bool> = (0..n)
        .map(|a| candidate[a] && !plan.removed[a] && !waiting[a])
        .collect();
    let nearest: Vec<Option<usize>> = (0..n)
        .map(|a| {
            if !pairable[a] {
                return None;
            }
            let mut best: Option<(f64, usize)> = None;
            for pair in solver.pairs.row(a) {
                let b = pair.b as usize;
                if !pairable[b] || p.mass[a] + p.mass[b] > limit {
                    continue;
                }
                let r2: f64 = pair.r.iter().map(|x| x * x).sum();
                let hs = 0.25 * (p.support_radius[a] + p.support_radius[b]);
                if r2 >= hs * hs {
                    continue;
                }
                if best.is_none_or(|(d, i)| r2 < d || (r2 == d && b < i)) {
                    best = Some((r2, b));
                }
            }
            best.map(|(_, b)| b)
        })
        .collect();
    for a in 0..n {
        if let Some(b) = nearest[a]
            && a < b
            && nearest[b] == Some(a)
        {
            plan.removed[a] = true;
            plan.removed[b] = true;
            plan.groups.push(Group {
                members: vec![a, b],
                family: None,
            });
        }
    }
    Ok(plan)
}

/// True when every member lies within h_p/2 of the members' centre of mass.
fn compact<const D: usize>(p: &Particles<D>, members: &[usize], alpha: f64) -> bool {
    let (x, _) = centre(p, members);
    members.iter().all(|&a| {
        let r2: f64 = (0..D).map(|d| (p.position[a][d] - x[d]).powi(2)).sum();
        let half = 0.5 * p.support_radius[a] / alpha;
        r2 <= half * half
    })
}

/// Centre of mass and total mass of a group.
fn centre<const D: usize>(p: &Particles<D>, members: &[usize]) -> ([f64; D], f64) {
    let m: f64 = members.iter().map(|&a| p.mass[a]).sum();
    let mut x = [0.0; D];
    for &a in members {
        for d in 0..D {
            x[d] += p.mass[a] * p.position[a][d];
        }
    }
    (x.map(|c| c / m), m)
}

/// Coalesce the planned groups: members get `keep = false`, the merged particles are appended
/// to `added` with their accelerations.
#[allow(clippy::too_many_arguments)]
pub fn apply<const D: usize>(
    p: &Particles<D>,
    acc: &[[f64; D]],
    plan: &Plan,
    params: &Params<D>,
    state: &mut State,
    steps: u64,
    h0: f64,
    keep: &mut [bool],
    added: &mut Vec<(NewParticle<D>, [f64; D])>,
) -> Result<(), Error> {
    let alpha = params.stencil.support_ratio;
    let exponent = (1.0 / alpha).ln() / (params.stencil.len() as f64).ln();
    for g in &plan.groups {
        let (x, m) = centre(p, &g.members);
        let (mut v, mut a_m, mut vol, mut pres) = ([0.0; D], [0.0; D], 0.0, 0.0);
        let mut h_mean = 0.0;
        for &k in &g.members {
            for d in 0..D {
                v[d] += p.mass[k] * p.velocity[k][d];
                a_m[d] += p.mass[k] * acc[k][d];
            }
            vol += p.mass[k] / p.density[k];
            pres += p.mass[k] * p.pressure[k];
            h_mean += p.mass[k] * p.support_radius[k];
            keep[k] = false;
        }
        let k = g.members.len() as f64;
        let h = (h_mean / m * k.powf(exponent)).min(h0);
        let (id, refinement) = match g.family {
            Some(parent) => (
                parent,
                Refinement {
                    level: p.refinement[g.members[0]].level.saturating_sub(1),
                    family: state.lineage.remove(&parent).unwrap_or(NO_FAMILY),
                    born: steps,
                    calm: 0,
                },
            ),
            None => (
                state.fresh_id()?,
                Refinement {
                    level: mass_level(m, params.base_mass, params.stencil.len()),
                    family: NO_FAMILY,
                    born: steps,
                    calm: 0,
                },
            ),
        };
        added.push((
            NewParticle {
                position: x,
                velocity: v.map(|c| c / m),
                density: m / vol,
                pressure: pres / m,
                mass: m,
                support_radius: h,
                id,
                refinement,
            },
            a_m.map(|c| c / m),
        ));
    }
    Ok(())
}
