//! Regular lattices filling a box, seeded perturbations of them, and a two-resolution lattice.

use super::{ParticleSet, Region, fraction, positive};
use crate::error::Error;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// The largest set a generator builds (guards against a typo in dx exhausting memory).
pub const MAX_PARTICLES: usize = 50_000_000;

/// Lattice type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LatticeKind {
    /// Square (2D) / simple cubic (3D) lattice, spacing dx, volume dx^D.
    Cartesian,
    /// Hexagonal (triangular) lattice in 2D: rows dx·√3/2 apart, alternate rows shifted by dx/2;
    /// nearest-neighbour distance dx, volume dx²·√3/2.
    Hexagonal,
    /// Face-centred cubic lattice in 3D with nearest-neighbour distance dx (cube side
    /// a = √2·dx, 4 particles per cube), volume a³/4 = dx³/√2.
    Fcc,
}

impl LatticeKind {
    /// Volume per particle (length^D) of the lattice with nearest-neighbour distance dx.
    pub fn volume(self, dx: f64, dim: usize) -> f64 {
        match self {
            LatticeKind::Cartesian => dx.powi(dim as i32),
            LatticeKind::Hexagonal => dx * dx * 3f64.sqrt() / 2.0,
            LatticeKind::Fcc => dx.powi(3) / 2f64.sqrt(),
        }
    }
}

/// Cartesian lattice of spacing `dx` (length) filling the box [0, extent_k) on each axis, with
/// particles at cell centres (dx/2, 3dx/2, …). Rows are ordered x fastest.
pub fn cartesian<const D: usize>(dx: f64, extent: [f64; D]) -> Result<Vec<[f64; D]>, Error> {
    Ok(lattice::<D>(LatticeKind::Cartesian, dx, [0.0; D], extent)?.positions)
}

/// Displace every particle uniformly in the cube [−amplitude, amplitude]^D (length), seeded
/// with a PCG-64 generator (`seed_from_u64`), independently of thread count.
pub fn jitter<const D: usize>(positions: &mut [[f64; D]], amplitude: f64, seed: u64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    for p in positions.iter_mut() {
        for x in p.iter_mut() {
            *x += amplitude * (2.0 * rng.random::<f64>() - 1.0);
        }
    }
}

/// A lattice of `kind` with nearest-neighbour distance `dx` (length) filling the box lo..hi,
/// particles at cell centres (x fastest). The region is the box, so every particle's boundary
/// distance is its distance to the nearest box face (dx/2 for the outer Cartesian layer).
pub fn lattice<const D: usize>(
    kind: LatticeKind,
    dx: f64,
    lo: [f64; D],
    hi: [f64; D],
) -> Result<ParticleSet<D>, Error> {
    positive("spacing dx", dx)?;
    super::Shape::Block { lo, hi }.validate()?;
    let positions = match (kind, D) {
        (LatticeKind::Cartesian, _) => grid_points(dx, lo, hi, |_| true)?,
        (LatticeKind::Hexagonal, 2) => hexagonal(dx, lo, hi)?,
        (LatticeKind::Fcc, 3) => {
            // FCC = the points of a cubic grid of spacing a/2 = dx/√2 whose index sum is even.
            grid_points(dx / 2f64.sqrt(), lo, hi, |m| {
                m.iter().sum::<usize>() % 2 == 0
            })?
        }
        (LatticeKind::Hexagonal, _) => return Err(bad_dim("hexagonal", 2)),
        (LatticeKind::Fcc, _) => return Err(bad_dim("fcc", 3)),
    };
    if positions.is_empty() {
        return Err(Error::InvalidInput(format!(
            "the box is smaller than the spacing dx = {dx}: no particle fits"
        )));
    }
    let n = positions.len();
    let v = kind.volume(dx, D);
    Ok(ParticleSet::in_region(
        positions,
        vec![v; n],
        vec![dx; n],
        Region::block(lo, hi),
    ))
}

/// A lattice ([`lattice`]) with every coordinate displaced uniformly by up to
/// `amplitude_fraction`·dx (0 ≤ fraction < 1), seeded ([`jitter`]). Volumes stay those of the
/// lattice; boundary distances are those of the displaced positions.
pub fn jittered<const D: usize>(
    kind: LatticeKind,
    dx: f64,
    lo: [f64; D],
    hi: [f64; D],
    amplitude_fraction: f64,
    seed: u64,
) -> Result<ParticleSet<D>, Error> {
    let mut set = lattice(kind, dx, lo, hi)?;
    set.jitter_relative(amplitude_fraction, seed)?;
    Ok(set)
}

