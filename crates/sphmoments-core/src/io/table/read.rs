//! A file's columns as they are, without choosing positions or volumes: what a script that
//! reads a particle file back wants (the Python package's `read`).
//!
//! * CSV: one column per header field, float when every cell parses as a number, else text.
//! * VTK (`.vtu`, `.vtp`, `.vtk`): the points as columns `x, y, z`, then the point-data arrays
//!   (`name`, or `name_0, name_1, …` for several components). A file whose arrays already hold
//!   `x` and `y` (sphmoments' own `.vtu` output) gets no point columns: its arrays are its table.

use super::super::points::PointSet;
use super::super::{Format, vtk_legacy, vtk_xml};
use super::{Column, Table};
use crate::error::Error;
use std::io::BufRead;
use std::path::Path;

/// Read the columns of a `.csv`, `.vtu`, `.vtp` or `.vtk` file.
pub fn read_table(path: &Path) -> Result<Table, Error> {
    if path.is_dir() {
        return Err(Error::InvalidInput(format!(
            "{}: is a directory, expected a particle file",
            path.display()
        )));
    }
    match Format::of(path) {
        Some(Format::Csv) => {
            let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
            read_csv_table(std::io::BufReader::with_capacity(1 << 20, file), path)
        }
        Some(Format::Vtu | Format::Vtp) => point_table(vtk_xml::read(path)?, path),
        Some(Format::LegacyVtk) => point_table(vtk_legacy::read(path)?, path),
        Some(Format::Npz) => point_table(super::super::npz::read_npz(path)?, path),
        _ => Err(super::super::unknown_input(
            path,
            ".csv, .vtu, .vtp, .vtk or .npz",
        )),
    }
}

fn parse_err(path: &Path, line: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line,
        column: String::new(),
        message: message.into(),
    }
}

/// Every column of a CSV (blank lines and lines starting with `#` skipped); `path` is only used
/// in messages.
pub fn read_csv_table(reader: impl BufRead, path: &Path) -> Result<Table, Error> {
    let mut names: Option<Vec<String>> = None;
    let mut cells: Vec<Vec<String>> = Vec::new();
    for (i, line) in reader.lines().enumerate() {
        let n = i + 1;
        let line = line.map_err(|e| parse_err(path, n, e.to_string()))?;
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let fields: Vec<String> = t.split(',').map(|s| s.trim().to_string()).collect();
        match &names {
            None => {
                for (k, name) in fields.iter().enumerate() {
                    if name.is_empty() {
                        return Err(parse_err(
                            path,
                            n,
                            format!("header field {} is empty", k + 1),
                        ));
                    }
                    if fields[..k].contains(name) {
                        return Err(parse_err(path, n, format!("duplicate column `{name}`")));
                    }
                }
                cells = vec![Vec::new(); fields.len()];
                names = Some(fields);
            }
            Some(h) if h.len() != fields.len() => {
                return Err(parse_err(
                    path,
                    n,
                    format!("{} fields, the header has {}", fields.len(), h.len()),
                ));
            }
            Some(_) => {
                for (c, f) in cells.iter_mut().zip(fields) {
                    c.push(f);
                }
            }
        }
    }
    let Some(names) = names else {
        return Err(parse_err(
            path,
            0,
            "the file is empty (expected a header line)",
        ));
    };
    let mut table = Table::default();
    for (name, col) in names.into_iter().zip(cells) {
        let numbers: Option<Vec<f64>> = col.iter().map(|s| s.parse::<f64>().ok()).collect();
        match numbers {
            Some(v) => table.push(name, Column::F64(v)),
            None => table.push(name, Column::Text(col)),
        }
    }
    Ok(table)
}

/// The points and point-data arrays of a VTK file as columns.
fn point_table(set: PointSet, path: &Path) -> Result<Table, Error> {
    set.check_arrays(path)?;
    let has = |name: &str| {
        set.arrays
            .iter()
            .any(|a| a.name == name && a.components == 1)
    };
    let mut table = Table::default();
    if !(has("x") && has("y")) {
        for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
            table.push(axis, Column::F64(set.points.iter().map(|p| p[k]).collect()));
        }
    }
    for a in set.arrays {
        if a.components == 1 {
            table.push(a.name, Column::F64(a.values));
            continue;
        }
        for c in 0..a.components {
            let col = a.values.iter().skip(c).step_by(a.components).copied();
            table.push(format!("{}_{c}", a.name), Column::F64(col.collect()));
        }
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_columns_are_numbers_or_text() {
        let text = "# comment\nx,y,name\n0,1.5,a\n\n2,3,b\n";
        let t = read_csv_table(text.as_bytes(), Path::new("t.csv")).unwrap();
        assert_eq!(t.names, ["x", "y", "name"]);
        assert_eq!(t.get("y"), Some(&Column::F64(vec![1.5, 3.0])));
        assert!(matches!(t.get("name"), Some(Column::Text(_))));
        assert!(read_csv_table("x,y\n1\n".as_bytes(), Path::new("t.csv")).is_err());
        assert!(read_csv_table("".as_bytes(), Path::new("t.csv")).is_err());
    }
}
