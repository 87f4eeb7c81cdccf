//! The zones of the resolution levels: unions of boxes, and the regions a level's particles
//! need around them.
//!
//! Level ℓ ≥ 1 carries the solution where its families' mothers lie inside its zone Z_ℓ
//! ([`super::roles`]). Around Z_ℓ, level ℓ keeps *passive* particles, whose fields come from
//! level ℓ − 1 (module docs of [`super`]):
//! * the spawn region S_ℓ = Z_ℓ grown by w_ℓ = h_ℓ + dx_{ℓ−1}: a particle of level ℓ − 1 in
//!   S_ℓ has daughters, so every active particle of level ℓ finds a full support of its own
//!   level (h_ℓ), with one parent spacing to spare for the daughters' offsets;
//! * the removal region R_ℓ = Z_ℓ grown by w_ℓ + dx_{ℓ−1}: a family is removed only once its
//!   mother has left R_ℓ and all its daughters have left S_ℓ (hysteresis of one parent
//!   spacing).

use crate::case::ZoneSpec;

/// An axis-aligned box (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb<const D: usize> {
    /// Lower corner (m).
    pub min: [f64; D],
    /// Upper corner (m).
    pub max: [f64; D],
}

impl<const D: usize> Aabb<D> {
    /// Euclidean distance (m) from `x` to the box (0 inside).
    pub fn distance(&self, x: &[f64; D]) -> f64 {
        let mut s = 0.0;
        for k in 0..D {
            let e = (self.min[k] - x[k]).max(x[k] - self.max[k]).max(0.0);
            s += e * e;
        }
        s.sqrt()
    }

    /// True when `x` lies in the box (faces included).
    pub fn contains(&self, x: &[f64; D]) -> bool {
        (0..D).all(|k| x[k] >= self.min[k] && x[k] <= self.max[k])
    }
}

/// The case's fixed boxes of `level`.
pub fn boxes_of_level<const D: usize>(specs: &[ZoneSpec], level: u8) -> Vec<Aabb<D>> {
    specs
        .iter()
        .filter(|z| z.level == level)
        .map(|z| Aabb {
            min: std::array::from_fn(|k| z.min[k]),
            max: std::array::from_fn(|k| z.max[k]),
        })
        .collect()
}

/// The zone of one level: a union of boxes, with the widths of its spawn and removal regions.
#[derive(Clone, Debug, PartialEq)]
pub struct Zone<const D: usize> {
    /// The boxes (m).
    pub boxes: Vec<Aabb<D>>,
    /// w_ℓ (m): the spawn region is the zone grown by this.
    pub spawn_width: f64,
    /// The removal region is the zone grown by this (m).
    pub removal_width: f64,
}

impl<const D: usize> Zone<D> {
    /// The zone of `level` from the case's boxes, for support radius `h` (m) of the level and
    /// spacing `parent_dx` (m) of the level below.
    pub fn from_specs(specs: &[ZoneSpec], level: u8, h: f64, parent_dx: f64) -> Self {
        Self::from_boxes(boxes_of_level(specs, level), h, parent_dx)
    }

    /// The zone of the boxes `boxes` (m), for support radius `h` (m) of the level and spacing
    /// `parent_dx` (m) of the level below.
    pub fn from_boxes(boxes: Vec<Aabb<D>>, h: f64, parent_dx: f64) -> Self {
        let spawn_width = h + parent_dx;
        Self {
            boxes,
            spawn_width,
            removal_width: spawn_width + parent_dx,
        }
    }

    /// Distance (m) from `x` to the zone (0 inside).
    pub fn distance(&self, x: &[f64; D]) -> f64 {
        self.boxes
            .iter()
            .map(|b| b.distance(x))
            .fold(f64::INFINITY, f64::min)
    }

    /// True inside the zone.
    pub fn contains(&self, x: &[f64; D]) -> bool {
        self.boxes.iter().any(|b| b.contains(x))
    }

    /// True inside the spawn region S_ℓ.
    pub fn in_spawn_region(&self, x: &[f64; D]) -> bool {
        self.distance(x) <= self.spawn_width
    }

    /// True inside the removal region R_ℓ.
    pub fn in_removal_region(&self, x: &[f64; D]) -> bool {
        self.distance(x) <= self.removal_width
    }

    /// True within `margin` (m) of the removal region: where the level keeps wall dummies.
    pub fn near(&self, x: &[f64; D], margin: f64) -> bool {
        self.distance(x) <= self.removal_width + margin
    }
}

/// The zones of all levels: `zones[ℓ − 1]` is the zone of level ℓ ≥ 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Zones<const D: usize> {
    /// Zones of levels 1, 2, ….
    pub zones: Vec<Zone<D>>,
}

impl<const D: usize> Zones<D> {
    /// Number of levels, the base included.
    pub fn n_levels(&self) -> usize {
        self.zones.len() + 1
    }

    /// True when `x` lies in the zone of `level` (every point is in level 0's).
    pub fn inside(&self, level: usize, x: &[f64; D]) -> bool {
        match level {
            0 => true,
            l if l <= self.zones.len() => self.zones[l - 1].contains(x),
            _ => false,
        }
    }

    /// The finest level whose zone contains `x` (where probes read).
    pub fn finest_at(&self, x: &[f64; D]) -> usize {
        (0..self.n_levels())
            .rev()
            .find(|&l| self.inside(l, x))
            .unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn zones() -> Zones<2> {
        let specs = vec![
            ZoneSpec {
                level: 1,
                min: vec![0.0, 0.0],
                max: vec![1.0, 1.0],
            },
            ZoneSpec {
                level: 2,
                min: vec![0.25, 0.25],
                max: vec![0.5, 0.5],
            },
        ];
        Zones {
            zones: vec![
                Zone::from_specs(&specs, 1, 0.1, 0.1),
                Zone::from_specs(&specs, 2, 0.05, 0.05),
            ],
        }
    }

    #[test]
    fn the_finest_level_at_a_point_is_the_last_zone_holding_it() {
        let z = zones();
        for (x, finest) in [
            ([-0.5, 0.5], 0),
            ([0.1, 0.1], 1),
            ([0.3, 0.3], 2),
            ([0.5, 0.5], 2),
            ([2.0, 2.0], 0),
        ] {
            assert_eq!(z.finest_at(&x), finest, "{x:?}");
            assert!((0..=finest).all(|l| z.inside(l, &x)) && !z.inside(finest + 1, &x));
        }
    }

    #[test]
    fn regions_grow_by_the_documented_widths() {
        let z = zones();
        let l1 = &z.zones[0];
        assert!((l1.spawn_width - 0.2).abs() < 1e-15);
        assert!((l1.removal_width - 0.3).abs() < 1e-15);
        assert!(l1.in_spawn_region(&[1.2, 0.5]));
        assert!(!l1.in_spawn_region(&[1.2001, 0.5]));
        assert!(l1.in_removal_region(&[1.0, 1.2]));
        let corner = 1.0 + 0.3 / 2f64.sqrt();
        assert!(l1.in_removal_region(&[corner - 1e-9, corner - 1e-9]));
        assert!(!l1.in_removal_region(&[corner + 1e-9, corner + 1e-9]));
    }
}
