//! Python values to library inputs (positions, scalars or per-particle arrays, boundary
//! particles) and library tables to dicts of NumPy arrays.

use crate::value_error;
use numpy::{AllowTypeChange, PyArray1, PyArrayLike1, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use sphmoments_core::io::{Column, Table};

/// Positions as a flat row-major vector and the dimension, from an (N, 2) or (N, 3) array-like
/// (any float dtype, lists, non-contiguous arrays).
pub fn positions(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<f64>, usize)> {
    let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj
        .extract()
        .map_err(|e: PyErr| value_error(format!("{what}: {e}")))?;
    let view = a.as_array();
    let shape = view.shape();
    if shape.len() != 2 || !(shape[1] == 2 || shape[1] == 3) {
        return Err(value_error(format!(
            "{what} must have shape (N, 2) or (N, 3), got {shape:?}"
        )));
    }
    Ok((view.iter().copied().collect(), shape[1]))
}

/// Flat row-major positions as `[f64; D]` rows.
pub fn rows<const D: usize>(flat: &[f64]) -> Vec<[f64; D]> {
    flat.chunks_exact(D)
        .map(|c| std::array::from_fn(|k| c[k]))
        .collect()
}

/// A scalar or an array of one value per particle.
pub enum PerParticle {
    /// One value for every particle.
    Scalar(f64),
    /// One value per particle.
    Array(Vec<f64>),
}

impl PerParticle {
    /// Read a float, or a 1-D array-like of floats.
    pub fn from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self> {
        let is_array = match obj.getattr("ndim") {
            Ok(ndim) => ndim.extract::<usize>().is_ok_and(|n| n > 0),
            Err(_) => false,
        };
        if !is_array && let Ok(v) = obj.extract::<f64>() {
            return Ok(PerParticle::Scalar(v));
        }
        let a: PyArrayLike1<'_, f64, AllowTypeChange> = obj.extract().map_err(|e: PyErr| {
            value_error(format!("{what} must be a number or a 1-D array: {e}"))
        })?;
        Ok(PerParticle::Array(a.as_array().iter().copied().collect()))
    }

    /// One value per particle for `n` particles (a scalar repeated); errors on a wrong length.
    pub fn expand(self, n: usize, what: &str) -> PyResult<Vec<f64>> {
        match self {
            PerParticle::Scalar(v) => Ok(vec![v; n]),
            PerParticle::Array(v) if v.len() == n => Ok(v),
            PerParticle::Array(v) => Err(value_error(format!(
                "{what} has {} values for {n} particles",
                v.len()
            ))),
        }
    }
}

/// Volumes: a positive scalar for every particle, or one per particle (length^d).
pub fn volumes(obj: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    match PerParticle::from_py(obj, what)? {
        PerParticle::Scalar(v) if !(v.is_finite() && v > 0.0) => {
            Err(value_error(format!("{what} must be positive, got {v}")))
        }
        p => p.expand(n, what),
    }
}

/// Boundary particles given as a dict `{"positions", "volumes"[, "h" | "smoothing_length"]}`
/// or a tuple `(positions, volumes[, h])`.
pub struct BoundaryArg<'py> {
    /// (M, d) positions.
    pub positions: Bound<'py, PyAny>,
    /// Scalar or (M,) volumes.
    pub volumes: Bound<'py, PyAny>,
    /// Scalar or (M,) support radii.
    pub h: Option<Bound<'py, PyAny>>,
    /// Scalar or (M,) smoothing lengths (multiplied by the support factor).
    pub smoothing_length: Option<Bound<'py, PyAny>>,
}

impl<'py> BoundaryArg<'py> {
    /// Unpack the dict or tuple.
    pub fn from_py(obj: &Bound<'py, PyAny>) -> PyResult<Self> {
        if let Ok(d) = obj.cast::<PyDict>() {
            for key in d.keys() {
                let k: String = key.extract()?;
                if !["positions", "volumes", "h", "smoothing_length"].contains(&k.as_str()) {
                    return Err(value_error(format!(
                        "boundary: unknown key `{k}` (positions, volumes, h, smoothing_length)"
                    )));
                }
            }
            let get = |k: &str| d.get_item(k);
            let need = |k: &str| -> PyResult<Bound<'py, PyAny>> {
                get(k)?.ok_or_else(|| value_error(format!("boundary needs the key `{k}`")))
            };
            return Ok(Self {
                positions: need("positions")?,
                volumes: need("volumes")?,
                h: get("h")?,
                smoothing_length: get("smoothing_length")?,
            });
        }
        if let Ok(t) = obj.cast::<PyTuple>()
            && (t.len() == 2 || t.len() == 3)
        {
            return Ok(Self {
                positions: t.get_item(0)?,
                volumes: t.get_item(1)?,
                h: if t.len() == 3 {
                    Some(t.get_item(2)?)
                } else {
                    None
                },
                smoothing_length: None,
            });
        }
        Err(value_error(
            "boundary must be a dict {\"positions\", \"volumes\"[, \"h\"]} or a tuple \
             (positions, volumes[, h])",
        ))
    }
}

/// A library table as a dict of 1-D NumPy arrays (floats `float64`, counts and flags
/// `uint32`, text a `str` array), in column order.
pub fn table_to_dict<'py>(py: Python<'py>, table: Table) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    let np = py.import("numpy")?;
    for (name, column) in table.names.into_iter().zip(table.columns) {
        match column {
            Column::F64(v) => dict.set_item(name, PyArray1::from_vec(py, v))?,
            Column::U32(v) => dict.set_item(name, PyArray1::from_vec(py, v))?,
            Column::Text(v) => {
                let list = PyList::new(py, v)?;
                dict.set_item(name, np.call_method1("array", (list, "U"))?)?
            }
        }
    }
    Ok(dict)
}
