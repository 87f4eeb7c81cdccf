//! The trip home: a rank's results (the rows it owns) go back to the ranks that read them,
//! in chunks of rows and one column at a time, each chunk freed on the owner once sent, so that
//! a rank holds about one copy of its results on the way (docs/mpi.md).

use super::{Part, exchange};
use crate::criterion::{Classification, ColumnValues};
use crate::error::Error;
use crate::io::{Column, ColumnView, Table, TableView};
use crate::moments::Diagnostics;
use exchange::Particles;

impl<const D: usize> Part<'_, D> {
    /// The output rows this rank read, in id order: the moments columns of `diag` (this
    /// rank's owned rows, from [`Self::diagnostics`]) and the criterion's columns of `class`,
    /// sent home one column at a time (each column of `diag` is freed once sent), then the
    /// carried-through columns (moved out of the part). The columns of the serial output, in
    /// its order.
    pub fn home_table(
        &mut self,
        diag: Diagnostics,
        class: Option<&Classification>,
    ) -> Result<HomeRows, Error> {
        let comm = self.comm;
        let me = comm.rank();
        let home = (self.starts[me + 1] - self.starts[me]) as usize;
        let ids = self.owned_ids();
        let (positions, _) = self.main_positions();
        self.local = Particles::default();
        let matrix_names = diag.matrix_column_names();
        let nn = matrix_names.len();
        let class_columns = class.map(|c| c.columns()).unwrap_or_default();
        let Columns {
            names,
            mut sources,
            mut matrix_source,
            matrix_at,
        } = columns(&positions, diag, &class_columns);
        drop(positions);
        // zeroed buffers: their pages are only touched as the rows arrive
        let mut sinks: Vec<Column> = sources
            .iter()
            .map(|s| match s {
                Source::U(_) | Source::Flag(_) => Column::U32(vec![0; home]),
                _ => Column::F64(vec![0.0; home]),
            })
            .collect();
        let mut matrix = vec![0.0; home * nn];
        let mut seen = vec![false; home];
        let n = ids.len();
        for chunk in (0..RETURN_CHUNKS).rev() {
            let (lo, hi) = (n * chunk / RETURN_CHUNKS, n * (chunk + 1) / RETURN_CHUNKS);
            let route = comm.agree(exchange::Route::new(
                comm,
                &ids[lo..hi],
                &self.starts,
                &mut seen,
            ))?;
            for k in 0..nn {
                route.send(
                    comm,
                    |i| matrix_source[(lo + i) * nn + k].to_bits(),
                    |a, w| matrix[a * nn + k] = f64::from_bits(w),
                )?;
            }
            shrink(&mut matrix_source, lo * nn);
            for (source, sink) in sources.iter_mut().zip(&mut sinks) {
                send_column(comm, &route, source, sink, lo)?;
            }
        }
        let missing = seen.iter().filter(|&&s| !s).count();
        comm.agree(if missing > 0 {
            Err(Error::Distributed(format!(
                "rank {me} is missing {missing} of its {home} result rows"
            )))
        } else {
            Ok(())
        })?;
        let mut t = Table::default();
        let first = self.starts[me];
        t.push(
            "id",
            Column::U32((0..home as u64).map(|i| (first + i) as u32).collect()),
        );
        for (name, c) in names.into_iter().zip(sinks) {
            t.push(name, c);
        }
        let extra = std::mem::take(&mut self.extra);
        for (name, c) in extra.names.into_iter().zip(extra.columns) {
            if !t.names.contains(&name) && !matrix_names.contains(&name) {
                t.push(name, c);
            }
        }
        Ok(HomeRows {
            table: t,
            matrix,
            matrix_names,
            matrix_at,
        })
    }
}

/// The result columns in the serial order (positions, n_h, sum_r, det_err, lambda_min, the
/// cheap matrix's det_err_con, the criterion's columns), with the matrix apart: it goes in
/// after lambda_min (`matrix_at`), interleaved.
struct Columns<'a> {
    names: Vec<String>,
    sources: Vec<Source<'a>>,
    matrix_source: Vec<f64>,
    matrix_at: usize,
}

