//! `read` and `write`: particle files (CSV, VTK) as dicts of NumPy arrays.

use crate::convert::table_to_dict;
use crate::{csv_table, to_py, value_error};
use numpy::{AllowTypeChange, PyArray1, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sphmoments_core::io::{self, Column, Table};
use std::path::PathBuf;

/// The columns of a `.csv`, `.vtu`, `.vtp` or legacy `.vtk` file (`.npz` is read by the
/// Python wrapper with `numpy.load`), see `sphmoments.read`. A CSV column whose every cell is
/// an integer literal (`12`, `-3`; not `1.0` or `1e3`) is an `int64` array (`csv_table`).
#[pyfunction]
pub fn read(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let is_csv = matches!(io::Format::of(&path), Some(io::Format::Csv)) && !path.is_dir();
    if !is_csv {
        let table = py.detach(|| io::read_table(&path)).map_err(to_py)?;
        return table_to_dict(py, table);
    }
    let columns = py.detach(|| csv_table::read_csv(&path)).map_err(to_py)?;
    let dict = PyDict::new(py);
    let np = py.import("numpy")?;
    for (name, column) in columns {
        match column {
            csv_table::Column::Int(v) => dict.set_item(name, PyArray1::from_vec(py, v))?,
            csv_table::Column::Float(v) => dict.set_item(name, PyArray1::from_vec(py, v))?,
            csv_table::Column::Text(v) => {
                dict.set_item(name, np.call_method1("array", (PyList::new(py, v)?, "U"))?)?
            }
        }
    }
    Ok(dict)
}

/// The largest integer below which every integer is a float64 exactly.
const EXACT_F64: u64 = 1 << 53;

/// An integer or bool column: counts (uint32) when every value fits one, else float64 (every
/// value exact: |x| <= 2^53), as the writers hold floats, counts and text only.
fn integer_column(name: &str, array: &Bound<'_, PyAny>, kind: &str) -> PyResult<Column> {
    // uint64 values beyond i64::MAX would wrap in int64: the unsigned ones as uint64
    let (values, negative): (Vec<u64>, Vec<bool>) = if kind == "u" {
        let a = array.call_method1("astype", ("uint64",))?;
        let a: PyArrayLike1<'_, u64, AllowTypeChange> = a.extract()?;
        a.as_array().iter().map(|&x| (x, false)).unzip()
    } else {
        let a = array.call_method1("astype", ("int64",))?;
        let a: PyArrayLike1<'_, i64, AllowTypeChange> = a.extract()?;
        a.as_array()
            .iter()
            .map(|&x| (x.unsigned_abs(), x < 0))
            .unzip()
    };
    if !negative.contains(&true) && values.iter().all(|&x| x <= u64::from(u32::MAX)) {
        return Ok(Column::U32(values.iter().map(|&x| x as u32).collect()));
    }
    let mut out = Vec::with_capacity(values.len());
    for (&x, &neg) in values.iter().zip(&negative) {
        if x > EXACT_F64 {
            let shown = if neg { format!("-{x}") } else { x.to_string() };
            return Err(value_error(format!(
                "column `{name}`: {shown} is neither an unsigned 32-bit count nor exact as a \
                 float64 (|x| <= 2^53); convert the column to float first"
            )));
        }
        out.push(if neg { -(x as f64) } else { x as f64 });
    }
    Ok(Column::F64(out))
}

/// One 1-D column from an array-like: integer and bool dtypes as uint32 (float64 when a value
/// is negative or beyond 2^32 − 1), floats as float64, strings as text.
fn column(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Column> {
    let np = value.py().import("numpy")?;
    let array = np.call_method1("asarray", (value,))?;
    let ndim: usize = array.getattr("ndim")?.extract()?;
    if ndim != 1 {
        return Err(value_error(format!(
            "column `{name}` must be a 1-D array, got {ndim} dimensions"
        )));
    }
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    match kind.as_str() {
        "b" | "i" | "u" => integer_column(name, &array, &kind),
        "f" => {
            let array = array.call_method1("astype", ("float64",))?;
            let a: PyArrayLike1<'_, f64, AllowTypeChange> = array.extract()?;
            Ok(Column::F64(a.as_array().iter().copied().collect()))
        }
        _ => {
            let items: Vec<Bound<'_, PyAny>> = array.call_method0("tolist")?.extract()?;
            let text = items
                .iter()
                .map(|x| x.str().map(|s| s.to_string()))
                .collect::<PyResult<Vec<String>>>()?;
            Ok(Column::Text(text))
        }
    }
}

/// Write columns to `.csv`, `.vtu` or `.npz` by the extension, see `sphmoments.write`.
#[pyfunction]
pub fn write(py: Python<'_>, path: PathBuf, columns: &Bound<'_, PyDict>) -> PyResult<Vec<String>> {
    let mut table = Table::default();
    for (key, value) in columns.iter() {
        let name: String = key
            .extract()
            .map_err(|_| value_error("column names must be strings"))?;
        if name == "matrix" {
            continue; // the m{i}{j} columns hold the same entries
        }
        let c = column(&name, &value)?;
        if let Some(n) = table.columns.first().map(Column::len)
            && c.len() != n
        {
            return Err(value_error(format!(
                "column `{name}` has {} rows, `{}` has {n}",
                c.len(),
                table.names[0]
            )));
        }
        table.push(name, c);
    }
    if table.columns.is_empty() {
        return Err(value_error("no columns to write"));
    }
    py.detach(|| io::write_table(&path, &table.view()))
        .map_err(to_py)
}
