//! `moments` and `classify`: the moments matrix diagnostics and the adaptivity criterion of a
//! particle set given as arrays.

use crate::assemble::{SetArgs, assemble};
use crate::convert;
use crate::{run_detached, to_py, value_error};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphmoments_core::criterion::{ColumnValues, Params, SurfaceMethod};
use sphmoments_core::io::Column;
use sphmoments_core::moments::{Diagnostics, MomentsInput};
use sphmoments_core::neighbors::resolution::{self, Check};

/// Check the resolution and compute the diagnostics, the GIL released; the message of a check
/// that did not stop the run comes back as a warning.
fn diagnostics<const D: usize>(
    py: Python<'_>,
    set: &MomentsInput<D>,
    cheap: bool,
    force: bool,
    threads: Option<usize>,
) -> PyResult<(Diagnostics, f64)> {
    let h = set.kernel().map_err(to_py)?.support_radius();
    let (check, diag) = run_detached(py, threads, || {
        let check = resolution::check(&set.positions, h)?;
        if matches!(check, Some(Check::TooMany(_))) && !force {
            return Ok((check, None));
        }
        set.diagnostics(cheap).map(|d| (check, Some(d)))
    })?
    .map_err(to_py)?;
    match (&check, diag) {
        (Some(Check::TooMany(m)), None) => {
            Err(value_error(format!("{m} Pass force=True to run anyway")))
        }
        (_, Some(d)) => {
            if let Some(Check::TooFew(m)) = &check {
                let message = std::ffi::CString::new(m.as_str()).unwrap_or_default();
                PyErr::warn(py, &py.get_type::<PyUserWarning>(), &message, 1)?;
            }
            Ok((d, h))
        }
        (_, None) => unreachable!("the diagnostics are computed unless the check stops"),
    }
}

