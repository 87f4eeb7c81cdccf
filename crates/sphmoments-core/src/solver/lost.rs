//! Lost particles: a fluid particle that has left the tank (beyond a side wall's outer face or
//! below the floor) or ended among the wall particles is excluded from the run, as DualSPHysics
//! does with its excluded particles, instead of stopping the run (docs/solver.md, "Walls in
//! violent flow").

use super::Solver;
use crate::error::Error;

/// A fluid particle excluded from the run ([`Solver::exclude_lost`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LostParticle<const D: usize> {
    /// Particle id.
    pub id: u32,
    /// Time of the exclusion (s).
    pub time: f64,
    /// Position (m) when excluded.
    pub position: [f64; D],
    /// Velocity (m/s) when excluded.
    pub velocity: [f64; D],
    /// Mass (kg per m^{3−D}).
    pub mass: f64,
}

impl<const D: usize> Solver<D> {
    /// Remove the fluid particles that have left the tank (beyond its walls' outer faces or
    /// below the floor) or lie inside a wall or an obstacle
    /// ([`super::tank::TankWalls::is_in_wall`], [`super::tank::TankWalls::is_in_obstacle`]:
    /// among the wall particles), with their accelerations, and return them (in id
    /// order). Nothing is removed without [`super::Params::tank`]. After a removal the cell order and
    /// the pairs are rebuilt ([`Solver::refresh`]).
    pub fn exclude_lost(&mut self) -> Result<Vec<LostParticle<D>>, Error> {
        let Some(tank) = &self.params.tank else {
            return Ok(Vec::new());
        };
        let p = &self.particles;
        let lost = |a: usize| {
            let x = &p.position[a];
            !p.is_wall[a]
                && if tank.is_inside_tank(x) {
                    tank.is_in_obstacle(x)
                } else {
                    tank.is_outside(x) || tank.is_in_wall(x)
                }
        };
        if !(0..p.len()).any(lost) {
            return Ok(Vec::new());
        }
        let keep: Vec<bool> = (0..p.len()).map(|a| !lost(a)).collect();
        let mut out: Vec<LostParticle<D>> = (0..p.len())
            .filter(|&a| !keep[a])
            .map(|a| LostParticle {
                id: p.id[a],
                time: self.time,
                position: p.position[a],
                velocity: p.velocity[a],
                mass: p.mass[a],
            })
            .collect();
        out.sort_unstable_by_key(|l| l.id);
        self.retain(&keep);
        self.refresh()?;
        Ok(out)
    }
}
