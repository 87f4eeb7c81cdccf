//! Borrowed, non-copying views of per-particle columns.
//!
//! A [`TableView`] names slices of data that already exist elsewhere (a [`Table`], the fields of
//! a diagnostics struct, interleaved matrix entries, the components of `[f64; D]` positions), so
//! writers can stream 10⁷-particle outputs without first copying every column.

use super::{Column, Table, numfmt};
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

    /// Append the little-endian bytes of `rows` to `out`: `u32` for integer columns, `f64` for
    /// the others (NaN for text cells that are not numbers).
    pub fn extend_le_bytes(&self, rows: std::ops::Range<usize>, out: &mut Vec<u8>) {
        out.reserve(rows.len() * if self.is_integer() { 4 } else { 8 });
        match *self {
            ColumnView::F64(v) => v[rows]
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            ColumnView::U32(v) => v[rows]
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            ColumnView::Index(_) => {
                rows.for_each(|i| out.extend_from_slice(&(i as u32).to_le_bytes()))
            }
            ColumnView::Strided {
                data,
                offset,
                stride,
            } => rows.for_each(|i| out.extend_from_slice(&data[offset + i * stride].to_le_bytes())),
            ColumnView::Text(_) => {
                rows.for_each(|i| out.extend_from_slice(&self.f64_at(i).to_le_bytes()))
            }
        }
    }

    /// Write row `i` as CSV text (floats in shortest round-trip form).
    pub fn write_cell(&self, i: usize, out: &mut impl Write) -> std::io::Result<()> {
        let mut text = Vec::with_capacity(32);
        self.push_cell(i, &mut text);
        out.write_all(&text)
    }

    /// Append row `i` as CSV text to `out`: the bytes `format!("{}", value)` writes (floats in
    /// shortest round-trip form).
    #[inline]
    pub fn push_cell(&self, i: usize, out: &mut Vec<u8>) {
        match *self {
            ColumnView::U32(v) => numfmt::push_u64(out, u64::from(v[i])),
            ColumnView::Index(_) => numfmt::push_u64(out, i as u64),
            ColumnView::Text(v) => out.extend_from_slice(v[i].as_bytes()),
            _ => numfmt::push_f64(out, self.f64_at(i)),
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

/// Rows formatted per task of the CSV writer (about 0.15 MB of text for a 2D moments table).
const CSV_ROWS_PER_PIECE: usize = 512;

/// Write a view as CSV (header, one row per particle) to any writer.
///
/// Rows are formatted in parallel, in pieces of `CSV_ROWS_PER_PIECE` rows, each into its own
/// buffer; the pieces of one batch are written in order while the next batch is formatted, so
/// the bytes are those of a row-by-row writer and only two batches of text are held at a time.
pub fn write_csv_to(w: &mut (impl Write + Send), table: &TableView) -> std::io::Result<()> {
    let bar = super::progress::rows(table.n_rows() as u64, "writing CSV");
    write_csv_rows(w, table, |rows| bar.set_position(rows as u64))?;
    bar.finish_and_clear();
    Ok(())
}

/// The CSV writer of [`write_csv_to`]; `progress` is told the rows written so far.
pub(crate) fn write_csv_rows(
    w: &mut (impl Write + Send),
    table: &TableView,
    progress: impl Fn(usize),
) -> std::io::Result<()> {
    use rayon::prelude::*;
    writeln!(w, "{}", table.names.join(","))?;
    let n = table.n_rows();
    let pieces = n.div_ceil(CSV_ROWS_PER_PIECE);
    let batch = 2 * rayon::current_num_threads().max(1);
    let format = |piece: usize, buf: &mut Vec<u8>| {
        buf.clear();
        let start = piece * CSV_ROWS_PER_PIECE;
        for i in start..(start + CSV_ROWS_PER_PIECE).min(n) {
            for (k, c) in table.columns.iter().enumerate() {
                if k > 0 {
                    buf.push(b',');
                }
                c.push_cell(i, buf);
            }
            buf.push(b'\n');
        }
    };
    let format_batch = |first: usize, bufs: &mut Vec<Vec<u8>>| {
        let count = batch.min(pieces - first);
        bufs.resize_with(count, Vec::new);
        bufs.par_iter_mut()
            .enumerate()
            .for_each(|(j, buf)| format(first + j, buf));
    };
    let (mut current, mut next) = (Vec::new(), Vec::new());
    let mut first = 0;
    format_batch(first, &mut current);
    while first < pieces {
        let after = first + current.len();
        let (written, ()) = rayon::join(
            || current.iter().try_for_each(|b| w.write_all(b)),
            || {
                if after < pieces {
                    format_batch(after, &mut next);
                } else {
                    next.clear();
                }
            },
        );
        written?;
        progress((after * CSV_ROWS_PER_PIECE).min(n));
        std::mem::swap(&mut current, &mut next);
        first = after;
    }
    Ok(())
}
