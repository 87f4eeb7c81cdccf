//! `moments` and `classify`: the moments matrix diagnostics and the adaptivity criterion of a
//! particle set given as arrays.

use crate::convert::{self, BoundaryArg, PerParticle};
use crate::{run_detached, to_py, value_error};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphmoments::criterion::{ColumnValues, Params, SurfaceMethod};
use sphmoments::io::Column;
use sphmoments::kernel::KernelKind;
use sphmoments::moments::{Diagnostics, MomentsInput};
use sphmoments::neighbors::periodic::{self, PeriodicAxis};
use sphmoments::neighbors::resolution::{self, Check};

/// The arguments `moments` and `classify` share.
struct SetArgs<'py, 'k> {
    positions: Bound<'py, PyAny>,
    volumes: Bound<'py, PyAny>,
    h: Option<Bound<'py, PyAny>>,
    kernel: &'k str,
    boundary: Option<Bound<'py, PyAny>>,
    smoothing_length: Option<Bound<'py, PyAny>>,
    support_factor: Option<f64>,
    periodic: Option<Bound<'py, PyAny>>,
    domain: Option<Vec<(f64, f64)>>,
}

/// The support radius per particle (or one for all), from h or smoothing_length·support_factor,
/// with the command line's rules and messages (flag names as argument names).
fn support(
    h: Option<&Bound<'_, PyAny>>,
    smoothing_length: Option<&Bound<'_, PyAny>>,
    support_factor: Option<f64>,
    what: &str,
) -> PyResult<PerParticle> {
    let positive = |v: f64| v.is_finite() && v > 0.0;
    match (h, smoothing_length, support_factor) {
        (Some(_), Some(_), _) => Err(value_error(format!(
            "{what}give h, or smoothing_length with support_factor, not both"
        ))),
        (Some(_), None, Some(_)) | (None, None, Some(_)) => Err(value_error(format!(
            "{what}support_factor goes with smoothing_length"
        ))),
        (None, None, None) => Err(value_error(format!(
            "{what}give h, or smoothing_length with support_factor"
        ))),
        (None, Some(_), None) => Err(value_error(format!(
            "{what}smoothing_length needs support_factor"
        ))),
        (Some(h), None, None) => match PerParticle::from_py(h, "h")? {
            PerParticle::Scalar(h) if !positive(h) => Err(value_error(format!(
                "{what}h must be a positive length, got {h}"
            ))),
            p => Ok(p),
        },
        (None, Some(hs), Some(f)) => {
            if !positive(f) {
                return Err(value_error(format!(
                    "{what}support_factor must be positive, got {f}"
                )));
            }
            match PerParticle::from_py(hs, "smoothing_length")? {
                PerParticle::Scalar(hs) if positive(hs) => Ok(PerParticle::Scalar(hs * f)),
                PerParticle::Scalar(hs) => Err(value_error(format!(
                    "{what}smoothing_length and support_factor must be positive, got {hs} and {f}"
                ))),
                PerParticle::Array(v) => {
                    if let Some(i) = v.iter().position(|&v| !positive(v)) {
                        return Err(value_error(format!(
                            "{what}row {} of `smoothing_length` is not a positive smoothing \
                             length: {}",
                            i + 1,
                            v[i]
                        )));
                    }
                    Ok(PerParticle::Array(v.iter().map(|&v| f * v).collect()))
                }
            }
        }
    }
}

/// The periodic axes: `periodic` a string `"x,y"` or a sequence of axis names, `domain` one
/// (min, max) pair per axis.
fn periodic_axes<const D: usize>(
    periodic: Option<&Bound<'_, PyAny>>,
    domain: &[(f64, f64)],
) -> PyResult<Vec<PeriodicAxis>> {
    let names: Vec<String> = match periodic {
        None => Vec::new(),
        Some(p) => match p.extract::<String>() {
            Ok(s) => s.split(',').map(str::to_string).collect(),
            Err(_) => p.extract::<Vec<String>>().map_err(|_| {
                value_error("periodic must be a string such as \"x,y\" or a list of axis names")
            })?,
        },
    };
    if names.len() != domain.len() {
        return Err(value_error(format!(
            "periodic names {} axes but {} domain (min, max) pairs were given (one per axis)",
            names.len(),
            domain.len()
        )));
    }
    names
        .iter()
        .zip(domain)
        .map(|(name, &(min, max))| {
            let axis = periodic::axis_index::<D>(name)
                .map_err(|e| value_error(format!("periodic: {e}")))?;
            Ok(PeriodicAxis { axis, min, max })
        })
        .collect()
}

