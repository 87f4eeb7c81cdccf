//! The tank's walls as geometry: where the wall solid is, which way its surface faces, and
//! when a fluid particle has left the tank.
//!
//! The tank is [0, L_0] × … × [0, L_{D−1}], open at the top (the last axis is vertical),
//! surrounded by wall layers of thickness t ([`super::setup`]). The wall particles sit at cell
//! centres, so the wall surface lies half a spacing in front of the first wall layer.
//!
//! Used by the wall's acoustic dissipation ([`super::momentum::wall_dissipation`], which needs
//! the normal of the wall face a fluid particle approaches) and by the exclusion of lost
//! particles ([`super::Solver::exclude_lost`]).

/// The tank's inner size and wall thickness (m), and the solid boxes inside it.
#[derive(Clone, Debug, PartialEq)]
pub struct TankWalls<const D: usize> {
    /// Inner tank size [L_0, …, L_{D−1}] (m), rounded to whole cells.
    pub size: [f64; D],
    /// Wall thickness t (m): the wall layers times dx.
    pub thickness: f64,
    /// Particle spacing dx (m) of the walls.
    pub spacing: f64,
    /// Solid boxes (obstacles) inside the tank, filled with wall particles.
    pub obstacles: Vec<Obstacle<D>>,
}

/// A solid box inside the tank (m): its faces are wall surfaces; a box standing on the floor
/// (`min` on the last axis at 0 or below) has no exposed bottom face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacle<const D: usize> {
    /// Lower corner (m).
    pub min: [f64; D],
    /// Upper corner (m).
    pub max: [f64; D],
}

impl<const D: usize> Obstacle<D> {
    /// Distance (m) from `x` to the box when `x` is outside it (0 on or inside it), and the
    /// outward unit normal of the face nearest to `x`: for a point outside, the face it lies
    /// farthest beyond; for a point inside, the face of least depth.
    pub fn distance_and_normal(&self, x: &[f64; D]) -> (f64, [f64; D]) {
        let mut outside2 = 0.0;
        let (mut beyond, mut axis, mut sign) = (f64::NEG_INFINITY, 0, 1.0);
        for k in 0..D {
            let below = self.min[k] - x[k];
            let above = x[k] - self.max[k];
            let (d, s) = if above >= below {
                (above, 1.0)
            } else {
                (below, -1.0)
            };
            if d > 0.0 {
                outside2 += d * d;
            }
            // the floor face of a box on the floor is not a surface
            let exposed = !(k == D - 1 && s < 0.0 && self.min[k] <= 0.0);
            if exposed && d > beyond {
                (beyond, axis, sign) = (d, k, s);
            }
        }
        let mut n = [0.0; D];
        n[axis] = sign;
        (outside2.sqrt(), n)
    }

    /// Depth (m) of `x` inside the box below its nearest exposed face; ≤ 0 outside.
    pub fn depth(&self, x: &[f64; D]) -> f64 {
        let mut depth = f64::INFINITY;
        for k in 0..D {
            if x[k] <= self.min[k] || x[k] >= self.max[k] {
                return 0.0;
            }
            if !(k == D - 1 && self.min[k] <= 0.0) {
                depth = depth.min(x[k] - self.min[k]);
            }
            depth = depth.min(self.max[k] - x[k]);
        }
        depth
    }
}

impl<const D: usize> TankWalls<D> {
    /// Unit normal into the fluid of the wall face nearest to `x` (m): +e_k for the face
    /// x_k = 0, −e_k for x_k = L_k (side walls), +e_{D−1} for the floor; on a tie the floor,
    /// then the lower axis and the lower face; an obstacle's face (outward from the box) when
    /// the box is strictly nearer ([`Obstacle::distance_and_normal`]).
    pub fn nearest_face_normal(&self, x: &[f64; D]) -> [f64; D] {
        let v = D - 1;
        let mut best = (x[v].abs(), v, 1.0);
        for k in 0..v {
            for (d, sign) in [(x[k].abs(), 1.0), ((self.size[k] - x[k]).abs(), -1.0)] {
                if d < best.0 {
                    best = (d, k, sign);
                }
            }
        }
        let mut n = [0.0; D];
        n[best.1] = best.2;
        for o in &self.obstacles {
            let (d, normal) = o.distance_and_normal(x);
            if d < best.0 {
                best.0 = d;
                n = normal;
            }
        }
        n
    }

    /// Calls `f(d, n)` for every wall face: the floor and the side walls' inner faces with the
    /// signed distance d (m) of `x` (m) from the face's plane (negative beyond it), and each
    /// obstacle with the distance from `x` to the box (0 on or inside it) and the normal of
    /// [`Obstacle::distance_and_normal`]; n is the face's unit normal into the fluid. The
    /// tank's 2D − 1 faces come first (floor, then each side axis' two faces), the obstacles
    /// after them in their order.
    pub fn for_each_face(&self, x: &[f64; D], mut f: impl FnMut(f64, [f64; D])) {
        let unit = |k: usize, sign: f64| -> [f64; D] {
            std::array::from_fn(|j| if j == k { sign } else { 0.0 })
        };
        let v = D - 1;
        f(x[v], unit(v, 1.0));
        for k in 0..v {
            f(x[k], unit(k, 1.0));
            f(self.size[k] - x[k], unit(k, -1.0));
        }
        for o in &self.obstacles {
            let (d, n) = o.distance_and_normal(x);
            f(d, n);
        }
    }

    /// Calls `f` with the unit normal into the fluid of every wall face that `x` (m) lies
    /// within `reach` (m) of, or beyond ([`TankWalls::for_each_face`]; a point inside an
    /// obstacle gets its face of least depth).
    pub fn for_each_face_near(&self, x: &[f64; D], reach: f64, mut f: impl FnMut([f64; D])) {
        self.for_each_face(x, |d, n| {
            if d < reach {
                f(n);
            }
        });
    }

