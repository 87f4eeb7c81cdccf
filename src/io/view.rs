//! Borrowed, non-copying views of per-particle columns.
//!
//! A [`TableView`] names slices of data that already exist elsewhere (a [`Table`], the fields of
//! a diagnostics struct, interleaved matrix entries, the components of `[f64; D]` positions), so
//! writers can stream 10⁷-particle outputs without first copying every column.

use super::{Column, Table};
use std::io::Write;

/// One column, borrowed.
#[derive(Clone, Copy, Debug)]
pub enum ColumnView<'a> {
    /// Floating-point values.
    F64(&'a [f64]),
    /// Counts and flags.
    U32(&'a [u32]),
    /// Text (written as a number where every cell parses as one, see [`ColumnView::is_numeric`]).
    Text(&'a [String]),
    /// Values `data[offset + k·stride]` for k = 0, 1, … (interleaved data such as the (d+1)²
    /// matrix entries of each particle or the components of `[f64; D]` positions).
    Strided {
        /// The interleaved values.
        data: &'a [f64],
        /// Index of the first value.
        offset: usize,
        /// Distance between consecutive values (≥ 1).
        stride: usize,
    },
    /// The row numbers 0, 1, …, n − 1.
    Index(usize),
}

impl ColumnView<'_> {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match *self {
            ColumnView::F64(v) => v.len(),
            ColumnView::U32(v) => v.len(),
            ColumnView::Text(v) => v.len(),
            ColumnView::Strided {
                data,
                offset,
                stride,
            } => (data.len().saturating_sub(offset)).div_ceil(stride.max(1)),
            ColumnView::Index(n) => n,
        }
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// True for integer columns (written as `UInt32` to VTK and `<u4` to NumPy).
    pub fn is_integer(&self) -> bool {
        matches!(self, ColumnView::U32(_) | ColumnView::Index(_))
    }

    /// True when every row has a numeric value (always, except for text cells that do not parse
    /// as a number).
    pub fn is_numeric(&self) -> bool {
        match self {
            ColumnView::Text(v) => v.iter().all(|s| s.trim().parse::<f64>().is_ok()),
            _ => true,
        }
    }

    /// Row `i` as a number (NaN for a text cell that is not a number).
    pub fn f64_at(&self, i: usize) -> f64 {
        match *self {
            ColumnView::F64(v) => v[i],
            ColumnView::U32(v) => f64::from(v[i]),
            ColumnView::Text(v) => v[i].trim().parse().unwrap_or(f64::NAN),
            ColumnView::Strided {
                data,
                offset,
                stride,
            } => data[offset + i * stride],
            ColumnView::Index(_) => i as f64,
        }
    }

    /// Row `i` as an unsigned integer (integer columns only; 0 otherwise).
    pub fn u32_at(&self, i: usize) -> u32 {
        match *self {
            ColumnView::U32(v) => v[i],
            ColumnView::Index(_) => i as u32,
            _ => 0,
        }
    }

    /// Write row `i` as CSV text (floats in shortest round-trip form).
    pub fn write_cell(&self, i: usize, out: &mut impl Write) -> std::io::Result<()> {
        match *self {
            ColumnView::U32(v) => write!(out, "{}", v[i]),
            ColumnView::Index(_) => write!(out, "{i}"),
            ColumnView::Text(v) => out.write_all(v[i].as_bytes()),
            _ => write!(out, "{}", self.f64_at(i)),
        }
    }
}

impl<'a> From<&'a Column> for ColumnView<'a> {
    fn from(c: &'a Column) -> Self {
        match c {
            Column::F64(v) => ColumnView::F64(v),
            Column::U32(v) => ColumnView::U32(v),
            Column::Text(v) => ColumnView::Text(v),
        }
    }
}

/// Named borrowed columns of equal length.
#[derive(Clone, Debug, Default)]
pub struct TableView<'a> {
    /// Column names, unique.
    pub names: Vec<String>,
    /// Columns, same order as `names`.
    pub columns: Vec<ColumnView<'a>>,
}

impl<'a> TableView<'a> {
    /// Append a column. Panics if its length differs from the existing ones (programmer error).
    pub fn push(&mut self, name: impl Into<String>, column: ColumnView<'a>) {
        if let Some(first) = self.columns.first() {
            assert_eq!(first.len(), column.len(), "column length mismatch");
        }
        self.names.push(name.into());
        self.columns.push(column);
    }

    /// Append every column of `table` whose name is not present yet.
    pub fn extend_from(&mut self, table: &'a Table) {
        for (name, col) in table.names.iter().zip(&table.columns) {
            if !self.names.contains(name) {
                self.push(name.clone(), col.into());
            }
        }
    }

    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.columns.first().map_or(0, ColumnView::len)
    }

    /// The names of the columns that cannot be written as numbers (text that does not parse).
    pub fn non_numeric(&self) -> Vec<&str> {
        self.names
            .iter()
            .zip(&self.columns)
            .filter(|(_, c)| !c.is_numeric())
            .map(|(n, _)| n.as_str())
            .collect()
    }
}

impl Table {
    /// A borrowed view of every column.
    pub fn view(&self) -> TableView<'_> {
        TableView {
            names: self.names.clone(),
            columns: self.columns.iter().map(ColumnView::from).collect(),
        }
    }
}

/// Component `k` of `[f64; D]` positions as a column, without copying.
pub fn component<const D: usize>(positions: &[[f64; D]], k: usize) -> ColumnView<'_> {
    ColumnView::Strided {
        data: positions.as_flattened(),
        offset: k,
        stride: D,
    }
}

/// Write a view as CSV (header, one row per particle) to any writer.
pub fn write_csv_to(w: &mut impl Write, table: &TableView) -> std::io::Result<()> {
    writeln!(w, "{}", table.names.join(","))?;
    let n = table.n_rows();
    let bar = super::progress::rows(n as u64, "writing CSV");
    for i in 0..n {
        for (k, c) in table.columns.iter().enumerate() {
            if k > 0 {
                w.write_all(b",")?;
            }
            c.write_cell(i, w)?;
        }
        w.write_all(b"\n")?;
        if i % super::progress::STEP == 0 {
            bar.set_position(i as u64);
        }
    }
    bar.finish_and_clear();
    Ok(())
}
