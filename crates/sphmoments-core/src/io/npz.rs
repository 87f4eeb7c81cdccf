//! NumPy `.npz` files: one 1-D array per column (`numpy.load(file)[name]`), written and read.
//!
//! Input ([`read_npz`]): arrays `x`, `y` (and `z`) of one value per particle are the positions;
//! every other numeric array of that length, 1-D or 2-D (one row per particle), is point data as
//! a VTU's (volumes, masses, densities by name). Floats, integers and booleans of either byte
//! order are read as f64. PySPH's own `.npz` dumps (pickled dicts of particle arrays) are not
//! this layout: they are refused with the route that reads them.
//!
//! Floats are `<f8`, counts `<u4`; text columns are written as `<f8` when every cell parses as a
//! number and are left out otherwise. Arrays are stored uncompressed (as `numpy.savez`). Every
//! zip entry carries the fixed modification time 1980-01-01 00:00 (the earliest a zip header can
//! hold) instead of the time of writing, so that the same table gives the same bytes.

use super::points::{Array, PointSet};
use super::view::TableView;
use super::{Table, atomic_write, progress};
use crate::error::Error;
use npyz::WriterBuilder;
use std::io::Write;
use std::path::Path;

/// Rows of one column converted to bytes at a time.
const BLOCK_ROWS: usize = 1 << 14;

/// Write every numeric column of `table` as an array of a `.npz` archive, atomically.
pub fn write_npz(path: &Path, table: &Table) -> Result<(), Error> {
    write_npz_view(path, &table.view())
}

/// Write every numeric column of a borrowed view to a `.npz` archive, atomically.
pub fn write_npz_view(path: &Path, table: &TableView) -> Result<(), Error> {
    atomic_write(path, |w| {
        let mut npz = npyz::npz::NpzWriter::new(w);
        let n = table.n_rows();
        let options = npyz::zip::write::FileOptions::default()
            .compression_method(npyz::zip::CompressionMethod::Stored)
            .last_modified_time(npyz::zip::DateTime::default())
            .large_file(n as u64 * 8 > u32::MAX as u64 / 2);
        let bar = progress::rows((n * table.columns.len()) as u64, "writing NPZ");
        let mut buf = Vec::with_capacity(BLOCK_ROWS * 8);
        for (k, (name, c)) in table.names.iter().zip(&table.columns).enumerate() {
            if !c.is_numeric() {
                continue;
            }
            let shape = [n as u64];
            // the header through npyz, the values in large blocks (the bytes npyz writes)
            let z = if c.is_integer() {
                npz.array::<u32>(name, options)?
                    .default_dtype()
                    .shape(&shape)
                    .write_header_only()?
            } else {
                npz.array::<f64>(name, options)?
                    .default_dtype()
                    .shape(&shape)
                    .write_header_only()?
            };
            for start in (0..n).step_by(BLOCK_ROWS) {
                buf.clear();
                c.extend_le_bytes(start..(start + BLOCK_ROWS).min(n), &mut buf);
                z.write_all(&buf)?;
            }
            bar.set_position(((k + 1) * n) as u64);
        }
        bar.finish_and_clear();
        npz.zip_writer().finish().map_err(std::io::Error::other)?;
        Ok(())
    })
}

/// The message of an `.npz` that is not one of 1-D arrays per particle.
fn not_columns(path: &Path, why: &str) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line: 0,
        column: String::new(),
        message: format!(
            "{why}: expected a NumPy .npz of numeric arrays, one value per particle, with `x` and `y` (a PySPH dump is read by the Python package's sphmoments.read_pysph, or converted to .vtu by `pysph dump_vtk`)"
        ),
    }
}

/// The values of one array as f64 (row-major), with its shape.
fn values<R: std::io::Read>(file: npyz::NpyFile<R>) -> Result<(Vec<u64>, Vec<f64>), String> {
    let shape = file.shape().to_vec();
    let fortran = file.order() == npyz::Order::Fortran;
    let npyz::DType::Plain(t) = file.dtype() else {
        return Err("a structured array".into());
    };
    let code = t.to_string();
    let kind = code.chars().nth(1).unwrap_or(' ');
    let io = |e: std::io::Error| e.to_string();
    // every numeric element type read as itself, then widened to f64
    macro_rules! widened {
        ($t:ty) => {
            file.into_vec::<$t>()
                .map_err(io)?
                .into_iter()
                .map(|x| x as f64)
                .collect()
        };
    }
    let v: Vec<f64> = match (kind, t.size_field()) {
        ('f', 8) => file.into_vec::<f64>().map_err(io)?,
        ('f', 4) => widened!(f32),
        ('i', 8) => widened!(i64),
        ('i', 4) => widened!(i32),
        ('u', 8) => widened!(u64),
        ('u', 4) => widened!(u32),
        ('u', 1) => widened!(u8),
        ('b', 1) => file
            .into_vec::<bool>()
            .map_err(io)?
            .into_iter()
            .map(|b| f64::from(u8::from(b)))
            .collect(),
        _ => return Err(format!("dtype {code} is not numeric")),
    };
    if fortran && shape.len() == 2 {
        let (n, k) = (shape[0] as usize, shape[1] as usize);
        let mut row = vec![0.0; v.len()];
        for p in 0..n {
            for c in 0..k {
                row[p * k + c] = v[c * n + p];
            }
        }
        return Ok((shape, row));
    }
    Ok((shape, v))
}