impl<const D: usize> ParticleSet<D> {
    /// Displace every coordinate of particle i uniformly by up to `fraction`·spacing_i
    /// (0 ≤ fraction < 1), seeded; on a uniform set this draws exactly what [`jitter`] draws.
    pub fn jitter_relative(&mut self, fraction_of_spacing: f64, seed: u64) -> Result<(), Error> {
        fraction("jitter amplitude (fraction of dx)", fraction_of_spacing)?;
        let mut rng = Pcg64::seed_from_u64(seed);
        for (p, s) in self.positions.iter_mut().zip(&self.spacing) {
            for x in p.iter_mut() {
                *x += fraction_of_spacing * s * (2.0 * rng.random::<f64>() - 1.0);
            }
        }
        self.refresh_boundary_distance();
        Ok(())
    }
}

/// Two resolutions with the same h (the paper's "low spatial resolution"): the left half of the
/// box (x < (lo_x + hi_x)/2) as a lattice of spacing `dx`, the right half at spacing `dx2`
/// (lengths). Each particle carries its own spacing and volume; the region is the whole box
/// (the resolution interface is not a free surface).
pub fn two_resolution<const D: usize>(
    kind: LatticeKind,
    dx: f64,
    dx2: f64,
    lo: [f64; D],
    hi: [f64; D],
) -> Result<ParticleSet<D>, Error> {
    positive("second spacing dx2", dx2)?;
    let mid = 0.5 * (lo[0] + hi[0]);
    let (mut hi_left, mut lo_right) = (hi, lo);
    hi_left[0] = mid;
    lo_right[0] = mid;
    let left = lattice(kind, dx, lo, hi_left)?;
    let right = lattice(kind, dx2, lo_right, hi)?;
    let cat = |a: &[f64], b: &[f64]| [a, b].concat();
    Ok(ParticleSet::in_region(
        [left.positions, right.positions].concat(),
        cat(&left.volumes, &right.volumes),
        cat(&left.spacing, &right.spacing),
        Region::block(lo, hi),
    ))
}

fn bad_dim(name: &str, d: usize) -> Error {
    Error::InvalidInput(format!("the {name} lattice exists only in {d}D"))
}

/// Number of cells of size `g` along each axis of lo..hi, guarded against huge sets.
fn counts<const D: usize>(g: f64, lo: &[f64; D], hi: &[f64; D]) -> Result<[usize; D], Error> {
    let mut c = [0usize; D];
    let mut total = 1.0f64;
    for k in 0..D {
        let n = ((hi[k] - lo[k]) / g + 1e-9).floor();
        total *= n.max(0.0);
        c[k] = n.max(0.0) as usize;
    }
    if total > MAX_PARTICLES as f64 {
        return Err(Error::InvalidInput(format!(
            "about {total:.3e} particles requested, more than the limit {MAX_PARTICLES}"
        )));
    }
    Ok(c)
}

/// Cell centres lo + (m + ½)·g of the grid of spacing g, x fastest, filtered by `keep(m)`.
fn grid_points<const D: usize>(
    g: f64,
    lo: [f64; D],
    hi: [f64; D],
    keep: impl Fn(&[usize; D]) -> bool,
) -> Result<Vec<[f64; D]>, Error> {
    let c = counts(g, &lo, &hi)?;
    let total: usize = c.iter().product();
    let mut out = Vec::with_capacity(total);
    for idx in 0..total {
        let mut m = [0usize; D];
        let mut rest = idx;
        for k in 0..D {
            m[k] = rest % c[k];
            rest /= c[k];
        }
        if keep(&m) {
            out.push(std::array::from_fn(|k| lo[k] + (m[k] as f64 + 0.5) * g));
        }
    }
    Ok(out)
}

/// Hexagonal lattice: row j at y = lo + (j + ½)·dx√3/2, x = lo + (i + ¼ + ½·(j mod 2))·dx.
fn hexagonal<const D: usize>(dx: f64, lo: [f64; D], hi: [f64; D]) -> Result<Vec<[f64; D]>, Error> {
    let dy = dx * 3f64.sqrt() / 2.0;
    let nx = counts(dx, &[lo[0]], &[hi[0]])?[0];
    let ny = counts(dy, &[lo[1]], &[hi[1]])?[0];
    if (nx as f64) * (ny as f64) > MAX_PARTICLES as f64 {
        return Err(Error::InvalidInput(format!(
            "{nx}×{ny} particles requested, more than the limit {MAX_PARTICLES}"
        )));
    }
    let mut out = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        let shift = 0.25 + 0.5 * (j % 2) as f64;
        for i in 0..nx {
            let mut p = [0.0; D];
            p[0] = lo[0] + (i as f64 + shift) * dx;
            p[1] = lo[1] + (j as f64 + 0.5) * dy;
            out.push(p);
        }
    }
    Ok(out)
}