/// Assemble the library input: particles, boundary, periodic images.
fn assemble<const D: usize>(
    a: &SetArgs<'_, '_>,
    flat: &[f64],
    kind: KernelKind,
) -> PyResult<MomentsInput<D>> {
    let positions = convert::rows::<D>(flat);
    let n = positions.len();
    let volumes = convert::volumes(&a.volumes, n, "volumes")?;
    let h = support(
        a.h.as_ref(),
        a.smoothing_length.as_ref(),
        a.support_factor,
        "",
    )?;
    let per_particle = matches!(h, PerParticle::Array(_));
    let mut set = match h {
        PerParticle::Scalar(h) => MomentsInput::new(positions, volumes, kind, h),
        PerParticle::Array(h) => MomentsInput::with_support(positions, volumes, kind, h),
    }
    .map_err(to_py)?;
    if let Some(b) = &a.boundary {
        let b = BoundaryArg::from_py(b)?;
        let (bflat, bdim) = convert::positions(&b.positions, "boundary positions")?;
        if bdim != D {
            return Err(value_error(format!(
                "boundary positions are {bdim}D but the particles {D}D"
            )));
        }
        let bpos = convert::rows::<D>(&bflat);
        let m = bpos.len();
        let bvol = convert::volumes(&b.volumes, m, "boundary volumes")?;
        let bh = match (b.h.as_ref(), b.smoothing_length.as_ref()) {
            (None, None) if per_particle => {
                return Err(value_error(
                    "the particles have a support radius each: the boundary needs \"h\" (or \
                     \"smoothing_length\") too",
                ));
            }
            (None, None) => None,
            (h, hs) => {
                let factor = if hs.is_some() { a.support_factor } else { None };
                let bh = support(h, hs, factor, "boundary: ")?.expand(m, "boundary h")?;
                if !per_particle {
                    return Err(value_error(
                        "the boundary has its own h but the particles one for all: give h per \
                         particle",
                    ));
                }
                Some(bh)
            }
        };
        set.add_boundary(&bpos, &bvol, bh.as_deref())
            .map_err(to_py)?;
    }
    let axes = periodic_axes::<D>(a.periodic.as_ref(), a.domain.as_deref().unwrap_or(&[]))?;
    set.add_periodic_images(&axes)
        .map_err(|e| value_error(format!("periodic: {e}")))?;
    Ok(set)
}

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
) -> PyResult<Bound<'py, PyDict>> {
    let mut table = diag.to_table(&set.positions);
    for (name, column) in extra {
        table.push(name, column);
    }
    let dict = convert::table_to_dict(py, table)?;
    let s = diag.side();
    let matrix = PyArray1::from_slice(py, &diag.m).reshape([diag.len(), s, s])?;
    dict.set_item("matrix", matrix)?;
    Ok(dict)
}

fn dim_of(a: &SetArgs<'_, '_>) -> PyResult<(Vec<f64>, usize, KernelKind)> {
    let (flat, d) = convert::positions(&a.positions, "positions")?;
    let kind = KernelKind::from_name(a.kernel).map_err(to_py)?;
    Ok((flat, d, kind))
}

