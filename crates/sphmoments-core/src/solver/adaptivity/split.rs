//! Splitting: a parent is replaced by the daughters of a [`super::stencil::Stencil`].
//!
//! Daughter k: x_k = x_p + ε h_p R e_k, m_k = λ_k m_p (Σ m_k = m_p to one rounding),
//! h_k = α h_p, v_k = v_p, ρ_k = ρ_p + ⟨∇ρ⟩_p·(x_k − x_p) (Taylor-corrected with the renormalised
//! density gradient; the pressure follows from the EOS), and the parent's acceleration of the last
//! evaluation. Hence Σ m_k = m_p and Σ m_k v_k = m_p v_p: mass and linear momentum are
//! conserved to rounding. R aligns the stencil with the velocity in 2D (Vacondio et al. 2012).
//!
//! A parent is split when it is triggered, not merged in the same adaptation, older than
//! `min_age` steps (particles of the set-up have no age limit), its lightest daughter would not
//! be below the finest mass, and no daughter would come closer than dx₀/2 to a wall particle
//! (dx₀ = base spacing; the first fluid layer sits dx₀ from the wall particles). Next to walls
//! (a wall particle among the neighbours) only level-0 particles are split.

use super::stencil::rotation_for;
use super::{NewParticle, Params, State};
use crate::error::Error;
use crate::solver::Solver;
use crate::solver::particles::{Particles, Refinement};

/// Indices (current order) of the particles to split.
pub fn plan<const D: usize>(
    solver: &Solver<D>,
    params: &Params<D>,
    triggered: &[bool],
    removed: &[bool],
) -> Vec<usize> {
    let p = &solver.particles;
    let steps = solver.steps;
    let dx0 = solver.params.spacing;
    let lightest = params.stencil.min_fraction();
    (0..p.len())
        .filter(|&a| {
            let r = &p.refinement[a];
            !p.is_wall[a]
                && triggered[a]
                && !removed[a]
                && (r.born == 0 || steps.saturating_sub(r.born) >= params.min_age)
                && p.mass[a] * lightest >= params.finest_mass * (1.0 - 1e-12)
                && r.level < u8::MAX
                && clear_of_walls(solver, a, params, dx0)
        })
        .collect()
}

/// True when every daughter of `a` stays at least dx₀/2 from every wall particle near it.
fn clear_of_walls<const D: usize>(
    solver: &Solver<D>,
    a: usize,
    params: &Params<D>,
    dx0: f64,
) -> bool {
    let p = &solver.particles;
    let offsets = params.stencil.offsets(
        p.support_radius[a],
        &rotation_for(&params.stencil, &p.velocity[a]),
    );
    let min2 = 0.25 * dx0 * dx0;
    solver.pairs.row(a).iter().all(|pair| {
        let b = pair.b as usize;
        !p.is_wall[b]
            || offsets.iter().all(|o| {
                // x_k − x_b = r_ab + o
                (0..D).map(|d| (pair.r[d] + o[d]).powi(2)).sum::<f64>() >= min2
            })
    })
}

/// The renormalised density gradient ⟨∇ρ⟩ᴸ (kg/m^{D+1}) of each planned parent, on the
/// current pairs (`crate::solver::continuity::DensityGradient`).
pub fn parent_gradients<const D: usize>(solver: &Solver<D>, parents: &[usize]) -> Vec<[f64; D]> {
    use crate::solver::pair_loop::PairLoop;
    let stage = crate::solver::continuity::DensityGradient {
        particles: &solver.particles,
    };
    parents
        .iter()
        .map(|&a| stage.particle(&solver.step_pairs, a))
        .collect()
}

/// Replace the planned parents by their daughters: parents get `keep = false`, daughters are
/// appended to `added` with their accelerations. `gradients` (one per parent) Taylor-correct
/// the daughters' density, ρ_k = ρ_p + ⟨∇ρ⟩_p·(x_k − x_p), so that a split in a stratified
/// fluid starts in hydrostatic balance (the masses stay λ_k m_p).
#[allow(clippy::too_many_arguments)]
pub fn apply<const D: usize>(
    p: &Particles<D>,
    acc: &[[f64; D]],
    parents: &[usize],
    gradients: &[[f64; D]],
    params: &Params<D>,
    state: &mut State,
    steps: u64,
    keep: &mut [bool],
    added: &mut Vec<(NewParticle<D>, [f64; D])>,
) -> Result<(), Error> {
    let s = &params.stencil;
    for (&a, grad) in parents.iter().zip(gradients) {
        let offsets = s.offsets(p.support_radius[a], &rotation_for(s, &p.velocity[a]));
        let masses = s.masses(p.mass[a]);
        let r = p.refinement[a];
        state.lineage.insert(p.id[a], r.family);
        for (o, m) in offsets.iter().zip(&masses) {
            let position = std::array::from_fn(|d| p.position[a][d] + o[d]);
            added.push((
                NewParticle {
                    position,
                    velocity: p.velocity[a],
                    density: p.density[a] + (0..D).map(|d| grad[d] * o[d]).sum::<f64>(),
                    pressure: p.pressure[a],
                    mass: *m,
                    support_radius: s.support_ratio * p.support_radius[a],
                    id: state.fresh_id()?,
                    refinement: Refinement {
                        level: r.level + 1,
                        family: p.id[a],
                        born: steps,
                        calm: 0,
                    },
                },
                acc[a],
            ));
        }
        keep[a] = false;
    }
    Ok(())
}
