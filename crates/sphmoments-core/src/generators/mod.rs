//! Particle arrangements for the paper's analysis (Sec. II-B): lattices, random sets with a
//! minimum distance, and the modifications the paper applies to them (particles removed, added,
//! rearranged; the set cut to a shape so kernels are truncated; a coarser half).
//!
//! Every generator returns a [`ParticleSet`]: positions, volumes V = m/ρ, the nominal spacing of
//! each particle, and the signed distance of each particle to the free boundary of the region the
//! set fills (ground truth for free-surface detection). Everything is deterministic: the same
//! parameters and seed give the same set, bit for bit (PCG-64 seeded with `seed_from_u64`,
//! single-threaded draws in a fixed order).
//!
//! # Example
//! ```
//! use sphmoments_core::generators::{lattice, LatticeKind, Shape};
//! // a 1 × 1 square lattice of spacing 0.05 with a round hole of radius 0.2 in its centre
//! let mut set = lattice::<2>(LatticeKind::Cartesian, 0.05, [0.0; 2], [1.0; 2]).unwrap();
//! set.keep(Shape::BlockWithHole { lo: [0.0; 2], hi: [1.0; 2], centre: [0.5; 2], radius: 0.2 })
//!     .unwrap();
//! let d = set.boundary_distance.as_ref().unwrap();
//! assert!(d.iter().all(|&d| d > 0.0)); // every kept particle lies inside the shape
//! assert!(set.len() < 400);
//! ```

mod lattice;
mod modify;
pub mod options;
mod poisson;
mod shape;
mod spec;

pub use lattice::{LatticeKind, cartesian, jitter, jittered, lattice, two_resolution};
pub use options::{ArrangementName, Options};
pub use poisson::poisson_disk;
pub use shape::{Region, Shape};
pub use spec::{Arrangement, FreeSurface, Spec};

use crate::error::Error;
use crate::io::{Column, Table};

/// A generated particle set (structure of arrays, one entry per particle).
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleSet<const D: usize> {
    /// Positions (length).
    pub positions: Vec<[f64; D]>,
    /// Volumes V = m/ρ (length^D): dx^D on a Cartesian lattice, the Voronoi cell of the lattice
    /// otherwise, box volume / N for Poisson-disk sets. Modifiers keep the volumes of existing
    /// particles unchanged (the paper keeps m and ρ constant, Sec. II-F).
    pub volumes: Vec<f64>,
    /// Nominal particle spacing dx of each particle (length): the lattice spacing (nearest
    /// neighbour distance), or (box volume / N)^(1/D) for Poisson-disk sets.
    pub spacing: Vec<f64>,
    /// Signed distance of each particle to the boundary of [`ParticleSet::region`] (length):
    /// positive inside; a perturbation can move a particle outside (negative). `None` for sets
    /// that have no known region. A particle with distance < its spacing lies at the free
    /// surface; with distance > h its kernel support is complete.
    pub boundary_distance: Option<Vec<f64>>,
    /// The region the set fills (the generation box intersected with every kept shape).
    pub region: Option<Region<D>>,
}

impl<const D: usize> ParticleSet<D> {
    /// A set of given positions with uniform volume and spacing and no known region.
    pub fn from_positions(positions: Vec<[f64; D]>, volume: f64, spacing: f64) -> Self {
        let n = positions.len();
        Self {
            positions,
            volumes: vec![volume; n],
            spacing: vec![spacing; n],
            boundary_distance: None,
            region: None,
        }
    }

    /// A set filling `region`, with boundary distances computed from it.
    pub(crate) fn in_region(
        positions: Vec<[f64; D]>,
        volumes: Vec<f64>,
        spacing: Vec<f64>,
        region: Region<D>,
    ) -> Self {
        let mut set = Self {
            positions,
            volumes,
            spacing,
            boundary_distance: None,
            region: Some(region),
        };
        set.refresh_boundary_distance();
        set
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Recompute `boundary_distance` from `region` (after positions changed).
    pub fn refresh_boundary_distance(&mut self) {
        self.boundary_distance = self.region.as_ref().map(|r| {
            self.positions
                .iter()
                .map(|x| r.signed_distance(x))
                .collect()
        });
    }

    /// Keep only the particles for which `keep(index)` is true, in order.
    pub(crate) fn retain_indices(&mut self, keep: impl Fn(usize) -> bool) {
        let idx: Vec<usize> = (0..self.len()).filter(|&i| keep(i)).collect();
        self.positions = idx.iter().map(|&i| self.positions[i]).collect();
        self.volumes = idx.iter().map(|&i| self.volumes[i]).collect();
        self.spacing = idx.iter().map(|&i| self.spacing[i]).collect();
        if let Some(d) = &self.boundary_distance {
            self.boundary_distance = Some(idx.iter().map(|&i| d[i]).collect());
        }
    }

    /// The set as a table: `x,y[,z],volume,spacing[,boundary_distance]` (docs/conventions.md § 6).
    pub fn to_table(&self) -> Table {
        let mut t = Table::default();
        for (k, name) in ["x", "y", "z"].iter().enumerate().take(D) {
            t.push(
                *name,
                Column::F64(self.positions.iter().map(|p| p[k]).collect()),
            );
        }
        t.push("volume", Column::F64(self.volumes.clone()));
        t.push("spacing", Column::F64(self.spacing.clone()));
        if let Some(d) = &self.boundary_distance {
            t.push("boundary_distance", Column::F64(d.clone()));
        }
        t
    }
}

/// Check that `v` is a positive finite length.
pub(crate) fn positive(name: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidInput(format!(
            "{name} must be a positive length, got {v}"
        )))
    }
}

/// Check that `f` is a fraction in [0, 1).
pub(crate) fn fraction(name: &str, f: f64) -> Result<(), Error> {
    if f.is_finite() && (0.0..1.0).contains(&f) {
        Ok(())
    } else {
        Err(Error::InvalidInput(format!(
            "{name} must be a fraction in [0, 1), got {f}"
        )))
    }
}
