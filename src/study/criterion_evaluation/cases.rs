//! Particle sets with known geometry for the criterion's evaluation: arrangement × shape, with
//! the exact distance of every particle to the free boundary (the ground truth).
//!
//! All lengths are in units of the nominal spacing dx = 1. Every arrangement has one particle
//! per volume dx^d (hexagonal: nearest-neighbour distance (2/√3)^{1/2}; fcc: cube edge 4^{1/3}),
//! so h/dx means the same number of neighbours for all of them; the Poisson-disk set's spacing is
//! its measured one, (box volume / count)^{1/d}. The hexagonal and fcc fills are here; the
//! Cartesian lattice, the jitter and the Poisson-disk sampler come from [`crate::generators`].

use crate::error::Error;
use crate::generators;

/// How particles are placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arrangement {
    /// Cartesian lattice, cell centres.
    Cartesian,
    /// Hexagonal lattice in 2D, face-centred cubic in 3D.
    Hexagonal,
    /// Cartesian, each coordinate displaced uniformly in [−0.1, 0.1] dx.
    Jitter10,
    /// Cartesian, each coordinate displaced uniformly in [−0.25, 0.25] dx.
    Jitter25,
    /// Maximal Poisson-disk sample (Bridson 2007), minimum distance 0.85 dx (2D) / 0.8 dx (3D).
    PoissonDisk,
}

impl Arrangement {
    /// All arrangements.
    pub const ALL: [Arrangement; 5] = [
        Arrangement::Cartesian,
        Arrangement::Hexagonal,
        Arrangement::Jitter10,
        Arrangement::Jitter25,
        Arrangement::PoissonDisk,
    ];

    /// Short name (`hexagonal` reads `fcc` in 3D).
    pub fn name(self, dim: usize) -> &'static str {
        match self {
            Arrangement::Cartesian => "cartesian",
            Arrangement::Hexagonal if dim == 3 => "fcc",
            Arrangement::Hexagonal => "hexagonal",
            Arrangement::Jitter10 => "jitter-0.10",
            Arrangement::Jitter25 => "jitter-0.25",
            Arrangement::PoissonDisk => "poisson-disk",
        }
    }

    /// Spacing between lattice layers normal to an axis (dx units).
    fn layer_spacing(self, dim: usize) -> f64 {
        match (self, dim) {
            (Arrangement::Hexagonal, 2) => hex_distance() * 3f64.sqrt() / 2.0,
            (Arrangement::Hexagonal, _) => fcc_edge() / 2.0,
            _ => 1.0,
        }
    }
}

/// The region the particles fill.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A square / cube of side L.
    Block,
    /// A disk / sphere of diameter L.
    Ball,
    /// A block of side L with a centred hole of radius L/5.
    BlockWithHole,
    /// A film two lattice layers thick, L wide.
    ThinFilm,
}

impl Shape {
    /// All shapes.
    pub const ALL: [Shape; 4] = [
        Shape::Block,
        Shape::Ball,
        Shape::BlockWithHole,
        Shape::ThinFilm,
    ];

    /// Short name.
    pub fn name(self, dim: usize) -> &'static str {
        match (self, dim) {
            (Shape::Block, _) => "block",
            (Shape::Ball, 2) => "disk",
            (Shape::Ball, _) => "sphere",
            (Shape::BlockWithHole, _) => "block-with-hole",
            (Shape::ThinFilm, _) => "thin-film",
        }
    }
}

/// A generated set and its ground truth.
#[derive(Clone, Debug)]
pub struct Case<const D: usize> {
    /// Positions (dx units).
    pub positions: Vec<[f64; D]>,
    /// Volumes V = dx_eff^d.
    pub volumes: Vec<f64>,
    /// Spacing of the set, (volume per particle)^{1/d} (1 except for Poisson-disk sets).
    pub dx: f64,
    /// Distance to the free boundary, positive inside, negative outside (dx units).
    pub depth: Vec<f64>,
    /// Outward unit normal of the nearest boundary (−∇depth).
    pub outward: Vec<[f64; D]>,
}

