//! The `Table` of named per-particle columns, and reading a file's columns as they are
//! ([`read`]).

pub mod read;

pub use read::{read_csv_table, read_table};

use std::io::Write;

/// One column of per-particle values.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// Floating-point values.
    F64(Vec<f64>),
    /// Counts and flags.
    U32(Vec<u32>),
    /// Carried-through text (columns of an input file the tool does not interpret).
    Text(Vec<String>),
}

impl Column {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::U32(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Write row `i` in shortest round-trip form.
    pub fn write_cell(&self, i: usize, out: &mut impl Write) -> std::io::Result<()> {
        match self {
            Column::F64(v) => write!(out, "{}", v[i]),
            Column::U32(v) => write!(out, "{}", v[i]),
            Column::Text(v) => out.write_all(v[i].as_bytes()),
        }
    }
}

/// Keep the entries of `v` whose `keep` flag is true, in order (`keep` has one flag per entry).
pub fn retain_rows<T>(v: &mut Vec<T>, keep: &[bool]) {
    let mut flags = keep.iter();
    v.retain(|_| flags.next().copied().unwrap_or(false));
}

/// A table of equally long named columns (one row per particle).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names, unique.
    pub names: Vec<String>,
    /// Columns, same order as `names`.
    pub columns: Vec<Column>,
}

impl Table {
    /// Append a column. Panics if its length differs from the existing ones (programmer error).
    pub fn push(&mut self, name: impl Into<String>, column: Column) {
        if let Some(first) = self.columns.first() {
            assert_eq!(first.len(), column.len(), "column length mismatch");
        }
        self.names.push(name.into());
        self.columns.push(column);
    }

    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    /// Column by name.
    pub fn get(&self, name: &str) -> Option<&Column> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| &self.columns[i])
    }

    /// The rows whose `keep` entry is true, in order.
    pub fn select_rows(&self, keep: &[bool]) -> Table {
        fn pick<T: Clone>(v: &[T], keep: &[bool]) -> Vec<T> {
            v.iter()
                .zip(keep)
                .filter(|(_, k)| **k)
                .map(|(x, _)| x.clone())
                .collect()
        }
        Table {
            names: self.names.clone(),
            columns: self
                .columns
                .iter()
                .map(|c| match c {
                    Column::F64(v) => Column::F64(pick(v, keep)),
                    Column::U32(v) => Column::U32(pick(v, keep)),
                    Column::Text(v) => Column::Text(pick(v, keep)),
                })
                .collect(),
        }
    }
}

impl Column {
    /// True when row `i` equals one of `values` (numbers compare as numbers, so `1` matches
    /// 1.0 in a float column; other text compares exactly).
    pub fn matches(&self, i: usize, values: &[String]) -> bool {
        let num = |x: f64| {
            values
                .iter()
                .any(|v| v.trim().parse::<f64>().is_ok_and(|y| y == x))
        };
        match self {
            Column::F64(v) => num(v[i]),
            Column::U32(v) => num(f64::from(v[i])),
            Column::Text(v) => match v[i].trim().parse::<f64>() {
                Ok(x) => num(x) || values.iter().any(|s| s.trim() == v[i].trim()),
                Err(_) => values.iter().any(|s| s.trim() == v[i].trim()),
            },
        }
    }
}
