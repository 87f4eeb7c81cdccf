//! The moments columns of docs/conventions.md § 6 as a [`Table`].

use super::Diagnostics;
use crate::io::view::component;
use crate::io::{Column, ColumnView, Table, TableView};

const AXES: [&str; 3] = ["x", "y", "z"];

impl Diagnostics {
    /// Columns `id,x,y[,z],n_h,sum_r,det_err,lambda_min,m00,…,m{d}{d}[,det_err_con]`.
    pub fn to_table<const D: usize>(&self, positions: &[[f64; D]]) -> Table {
        assert_eq!(D, self.dim, "dimension mismatch");
        let n = self.len();
        let mut t = Table::default();
        t.push("id", Column::U32((0..n as u32).collect()));
        for k in 0..D {
            t.push(
                AXES[k],
                Column::F64(positions.iter().map(|p| p[k]).collect()),
            );
        }
        t.push("n_h", Column::U32(self.n_h.clone()));
        t.push("sum_r", Column::F64(self.sum_r.clone()));
        t.push("det_err", Column::F64(self.det_err.clone()));
        t.push("lambda_min", Column::F64(self.lambda_min.clone()));
        let nn = self.side() * self.side();
        for (k, name) in self.matrix_column_names().into_iter().enumerate() {
            t.push(
                name,
                Column::F64((0..n).map(|a| self.m[a * nn + k]).collect()),
            );
        }
        if let Some(c) = &self.det_err_con {
            t.push("det_err_con", Column::F64(c.clone()));
        }
        t
    }

    /// The same columns as [`Diagnostics::to_table`], borrowed instead of copied (for writing
    /// large outputs without doubling the memory).
    pub fn table_view<'a, const D: usize>(&'a self, positions: &'a [[f64; D]]) -> TableView<'a> {
        assert_eq!(D, self.dim, "dimension mismatch");
        let mut t = TableView::default();
        t.push("id", ColumnView::Index(self.len()));
        for k in 0..D {
            t.push(AXES[k], component(positions, k));
        }
        t.push("n_h", ColumnView::U32(&self.n_h));
        t.push("sum_r", ColumnView::F64(&self.sum_r));
        t.push("det_err", ColumnView::F64(&self.det_err));
        t.push("lambda_min", ColumnView::F64(&self.lambda_min));
        let nn = self.side() * self.side();
        for (k, name) in self.matrix_column_names().into_iter().enumerate() {
            let data = &self.m;
            t.push(
                name,
                ColumnView::Strided {
                    data,
                    offset: k,
                    stride: nn,
                },
            );
        }
        if let Some(c) = &self.det_err_con {
            t.push("det_err_con", ColumnView::F64(c));
        }
        t
    }
}