fn columns<'a, const D: usize>(
    positions: &[[f64; D]],
    diag: Diagnostics,
    class_columns: &'a [(&'static str, ColumnValues<'a>)],
) -> Columns<'a> {
    let mut names: Vec<String> = ["x", "y", "z"][..D].iter().map(|s| s.to_string()).collect();
    let mut sources: Vec<Source> = (0..D)
        .map(|k| Source::F(positions.iter().map(|p| p[k]).collect()))
        .collect();
    let Diagnostics {
        m,
        det_err,
        sum_r,
        n_h,
        lambda_min,
        det_err_con,
        ..
    } = diag;
    names.push("n_h".into());
    sources.push(Source::U(n_h));
    for (name, v) in [
        ("sum_r", sum_r),
        ("det_err", det_err),
        ("lambda_min", lambda_min),
    ] {
        names.push(name.into());
        sources.push(Source::F(v));
    }
    let matrix_at = 1 + names.len();
    if let Some(v) = det_err_con {
        names.push("det_err_con".into());
        sources.push(Source::F(v));
    }
    for (name, values) in class_columns {
        names.push(name.to_string());
        sources.push(match values {
            ColumnValues::Flag(v) => Source::Flag(v),
            ColumnValues::Score(v) => Source::Score(v),
        });
    }
    Columns {
        names,
        sources,
        matrix_source: m,
        matrix_at,
    }
}

/// Send the rows `lo..` of one column home along `route` into `sink` (its values on the owner
/// freed once sent).
fn send_column(
    comm: &super::comm::Comm,
    route: &exchange::Route,
    source: &mut Source,
    sink: &mut Column,
    lo: usize,
) -> Result<(), Error> {
    match (source, sink) {
        (Source::F(v), Column::F64(out)) => {
            route.send(
                comm,
                |i| v[lo + i].to_bits(),
                |a, w| out[a] = f64::from_bits(w),
            )?;
            shrink(v, lo);
        }
        (Source::U(v), Column::U32(out)) => {
            route.send(comm, |i| u64::from(v[lo + i]), |a, w| out[a] = w as u32)?;
            shrink(v, lo);
        }
        (Source::Flag(v), Column::U32(out)) => {
            route.send(comm, |i| u64::from(v[lo + i]), |a, w| out[a] = w as u32)?;
        }
        (Source::Score(v), Column::F64(out)) => {
            route.send(
                comm,
                |i| v[lo + i].to_bits(),
                |a, w| out[a] = f64::from_bits(w),
            )?;
        }
        _ => unreachable!("each sink has its source's type"),
    }
    Ok(())
}

/// Result rows go home in this many chunks of rows (each freed on the owner once sent).
const RETURN_CHUNKS: usize = 8;

/// A result column on its owner.
enum Source<'a> {
    F(Vec<f64>),
    U(Vec<u32>),
    Flag(&'a [bool]),
    Score(&'a [f64]),
}

/// Keep the first `n` values and give the rest of the memory back.
fn shrink<T>(v: &mut Vec<T>, n: usize) {
    v.truncate(n);
    v.shrink_to_fit();
}

/// A rank's output rows: the table, with the (d+1)² matrix entries kept interleaved (as the
/// diagnostics hold them) and shown as columns by [`HomeRows::view`].
#[derive(Clone, Debug, Default)]
pub struct HomeRows {
    table: Table,
    matrix: Vec<f64>,
    matrix_names: Vec<String>,
    matrix_at: usize,
}

impl HomeRows {
    /// The columns of the serial output, in its order.
    pub fn view(&self) -> TableView<'_> {
        let mut v = TableView::default();
        let nn = self.matrix_names.len();
        for (k, (name, c)) in self.table.names.iter().zip(&self.table.columns).enumerate() {
            if k == self.matrix_at {
                self.push_matrix(&mut v, nn);
            }
            v.push(name.clone(), c.into());
        }
        if self.matrix_at >= self.table.names.len() {
            self.push_matrix(&mut v, nn);
        }
        v
    }

    fn push_matrix<'a>(&'a self, v: &mut TableView<'a>, nn: usize) {
        for (k, name) in self.matrix_names.iter().enumerate() {
            v.push(
                name.clone(),
                ColumnView::Strided {
                    data: &self.matrix,
                    offset: k,
                    stride: nn,
                },
            );
        }
    }
}