/// The moments columns and the `matrix` entry (N, d+1, d+1).
fn moments_dict<'py, const D: usize>(
    py: Python<'py>,
    set: &MomentsInput<D>,
    diag: &Diagnostics,
    extra: Vec<(&'static str, Column)>,
    carried: Vec<(String, Bound<'py, PyAny>)>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut table = diag.to_table(&set.positions);
    for (name, column) in extra {
        table.push(name, column);
    }
    let dict = convert::table_to_dict(py, table)?;
    let s = diag.side();
    let matrix = PyArray1::from_slice(py, &diag.m).reshape([diag.len(), s, s])?;
    dict.set_item("matrix", matrix)?;
    // then the input's other columns (a computed column of the same name wins)
    for (name, values) in carried {
        if !dict.contains(&name)? {
            dict.set_item(name, values)?;
        }
    }
    Ok(dict)
}

/// Per-particle moments matrix M_a and diagnostics, as `sphmoments moments`.
///
/// M_a = [[Σ V_b W_ab, −Σ V_b r_abᵀ W_ab], [Σ V_b ∇_a W_ab, −Σ V_b ∇_a W_ab ⊗ r_ab]] over the
/// neighbours b with |r_ab| < h (b = a included), r_ab = r_a − r_b; ideal value: the identity.
///
/// Parameters
/// ----------
/// positions : array_like or dict
///     The particles: an (N, 2) or (N, 3) array of positions in a length unit L, or a table
///     (a dict of 1-D columns, as `read` returns) whose `x, y[, z]` columns are the
///     positions; a 2D table with a `z` column lies in the x-y plane (every z 0) or the x-z
///     plane (every y 0), as the command line reads VTK points.
/// volumes : float or array_like, optional
///     V = m/ρ (L^d), one for all or (N,). Needed with an array of positions; with a table,
///     None takes them from its columns: `volume_from`, or `mass_from` and `density_from`,
///     or the recognised names (volume, vol, VolumetricMeasure; mass, m; density, rho, Rhop,
///     dens; any case), as `sphmoments moments` does.
/// h : float or array_like or str, optional
///     Kernel support radius (L; W = 0 for r ≥ h): one for all, or (N,) (pairs then use
///     h_ab = (h_a + h_b)/2), or with a table the name of a column. Give `h`, or
///     `smoothing_length` with `support_factor`.
/// dim : {2, 3}, optional
///     Spatial dimension; None: the positions' columns (a table: 3 with a `z` column).
/// kernel : str, default "wendland-c2"
///     wendland-c2, wendland-c4, wendland-c6, poly6, cubic-spline, quintic-spline, gaussian
///     (`kernels()["kernel"]`).
/// cheap : bool, default False
///     Also compute det_err_con of the cheap matrix (∇W ≈ −(c_K/h²) r W).
/// boundary : dict or tuple, optional
///     Boundary (wall) particles that complete the supports but are not output:
///     {"positions", "volumes"[, "h" or "smoothing_length"]} or (positions, volumes[, h]).
/// boundary_where : str, optional
///     With a table: `NAME=V[,V...]` (e.g. "type=1" or "Type=0,1"); the rows whose column
///     NAME holds one of the values are boundary particles (numbers compare as numbers),
///     as `--boundary-where`. They come before `boundary`'s particles.
/// smoothing_length : float or array_like or str, optional
///     Smoothing length h_s (L) of a code whose support is F·h_s: one for all, (N,), or with
///     a table a column's name (`--smoothing-length-from`); h = F·h_s.
/// support_factor : float, optional
///     F = support radius / smoothing length (dimensionless), with `smoothing_length`.
/// volume_from : str, optional
///     With a table: the column holding V (`--volume-from`).
/// mass_from, density_from : str, optional
///     With a table: the columns holding m and ρ, V = m/ρ (`--mass-from`, `--density-from`).
/// periodic : str or sequence of str, optional
///     Periodic axes, "x,y" or ["x", "y"], with `domain`.
/// domain : sequence of (float, float), optional
///     One (min, max) pair (L) per periodic axis; every particle must lie inside.
/// force : bool, default False
///     Run even when h gives more than 10³ (2D) / 10⁴ (3D) neighbours (h in the wrong unit).
/// threads : int, optional
///     Size of a rayon pool for this call (None: the global pool). The GIL is released
///     while computing.
///
/// Returns
/// -------
/// dict of numpy.ndarray
///     Named like the command's CSV columns: `id`, `x, y[, z]` (L), `n_h` (neighbours
///     b ≠ a), `sum_r` (‖Σ r_ab‖, L), `det_err` (|det M − 1|), `lambda_min` (smallest
///     eigenvalue of the lower-right d×d block), `m00 … m{d}{d}` (row-major entries of M),
///     `det_err_con` with `cheap=True`, `matrix` (the same M, (N, d+1, d+1)), then, for a
///     table, its other columns (of the rows output) under their own names and dtypes.
///
/// Raises
/// ------
/// ValueError
///     Bad input, with the command line's message.
///
/// Warns
/// -----
/// UserWarning
///     When h gives fewer than 4 neighbours per particle.
///
/// Examples
/// --------
/// >>> import numpy as np, sphmoments
/// >>> g = sphmoments.generate("cartesian", 2, 0.1, [1, 1])
/// >>> r = sphmoments.moments(np.column_stack([g["x"], g["y"]]), g["volume"], 0.31)
/// >>> r["matrix"].shape
/// (100, 3, 3)
#[pyfunction]
#[pyo3(signature = (positions, volumes=None, h=None, *, dim=None, kernel="wendland-c2",
    cheap=false, boundary=None, boundary_where=None, smoothing_length=None,
    support_factor=None, volume_from=None, mass_from=None, density_from=None, periodic=None,
    domain=None, force=false, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn moments<'py>(
    py: Python<'py>,
    positions: Bound<'py, PyAny>,
    volumes: Option<Bound<'py, PyAny>>,
    h: Option<Bound<'py, PyAny>>,
    dim: Option<usize>,
    kernel: &str,
    cheap: bool,
    boundary: Option<Bound<'py, PyAny>>,
    boundary_where: Option<String>,
    smoothing_length: Option<Bound<'py, PyAny>>,
    support_factor: Option<f64>,
    volume_from: Option<String>,
    mass_from: Option<String>,
    density_from: Option<String>,
    periodic: Option<Bound<'py, PyAny>>,
    domain: Option<Vec<(f64, f64)>>,
    force: bool,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let a = SetArgs {
        positions,
        volumes,
        h,
        dim,
        kernel,
        boundary,
        boundary_where,
        smoothing_length,
        support_factor,
        volume_from,
        mass_from,
        density_from,
        periodic,
        domain,
    };
    let given = a.given()?;
    fn run<'py, const D: usize>(
        py: Python<'py>,
        a: &SetArgs<'py, '_>,
        given: &crate::assemble::Given<'py>,
        cheap: bool,
        force: bool,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (set, carried) = assemble::<D>(a, given)?;
        let (diag, _) = diagnostics(py, &set, cheap, force, threads)?;
        moments_dict(py, &set, &diag, Vec::new(), carried)
    }
    match given.dim {
        2 => run::<2>(py, &a, &given, cheap, force, threads),
        _ => run::<3>(py, &a, &given, cheap, force, threads),
    }
}

