//! Particle storage as a structure of arrays: fluid and wall (dummy) particles side by side.

/// Fluid and wall particles, one entry per particle in every array (structure of arrays).
///
/// The arrays are kept sorted by neighbour-search cell (see [`Particles::permute`]); `id` is
/// the particle's index in the initial set-up, so outputs can be matched across time.
///
/// The serde form (the application's checkpoints) is the arrays in this order, each one byte
/// string of little-endian values (`super::serde_arrays`; the refinement bookkeeping as four
/// such columns); a change of a field changes the checkpoint format.
#[derive(Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Particles<const D: usize> {
    /// Position (m).
    #[serde(with = "super::serde_arrays::points")]
    pub position: Vec<[f64; D]>,
    /// Velocity (m/s); zero on walls.
    #[serde(with = "super::serde_arrays::points")]
    pub velocity: Vec<[f64; D]>,
    /// Density (kg/m^D); walls: from the inverse equation of state (Adami et al. 2012, Eq. 28).
    #[serde(with = "super::serde_arrays::plain")]
    pub density: Vec<f64>,
    /// Pressure (Pa); walls: extrapolated from the fluid (Adami et al. 2012, Eq. 27).
    #[serde(with = "super::serde_arrays::plain")]
    pub pressure: Vec<f64>,
    /// Mass (kg), constant in time.
    #[serde(with = "super::serde_arrays::plain")]
    pub mass: Vec<f64>,
    /// True for wall (dummy) particles, false for fluid.
    #[serde(with = "super::serde_arrays::flags")]
    pub is_wall: Vec<bool>,
    /// Particle id: the index in the initial set-up; particles created by splitting or
    /// merging take fresh ids above every earlier one (see [`crate::solver::adaptivity`]).
    #[serde(with = "super::serde_arrays::plain")]
    pub id: Vec<u32>,
    /// Kernel support radius h_a (m); walls keep the base value.
    #[serde(with = "super::serde_arrays::plain")]
    pub support_radius: Vec<f64>,
    /// Refinement bookkeeping (level, family, age, calm count).
    #[serde(with = "refinement_columns")]
    pub refinement: Vec<Refinement>,
}

/// `clone_from` reuses the target's arrays (the run keeps a copy of the last good state at
/// every step; a fresh clone would allocate, and page in, every array each time).
impl<const D: usize> Clone for Particles<D> {
    fn clone(&self) -> Self {
        let mut copy = Self::default();
        copy.clone_from(self);
        copy
    }

    fn clone_from(&mut self, other: &Self) {
        // two halves of about the same number of bytes on two threads
        rayon::join(
            || {
                self.position.clone_from(&other.position);
                self.velocity.clone_from(&other.velocity);
            },
            || {
                self.density.clone_from(&other.density);
                self.pressure.clone_from(&other.pressure);
                self.mass.clone_from(&other.mass);
                self.is_wall.clone_from(&other.is_wall);
                self.id.clone_from(&other.id);
                self.support_radius.clone_from(&other.support_radius);
                self.refinement.clone_from(&other.refinement);
            },
        );
    }
}

/// Refinement bookkeeping of one particle (no effect on the physics).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Refinement {
    /// Split generations: 0 at the base resolution, parent + 1 for a daughter.
    pub level: u8,
    /// Id of the particle this one was split from ([`NO_FAMILY`] for none).
    pub family: u32,
    /// Step at which the particle was created by a split or a merge (0 for the set-up).
    pub born: u64,
    /// Consecutive adaptations at which the particle was not marked for refinement.
    pub calm: u32,
}

/// `family` of particles that were not split from another.
pub const NO_FAMILY: u32 = u32::MAX;

impl Default for Refinement {
    fn default() -> Self {
        Self {
            level: 0,
            family: NO_FAMILY,
            born: 0,
            calm: 0,
        }
    }
}

impl<const D: usize> Particles<D> {
    /// Number of particles (fluid and wall).
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Number of fluid particles.
    pub fn n_fluid(&self) -> usize {
        self.is_wall.iter().filter(|w| !**w).count()
    }

    /// Append one particle at rest with support radius `h` (m).
    pub fn push(&mut self, position: [f64; D], density: f64, mass: f64, h: f64, is_wall: bool) {
        self.id.push(self.position.len() as u32);
        self.support_radius.push(h);
        self.refinement.push(Refinement::default());
        self.position.push(position);
        self.velocity.push([0.0; D]);
        self.density.push(density);
        self.pressure.push(0.0);
        self.mass.push(mass);
        self.is_wall.push(is_wall);
    }

