//! Shapes a particle set can be cut to, and their signed distance functions.
//!
//! The signed distance φ(x) of a shape is positive inside, zero on the boundary and negative
//! outside (length unit of the positions). A [`Region`] is the intersection of shapes; its
//! distance min_k φ_k(x) is the exact distance to the region's boundary for every point inside
//! it (the nearest boundary point of the closest shape lies in all the others), and a lower bound
//! of the distance outside.

use crate::error::Error;

/// A shape in D dimensions (lengths in the unit of the positions).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape<const D: usize> {
    /// The axis-aligned box lo ≤ x ≤ hi.
    Block {
        /// Lower corner.
        lo: [f64; D],
        /// Upper corner.
        hi: [f64; D],
    },
    /// The disk (2D) or sphere (3D) |x − centre| ≤ radius.
    Ball {
        /// Centre.
        centre: [f64; D],
        /// Radius.
        radius: f64,
    },
    /// A block with a round hole (disk/sphere removed).
    BlockWithHole {
        /// Lower corner.
        lo: [f64; D],
        /// Upper corner.
        hi: [f64; D],
        /// Centre of the hole.
        centre: [f64; D],
        /// Radius of the hole.
        radius: f64,
    },
    /// The half space (x − point)·normal ≤ 0: a cut by a plane whose `normal` points out of the
    /// kept part (need not be unit length).
    HalfSpace {
        /// A point on the plane.
        point: [f64; D],
        /// Outward normal.
        normal: [f64; D],
    },
}

impl<const D: usize> Shape<D> {
    /// A thin film of `layers` particle layers `layer_spacing` apart (length): the block spanning
    /// `lo..hi` on every axis except `axis`, where it is `layers·layer_spacing` thick, placed near
    /// the middle of `lo[axis]..hi[axis]` at a whole number of layer spacings from `lo[axis]`.
    /// Cut from a lattice generated in `lo..hi` whose layers along `axis` are `layer_spacing`
    /// apart (dx for Cartesian, dx·√3/2 for hexagonal rows along y), it keeps exactly `layers`
    /// layers, each half a spacing from the film's faces.
    pub fn film(
        lo: [f64; D],
        hi: [f64; D],
        axis: usize,
        layers: usize,
        layer_spacing: f64,
    ) -> Self {
        let mut lo2 = lo;
        let mut hi2 = hi;
        let thickness = layers as f64 * layer_spacing;
        let free = ((hi[axis] - lo[axis] - thickness) / 2.0 / layer_spacing)
            .floor()
            .max(0.0);
        lo2[axis] = lo[axis] + free * layer_spacing;
        hi2[axis] = lo2[axis] + thickness;
        Shape::Block { lo: lo2, hi: hi2 }
    }

    /// Check the parameters (finite, radius > 0, lo < hi, normal ≠ 0).
    pub fn validate(&self) -> Result<(), Error> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let bad = |m: &str| Err(Error::InvalidInput(m.to_string()));
        match self {
            Shape::Block { lo, hi } => check_block(lo, hi),
            Shape::Ball { centre, radius } => {
                if !(finite(centre) && radius.is_finite() && *radius > 0.0) {
                    return bad("ball needs a finite centre and a positive radius");
                }
                Ok(())
            }
            Shape::BlockWithHole {
                lo,
                hi,
                centre,
                radius,
            } => {
                check_block(lo, hi)?;
                if !(finite(centre) && radius.is_finite() && *radius > 0.0) {
                    return bad("hole needs a finite centre and a positive radius");
                }
                Ok(())
            }
            Shape::HalfSpace { point, normal } => {
                if !finite(point) || !finite(normal) || norm(normal) == 0.0 {
                    return bad("plane needs a finite point and a non-zero normal");
                }
                Ok(())
            }
        }
    }

    /// Signed distance φ(x): positive inside, negative outside (length).
    pub fn signed_distance(&self, x: &[f64; D]) -> f64 {
        match self {
            Shape::Block { lo, hi } => block_distance(lo, hi, x),
            Shape::Ball { centre, radius } => radius - dist(x, centre),
            Shape::BlockWithHole {
                lo,
                hi,
                centre,
                radius,
            } => block_distance(lo, hi, x).min(dist(x, centre) - radius),
            Shape::HalfSpace { point, normal } => {
                let n = norm(normal);
                -(0..D).map(|k| (x[k] - point[k]) * normal[k]).sum::<f64>() / n
            }
        }
    }

    /// True when x is strictly inside (φ > 0).
    pub fn contains(&self, x: &[f64; D]) -> bool {
        self.signed_distance(x) > 0.0
    }
}

fn check_block<const D: usize>(lo: &[f64; D], hi: &[f64; D]) -> Result<(), Error> {
    for k in 0..D {
        if !(lo[k].is_finite() && hi[k].is_finite() && lo[k] < hi[k]) {
            return Err(Error::InvalidInput(format!(
                "block needs lo < hi on every axis, got {} .. {} on axis {k}",
                lo[k], hi[k]
            )));
        }
    }
    Ok(())
}

/// Signed distance to the box lo..hi.
fn block_distance<const D: usize>(lo: &[f64; D], hi: &[f64; D], x: &[f64; D]) -> f64 {
    let mut inside = f64::INFINITY;
    let mut outside2 = 0.0;
    for k in 0..D {
        let d = (x[k] - lo[k]).min(hi[k] - x[k]);
        inside = inside.min(d);
        if d < 0.0 {
            outside2 += d * d;
        }
    }
    if inside >= 0.0 {
        inside
    } else {
        -outside2.sqrt()
    }
}

fn norm<const D: usize>(v: &[f64; D]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn dist<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    (0..D).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

/// The region a particle set fills: the intersection of its shapes (the first is the
/// generation box). Its boundary is the free surface of the set.
#[derive(Clone, Debug, PartialEq)]
pub struct Region<const D: usize> {
    /// Shapes, intersected.
    pub shapes: Vec<Shape<D>>,
}

impl<const D: usize> Region<D> {
    /// The region of one block lo..hi.
    pub fn block(lo: [f64; D], hi: [f64; D]) -> Self {
        Self {
            shapes: vec![Shape::Block { lo, hi }],
        }
    }

    /// Signed distance to the region boundary, min over the shapes (length).
    pub fn signed_distance(&self, x: &[f64; D]) -> f64 {
        self.shapes
            .iter()
            .map(|s| s.signed_distance(x))
            .fold(f64::INFINITY, f64::min)
    }

    /// Bounding box of the first block-like shape (the generation box).
    pub fn bounding_box(&self) -> Option<([f64; D], [f64; D])> {
        self.shapes.iter().find_map(|s| match s {
            Shape::Block { lo, hi } | Shape::BlockWithHole { lo, hi, .. } => Some((*lo, *hi)),
            _ => None,
        })
    }
}