/// Generate `arrangement` filling `shape` of size `size` (dx units), with `seed` for the random
/// arrangements. Errors when the shape holds no particle.
pub fn generate<const D: usize>(
    arrangement: Arrangement,
    shape: Shape,
    size: f64,
    seed: u64,
) -> Result<Case<D>, Error> {
    let geometry = Geometry::<D>::new(shape, size, arrangement.layer_spacing(D));
    let (mut positions, dx) = fill::<D>(arrangement, geometry.extent, seed)?;
    positions.retain(|p| geometry.depth(p) > 0.0);
    match arrangement {
        Arrangement::Jitter10 => generators::jitter(&mut positions, 0.1, seed),
        Arrangement::Jitter25 => generators::jitter(&mut positions, 0.25, seed),
        _ => {}
    }
    if positions.is_empty() {
        return Err(Error::InvalidInput(format!(
            "shape of size {size} holds no particle"
        )));
    }
    let depth = positions.iter().map(|p| geometry.depth(p)).collect();
    let outward = positions.iter().map(|p| geometry.outward(p)).collect();
    let volumes = vec![dx.powi(D as i32); positions.len()];
    Ok(Case {
        positions,
        volumes,
        dx,
        depth,
        outward,
    })
}

/// Shapes as exact distance functions.
#[derive(Clone, Copy, Debug)]
pub struct Geometry<const D: usize> {
    shape: Shape,
    /// Bounding box [0, extent] (dx units).
    pub extent: [f64; D],
    size: f64,
}

impl<const D: usize> Geometry<D> {
    /// The shape of side/diameter `size`; a thin film is 2 `layer` thick along the last axis.
    pub fn new(shape: Shape, size: f64, layer: f64) -> Self {
        let mut extent = [size; D];
        if shape == Shape::ThinFilm {
            extent[D - 1] = 2.0 * layer;
        }
        Self {
            shape,
            extent,
            size,
        }
    }

    /// Signed distance to the boundary, positive inside.
    pub fn depth(&self, p: &[f64; D]) -> f64 {
        let box_depth = (0..D)
            .map(|k| p[k].min(self.extent[k] - p[k]))
            .fold(f64::INFINITY, f64::min);
        let centre_dist = (0..D)
            .map(|k| (p[k] - 0.5 * self.size).powi(2))
            .sum::<f64>()
            .sqrt();
        match self.shape {
            Shape::Block | Shape::ThinFilm => box_depth,
            Shape::Ball => 0.5 * self.size - centre_dist,
            Shape::BlockWithHole => box_depth.min(centre_dist - 0.2 * self.size),
        }
    }
}

impl<const D: usize> Geometry<D> {
    /// Outward unit normal −∇depth by central differences (step 1e-6 dx).
    pub fn outward(&self, p: &[f64; D]) -> [f64; D] {
        let eps = 1e-6;
        let mut g = [0.0; D];
        for k in 0..D {
            let (mut a, mut b) = (*p, *p);
            a[k] += eps;
            b[k] -= eps;
            g[k] = -(self.depth(&a) - self.depth(&b)) / (2.0 * eps);
        }
        let len = g.iter().map(|x| x * x).sum::<f64>().sqrt();
        if len > 0.0 { g.map(|x| x / len) } else { g }
    }
}

fn hex_distance() -> f64 {
    (2.0 / 3f64.sqrt()).sqrt()
}

fn fcc_edge() -> f64 {
    4f64.cbrt()
}

/// Fill the box [0, extent] with the arrangement (before jitter); returns the positions and
/// the spacing dx_eff.
fn fill<const D: usize>(
    arrangement: Arrangement,
    extent: [f64; D],
    seed: u64,
) -> Result<(Vec<[f64; D]>, f64), Error> {
    match arrangement {
        Arrangement::Hexagonal if D == 2 => Ok((hexagonal(extent), 1.0)),
        Arrangement::Hexagonal => Ok((fcc(extent), 1.0)),
        Arrangement::PoissonDisk => {
            let r = if D == 2 { 0.85 } else { 0.8 };
            let pos = generators::poisson_disk([0.0; D], extent, r, seed)?.positions;
            let volume: f64 = extent.iter().product();
            let dx = (volume / pos.len().max(1) as f64).powf(1.0 / D as f64);
            Ok((pos, dx))
        }
        _ => Ok((generators::cartesian(1.0, extent)?, 1.0)),
    }
}

