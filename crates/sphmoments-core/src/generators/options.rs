//! The arrangements and modifiers of `sphmoments generate` as plain values (names and
//! numbers), turned into a [`Spec`] with the command's defaults. The command line and the
//! Python package both build their sets here.

use super::{Arrangement, FreeSurface, LatticeKind, Spec};
use crate::error::Error;

/// Arrangement names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArrangementName {
    /// Square (2D) / cubic (3D) lattice, particles at cell centres.
    Cartesian,
    /// Hexagonal lattice (2D only), nearest-neighbour distance dx.
    Hexagonal,
    /// Face-centred cubic lattice (3D only), nearest-neighbour distance dx.
    Fcc,
    /// Cartesian lattice, each coordinate displaced uniformly by up to `jitter`·dx.
    Jittered,
    /// Random positions at least `min_dist` apart (Bridson's Poisson-disk sampling).
    Poisson,
}

impl ArrangementName {
    /// Every arrangement.
    pub const ALL: [ArrangementName; 5] = [
        ArrangementName::Cartesian,
        ArrangementName::Hexagonal,
        ArrangementName::Fcc,
        ArrangementName::Jittered,
        ArrangementName::Poisson,
    ];

    /// The name: cartesian, hexagonal, fcc, jittered, poisson.
    pub fn name(self) -> &'static str {
        match self {
            ArrangementName::Cartesian => "cartesian",
            ArrangementName::Hexagonal => "hexagonal",
            ArrangementName::Fcc => "fcc",
            ArrangementName::Jittered => "jittered",
            ArrangementName::Poisson => "poisson",
        }
    }

    /// Parse a name.
    pub fn from_name(s: &str) -> Result<Self, Error> {
        Self::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| {
                Error::InvalidInput(format!(
                    "unknown arrangement `{s}` (cartesian, hexagonal, fcc, jittered, poisson)"
                ))
            })
    }
}

/// A generated set as `sphmoments generate` describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Arrangement.
    pub arrangement: ArrangementName,
    /// Spatial dimension, 2 or 3.
    pub dim: usize,
    /// Particle spacing dx (length).
    pub dx: f64,
    /// Box extent L_k (length), `dim` values: particles fill [0, L_k).
    pub extent: Vec<f64>,
    /// Seed of every random step.
    pub seed: u64,
    /// Jitter amplitude as a fraction of dx, for `jittered` (default 0.25).
    pub jitter: f64,
    /// Minimum distance for `poisson` (length; default 0.8·dx).
    pub min_dist: Option<f64>,
    /// Spacing of the right half (length), same h.
    pub two_resolution: Option<f64>,
    /// Free-surface cuts, applied in order.
    pub free_surface: Vec<FreeSurface>,
    /// Sub-box `X0,Y0[,Z0],X1,Y1[,Z1]` (length) whose particles are rearranged at random.
    pub perturb_region: Option<Vec<f64>>,
    /// Fraction of particles deleted at random (0 ≤ F < 1).
    pub remove_fraction: f64,
    /// Fraction of particles inserted at random (0 ≤ F < 1).
    pub add_fraction: Option<f64>,
    /// Minimum distance of inserted and rearranged particles (length; default 0.5·dx).
    pub add_min_dist: Option<f64>,
}

impl Options {
    /// An arrangement without modifiers, with the command's defaults (seed 1, jitter 0.25).
    pub fn new(arrangement: ArrangementName, dim: usize, dx: f64, extent: Vec<f64>) -> Self {
        Self {
            arrangement,
            dim,
            dx,
            extent,
            seed: 1,
            jitter: 0.25,
            min_dist: None,
            two_resolution: None,
            free_surface: Vec::new(),
            perturb_region: None,
            remove_fraction: 0.0,
            add_fraction: None,
            add_min_dist: None,
        }
    }

    /// The [`Spec`]; errors when `extent` or `perturb_region` have the wrong number of values.
    pub fn spec(&self) -> Result<Spec, Error> {
        if !(self.dim == 2 || self.dim == 3) {
            return Err(Error::InvalidInput(format!(
                "dimension must be 2 or 3, got {}",
                self.dim
            )));
        }
        if self.extent.len() != self.dim {
            return Err(Error::InvalidInput(format!(
                "extent needs {} values in {}D, got {}",
                self.dim,
                self.dim,
                self.extent.len()
            )));
        }
        let arrangement = match self.arrangement {
            ArrangementName::Cartesian => Arrangement::Lattice(LatticeKind::Cartesian),
            ArrangementName::Hexagonal => Arrangement::Lattice(LatticeKind::Hexagonal),
            ArrangementName::Fcc => Arrangement::Lattice(LatticeKind::Fcc),
            ArrangementName::Jittered => Arrangement::Jittered {
                fraction: self.jitter,
            },
            ArrangementName::Poisson => Arrangement::Poisson {
                min_dist: self.min_dist.unwrap_or(0.8 * self.dx),
            },
        };
        let mut spec = Spec::new(arrangement, self.dx, self.extent.clone(), self.seed);
        let min_dist = self.add_min_dist.unwrap_or(0.5 * self.dx);
        spec.two_resolution = self.two_resolution;
        spec.remove_fraction = self.remove_fraction;
        spec.add_fraction = self.add_fraction.map(|f| (f, min_dist));
        if let Some(b) = &self.perturb_region {
            let d = self.dim;
            if b.len() != 2 * d {
                return Err(Error::InvalidInput(format!(
                    "perturb region needs {} values (two corners), got {}",
                    2 * d,
                    b.len()
                )));
            }
            spec.perturb_region = Some((b[..d].to_vec(), b[d..].to_vec(), min_dist));
        }
        spec.free_surface = self.free_surface.clone();
        Ok(spec)
    }
}

impl FreeSurface {
    /// Parse `plane:PX,PY[,PZ]:NX,NY[,NZ]`, `ball:CX,CY[,CZ]:R`, `hole:CX,CY[,CZ]:R`,
    /// `block:X0,Y0[,Z0]:X1,Y1[,Z1]` or `film:AXIS:LAYERS` (lengths in the unit of dx).
    pub fn parse(s: &str) -> Result<Self, Error> {
        let parts: Vec<&str> = s.split(':').collect();
        let bad = || {
            Error::InvalidInput(format!(
                "`{s}`: expected plane:P:N, ball:C:R, hole:C:R, block:LO:HI or film:AXIS:LAYERS"
            ))
        };
        if parts.len() != 3 {
            return Err(bad());
        }
        let list = |t: &str| -> Result<Vec<f64>, Error> {
            t.split(',')
                .map(|v| v.trim().parse::<f64>().map_err(|_| bad()))
                .collect()
        };
        let number = |t: &str| t.trim().parse::<f64>().map_err(|_| bad());
        Ok(match parts[0] {
            "plane" => FreeSurface::Plane {
                point: list(parts[1])?,
                normal: list(parts[2])?,
            },
            "ball" => FreeSurface::Ball {
                centre: list(parts[1])?,
                radius: number(parts[2])?,
            },
            "hole" => FreeSurface::Hole {
                centre: list(parts[1])?,
                radius: number(parts[2])?,
            },
            "block" => FreeSurface::Block {
                lo: list(parts[1])?,
                hi: list(parts[2])?,
            },
            "film" => FreeSurface::Film {
                axis: match parts[1] {
                    "x" => 0,
                    "y" => 1,
                    "z" => 2,
                    _ => return Err(bad()),
                },
                layers: parts[2].trim().parse().map_err(|_| bad())?,
            },
            _ => return Err(bad()),
        })
    }
}