    /// The no-penetration guard (after DualSPHysics' mDBC no-penetration, English et al. 2022,
    /// Comput. Part. Mech. 9:911–925): remove from `v` (m/s) its component into every wall face
    /// that `x` (m) lies within `reach` (m) of or beyond, v ← v + u_n n with n the face's unit
    /// normal into the fluid and u_n = −v·n the speed into the face, when 0 < u_n ≤ `speed`
    /// (m/s; `f64::INFINITY`: any speed). The walls are at rest, so this is the velocity
    /// relative to the wall. A side wall's face counts only below the walls' top (the last
    /// axis' size): a particle above it is over the wall, not at its face. Returns true when
    /// `v` was changed. Nothing changes for a particle at rest or moving away from the walls.
    pub fn hold_off(&self, x: &[f64; D], reach: f64, speed: f64, v: &mut [f64; D]) -> bool {
        let below_top = x[D - 1] < self.size[D - 1];
        let sides = 2 * (D - 1);
        let (mut face, mut held) = (0usize, false);
        self.for_each_face(x, |d, n| {
            let side = (1..=sides).contains(&face);
            face += 1;
            if d < reach && (below_top || !side) {
                let vn: f64 = (0..D).map(|k| v[k] * n[k]).sum();
                if vn < 0.0 && -vn <= speed {
                    for k in 0..D {
                        v[k] -= vn * n[k];
                    }
                    held = true;
                }
            }
        });
        held
    }

    /// True when `x` (m) lies inside an obstacle deeper than half a spacing below its surface
    /// (among its wall particles).
    pub fn is_in_obstacle(&self, x: &[f64; D]) -> bool {
        self.obstacles
            .iter()
            .any(|o| o.depth(x) > 0.5 * self.spacing)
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
            obstacles: Vec::new(),
        }
    }

    #[test]
    fn the_nearest_face_normal_points_into_the_tank() {
        let t = tank2();
        let cases = [
            ([0.05, 0.5], [1.0, 0.0]),
            ([1.95, 0.5], [-1.0, 0.0]),
            ([1.0, 0.05], [0.0, 1.0]),
            // near the bottom-right corner: the nearer face wins, the floor on a tie
            ([1.97, 0.02], [0.0, 1.0]),
            ([1.99, 0.02], [-1.0, 0.0]),
            ([1.98, 0.02], [0.0, 1.0]),
            // high up, beside the left wall
            ([0.1, 5.0], [1.0, 0.0]),
        ];
        for (x, n) in cases {
            assert_eq!(t.nearest_face_normal(&x), n, "{x:?}");
        }
        let t3 = TankWalls {
            size: [2.0, 1.0, 1.0],
            thickness: 0.3,
            spacing: 0.1,
            obstacles: Vec::new(),
        };
        assert_eq!(t3.nearest_face_normal(&[1.0, 0.95, 0.5]), [0.0, -1.0, 0.0]);
        assert_eq!(t3.nearest_face_normal(&[1.0, 0.05, 0.5]), [0.0, 1.0, 0.0]);
        assert_eq!(t3.nearest_face_normal(&[1.0, 0.5, 0.04]), [0.0, 0.0, 1.0]);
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
    fn the_guard_removes_only_the_velocity_into_near_faces() {
        let t = TankWalls {
            size: [1.0, 1.0],
            thickness: 0.1,
            spacing: 0.02,
            obstacles: vec![Obstacle {
                min: [0.5, 0.0],
                max: [0.6, 0.2],
            }],
        };
        let r = 0.01;
        let cases = [
            // (x, v before, v after)
            ([0.3, 0.005], [0.7, -0.2], [0.7, 0.0]), // into the floor: normal part removed
            ([0.3, 0.005], [0.7, 0.2], [0.7, 0.2]),  // away from the floor: kept
            ([0.3, 0.05], [0.7, -0.2], [0.7, -0.2]), // beyond reach: kept
            ([0.005, 0.005], [-1.0, -2.0], [0.0, 0.0]), // corner: both removed
            ([0.995, 0.4], [3.0, 1.0], [0.0, 1.0]),  // right wall
            ([0.495, 0.1], [0.5, 0.25], [0.0, 0.25]), // the obstacle's left face
            ([0.55, 0.205], [0.1, -0.3], [0.1, 0.0]), // the obstacle's top
            ([0.3, -0.004], [0.0, -0.1], [0.0, 0.0]), // beyond the floor's face
            ([1.003, 0.5], [0.2, 0.0], [0.0, 0.0]),  // beyond the right face, below its top
            ([1.003, 1.2], [0.2, -0.1], [0.2, -0.1]), // over the right wall's top: no face
            ([0.0, 0.0], [0.0, 0.0], [0.0, 0.0]),    // at rest: nothing
        ];
        for (x, v0, want) in cases {
            let mut v = v0;
            let held = t.hold_off(&x, r, f64::INFINITY, &mut v);
            assert_eq!(v, want, "x = {x:?}, v = {v0:?}");
            assert_eq!(held, v != v0, "x = {x:?}, v = {v0:?}");
        }
        // a speed limit: only a slower approach is held
        let (x, slow, fast) = ([0.3, 0.005], [0.7, -0.2], [0.7, -0.5]);
        let (mut a, mut b) = (slow, fast);
        assert!(t.hold_off(&x, r, 0.3, &mut a) && a == [0.7, 0.0]);
        assert!(!t.hold_off(&x, r, 0.3, &mut b) && b == fast);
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
