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
        let lost = self.lost_where(None);
        if !lost.iter().any(|&l| l) {
            return Ok(Vec::new());
        }
        let keep: Vec<bool> = lost.iter().map(|&l| !l).collect();
        let out = self.lost_particles(&keep);
        self.retain(&keep);
        self.refresh()?;
        Ok(out)
    }

    /// Per particle: true for a fluid particle that is lost (and, with `among`, marked there);
    /// all false without [`super::Params::tank`].
    pub(super) fn lost_where(&self, among: Option<&[bool]>) -> Vec<bool> {
        let p = &self.particles;
        let Some(tank) = &self.params.tank else {
            return vec![false; p.len()];
        };
        (0..p.len())
            .map(|a| {
                let x = &p.position[a];
                among.is_none_or(|m| m[a])
                    && !p.is_wall[a]
                    && if tank.is_inside_tank(x) {
                        tank.is_in_obstacle(x)
                    } else {
                        tank.is_outside(x) || tank.is_in_wall(x)
                    }
            })
            .collect()
    }

    /// The particles whose `keep` entry is false, in id order.
    pub(super) fn lost_particles(&self, keep: &[bool]) -> Vec<LostParticle<D>> {
        let p = &self.particles;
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
        out
    }
}

/// Why a fluid particle was excluded, from where it was ([`place`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Cause {
    /// Among a side wall's particles (behind an inner face, below the walls' top).
    ThroughWall,
    /// In or below the floor (behind the floor's face, within the tank's outer faces).
    BelowFloor,
    /// Inside an obstacle.
    InObstacle,
    /// Beyond a side wall's outer face (over its top, or through it).
    OutOfTank,
}

impl Cause {
    /// The name in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Cause::ThroughWall => "through_wall",
            Cause::BelowFloor => "below_floor",
            Cause::InObstacle => "in_obstacle",
            Cause::OutOfTank => "out_of_tank",
        }
    }
}

/// The wall face an excluded particle went through ([`place`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Face {
    /// The floor.
    Floor,
    /// A side wall: the face x_axis = 0 (`high` false) or x_axis = L_axis (`high` true).
    Side {
        /// Axis (0 = x, 1 = y).
        axis: usize,
        /// The face at the tank's upper end of the axis.
        high: bool,
    },
    /// A face of obstacle `index`: its lower (`high` false) or upper face on `axis`.
    Obstacle {
        /// The obstacle's index in the case.
        index: usize,
        /// Axis (the last is vertical: `high` on it is the box's top).
        axis: usize,
        /// The box's upper face on the axis.
        high: bool,
    },
}

impl std::fmt::Display for Face {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let side = |axis: usize, high: bool| {
            let name = ["x", "y", "z"][axis.min(2)];
            format!("{name}_{}", if high { "max" } else { "min" })
        };
        match *self {
            Face::Floor => write!(f, "floor"),
            Face::Side { axis, high } => write!(f, "{}", side(axis, high)),
            Face::Obstacle { index, axis, high } => {
                write!(f, "obstacle[{index}].{}", side(axis, high))
            }
        }
    }
}

/// Where a fluid particle at `x` (m) that [`Solver::exclude_lost`] removed was: the cause of
/// its exclusion and the face it went through. Inside an obstacle: the box face of least depth;
/// behind the tank's inner faces: the face it lies deepest behind (the floor on a tie); beyond
/// a side wall's outer face: that side.
pub fn place<const D: usize>(tank: &super::tank::TankWalls<D>, x: &[f64; D]) -> (Cause, Face) {
    let v = D - 1;
    for (index, o) in tank.obstacles.iter().enumerate() {
        if o.depth(x) > 0.0 {
            let (_, n) = o.distance_and_normal(x);
            let axis = (0..D).find(|&k| n[k] != 0.0).unwrap_or(v);
            return (
                Cause::InObstacle,
                Face::Obstacle {
                    index,
                    axis,
                    high: n[axis] > 0.0,
                },
            );
        }
    }
    // the deepest side beyond an inner face (depth behind the face, m)
    let mut side: Option<(f64, usize, bool)> = None;
    for k in 0..v {
        for (depth, high) in [(-x[k], false), (x[k] - tank.size[k], true)] {
            if depth > 0.0 && side.is_none_or(|s| depth > s.0) {
                side = Some((depth, k, high));
            }
        }
    }
    let outside = (0..v).any(|k| x[k] < -tank.thickness || x[k] > tank.size[k] + tank.thickness);
    match side {
        Some((_, axis, high)) if outside || x[v] >= tank.size[v] => {
            (Cause::OutOfTank, Face::Side { axis, high })
        }
        Some((depth, axis, high)) if depth > -x[v] => {
            (Cause::ThroughWall, Face::Side { axis, high })
        }
        _ => (Cause::BelowFloor, Face::Floor),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::tank::{Obstacle, TankWalls};

    #[test]
    fn every_exclusion_has_its_cause_and_face() {
        let t = TankWalls {
            size: [2.0, 1.0, 1.0],
            thickness: 0.3,
            spacing: 0.1,
            obstacles: vec![Obstacle {
                min: [0.5, 0.4, 0.0],
                max: [0.7, 0.6, 0.2],
            }],
        };
        let floor = (Cause::BelowFloor, Face::Floor);
        let side = |axis, high| Face::Side { axis, high };
        let cases = [
            ([1.0, 0.5, -0.06], floor),
            ([1.0, 0.5, -0.5], floor),
            ([2.06, 0.5, 0.5], (Cause::ThroughWall, side(0, true))),
            ([1.0, -0.07, 0.5], (Cause::ThroughWall, side(1, false))),
            // in the bottom corner: the deeper face
            ([-0.08, 0.5, -0.06], (Cause::ThroughWall, side(0, false))),
            ([-0.06, 0.5, -0.08], floor),
            ([2.4, 0.5, 0.5], (Cause::OutOfTank, side(0, true))),
            ([2.1, 0.5, 1.2], (Cause::OutOfTank, side(0, true))),
            (
                [0.6, 0.5, 0.15],
                (
                    Cause::InObstacle,
                    Face::Obstacle {
                        index: 0,
                        axis: 2,
                        high: true,
                    },
                ),
            ),
            (
                [0.52, 0.5, 0.1],
                (
                    Cause::InObstacle,
                    Face::Obstacle {
                        index: 0,
                        axis: 0,
                        high: false,
                    },
                ),
            ),
        ];
        for (x, want) in cases {
            assert_eq!(place(&t, &x), want, "{x:?}");
        }
        let names: Vec<String> = [
            Face::Floor,
            side(0, false),
            side(1, true),
            Face::Obstacle {
                index: 2,
                axis: 2,
                high: true,
            },
        ]
        .iter()
        .map(|f| f.to_string())
        .collect();
        assert_eq!(names, ["floor", "x_min", "y_max", "obstacle[2].z_max"]);
    }
}