/// The adaptivity criterion: per-particle flags and scores, as `sphmoments classify`.
///
/// Parameters
/// ----------
/// positions : array_like or dict
///     The particles: an (N, 2) or (N, 3) array of positions in a length unit L, or a table
///     (a dict of 1-D columns, as `read` returns) whose `x, y[, z]` columns are the
///     positions; a 2D table with a `z` column lies in the x-y plane (every z 0) or the x-z
///     plane (every y 0), as the command line reads VTK points.
/// volumes : float or array_like, optional
///     V = m/ρ (L^d), one for all or (N,). Needed with an array of positions; with a table,
///     None takes them from its columns: `volume_from`, or `mass_from` and `density_from`,
///     or the recognised names (volume, vol, VolumetricMeasure; mass, m; density, rho, Rhop,
///     dens; any case), as `sphmoments moments` does.
/// h : float or array_like or str, optional
///     Kernel support radius (L; W = 0 for r ≥ h): one for all, or (N,) (pairs then use
///     h_ab = (h_a + h_b)/2), or with a table the name of a column. Give `h`, or
///     `smoothing_length` with `support_factor`.
/// dim : {2, 3}, optional
///     Spatial dimension; None: the positions' columns (a table: 3 with a `z` column).
/// kernel : str, default "wendland-c2"
///     wendland-c2, wendland-c4, wendland-c6, poly6, cubic-spline, quintic-spline, gaussian
///     (`kernels()["kernel"]`).
/// boundary : dict or tuple, optional
///     Boundary (wall) particles that complete the supports but are not output:
///     {"positions", "volumes"[, "h" or "smoothing_length"]} or (positions, volumes[, h]).
/// boundary_where : str, optional
///     With a table: `NAME=V[,V...]` (e.g. "type=1" or "Type=0,1"); the rows whose column
///     NAME holds one of the values are boundary particles (numbers compare as numbers),
///     as `--boundary-where`. They come before `boundary`'s particles.
/// smoothing_length : float or array_like or str, optional
///     Smoothing length h_s (L) of a code whose support is F·h_s: one for all, (N,), or with
///     a table a column's name (`--smoothing-length-from`); h = F·h_s.
/// support_factor : float, optional
///     F = support radius / smoothing length (dimensionless), with `smoothing_length`.
/// volume_from : str, optional
///     With a table: the column holding V (`--volume-from`).
/// mass_from, density_from : str, optional
///     With a table: the columns holding m and ρ, V = m/ρ (`--mass-from`, `--density-from`).
/// periodic : str or sequence of str, optional
///     Periodic axes, "x,y" or ["x", "y"], with `domain`.
/// domain : sequence of (float, float), optional
///     One (min, max) pair (L) per periodic axis; every particle must lie inside.
/// force : bool, default False
///     Run even when h gives more than 10³ (2D) / 10⁴ (3D) neighbours (h in the wrong unit).
/// threads : int, optional
///     Size of a rayon pool for this call (None: the global pool). The GIL is released
///     while computing.
/// surface_method : {"paper", "marrone", "both"}, default "paper"
///     Free-surface detector: the first-order diagonal against its set median, Marrone et
///     al. 2010 (λ_min and scan region), or both (surface where both agree).
/// surface_drop : float, optional
///     Surface when min_i M[1+i][1+i] < (1 − drop)·median. None: the command's default
///     (`CLASSIFY_DEFAULTS["surface_drop"]`, as every threshold below).
/// lambda_candidate, lambda_isolated : float, optional
///     Marrone's λ_min thresholds (candidate; surface without the scan test).
/// resolution_drop : float, optional
///     Low resolution when the truncation-corrected neighbour ratio is below 1 − drop.
/// coarsen_margin : float, optional
///     In [0, 1]: coarsen only particles whose diagnostics stay below this fraction of the
///     distance from the bulk median to their flag's threshold.
///
/// All thresholds are dimensionless; with h per particle they use the median h.
///
/// Returns
/// -------
/// dict of numpy.ndarray
///     The moments columns, then the flags `free_surface, low_resolution, nonuniform,
///     refine, coarsen` (uint32 0/1), the scores `surface_score, low_resolution_score,
///     nonuniform_score`, with `surface_method="both"` also `free_surface_paper,
///     free_surface_marrone, surface_score_paper, surface_score_marrone`, `matrix`
///     (N, d+1, d+1), then, for a table, its other columns.
///
/// Raises
/// ------
/// ValueError
///     Bad input or thresholds, with the command line's message.
#[pyfunction]
#[pyo3(signature = (positions, volumes=None, h=None, *, dim=None, kernel="wendland-c2",
    boundary=None, boundary_where=None, smoothing_length=None, support_factor=None,
    volume_from=None, mass_from=None, density_from=None, periodic=None, domain=None,
    force=false, threads=None, surface_method="paper", surface_drop=None,
    lambda_candidate=None, lambda_isolated=None, resolution_drop=None, coarsen_margin=None))]
