//! `read` of a CSV: every column in one pass over the cells, each cell parsed once, as an
//! integer literal (`12`, `-3`), else a number, else kept as text. The rules are those of the
//! core's `io::read_csv_table` (blank lines and `#` lines skipped, fields split at commas and
//! trimmed, the same header checks and messages), which gives float or text columns only.

use sphmoments_core::Error;
use std::path::Path;

/// One column's values, as far as its cells have been read.
pub enum Values {
    /// Every cell so far an integer literal.
    Int(Vec<i64>),
    /// Every cell so far a number, not all integer literals.
    Float(Vec<f64>),
    /// Some cell not a number: the cells as they are.
    Text,
}

/// A column being read: its cells (kept for a text column) and its values.
struct Reading<'a> {
    cells: Vec<&'a str>,
    values: Values,
}

impl<'a> Reading<'a> {
    fn push(&mut self, cell: &'a str) {
        let values = std::mem::replace(&mut self.values, Values::Text);
        self.values = match values {
            Values::Int(mut v) => match cell.parse::<i64>() {
                Ok(x) => {
                    v.push(x);
                    Values::Int(v)
                }
                Err(_) => match cell.parse::<f64>() {
                    Ok(x) => {
                        let mut f: Vec<f64> = v
                            .iter()
                            .zip(&self.cells)
                            .map(|(&i, c)| as_float(i, c))
                            .collect();
                        f.push(x);
                        Values::Float(f)
                    }
                    Err(_) => Values::Text,
                },
            },
            Values::Float(mut v) => match cell.parse::<f64>() {
                Ok(x) => {
                    v.push(x);
                    Values::Float(v)
                }
                Err(_) => Values::Text,
            },
            Values::Text => Values::Text,
        };
        self.cells.push(cell);
    }
}

/// The float that `literal.parse::<f64>()` gives for an integer literal whose value is `i`:
/// `i as f64` rounds to nearest, ties to even, as the correctly rounded parse does; only the
/// sign of a zero (`-0`) is not in `i`.
fn as_float(i: i64, literal: &str) -> f64 {
    if i == 0 && literal.starts_with('-') {
        -0.0
    } else {
        i as f64
    }
}

/// A CSV column read by `read_csv`.
pub enum Column {
    Int(Vec<i64>),
    Float(Vec<f64>),
    Text(Vec<String>),
}

fn parse_err(path: &Path, line: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line,
        column: String::new(),
        message: message.into(),
    }
}

/// The columns of the CSV `path`, by header name in file order.
pub fn read_csv(path: &Path) -> Result<Vec<(String, Column)>, Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    columns(&bytes, path)
}

/// The columns of CSV text; `path` is only used in messages.
pub fn columns(bytes: &[u8], path: &Path) -> Result<Vec<(String, Column)>, Error> {
    let mut names: Option<Vec<String>> = None;
    let mut reading: Vec<Reading<'_>> = Vec::new();
    let mut cells: Vec<&str> = Vec::new(); // one line's fields
    let mut rest = bytes;
    let mut n = 0;
    while !rest.is_empty() {
        n += 1;
        let (line, next) = match rest.iter().position(|&b| b == b'\n') {
            Some(k) => (&rest[..k], &rest[k + 1..]),
            None => (rest, &rest[rest.len()..]),
        };
        rest = next;
        let line = std::str::from_utf8(line)
            .map_err(|_| parse_err(path, n, "stream did not contain valid UTF-8"))?;
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        match &names {
            None => {
                let fields: Vec<String> = t.split(',').map(|s| s.trim().to_string()).collect();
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
                reading = (0..fields.len())
                    .map(|_| Reading {
                        cells: Vec::new(),
                        values: Values::Int(Vec::new()),
                    })
                    .collect();
                names = Some(fields);
            }
            Some(h) => {
                cells.clear();
                cells.extend(t.split(',').map(str::trim));
                if cells.len() != h.len() {
                    return Err(parse_err(
                        path,
                        n,
                        format!("{} fields, the header has {}", cells.len(), h.len()),
                    ));
                }
                for (col, &cell) in reading.iter_mut().zip(&cells) {
                    col.push(cell);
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
    Ok(names
        .into_iter()
        .zip(reading)
        .map(|(name, col)| {
            let column = match col.values {
                // a column without rows is a float column, as the core reads it
                Values::Int(v) if v.is_empty() => Column::Float(Vec::new()),
                Values::Int(v) => Column::Int(v),
                Values::Float(v) => Column::Float(v),
                Values::Text => Column::Text(col.cells.iter().map(|c| c.to_string()).collect()),
            };
            (name, column)
        })
        .collect())
}