/// Hexagonal lattice (rows along x, row spacing a√3/2, odd rows shifted by a/2).
fn hexagonal<const D: usize>(extent: [f64; D]) -> Vec<[f64; D]> {
    let a = hex_distance();
    let dy = a * 3f64.sqrt() / 2.0;
    let mut out = Vec::new();
    let mut j = 0;
    while (j as f64 + 0.5) * dy < extent[1] {
        let shift = if j % 2 == 1 { 0.5 } else { 0.0 };
        let mut i = 0;
        while (i as f64 + 0.25 + shift) * a < extent[0] {
            let mut p = [0.0; D];
            p[0] = (i as f64 + 0.25 + shift) * a;
            p[1] = (j as f64 + 0.5) * dy;
            out.push(p);
            i += 1;
        }
        j += 1;
    }
    out
}

/// Face-centred cubic lattice of cube edge 4^{1/3}, offset by a quarter edge.
fn fcc<const D: usize>(extent: [f64; D]) -> Vec<[f64; D]> {
    let c = fcc_edge();
    let basis = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 0.0, 0.5],
        [0.0, 0.5, 0.5],
    ];
    let n: Vec<usize> = (0..D)
        .map(|k| (extent[k] / c).ceil() as usize + 1)
        .collect();
    let mut out = Vec::new();
    for iz in 0..n[D - 1] {
        for iy in 0..n[1] {
            for ix in 0..n[0] {
                for b in &basis {
                    let idx = [ix, iy, iz];
                    let mut p = [0.0; D];
                    for k in 0..D {
                        p[k] = (idx[k] as f64 + b[k] + 0.25) * c;
                    }
                    if (0..D).all(|k| p[k] < extent[k]) {
                        out.push(p);
                    }
                }
            }
        }
    }
    out
}

/// A block whose left half (x < L/2) has spacing 1 and right half spacing 2, with consistent
/// volumes (1 and 2^d), for the `low_resolution` evaluation.
#[derive(Clone, Debug)]
pub struct TwoResolution<const D: usize> {
    /// The particles; `depth` is the distance to the block's boundary.
    pub case: Case<D>,
    /// True in the coarse half.
    pub coarse: Vec<bool>,
    /// Distance to the plane x = L/2 between the halves (dx units).
    pub interface_distance: Vec<f64>,
}

/// Two-resolution block of side `size`; `jitter` displaces by that fraction of the local
/// spacing (0 for lattices).
pub fn two_resolution<const D: usize>(
    size: f64,
    jitter: f64,
    seed: u64,
) -> Result<TwoResolution<D>, Error> {
    let mut half = [size; D];
    half[0] = 0.5 * size;
    let geometry = Geometry::<D>::new(Shape::Block, size, 1.0);
    let mut positions = generators::cartesian(1.0, half)?;
    let n_fine = positions.len();
    let mut coarse_part = generators::cartesian(2.0, half)?;
    if jitter > 0.0 {
        generators::jitter(&mut positions, jitter, seed);
        generators::jitter(&mut coarse_part, 2.0 * jitter, seed + 1);
    }
    for p in coarse_part.iter_mut() {
        p[0] += 0.5 * size;
    }
    positions.extend(coarse_part);
    let coarse: Vec<bool> = (0..positions.len()).map(|a| a >= n_fine).collect();
    let volumes = coarse
        .iter()
        .map(|&c| if c { 2f64.powi(D as i32) } else { 1.0 })
        .collect();
    let depth = positions.iter().map(|p| geometry.depth(p)).collect();
    let outward = positions.iter().map(|p| geometry.outward(p)).collect();
    let interface_distance = positions
        .iter()
        .map(|p| (p[0] - 0.5 * size).abs())
        .collect();
    Ok(TwoResolution {
        case: Case {
            positions,
            volumes,
            dx: 1.0,
            depth,
            outward,
        },
        coarse,
        interface_distance,
    })
}