/// Read a `.npz` of particle columns (module docs) as points and point data.
pub fn read_npz(path: &Path) -> Result<PointSet, Error> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut archive = npyz::npz::NpzArchive::new(std::io::BufReader::new(file))
        .map_err(|e| not_columns(path, &format!("not a readable .npz ({e})")))?;
    // the arrays in the archive's order (npyz's `array_names` follows a hash map's)
    let mut names = Vec::new();
    let zip = archive.zip_archive();
    for i in 0..zip.len() {
        let entry = zip
            .by_index(i)
            .map_err(|e| not_columns(path, &format!("not a readable .npz ({e})")))?;
        if let Some(name) = npyz::npz::array_name_from_file_name(entry.name()) {
            names.push(name.to_owned());
        }
    }
    let mut arrays: Vec<(String, Vec<u64>, Vec<f64>)> = Vec::with_capacity(names.len());
    for name in names {
        let file = archive
            .by_name(&name)
            .map_err(|e| not_columns(path, &format!("array `{name}` ({e})")))?
            .ok_or_else(|| not_columns(path, &format!("array `{name}` missing")))?;
        let (shape, v) =
            values(file).map_err(|why| not_columns(path, &format!("array `{name}`: {why}")))?;
        arrays.push((name, shape, v));
    }
    let column = |axis: &str| {
        arrays
            .iter()
            .find(|a| a.0 == axis && a.1.len() == 1)
            .map(|a| a.2.clone())
    };
    let (Some(x), Some(y)) = (column("x"), column("y")) else {
        return Err(not_columns(path, "no 1-D arrays `x` and `y`"));
    };
    let n = x.len();
    let z = column("z").unwrap_or_else(|| vec![0.0; n]);
    if y.len() != n || z.len() != n {
        return Err(not_columns(path, "`x`, `y` and `z` differ in length"));
    }
    let points = (0..n).map(|p| [x[p], y[p], z[p]]).collect();
    let mut out = Vec::new();
    for (name, shape, v) in arrays {
        if ["x", "y", "z"].contains(&name.as_str()) && shape.len() == 1 {
            continue;
        }
        let ok = shape.first() == Some(&(n as u64)) && shape.len() <= 2;
        if !ok {
            return Err(not_columns(
                path,
                &format!("array `{name}` has shape {shape:?} for {n} particles"),
            ));
        }
        let components = shape.get(1).map_or(1, |&k| k as usize);
        out.push(Array {
            name,
            components,
            values: v,
        });
    }
    Ok(PointSet {
        points,
        arrays: out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::Column;

    #[test]
    fn the_same_table_gives_the_same_bytes_with_fixed_entry_times() {
        let mut table = Table::default();
        table.push("x", Column::F64(vec![0.5, -1.25, 3.0]));
        table.push("n_h", Column::U32(vec![3, 0, 7]));
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.npz"), dir.path().join("b.npz"));
        write_npz(&a, &table).unwrap();
        write_npz(&b, &table).unwrap();
        assert!(std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap());
        // the time of writing is not recorded: every entry has the zip format's earliest time
        let mut zip = npyz::zip::ZipArchive::new(std::fs::File::open(&a).unwrap()).unwrap();
        assert_eq!(zip.len(), 2);
        for i in 0..zip.len() {
            let entry = zip.by_index(i).unwrap();
            let t = entry.last_modified();
            assert_eq!(
                (
                    t.year(),
                    t.month(),
                    t.day(),
                    t.hour(),
                    t.minute(),
                    t.second()
                ),
                (1980, 1, 1, 0, 0, 0),
                "{}",
                entry.name()
            );
        }
    }

    #[test]
    fn a_written_table_reads_back_bit_for_bit() {
        let mut table = Table::default();
        table.push("x", Column::F64(vec![0.5, -1.25, 3.0]));
        table.push("y", Column::F64(vec![1e-300, 2.0, -0.0]));
        table.push("volume", Column::F64(vec![0.1, 0.2, 0.3]));
        table.push("n_h", Column::U32(vec![3, 0, 7]));
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.npz");
        write_npz(&path, &table).unwrap();
        let set = read_npz(&path).unwrap();
        assert_eq!(set.points.len(), 3);
        for p in 0..3 {
            assert_eq!(set.points[p][2], 0.0);
        }
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let xs: Vec<f64> = set.points.iter().map(|p| p[0]).collect();
        let ys: Vec<f64> = set.points.iter().map(|p| p[1]).collect();
        assert_eq!(bits(&xs), bits(&[0.5, -1.25, 3.0]));
        assert_eq!(bits(&ys), bits(&[1e-300, 2.0, -0.0]));
        let names: Vec<&str> = set.arrays.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["volume", "n_h"]);
        assert_eq!(set.arrays[1].values, [3.0, 0.0, 7.0]);
    }

    #[test]
    fn a_file_without_positions_or_not_a_zip_is_refused_with_the_pysph_route() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.npz");
        let mut table = Table::default();
        table.push("rho", Column::F64(vec![1.0]));
        write_npz(&path, &table).unwrap();
        let m = read_npz(&path).unwrap_err().to_string();
        assert!(
            m.contains("no 1-D arrays `x` and `y`") && m.contains("read_pysph"),
            "{m}"
        );
        std::fs::write(&path, b"not a zip").unwrap();
        let m = read_npz(&path).unwrap_err().to_string();
        assert!(
            m.contains("not a readable .npz") && m.contains("read_pysph"),
            "{m}"
        );
    }
}
