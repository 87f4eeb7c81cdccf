//! The wall dummies of a level whose zone moves: the level's full set of wall sites (the tank
//! and the obstacles at the level's own spacing, `build::wall_pool`), of which the
//! level keeps those its zone can reach: within one support and one spacing of the zone's
//! removal region ([`super::zone::Zone::near`], as fixed zones keep theirs at the set-up).
//! Walls do not move, so a site is known by its position; sites that leave the reach are
//! removed, new ones are appended with fresh ids of the level.

use super::Level;
use super::family;
use super::zone::Zone;
use crate::error::Error;
use crate::solver::particles::Particles;
use std::collections::HashSet;

/// A wall site of a level: position (m), density (kg/m^D) and mass (kg per m^{3−D}).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallSite<const D: usize> {
    /// Position (m).
    pub position: [f64; D],
    /// Initial density (kg/m^D).
    pub density: f64,
    /// Mass (kg per m^{3−D}).
    pub mass: f64,
}

/// The position's bits, the key of a site.
fn key<const D: usize>(x: &[f64; D]) -> [u64; D] {
    std::array::from_fn(|k| x[k].to_bits())
}

/// Give `level` (number `l`) the wall dummies of `pool` that `zone` reaches, and no other;
/// returns true when the set changed (the solver is then refreshed).
pub fn sync<const D: usize>(
    level: &mut Level<D>,
    l: u8,
    pool: &[WallSite<D>],
    zone: &Zone<D>,
) -> Result<bool, Error> {
    let margin = level.solver.params.support_radius + level.spacing;
    let wanted: HashSet<[u64; D]> = pool
        .iter()
        .filter(|s| zone.near(&s.position, margin))
        .map(|s| key(&s.position))
        .collect();
    let p = &level.solver.particles;
    let keep: Vec<bool> = (0..p.len())
        .map(|a| !p.is_wall[a] || wanted.contains(&key(&p.position[a])))
        .collect();
    let present: HashSet<[u64; D]> = (0..p.len())
        .filter(|&a| p.is_wall[a] && keep[a])
        .map(|a| key(&p.position[a]))
        .collect();
    let removed = keep.iter().any(|k| !k);
    let h = level.solver.params.support_radius;
    let mut new = Particles::default();
    for s in pool {
        let k = key(&s.position);
        if wanted.contains(&k) && !present.contains(&k) {
            new.push(s.position, s.density, s.mass, h, true);
            let last = new.len() - 1;
            new.id[last] = level.next_id;
            new.refinement[last].level = l;
            level.next_id += 1;
        }
    }
    if !removed && new.is_empty() {
        return Ok(false);
    }
    if removed {
        level.solver.retain(&keep);
    }
    let (p, acc) = level.solver.state_mut();
    family::append(p, acc, new);
    level.solver.refresh()?;
    Ok(true)
}