#[allow(clippy::too_many_arguments)]
pub fn classify<'py>(
    py: Python<'py>,
    positions: Bound<'py, PyAny>,
    volumes: Option<Bound<'py, PyAny>>,
    h: Option<Bound<'py, PyAny>>,
    dim: Option<usize>,
    kernel: &str,
    boundary: Option<Bound<'py, PyAny>>,
    boundary_where: Option<String>,
    smoothing_length: Option<Bound<'py, PyAny>>,
    support_factor: Option<f64>,
    volume_from: Option<String>,
    mass_from: Option<String>,
    density_from: Option<String>,
    periodic: Option<Bound<'py, PyAny>>,
    domain: Option<Vec<(f64, f64)>>,
    force: bool,
    threads: Option<usize>,
    surface_method: &str,
    surface_drop: Option<f64>,
    lambda_candidate: Option<f64>,
    lambda_isolated: Option<f64>,
    resolution_drop: Option<f64>,
    coarsen_margin: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let a = SetArgs {
        positions,
        volumes,
        h,
        dim,
        kernel,
        boundary,
        boundary_where,
        smoothing_length,
        support_factor,
        volume_from,
        mass_from,
        density_from,
        periodic,
        domain,
    };
    let defaults = Params::default();
    let params = Params {
        surface_method: SurfaceMethod::from_name(surface_method).map_err(to_py)?,
        surface_drop: surface_drop.unwrap_or(defaults.surface_drop),
        marrone_lambda_candidate: lambda_candidate.unwrap_or(defaults.marrone_lambda_candidate),
        marrone_lambda_isolated: lambda_isolated.unwrap_or(defaults.marrone_lambda_isolated),
        resolution_drop: resolution_drop.unwrap_or(defaults.resolution_drop),
        coarsen_margin: coarsen_margin.unwrap_or(defaults.coarsen_margin),
        ..defaults
    };
    params.validate().map_err(to_py)?;
    let given = a.given()?;
    fn run<'py, const D: usize>(
        py: Python<'py>,
        a: &SetArgs<'py, '_>,
        given: &crate::assemble::Given<'py>,
        params: &Params,
        force: bool,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (set, carried) = assemble::<D>(a, given)?;
        let (diag, _) = diagnostics(py, &set, false, force, threads)?;
        let c = run_detached(py, threads, || set.classify(&diag, params))?.map_err(to_py)?;
        let columns = c
            .columns()
            .into_iter()
            .map(|(name, values)| {
                let column = match values {
                    ColumnValues::Flag(v) => Column::U32(v.iter().map(|&b| u32::from(b)).collect()),
                    ColumnValues::Score(v) => Column::F64(v.to_vec()),
                };
                (name, column)
            })
            .collect();
        moments_dict(py, &set, &diag, columns, carried)
    }
    match given.dim {
        2 => run::<2>(py, &a, &given, &params, force, threads),
        _ => run::<3>(py, &a, &given, &params, force, threads),
    }
}

/// The criterion's default thresholds (`criterion::Params::default()`), by argument name.
pub fn classify_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = Params::default();
    let dict = PyDict::new(py);
    dict.set_item("surface_drop", d.surface_drop)?;
    dict.set_item("lambda_candidate", d.marrone_lambda_candidate)?;
    dict.set_item("lambda_isolated", d.marrone_lambda_isolated)?;
    dict.set_item("resolution_drop", d.resolution_drop)?;
    dict.set_item("coarsen_margin", d.coarsen_margin)?;
    Ok(dict)
}
