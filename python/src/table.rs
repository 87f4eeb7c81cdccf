//! Particles given as a table (a dict of columns, as `read` returns it): positions from the
//! `x, y[, z]` columns, volumes from the named or recognised columns (the command line's
//! `--volume-from`, `--mass-from`, `--density-from`), boundary rows by a column's value
//! (`--boundary-where`), and the other columns carried through to the result.

use crate::{to_py, value_error};
use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphmoments_core::io::points::{Array, PointSet};
use sphmoments_core::io::{Column, VolumeSource};
use sphmoments_core::moments::boundary_where::BoundaryWhere;
use std::path::Path;

/// The name the library's messages give a table (in place of a file name).
const TABLE: &str = "table";

/// A table's positions, volumes (None when it has no volume columns) and the names of the
/// columns carried through.
pub type TableParticles<const D: usize> = (Vec<[f64; D]>, Option<Vec<f64>>, Vec<String>);

/// The columns of a table, in order, each a NumPy array.
pub struct Columns<'py> {
    /// (name, array) in the table's order.
    pub items: Vec<(String, Bound<'py, PyAny>)>,
}

/// True when `obj` is a table: a mapping of column names (not an array-like of positions).
pub fn is_table(obj: &Bound<'_, PyAny>) -> bool {
    obj.cast::<PyDict>().is_ok()
        || (obj.hasattr("keys").unwrap_or(false) && !obj.hasattr("ndim").unwrap_or(false))
}

/// The dtype kind of a NumPy array (`f`, `i`, `u`, `b`, `U`, …).
fn kind(array: &Bound<'_, PyAny>) -> PyResult<String> {
    array.getattr("dtype")?.getattr("kind")?.extract()
}

fn floats(array: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let a: PyArrayLike1<'_, f64, AllowTypeChange> = array
        .extract()
        .map_err(|e: PyErr| value_error(format!("column `{name}`: {e}")))?;
    Ok(a.as_array().iter().copied().collect())
}

impl<'py> Columns<'py> {
    /// Every column of the mapping as a 1-D NumPy array of one length (the result's own
    /// `matrix` entry is left out).
    pub fn from_py(obj: &Bound<'py, PyAny>) -> PyResult<Self> {
        let np = obj.py().import("numpy")?;
        let mut items = Vec::new();
        let mut rows: Option<(String, usize)> = None;
        for key in obj.call_method0("keys")?.try_iter()? {
            let key = key?;
            let name: String = key
                .extract()
                .map_err(|_| value_error("the table's column names must be strings"))?;
            if name == "matrix" {
                continue;
            }
            let array = np.call_method1("asarray", (obj.get_item(&key)?,))?;
            let shape: Vec<usize> = array.getattr("shape")?.extract()?;
            let [n] = shape[..] else {
                return Err(value_error(format!(
                    "column `{name}` must be a 1-D array, got shape {shape:?}"
                )));
            };
            match &rows {
                Some((first, m)) if *m != n => {
                    return Err(value_error(format!(
                        "column `{name}` has {n} rows, `{first}` has {m}"
                    )));
                }
                None => rows = Some((name.clone(), n)),
                _ => {}
            }
            items.push((name, array));
        }
        Ok(Self { items })
    }