/// Per-particle moments matrix M_a and diagnostics, as `sphmoments moments`.
///
/// M_a = [[Σ V_b W_ab, −Σ V_b r_abᵀ W_ab], [Σ V_b ∇_a W_ab, −Σ V_b ∇_a W_ab ⊗ r_ab]] over the
/// neighbours b with |r_ab| < h (b = a included), r_ab = r_a − r_b; ideal value: the identity.
///
/// Parameters: `positions` (N, 2) or (N, 3) in a length unit L; `volumes` V = m/ρ in L^d, a
/// scalar or (N,); `h` the kernel support radius in L (W = 0 for r ≥ h), a scalar or (N,)
/// (pairs then use (h_a + h_b)/2), or else `smoothing_length` (L, scalar or (N,)) with
/// `support_factor` F (dimensionless, h = F·h_s); `kernel` wendland-c2, wendland-c4,
/// wendland-c6, poly6, cubic-spline, quintic-spline or gaussian; `cheap` also computes
/// det_err_con of the cheap matrix (∇W ≈ −(c_K/h²) r W); `boundary` particles that complete
/// the supports but are not output: a dict {"positions", "volumes"[, "h" or
/// "smoothing_length"]} or a tuple (positions, volumes[, h]); `periodic` axes ("x,y" or
/// ["x", "y"]) with `domain`, one (min, max) pair in L per axis; `force` runs even when h
/// gives more than 10³ (2D) / 10⁴ (3D) neighbours; `threads` the size of a rayon pool for
/// this call (None: the global pool). The GIL is released while computing.
///
/// Returns a dict of NumPy arrays named like the command's CSV columns: `id`, `x, y[, z]` (L),
/// `n_h` (neighbours b ≠ a), `sum_r` (‖Σ r_ab‖, L), `det_err` (|det M − 1|), `lambda_min`
/// (smallest eigenvalue of the lower-right d×d block), `m00 … m{d}{d}` (row-major entries of
/// M, dimensionless), `det_err_con` with `cheap=True`, and `matrix`, the same M as an
/// (N, d+1, d+1) array. Raises ValueError on bad input, with the command's message.
#[pyfunction]
#[pyo3(signature = (positions, volumes, h=None, *, kernel="wendland-c2", cheap=false,
    boundary=None, smoothing_length=None, support_factor=None, periodic=None, domain=None,
    force=false, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn moments<'py>(
    py: Python<'py>,
    positions: Bound<'py, PyAny>,
    volumes: Bound<'py, PyAny>,
    h: Option<Bound<'py, PyAny>>,
    kernel: &str,
    cheap: bool,
    boundary: Option<Bound<'py, PyAny>>,
    smoothing_length: Option<Bound<'py, PyAny>>,
    support_factor: Option<f64>,
    periodic: Option<Bound<'py, PyAny>>,
    domain: Option<Vec<(f64, f64)>>,
    force: bool,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let a = SetArgs {
        positions,
        volumes,
        h,
        kernel,
        boundary,
        smoothing_length,
        support_factor,
        periodic,
        domain,
    };
    let (flat, d, kind) = dim_of(&a)?;
    fn run<'py, const D: usize>(
        py: Python<'py>,
        a: &SetArgs<'py, '_>,
        flat: &[f64],
        kind: KernelKind,
        cheap: bool,
        force: bool,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let set = assemble::<D>(a, flat, kind)?;
        let (diag, _) = diagnostics(py, &set, cheap, force, threads)?;
        moments_dict(py, &set, &diag, Vec::new())
    }
    match d {
        2 => run::<2>(py, &a, &flat, kind, cheap, force, threads),
        _ => run::<3>(py, &a, &flat, kind, cheap, force, threads),
    }
}

/// The adaptivity criterion: per-particle flags and scores, as `sphmoments classify`.
///
/// Takes the parameters of `moments` (without `cheap`) and the criterion's thresholds, all
/// dimensionless, None meaning the default: `surface_method` "paper" (first-order diagonal
/// against its set median), "marrone" (Marrone et al. 2010, λ_min and scan region) or "both";
/// `surface_drop` (0.2: surface when min_i M[1+i][1+i] < (1 − drop)·median);
/// `lambda_candidate` (0.8) and `lambda_isolated` (0.2), Marrone's λ_min thresholds;
/// `resolution_drop` (0.5: low resolution when the truncation-corrected neighbour ratio is
/// below 1 − drop); `coarsen_margin` (0.5, in [0, 1]). With h per particle the thresholds use
/// the median h.
///
/// Returns the moments columns, then the flags `free_surface, low_resolution, nonuniform,
/// refine, coarsen` (uint32 0/1), the scores `surface_score, low_resolution_score,
/// nonuniform_score` (dimensionless), with `surface_method="both"` also `free_surface_paper,
/// free_surface_marrone, surface_score_paper, surface_score_marrone`, and `matrix`
/// (N, d+1, d+1).
#[pyfunction]
#[pyo3(signature = (positions, volumes, h=None, *, kernel="wendland-c2",
    boundary=None, smoothing_length=None, support_factor=None, periodic=None, domain=None,
    force=false, threads=None, surface_method="paper", surface_drop=None,
    lambda_candidate=None, lambda_isolated=None, resolution_drop=None, coarsen_margin=None))]
#[allow(clippy::too_many_arguments)]
pub fn classify<'py>(
    py: Python<'py>,
    positions: Bound<'py, PyAny>,
    volumes: Bound<'py, PyAny>,
    h: Option<Bound<'py, PyAny>>,
    kernel: &str,
    boundary: Option<Bound<'py, PyAny>>,
    smoothing_length: Option<Bound<'py, PyAny>>,
    support_factor: Option<f64>,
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
        kernel,
        boundary,
        smoothing_length,
        support_factor,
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
    let (flat, d, kind) = dim_of(&a)?;
    fn run<'py, const D: usize>(
        py: Python<'py>,
        a: &SetArgs<'py, '_>,
        flat: &[f64],
        kind: KernelKind,
        params: &Params,
        force: bool,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let set = assemble::<D>(a, flat, kind)?;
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
        moments_dict(py, &set, &diag, columns)
    }
    match d {
        2 => run::<2>(py, &a, &flat, kind, &params, force, threads),
        _ => run::<3>(py, &a, &flat, kind, &params, force, threads),
    }
}
