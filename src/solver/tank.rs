//! The tank's walls as geometry: where the wall solid is, which way its surface faces, and
//! when a fluid particle has left the tank.
//!
//! The tank is [0, L_0] × … × [0, L_{D−1}], open at the top (the last axis is vertical),
//! surrounded by wall layers of thickness t ([`super::setup`]). The wall particles sit at cell
//! centres, so the wall surface lies half a spacing in front of the first wall layer.
//!
//! Used by the wall's acoustic dissipation ([`super::momentum::wall_dissipation`], which needs
//! each wall particle's normal) and by the exclusion of lost particles
//! ([`super::Solver::exclude_lost`]).

/// The tank's inner size and wall thickness (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TankWalls<const D: usize> {
    /// Inner tank size [L_0, …, L_{D−1}] (m), rounded to whole cells.
    pub size: [f64; D],
    /// Wall thickness t (m): the wall layers times dx.
    pub thickness: f64,
    /// Particle spacing dx (m) of the walls.
    pub spacing: f64,
}

impl<const D: usize> TankWalls<D> {
    /// Unit vector from a wall point `x` (m) towards the nearest point of the tank's inside
    /// [0, L_0] × … × [0, ∞): the wall's normal into the fluid (diagonal at the corners); zero
    /// for a point inside the tank.
    pub fn inward_normal(&self, x: &[f64; D]) -> [f64; D] {
        let v = D - 1;
        let mut d = [0.0; D];
        for k in 0..D {
            let hi = if k == v { f64::INFINITY } else { self.size[k] };
            d[k] = x[k].clamp(0.0, hi) - x[k];
        }
        let n = d.iter().map(|c| c * c).sum::<f64>().sqrt();
        if n > 0.0 { d.map(|c| c / n) } else { [0.0; D] }
    }

    /// True when `x` (m) lies inside the tank, above the floor and between the side walls'
    /// inner faces (at any height): neither outside nor in a wall. The cheap test first.
    #[inline]
    pub fn is_inside_tank(&self, x: &[f64; D]) -> bool {
        let v = D - 1;
        x[v] > 0.0 && (0..v).all(|k| x[k] > 0.0 && x[k] < self.size[k])
    }

    /// True when `x` (m) lies outside the tank with its walls: below the floor's underside or
    /// beyond a side wall's outer face. A fluid particle there has left the domain for good.
    pub fn is_outside(&self, x: &[f64; D]) -> bool {
        let (s, t) = (self.size, self.thickness);
        let v = D - 1;
        x[v] < -t || (0..v).any(|k| x[k] < -t || x[k] > s[k] + t)
    }

    /// True when `x` (m) lies inside the wall solid deeper than half a spacing behind its
    /// surface, i.e. among the wall particles (beyond the centres of the first wall layer). The
    /// depth is the distance to the nearest point outside the solid: the tank's inside, the
    /// space above the side walls' tops, or the outside of the outer faces.
    pub fn is_in_wall(&self, x: &[f64; D]) -> bool {
        let (s, t) = (self.size, self.thickness);
        let v = D - 1;
        let mut to_inside = 0.0;
        for k in 0..D {
            let hi = if k == v { f64::INFINITY } else { s[k] };
            to_inside += (x[k] - x[k].clamp(0.0, hi)).powi(2);
        }
        let mut depth = to_inside.sqrt().min(s[v] - x[v]).min(x[v] + t);
        for k in 0..v {
            depth = depth.min(x[k] + t).min(s[k] + t - x[k]);
        }
        depth > 0.5 * self.spacing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tank2() -> TankWalls<2> {
        TankWalls {
            size: [2.0, 1.0],
            thickness: 0.3,
            spacing: 0.1,
        }
    }

    #[test]
    fn normals_point_into_the_tank() {
        let t = tank2();
        let s = 0.5f64.sqrt();
        let cases = [
            ([-0.05, 0.5], [1.0, 0.0]),
            ([2.05, 0.5], [-1.0, 0.0]),
            ([1.0, -0.05], [0.0, 1.0]),
            ([-0.05, -0.05], [s, s]),
            ([2.15, -0.15], [-s, s]),
            // a side wall's top: the nearest inside point is beside it, not above
            ([2.05, 0.95], [-1.0, 0.0]),
        ];
        for (x, n) in cases {
            let got = t.inward_normal(&x);
            for k in 0..2 {
                assert!((got[k] - n[k]).abs() < 1e-15, "{x:?}: {got:?}, want {n:?}");
            }
        }
        assert_eq!(t.inward_normal(&[1.0, 0.5]), [0.0, 0.0]);
        let t3 = TankWalls {
            size: [2.0, 1.0, 1.0],
            thickness: 0.3,
            spacing: 0.1,
        };
        let n = t3.inward_normal(&[2.1, -0.1, -0.1]);
        let r = 1.0 / 3f64.sqrt();
        for (a, b) in n.iter().zip([-r, r, r]) {
            assert!((a - b).abs() < 1e-15);
        }
    }

    #[test]
    fn outside_is_beyond_the_outer_faces() {
        let t = tank2();
        assert!(!t.is_outside(&[1.0, 5.0]));
        assert!(!t.is_outside(&[-0.29, 0.5]));
        assert!(t.is_outside(&[-0.31, 0.5]));
        assert!(t.is_outside(&[2.31, 0.5]));
        assert!(t.is_outside(&[1.0, -0.31]));
        assert!(t.is_inside_tank(&[1.0, 5.0]) && t.is_inside_tank(&[0.01, 0.01]));
        assert!(!t.is_inside_tank(&[2.01, 0.5]) && !t.is_inside_tank(&[1.0, -0.01]));
        // over the top of a wall, outside its outer face
        assert!(t.is_outside(&[2.4, 1.5]));
    }

    #[test]
    fn in_wall_means_among_the_wall_particles() {
        let t = tank2();
        // in the tank, on or just behind a surface, above the walls: not in a wall
        for x in [
            [1.0, 0.5],
            [2.04, 0.5],
            [1.0, -0.04],
            [-0.04, 0.2],
            [2.1, 1.01],
            [1.0, 3.0],
        ] {
            assert!(!t.is_in_wall(&x), "{x:?}");
        }
        // deeper than half a spacing behind the inner faces, in a corner, below a wall's top
        for x in [
            [2.06, 0.5],
            [1.0, -0.06],
            [-0.06, 0.2],
            [2.1, -0.1],
            [2.1, 0.9],
        ] {
            assert!(t.is_in_wall(&x), "{x:?}");
        }
        // near a wall's top or outer face only half a spacing deep at most
        for x in [[2.1, 0.97], [2.27, 0.5], [-0.27, 0.5], [1.0, -0.27]] {
            assert!(!t.is_in_wall(&x), "{x:?}");
        }
    }
}