    /// The column `name`, if the table has it.
    pub fn get(&self, name: &str) -> Option<&Bound<'py, PyAny>> {
        self.items.iter().find(|(n, _)| n == name).map(|(_, a)| a)
    }

    fn names_except(&self, skip: &[&str]) -> String {
        let names: Vec<&str> = self
            .items
            .iter()
            .map(|(n, _)| n.as_str())
            .filter(|n| !skip.contains(n))
            .collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join(", ")
        }
    }

    /// A column of floats (a smoothing length per particle named by a string).
    pub fn floats(&self, name: &str, what: &str) -> PyResult<Vec<f64>> {
        let column = self.get(name).ok_or_else(|| {
            value_error(format!(
                "{what} names the column `{name}`, which the table does not have (its columns: \
                 {})",
                self.names_except(&[])
            ))
        })?;
        floats(column, name)
    }

    /// Positions in `D` dimensions (x-y plane, or x-z when every y is 0, as for VTK points),
    /// the volumes found by `source` (None when the table has none) and the names of the
    /// columns carried through (all but the positions and the volume columns used).
    pub fn particles<const D: usize>(&self, source: &VolumeSource) -> PyResult<TableParticles<D>> {
        let coordinate = |axis: &str| -> PyResult<Option<Vec<f64>>> {
            self.get(axis).map(|a| floats(a, axis)).transpose()
        };
        let (Some(x), Some(y)) = (coordinate("x")?, coordinate("y")?) else {
            return Err(value_error(format!(
                "a table of particles needs the columns x and y (its columns: {})",
                self.names_except(&[])
            )));
        };
        let z = coordinate("z")?;
        if D == 3 && z.is_none() {
            return Err(value_error("dim is 3 but the table has no column z"));
        }
        let points = (0..x.len())
            .map(|i| [x[i], y[i], z.as_ref().map_or(0.0, |z| z[i])])
            .collect();
        let mut arrays = Vec::new();
        for (name, array) in &self.items {
            if ["x", "y", "z"].contains(&name.as_str()) || !"biuf".contains(kind(array)?.as_str()) {
                continue;
            }
            arrays.push(Array {
                name: name.clone(),
                components: 1,
                values: floats(array, name)?,
            });
        }
        let numeric: Vec<String> = arrays.iter().map(|a| a.name.clone()).collect();
        let file = PointSet { points, arrays }
            .into_particles::<D>(Path::new(TABLE), source)
            .map_err(to_py)?;
        // the volume columns used are the numeric ones the library did not carry through
        let used: Vec<&String> = numeric
            .iter()
            .filter(|n| !file.extra.names.contains(n))
            .collect();
        let carried = self
            .items
            .iter()
            .map(|(n, _)| n)
            .filter(|n| !["x", "y", "z"].contains(&n.as_str()) && !used.contains(n))
            .cloned()
            .collect();
        Ok((file.positions, file.volumes, carried))
    }

    /// The rows that `boundary_where` (`NAME=V[,V...]`) marks as boundary particles.
    pub fn boundary_rows(&self, spec: &str) -> PyResult<Vec<bool>> {
        let select = BoundaryWhere::parse(spec).map_err(|e| value_error(e.to_string()))?;
        let name = select.name.as_str();
        let array = self.get(name).ok_or_else(|| {
            value_error(format!(
                "boundary_where names the column `{name}`, which the table does not have (its \
                 other columns: {})",
                self.names_except(&["x", "y", "z"])
            ))
        })?;
        let column = if "biuf".contains(kind(array)?.as_str()) {
            Column::F64(floats(array, name)?)
        } else {
            let items: Vec<Bound<'_, PyAny>> = array.call_method0("tolist")?.extract()?;
            Column::Text(
                items
                    .iter()
                    .map(|x| x.str().map(|s| s.to_string()))
                    .collect::<PyResult<_>>()?,
            )
        };
        Ok(select.rows(&column))
    }
}

/// A volume per particle, as a NumPy array.
type Volumes<'py> = Bound<'py, numpy::PyArray1<f64>>;

/// Positions (N, dim) and volumes (None when the table has no volume columns) of a table, by
/// the library's rules: the x-y or x-z plane in 2D, the named or recognised volume, mass and
/// density columns. For the ParaView plugin, which reads its point arrays into a table.
#[pyfunction]
#[pyo3(signature = (table, dim, volume_from=None, mass_from=None, density_from=None))]
pub fn table_particles<'py>(
    table: &Bound<'py, PyAny>,
    dim: usize,
    volume_from: Option<String>,
    mass_from: Option<String>,
    density_from: Option<String>,
) -> PyResult<(Bound<'py, PyAny>, Option<Volumes<'py>>)> {
    let py = table.py();
    let columns = Columns::from_py(table)?;
    let source = VolumeSource {
        volume: volume_from,
        mass: mass_from,
        density: density_from,
    };
    fn flat<const D: usize>(
        columns: &Columns<'_>,
        source: &VolumeSource,
    ) -> PyResult<(Vec<f64>, Option<Vec<f64>>)> {
        let (positions, volumes, _) = columns.particles::<D>(source)?;
        Ok((positions.into_iter().flatten().collect(), volumes))
    }
    let (positions, volumes) = match dim {
        2 => flat::<2>(&columns, &source)?,
        3 => flat::<3>(&columns, &source)?,
        d => return Err(value_error(format!("dim must be 2 or 3, got {d}"))),
    };
    let n = positions.len() / dim;
    let positions = numpy::PyArray1::from_vec(py, positions)
        .into_any()
        .call_method1("reshape", ((n, dim),))?;
    Ok((positions, volumes.map(|v| numpy::PyArray1::from_vec(py, v))))
}
