//! Mothers and daughters: the creation and removal of a level's particles (the overlapping
//! levels of adaptive particle refinement, Barcarolo et al. 2014, Chiron et al. 2018).
//!
//! * **Spawn.** A fluid particle of level ℓ − 1 inside the spawn region S_ℓ without a family
//!   spawns the 2^D daughters of the lattice stencil
//!   ([`crate::solver::adaptivity::stencil::lattice`]) at x ± dx_ℓ/2 per axis, each of mass
//!   m/2^D, so a block of the parent lattice becomes the lattice of half the spacing. The
//!   daughters' ρ and v come from level ℓ − 1 by the corrected interpolation, so a linear
//!   field is carried exactly.
//! * **Near a wall.** A mother closer to a wall face than dx_{ℓ−1}/2 (the tip of a surge rides
//!   the floor closer than that) would put daughters nearer the face than the level's own
//!   stand-off dx_ℓ/2, or beyond it. Her whole stencil is moved along the face's normal until
//!   every daughter stands dx_ℓ/2 off ([`place`]); masses are unchanged, so mass and momentum
//!   stay exact, and the family's centroid moves by at most dx_{ℓ−1}/2. (Without the move such a
//!   mother never got daughters and carried the front through the zones at the coarse
//!   resolution: in the Colagrossi case the two leading particles on the floor.) A mother whose
//!   daughters still land outside the tank or in an obstacle waits for a later adaptation.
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
use crate::solver::tank::TankWalls;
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
/// coarse level's particle order, placed by [`place`] in the walls `tank` of the fine level
/// with its stand-off `standoff` (m).
pub fn plan_spawns<const D: usize>(
    coarse: &Level<D>,
    zone: &Zone<D>,
    families: &BTreeMap<u32, bool>,
    tank: Option<&TankWalls<D>>,
    standoff: f64,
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
        let Some(pos) = place(tank, standoff, &p.position[a], &offsets) else {
            continue;
        };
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

/// The positions of the daughters of a mother at `x` (m) with the stencil `offsets` (m): x +
/// offsets, moved as a whole along the normal of each wall face of `tank` (floor, side walls,
/// obstacles the mother lies outside of) that a daughter would stand nearer than `standoff`
/// (m) to. None when a daughter still lies outside the tank or inside an obstacle.
pub fn place<const D: usize>(
    tank: Option<&TankWalls<D>>,
    standoff: f64,
    x: &[f64; D],
    offsets: &[[f64; D]],
) -> Option<Vec<[f64; D]>> {
    let mut centre = *x;
    if let Some(t) = tank {
        // the tank's 2D − 1 faces come first; an obstacle the mother lies in (distance 0)
        // gives no direction, and `allowed` refuses her below
        let mut face = 0;
        t.for_each_face(x, |s, n| {
            face += 1;
            if face > 2 * D - 1 && s <= 0.0 {
                return;
            }
            let nearest = offsets
                .iter()
                .map(|o| (0..D).map(|k| o[k] * n[k]).sum::<f64>())
                .fold(f64::INFINITY, f64::min);
            let deficit = standoff - (s + nearest);
            // a daughter exactly at the stand-off (a mother on the initial lattice) stays put
            if deficit > 1e-9 * standoff {
                for k in 0..D {
                    centre[k] += deficit * n[k];
                }
            }
        });
    }
    let pos: Vec<[f64; D]> = offsets
        .iter()
        .map(|o| std::array::from_fn(|k| centre[k] + o[k]))
        .collect();
    let allowed = |y: &[f64; D]| tank.is_none_or(|t| t.is_inside_tank(y) && !t.is_in_obstacle(y));
    pos.iter().all(allowed).then_some(pos)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::tank::Obstacle;

    #[test]
    fn daughters_of_a_mother_near_a_wall_stand_off_it_by_half_their_spacing() {
        let dx = 0.02; // the mother's spacing; the daughters' is dx/2, their stand-off dx/4
        let tank = TankWalls::<2> {
            size: [1.0, 1.0],
            thickness: 0.06,
            spacing: 0.5 * dx,
            obstacles: vec![Obstacle {
                min: [0.5, 0.0],
                max: [0.6, 0.2],
            }],
        };
        let q = 0.25 * dx;
        let offsets = [[-q, -q], [q, -q], [-q, q], [q, q]];
        let standoff = 0.25 * dx;
        let near = |x: [f64; 2]| place(Some(&tank), standoff, &x, &offsets).unwrap();
        // on the initial lattice (dx/2 off the floor): the plain stencil
        let on_lattice = near([0.31, 0.5 * dx]);
        for (d, o) in on_lattice.iter().zip(&offsets) {
            assert_eq!(*d, [0.31 + o[0], 0.5 * dx + o[1]]);
        }
        // sunk to 0.001 m above the floor: moved up as a whole, the lowest at the stand-off
        let sunk = near([0.31, 0.001]);
        let lowest = sunk.iter().map(|d| d[1]).fold(f64::INFINITY, f64::min);
        assert!(
            (lowest - standoff).abs() < 1e-15,
            "lowest daughter at {lowest}"
        );
        assert!((sunk[3][1] - sunk[0][1] - 2.0 * q).abs() < 1e-15);
        assert!(sunk.iter().zip(&offsets).all(|(d, o)| d[0] == 0.31 + o[0]));
        // in the corner of the floor and the left wall: moved along both normals
        let corner = near([0.002, 0.003]);
        assert!(
            corner
                .iter()
                .all(|d| d[0] >= standoff * (1.0 - 1e-12) && d[1] >= standoff * (1.0 - 1e-12))
        );
        // next to the obstacle's left face: moved to the left
        let by_obstacle = near([0.499, 0.1]);
        let rightmost = by_obstacle
            .iter()
            .map(|d| d[0])
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((0.5 - rightmost - standoff).abs() < 1e-12, "{rightmost}");
        // inside the obstacle: no family
        assert!(place(Some(&tank), standoff, &[0.55, 0.1], &offsets).is_none());
    }
}
