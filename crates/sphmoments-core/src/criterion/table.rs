//! The classification as named output columns, in the order `sphmoments classify` writes them.
//! No file format here: the caller turns the values into its own table (the CLI into an
//! `io::Table`), so the criterion imports no I/O.

use super::Classification;

/// The values of one output column (borrowed from the [`Classification`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ColumnValues<'a> {
    /// A per-particle flag (written 0/1).
    Flag(&'a [bool]),
    /// A per-particle score (dimensionless).
    Score(&'a [f64]),
}

impl Classification {
    /// The output columns: the flags `free_surface, low_resolution, nonuniform, refine, coarsen`,
    /// the scores `surface_score, low_resolution_score, nonuniform_score`, and, when both surface
    /// methods ran, `free_surface_paper, free_surface_marrone, surface_score_paper,
    /// surface_score_marrone`.
    pub fn columns(&self) -> Vec<(&'static str, ColumnValues<'_>)> {
        use ColumnValues::{Flag, Score};
        let mut out = vec![
            ("free_surface", Flag(&self.free_surface)),
            ("low_resolution", Flag(&self.low_resolution)),
            ("nonuniform", Flag(&self.nonuniform)),
            ("refine", Flag(&self.refine)),
            ("coarsen", Flag(&self.coarsen)),
            ("surface_score", Score(&self.surface_score)),
            ("low_resolution_score", Score(&self.low_resolution_score)),
            ("nonuniform_score", Score(&self.nonuniform_score)),
        ];
        if let (Some(p), Some(m)) = (&self.paper, &self.marrone) {
            out.extend([
                ("free_surface_paper", Flag(&p.flag)),
                ("free_surface_marrone", Flag(&m.flag)),
                ("surface_score_paper", Score(&p.score)),
                ("surface_score_marrone", Score(&m.score)),
            ]);
        }
        out
    }

    /// Number of particles with each flag, named like its column: free_surface,
    /// low_resolution, nonuniform, refine, coarsen.
    pub fn counts(&self) -> [(&'static str, usize); 5] {
        let c = |v: &[bool]| v.iter().filter(|&&b| b).count();
        [
            ("free_surface", c(&self.free_surface)),
            ("low_resolution", c(&self.low_resolution)),
            ("nonuniform", c(&self.nonuniform)),
            ("refine", c(&self.refine)),
            ("coarsen", c(&self.coarsen)),
        ]
    }
}