    /// Reorder every array so that new entry s is old entry `order[s]`; `scratch` holds the
    /// previous arrays afterwards (its allocations are reused, none is made per step).
    pub fn permute(&mut self, order: &[u32], scratch: &mut Self) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[u32], buf: &mut Vec<T>) {
            buf.clear();
            buf.extend(order.iter().map(|&i| v[i as usize]));
            std::mem::swap(v, buf);
        }
        apply(&mut self.position, order, &mut scratch.position);
        apply(&mut self.velocity, order, &mut scratch.velocity);
        apply(&mut self.density, order, &mut scratch.density);
        apply(&mut self.pressure, order, &mut scratch.pressure);
        apply(&mut self.mass, order, &mut scratch.mass);
        apply(&mut self.is_wall, order, &mut scratch.is_wall);
        apply(&mut self.id, order, &mut scratch.id);
        apply(&mut self.support_radius, order, &mut scratch.support_radius);
        apply(&mut self.refinement, order, &mut scratch.refinement);
    }

    /// Remove the particles whose `keep` entry is false, keeping the order of the others.
    pub fn retain(&mut self, keep: &[bool]) {
        use crate::io::retain_rows;
        retain_rows(&mut self.position, keep);
        retain_rows(&mut self.velocity, keep);
        retain_rows(&mut self.density, keep);
        retain_rows(&mut self.pressure, keep);
        retain_rows(&mut self.mass, keep);
        retain_rows(&mut self.is_wall, keep);
        retain_rows(&mut self.id, keep);
        retain_rows(&mut self.support_radius, keep);
        retain_rows(&mut self.refinement, keep);
    }

    /// Smallest and largest support radius (m) over all particles.
    pub fn support_range(&self) -> (f64, f64) {
        self.support_radius
            .iter()
            .fold((f64::INFINITY, 0.0), |(lo, hi), &h| (lo.min(h), hi.max(h)))
    }

    /// Total fluid linear momentum (kg m/s per m^{3−D}), summed in id order.
    pub fn fluid_momentum(&self) -> [f64; D] {
        let mut by_id: Vec<(u32, usize)> = (0..self.len())
            .filter(|&a| !self.is_wall[a])
            .map(|a| (self.id[a], a))
            .collect();
        by_id.sort_unstable_by_key(|e| e.0);
        let mut p = [0.0; D];
        for (_, a) in by_id {
            for d in 0..D {
                p[d] += self.mass[a] * self.velocity[a][d];
            }
        }
        p
    }

    /// Total fluid mass (kg), summed in id order so the value does not depend on the sorting.
    pub fn fluid_mass(&self) -> f64 {
        let mut by_id: Vec<(u32, f64)> = (0..self.len())
            .filter(|&a| !self.is_wall[a])
            .map(|a| (self.id[a], self.mass[a]))
            .collect();
        by_id.sort_unstable_by_key(|e| e.0);
        by_id.iter().map(|e| e.1).sum()
    }
}

/// The refinement bookkeeping as four columns of little-endian values (level, family, born,
/// calm), each one byte string (`super::serde_arrays`).
mod refinement_columns {
    use super::Refinement;
    use crate::solver::serde_arrays::{Le, LeVec};
    use serde::de::Error as _;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub(super) fn serialize<S: Serializer>(r: &[Refinement], s: S) -> Result<S::Ok, S::Error> {
        let level: Vec<u8> = r.iter().map(|x| x.level).collect();
        let family: Vec<u32> = r.iter().map(|x| x.family).collect();
        let born: Vec<u64> = r.iter().map(|x| x.born).collect();
        let calm: Vec<u32> = r.iter().map(|x| x.calm).collect();
        (Le(&level), Le(&family), Le(&born), Le(&calm)).serialize(s)
    }

    pub(super) fn deserialize<'de, De: Deserializer<'de>>(
        d: De,
    ) -> Result<Vec<Refinement>, De::Error> {
        let (LeVec(level), LeVec(family), LeVec(born), LeVec(calm)) =
            <(LeVec<u8>, LeVec<u32>, LeVec<u64>, LeVec<u32>)>::deserialize(d)?;
        let n = level.len();
        if [family.len(), born.len(), calm.len()] != [n; 3] {
            return Err(De::Error::custom("refinement columns of different lengths"));
        }
        Ok((0..n)
            .map(|a| Refinement {
                level: level[a],
                family: family[a],
                born: born[a],
                calm: calm[a],
            })
            .collect())
    }
}
