//! Mothers and daughters: the creation and removal of a level's particles (the overlapping
//! levels of adaptive particle refinement, Barcarolo et al. 2014, Chiron et al. 2018).
//!
//! * **Spawn.** A fluid particle of level ℓ − 1 inside the spawn region S_ℓ without a family
//!   spawns the 2^D daughters of the lattice stencil
//!   ([`crate::solver::adaptivity::stencil::lattice`]) at x ± dx_ℓ/2 per axis, each of mass
//!   m/2^D, so a block of the parent lattice becomes the lattice of half the spacing. The
//!   daughters' ρ and v come from level ℓ − 1 by the corrected interpolation, so a linear
//!   field is carried exactly. A mother whose daughters would land outside the tank or in a
//!   wall waits for a later adaptation.
//! * **Remove.** A family (the daughters that name one mother) is removed once its mother has
//!   left the removal region R_ℓ (or no longer exists) and none of its daughters is in S_ℓ.
//!
//! Mother and daughters stay linked by the daughters' `refinement.family` (the mother's id on
//! level ℓ − 1); a mother is never changed.

use super::Level;
use super::coupling::{self, FIELDS};
use super::zone::Zone;
use crate::error::Error;
use crate::moments::interpolate::{Fallback, Method};
use crate::solver::adaptivity::stencil;
use crate::solver::eos::Tait;
use crate::solver::particles::{Particles, Refinement};
use std::collections::BTreeMap;

/// A daughter to create on level ℓ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Daughter<const D: usize> {
    /// Position (m).
    pub position: [f64; D],
    /// Mass (kg per m^{3−D}).
    pub mass: f64,
    /// Id of the mother on level ℓ − 1.
    pub mother: u32,
}

/// The families of level `fine` (by mother id): true when some daughter lies in S_ℓ.
pub fn families<const D: usize>(fine: &Level<D>, zone: &Zone<D>) -> BTreeMap<u32, bool> {
    let p = &fine.solver.particles;
    let mut out = BTreeMap::new();
    for a in 0..p.len() {
        if !p.is_wall[a] {
            let in_s = zone.in_spawn_region(&p.position[a]);
            *out.entry(p.refinement[a].family).or_insert(false) |= in_s;
        }
    }
    out
}

/// The daughters of every mother of `coarse` in S_ℓ without a family (`families`), in the
/// coarse level's particle order; `allowed` tells where a daughter may lie.
pub fn plan_spawns<const D: usize>(
    coarse: &Level<D>,
    zone: &Zone<D>,
    families: &BTreeMap<u32, bool>,
    allowed: impl Fn(&[f64; D]) -> bool,
) -> Vec<Daughter<D>> {
    let p = &coarse.solver.particles;
    let kappa = coarse.solver.params.support_radius / coarse.spacing;
    let st = stencil::lattice::<D>(kappa);
    let identity: [[f64; D]; D] =
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))));
    let offsets = st.offsets(coarse.solver.params.support_radius, &identity);
    let mut out = Vec::new();
    for a in 0..p.len() {
        if p.is_wall[a] || families.contains_key(&p.id[a]) || !zone.in_spawn_region(&p.position[a])
        {
            continue;
        }
        let x = p.position[a];
        let pos: Vec<[f64; D]> = offsets
            .iter()
            .map(|o| std::array::from_fn(|k| x[k] + o[k]))
            .collect();
        if !pos.iter().all(&allowed) {
            continue;
        }
        let masses = st.masses(p.mass[a]);
        for (position, mass) in pos.into_iter().zip(masses) {
            out.push(Daughter {
                position,
                mass,
                mother: p.id[a],
            });
        }
    }
    out
}

/// The fluid particles of `fine` whose families are to be removed: mother gone or outside
/// R_ℓ (`mother_in_removal` by mother id), and no daughter in S_ℓ.
pub fn plan_removals<const D: usize>(
    fine: &Level<D>,
    families: &BTreeMap<u32, bool>,
    mother_in_removal: &BTreeMap<u32, bool>,
) -> Vec<usize> {
    let p = &fine.solver.particles;
    (0..p.len())
        .filter(|&a| {
            let fam = p.refinement[a].family;
            !p.is_wall[a]
                && !families.get(&fam).copied().unwrap_or(false)
                && !mother_in_removal.get(&fam).copied().unwrap_or(false)
        })
        .collect()
}

/// The particles of `daughters` for a level of support radius `h` (m) and equation of state
/// `eos` (index `level`), created at step `step` with ρ and v interpolated from `coarse`; their
/// ids count up from `next_id`.
#[allow(clippy::too_many_arguments)]
pub fn daughters_as_particles<const D: usize>(
    daughters: &[Daughter<D>],
    coarse: &Level<D>,
    h: f64,
    eos: Tait,
    level: u8,
    next_id: &mut u32,
    step: u64,
    fallback: Fallback,
) -> Result<Particles<D>, Error> {
    let mut p = Particles::default();
    if daughters.is_empty() {
        return Ok(p);
    }
    let targets: Vec<[f64; D]> = daughters.iter().map(|d| d.position).collect();
    let fields = coupling::from_level(coarse, &targets, fallback)?;
    for (d, f) in daughters.iter().zip(&fields) {
        let v: [f64; FIELDS] = if f.method == Method::NoSupport {
            let mut v = [0.0; FIELDS];
            v[0] = eos.rest_density;
            v
        } else {
            f.values
        };
        p.push(d.position, v[0], d.mass, h, false);
        let last = p.len() - 1;
        p.pressure[last] = eos.pressure(v[0]);
        p.velocity[last].copy_from_slice(&v[1..=D]);
        p.id[last] = *next_id;
        p.refinement[last] = Refinement {
            level,
            family: d.mother,
            born: step,
            calm: 0,
        };
        *next_id += 1;
    }
    Ok(p)
}

/// Append `new` to `p`, with zero accelerations in `acc` when it holds one per particle.
pub fn append<const D: usize>(p: &mut Particles<D>, acc: &mut Vec<[f64; D]>, new: Particles<D>) {
    let with_acc = acc.len() == p.len();
    let n = new.len();
    p.position.extend(new.position);
    p.velocity.extend(new.velocity);
    p.density.extend(new.density);
    p.pressure.extend(new.pressure);
    p.mass.extend(new.mass);
    p.is_wall.extend(new.is_wall);
    p.id.extend(new.id);
    p.support_radius.extend(new.support_radius);
    p.refinement.extend(new.refinement);
    if with_acc {
        acc.extend(std::iter::repeat_n([0.0; D], n));
    }
}
