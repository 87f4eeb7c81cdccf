//! The study's built-in particle sets (2D and 3D), and the moments of each for every kernel.
//!
//! All sets fill the unit box (side 1 m) at spacing dx (2D: 0.02 m, 2500 lattice particles;
//! 3D: 0.05 m, 8000), with support radius h = 3.1 dx (28 neighbours on the square lattice).
//! (h/dx)² is not an integer, so no distance of the square, hexagonal or FCC lattice (all
//! √n·dx) equals h: with h = 3 dx whole shells of neighbours would sit at r = h exactly, where
//! rounding of the coordinates decides membership and breaks the lattice's symmetry in N_h and
//! ‖Σr_ab‖.
//! `holes` removes 5 % of a Cartesian lattice at random; `free-surface` cuts a round hole of
//! radius 0.2 m out of it (the box faces are free surfaces in every case);
//! `two-resolution` has its right half at 2 dx.

use crate::error::Error;
use crate::generators::{Arrangement, FreeSurface, LatticeKind, ParticleSet, Spec};
use crate::kernel::{Kernel, KernelKind};
use crate::moments::{self, Diagnostics};

/// Support radius over spacing of the built-in cases.
pub const H_OVER_DX: f64 = 3.1;

/// Spacing of the built-in cases in dimension d (m).
pub fn spacing(dim: usize) -> f64 {
    if dim == 2 { 0.02 } else { 0.05 }
}

/// Names of the built-in cases, in report order.
pub const CASE_NAMES: [&str; 7] = [
    "cartesian",
    "hexagonal/fcc",
    "jittered",
    "random",
    "holes",
    "free-surface",
    "two-resolution",
];

/// The spec of built-in case `name` in dimension `dim` (seeded, fixed).
pub fn case_spec(name: &str, dim: usize) -> Spec {
    let dx = spacing(dim);
    let extent = vec![1.0; dim];
    let centre = vec![0.5; dim];
    let lat = |k| Arrangement::Lattice(k);
    let mut spec = match name {
        "hexagonal/fcc" if dim == 2 => Spec::new(lat(LatticeKind::Hexagonal), dx, extent, 1),
        "hexagonal/fcc" => Spec::new(lat(LatticeKind::Fcc), dx, extent, 1),
        "jittered" => Spec::new(Arrangement::Jittered { fraction: 0.25 }, dx, extent, 2),
        "random" => Spec::new(Arrangement::Poisson { min_dist: 0.8 * dx }, dx, extent, 3),
        _ => Spec::new(lat(LatticeKind::Cartesian), dx, extent, 4),
    };
    match name {
        "holes" => spec.remove_fraction = 0.05,
        "free-surface" => spec.free_surface.push(FreeSurface::Hole {
            centre,
            radius: 0.2,
        }),
        "two-resolution" => spec.two_resolution = Some(2.0 * dx),
        _ => {}
    }
    spec
}

/// The moments of one case with one kernel, reduced to dimension-free data.
#[derive(Clone, Debug)]
pub struct CaseRun {
    /// Case name.
    pub case: String,
    /// Dimension.
    pub dim: usize,
    /// Kernel.
    pub kernel: KernelKind,
    /// Support radius h (m).
    pub h: f64,
    /// Diagnostics (with `det_err_con`).
    pub diag: Diagnostics,
    /// Signed distance of each particle to the free boundary (m).
    pub boundary_distance: Vec<f64>,
    /// Σ_{b≠a, r<h} V_b of each particle (m^d), for the bound of [`super::fit`].
    pub neighbor_volume: Vec<f64>,
    /// First two coordinates of each particle (m), for maps.
    pub xy: Vec<[f64; 2]>,
}

/// Build the set of `spec` and compute its moments with each kernel of `kernels`.
pub fn run_case<const D: usize>(
    name: &str,
    spec: &Spec,
    h: f64,
    kernels: &[KernelKind],
) -> Result<Vec<CaseRun>, Error> {
    let set: ParticleSet<D> = spec.build()?;
    let bd = set
        .boundary_distance
        .clone()
        .unwrap_or_else(|| vec![f64::INFINITY; set.len()]);
    let xy: Vec<[f64; 2]> = set.positions.iter().map(|p| [p[0], p[1]]).collect();
    let cells = crate::neighbors::CellList::new(&set.positions, h)?;
    let order = cells.order();
    let mut neighbor_volume = vec![0.0; set.len()];
    for s in 0..set.len() {
        let mut sum = 0.0;
        cells.for_each_neighbor(s, |t, _, _| sum += set.volumes[order[t] as usize]);
        neighbor_volume[order[s] as usize] = sum;
    }
    kernels
        .iter()
        .map(|&kernel| {
            let k = Kernel::<D>::new(kernel, h)?;
            Ok(CaseRun {
                case: name.to_string(),
                dim: D,
                kernel,
                h,
                diag: moments::compute_with(&cells, &set.volumes, &k, true)?,
                boundary_distance: bd.clone(),
                neighbor_volume: neighbor_volume.clone(),
                xy: xy.clone(),
            })
        })
        .collect()
}

impl CaseRun {
    /// Indices of interior particles: complete kernel support (boundary distance > h).
    pub fn interior(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.diag.len()).filter(|&a| self.boundary_distance[a] > self.h)
    }

    /// Points (`M[0][1+i]`, `M[1+i][0]`) of every particle for axis i (Fig. 3).
    pub fn gradient_pairs(&self, i: usize) -> Vec<(f64, f64)> {
        (0..self.diag.len())
            .map(|a| (self.diag.m(a, 0, 1 + i), self.diag.m(a, 1 + i, 0)))
            .collect()
    }

    /// Largest |B_ij − B_ji| of the lower-right block over all particles (1).
    pub fn max_asymmetry(&self) -> f64 {
        let d = self.dim;
        let mut m: f64 = 0.0;
        for a in 0..self.diag.len() {
            for i in 0..d {
                for j in 0..i {
                    m = m.max((self.diag.m(a, 1 + i, 1 + j) - self.diag.m(a, 1 + j, 1 + i)).abs());
                }
            }
        }
        m
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.diag.len()
    }

    /// True when the case has no particle.
    pub fn is_empty(&self) -> bool {
        self.diag.is_empty()
    }
}
