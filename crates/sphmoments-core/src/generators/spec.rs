//! A particle set described by plain data (arrangement, spacing, box, modifiers), built in one
//! call: what `sphmoments generate` and the study's built-in cases use.
//!
//! Order of application: the arrangement (with the optional coarse right half), then every
//! free-surface shape, then the rearranged sub-box, then removal, then addition. Each random step
//! draws from its own seed derived from [`Spec::seed`], so adding one modifier does not change
//! what another draws.

use super::{LatticeKind, ParticleSet, Shape, jittered, lattice, poisson_disk, two_resolution};
use crate::error::Error;

/// How the particles are placed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Arrangement {
    /// A regular lattice.
    Lattice(LatticeKind),
    /// A Cartesian lattice, each coordinate displaced uniformly by up to `fraction`·dx.
    Jittered {
        /// Amplitude as a fraction of dx (0 ≤ fraction < 1).
        fraction: f64,
    },
    /// Poisson-disk sampling with this minimum distance (length).
    Poisson {
        /// Minimum distance between particles (length).
        min_dist: f64,
    },
}

/// A free-surface cut, in coordinates given as plain vectors of length D.
#[derive(Clone, Debug, PartialEq)]
pub enum FreeSurface {
    /// Keep (x − point)·normal ≤ 0.
    Plane {
        /// A point on the plane.
        point: Vec<f64>,
        /// Normal pointing out of the kept part.
        normal: Vec<f64>,
    },
    /// Keep the disk/sphere.
    Ball {
        /// Centre.
        centre: Vec<f64>,
        /// Radius (length).
        radius: f64,
    },
    /// Keep the box minus a disk/sphere (a hole).
    Hole {
        /// Centre of the hole.
        centre: Vec<f64>,
        /// Radius of the hole (length).
        radius: f64,
    },
    /// Keep a sub-block.
    Block {
        /// Lower corner.
        lo: Vec<f64>,
        /// Upper corner.
        hi: Vec<f64>,
    },
    /// Keep a film of this many layers, normal to axis `axis` (0 = x, 1 = y, 2 = z).
    Film {
        /// Axis normal to the film.
        axis: usize,
        /// Number of particle layers.
        layers: usize,
    },
}

/// Everything that defines a generated set.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// Arrangement.
    pub arrangement: Arrangement,
    /// Spacing dx (length): lattice nearest-neighbour distance.
    pub dx: f64,
    /// Box extent L_k (length): the set fills [0, L_k) on each axis; length D.
    pub extent: Vec<f64>,
    /// Seed of every random step.
    pub seed: u64,
    /// Spacing of the right half (length), same h: the paper's low resolution.
    pub two_resolution: Option<f64>,
    /// Free-surface cuts, applied in order.
    pub free_surface: Vec<FreeSurface>,
    /// Sub-box (lo, hi) whose particles are rearranged randomly, and their minimum distance.
    pub perturb_region: Option<(Vec<f64>, Vec<f64>, f64)>,
    /// Fraction of particles removed at random.
    pub remove_fraction: f64,
    /// Fraction of particles added at random, and their minimum distance (length).
    pub add_fraction: Option<(f64, f64)>,
}

impl Spec {
    /// A plain arrangement without modifiers.
    pub fn new(arrangement: Arrangement, dx: f64, extent: Vec<f64>, seed: u64) -> Self {
        Self {
            arrangement,
            dx,
            extent,
            seed,
            two_resolution: None,
            free_surface: Vec::new(),
            perturb_region: None,
            remove_fraction: 0.0,
            add_fraction: None,
        }
    }

    /// Build the set in D dimensions.
    pub fn build<const D: usize>(&self) -> Result<ParticleSet<D>, Error> {
        let hi: [f64; D] = to_array(&self.extent, "extent")?;
        let lo = [0.0; D];
        let mut set = self.base(lo, hi)?;
        for cut in &self.free_surface {
            set.keep(self.shape(cut, lo, hi)?)?;
        }
        if let Some((a, b, m)) = &self.perturb_region {
            set.perturb_region(
                to_array(a, "region")?,
                to_array(b, "region")?,
                *m,
                self.seed ^ 1,
            )?;
        }
        if self.remove_fraction > 0.0 {
            set.remove_fraction(self.remove_fraction, self.seed ^ 2)?;
        }
        if let Some((f, m)) = self.add_fraction {
            set.add_fraction(f, m, self.seed ^ 3)?;
        }
        Ok(set)
    }

    fn base<const D: usize>(&self, lo: [f64; D], hi: [f64; D]) -> Result<ParticleSet<D>, Error> {
        match (self.arrangement, self.two_resolution) {
            (Arrangement::Lattice(k), None) => lattice(k, self.dx, lo, hi),
            (Arrangement::Lattice(k), Some(dx2)) => two_resolution(k, self.dx, dx2, lo, hi),
            (Arrangement::Jittered { fraction }, None) => {
                jittered(LatticeKind::Cartesian, self.dx, lo, hi, fraction, self.seed)
            }
            (Arrangement::Jittered { fraction }, Some(dx2)) => {
                let mut set = two_resolution(LatticeKind::Cartesian, self.dx, dx2, lo, hi)?;
                set.jitter_relative(fraction, self.seed)?;
                Ok(set)
            }
            (Arrangement::Poisson { .. }, Some(_)) => Err(Error::InvalidInput(
                "two resolutions need a lattice arrangement, not poisson".to_string(),
            )),
            (Arrangement::Poisson { min_dist }, None) => poisson_disk(lo, hi, min_dist, self.seed),
        }
    }

    /// The shape of a cut in the box lo..hi.
    fn shape<const D: usize>(
        &self,
        cut: &FreeSurface,
        lo: [f64; D],
        hi: [f64; D],
    ) -> Result<Shape<D>, Error> {
        Ok(match cut {
            FreeSurface::Plane { point, normal } => Shape::HalfSpace {
                point: to_array(point, "plane point")?,
                normal: to_array(normal, "plane normal")?,
            },
            FreeSurface::Ball { centre, radius } => Shape::Ball {
                centre: to_array(centre, "ball centre")?,
                radius: *radius,
            },
            FreeSurface::Hole { centre, radius } => Shape::BlockWithHole {
                lo,
                hi,
                centre: to_array(centre, "hole centre")?,
                radius: *radius,
            },
            FreeSurface::Block { lo, hi } => Shape::Block {
                lo: to_array(lo, "block corner")?,
                hi: to_array(hi, "block corner")?,
            },
            FreeSurface::Film { axis, layers } => {
                if *axis >= D || *layers == 0 {
                    return Err(Error::InvalidInput(format!(
                        "film needs an axis below {D} and at least one layer"
                    )));
                }
                let hex_rows =
                    self.arrangement == Arrangement::Lattice(LatticeKind::Hexagonal) && *axis == 1;
                let layer = match self.arrangement {
                    Arrangement::Lattice(LatticeKind::Fcc) => self.dx / 2f64.sqrt(),
                    _ if hex_rows => self.dx * 3f64.sqrt() / 2.0,
                    _ => self.dx,
                };
                Shape::film(lo, hi, *axis, *layers, layer)
            }
        })
    }
}

/// A slice of length D as an array, or an error naming `what`.
fn to_array<const D: usize>(v: &[f64], what: &str) -> Result<[f64; D], Error> {
    v.try_into().map_err(|_| {
        Error::InvalidInput(format!(
            "{what} needs {D} coordinates (the dimension), got {}",
            v.len()
        ))
    })
}
