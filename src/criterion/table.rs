//! The classification as output columns.

use super::Classification;
use crate::io::{Column, Table};

fn flags(v: &[bool]) -> Column {
    Column::U32(v.iter().map(|&b| b as u32).collect())
}

impl Classification {
    /// Append `free_surface, low_resolution, nonuniform, refine` (0/1), the scores
    /// `surface_score, low_resolution_score, nonuniform_score`, and, when both surface methods
    /// ran, `free_surface_paper, free_surface_marrone, surface_score_paper, surface_score_marrone`.
    pub fn append_to(&self, table: &mut Table) {
        table.push("free_surface", flags(&self.free_surface));
        table.push("low_resolution", flags(&self.low_resolution));
        table.push("nonuniform", flags(&self.nonuniform));
        table.push("refine", flags(&self.refine));
        table.push("surface_score", Column::F64(self.surface_score.clone()));
        table.push(
            "low_resolution_score",
            Column::F64(self.low_resolution_score.clone()),
        );
        table.push(
            "nonuniform_score",
            Column::F64(self.nonuniform_score.clone()),
        );
        if let (Some(p), Some(m)) = (&self.paper, &self.marrone) {
            table.push("free_surface_paper", flags(&p.flag));
            table.push("free_surface_marrone", flags(&m.flag));
            table.push("surface_score_paper", Column::F64(p.score.clone()));
            table.push("surface_score_marrone", Column::F64(m.score.clone()));
        }
    }

    /// Number of particles with each flag: (free_surface, low_resolution, nonuniform, refine).
    pub fn counts(&self) -> [usize; 4] {
        let c = |v: &[bool]| v.iter().filter(|&&b| b).count();
        [
            c(&self.free_surface),
            c(&self.low_resolution),
            c(&self.nonuniform),
            c(&self.refine),
        ]
    }
}
