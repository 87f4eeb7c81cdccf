//! `kernels` and `generate`: the kernel table and the particle arrangements of
//! `sphmoments generate`.

use crate::convert::table_to_dict;
use crate::{to_py, value_error};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sphmoments_core::generators::{ArrangementName, FreeSurface, Options};
use sphmoments_core::kernel::KernelKind;

/// The kernel table of `sphmoments kernels --dim dim`, at full precision.
///
/// Parameters
/// ----------
/// dim : {1, 2, 3}, default 2
///     The spatial dimension of the normalisation.
///
/// Returns
/// -------
/// dict
///     `kernel` (list of names, as `KERNELS`), `alpha` (normalisation α_d of
///     W = α_d/h^d f(r/h), dimensionless), `mu2_hat` (μ̂₂ = (1/h²)∫r²W dV, dimensionless)
///     and `c_k` (consistency constant c_K = d/μ̂₂ of the cheap matrix), float64 arrays.
///
/// Raises
/// ------
/// ValueError
///     A dimension other than 1, 2 or 3.
#[pyfunction]
#[pyo3(signature = (dim=2))]
pub fn kernels(py: Python<'_>, dim: usize) -> PyResult<Bound<'_, PyDict>> {
    if !(1..=3).contains(&dim) {
        return Err(value_error(format!("dim must be 1, 2 or 3, got {dim}")));
    }
    let all = KernelKind::ALL;
    let dict = PyDict::new(py);
    dict.set_item("kernel", PyList::new(py, all.iter().map(|k| k.name()))?)?;
    let column =
        |f: fn(KernelKind, usize) -> f64| -> Vec<f64> { all.iter().map(|&k| f(k, dim)).collect() };
    dict.set_item("alpha", PyArray1::from_vec(py, column(KernelKind::alpha)))?;
    dict.set_item("mu2_hat", PyArray1::from_vec(py, column(KernelKind::mu2)))?;
    dict.set_item("c_k", PyArray1::from_vec(py, column(KernelKind::c_k)))?;
    Ok(dict)
}

/// A seeded, deterministic particle arrangement, as `sphmoments generate` writes it.
///
/// Parameters
/// ----------
/// arrangement : str
///     cartesian, hexagonal (2D), fcc (3D), jittered, poisson (`ARRANGEMENTS`).
/// dim : {2, 3}
///     The spatial dimension.
/// dx : float
///     Spacing (length L; the lattice's nearest-neighbour distance).
/// extent : sequence of float
///     dim values (L): particles fill [0, L) per axis.
/// seed : int, default 1
///     Seed of every random step (same seed, same set).
/// jitter : float, default 0.25
///     Amplitude as a fraction of dx (jittered; 0 ≤ F < 1).
/// min_dist : float, optional
///     Minimum distance for poisson (L; default 0.8·dx).
/// two_resolution : float, optional
///     Spacing of the right half (L).
/// free_surface : sequence of str, default ()
///     Cuts as the command's strings: `plane:P:N`, `ball:C:R`, `hole:C:R`, `block:LO:HI`,
///     `film:AXIS:LAYERS`, applied in order.
/// perturb_region : sequence of float, optional
///     [x0, y0[, z0], x1, y1[, z1]] (L), rearranged at random.
/// remove_fraction : float, default 0.0
///     Fraction deleted at random (0 ≤ F < 1).
/// add_fraction : float, optional
///     Fraction inserted at random (0 ≤ F < 1).
/// add_min_dist : float, optional
///     Minimum distance of inserted and rearranged particles (L; default 0.5·dx).
///
/// Returns
/// -------
/// dict of numpy.ndarray
///     `x, y[, z]` (L), `volume` (L^d), `spacing` (L) and `boundary_distance` (L, the
///     signed distance to the free boundary).
///
/// Raises
/// ------
/// ValueError
///     An unknown arrangement or a bad option, with the command's message.
#[pyfunction]
#[pyo3(signature = (arrangement, dim, dx, extent, *, seed=1, jitter=0.25, min_dist=None,
    two_resolution=None, free_surface=Vec::new(), perturb_region=None, remove_fraction=0.0,
    add_fraction=None, add_min_dist=None),
    text_signature = "(arrangement, dim, dx, extent, *, seed=1, jitter=0.25, min_dist=None, \
    two_resolution=None, free_surface=(), perturb_region=None, remove_fraction=0.0, \
    add_fraction=None, add_min_dist=None)")]
#[allow(clippy::too_many_arguments)]
pub fn generate<'py>(
    py: Python<'py>,
    arrangement: &str,
    dim: usize,
    dx: f64,
    extent: Vec<f64>,
    seed: u64,
    jitter: f64,
    min_dist: Option<f64>,
    two_resolution: Option<f64>,
    free_surface: Vec<String>,
    perturb_region: Option<Vec<f64>>,
    remove_fraction: f64,
    add_fraction: Option<f64>,
    add_min_dist: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let arrangement = ArrangementName::from_name(arrangement).map_err(to_py)?;
    let free_surface = free_surface
        .iter()
        .map(|s| FreeSurface::parse(s).map_err(|e| value_error(format!("free_surface {e}"))))
        .collect::<PyResult<Vec<_>>>()?;
    let options = Options {
        seed,
        jitter,
        min_dist,
        two_resolution,
        free_surface,
        perturb_region,
        remove_fraction,
        add_fraction,
        add_min_dist,
        ..Options::new(arrangement, dim, dx, extent)
    };
    let spec = options.spec().map_err(to_py)?;
    let table = py
        .detach(|| match dim {
            2 => spec.build::<2>().map(|s| s.to_table()),
            _ => spec.build::<3>().map(|s| s.to_table()),
        })
        .map_err(to_py)?;
    table_to_dict(py, table)
}
