//! Snapshots: one table per output time with position, velocity, pressure, density, the wall
//! flag and, on fluid particles, every moments diagnostic and the criterion flags.
//!
//! The moments are computed over fluid and wall particles together (walls complete the kernel
//! support, so only the free surface truncates it); wall rows carry NaN diagnostics and zero
//! flags. Snapshots are written by [`write_snapshot`], the one place that picks the format.

use super::particles::Particles;
use crate::error::Error;
use crate::io::{Column, Table};
use crate::kernel::Kernel;
use crate::moments::{self, Diagnostics};
use std::path::{Path, PathBuf};

/// λ_min below which a particle counts as a free-surface particle (Marrone et al. 2010,
/// candidate threshold).
pub const SURFACE_LAMBDA: f64 = 0.75;

/// Deviation, in robust standard deviations (1.4826 · median absolute deviation), from the
/// median over interior particles beyond which M[0][0] or ‖Σ r_ab‖ marks a particle for
/// refinement.
pub const REFINE_SIGMAS: f64 = 3.0;

/// Per-particle flags of the run-time criterion (fluid rows; walls 0).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Flags {
    /// 1 for free-surface (edge) particles.
    pub surface: Vec<u32>,
    /// 1 for particles marked for refinement.
    pub refine: Vec<u32>,
}

/// Moments diagnostics of all particles (volumes m/ρ) with the kernel of the run.
pub fn diagnostics<const D: usize>(
    p: &Particles<D>,
    kernel: &Kernel<D>,
) -> Result<Diagnostics, Error> {
    let volumes: Vec<f64> = (0..p.len()).map(|a| p.mass[a] / p.density[a]).collect();
    moments::compute(&p.position, &volumes, kernel, false)
}

/// The run-time criterion, after the paper's Sec. III-D: edge particles are found from the
/// distance block of M_a (λ_min < [`SURFACE_LAMBDA`]) and left out; the others are compared
/// with the average: a particle whose M[0][0] or ‖Σ r_ab‖ deviates from the interior median by
/// more than [`REFINE_SIGMAS`] robust standard deviations is marked for refinement.
pub fn criterion_flags<const D: usize>(p: &Particles<D>, diag: &Diagnostics) -> Flags {
    let n = p.len();
    let fluid = |a: usize| !p.is_wall[a];
    let surface: Vec<u32> = (0..n)
        .map(|a| u32::from(fluid(a) && diag.lambda_min[a] < SURFACE_LAMBDA))
        .collect();
    let interior = |a: usize| fluid(a) && surface[a] == 0;
    let m00: Vec<f64> = (0..n).map(|a| diag.m(a, 0, 0)).collect();
    let (m_med, m_sig) = robust(&m00, interior);
    let (r_med, r_sig) = robust(&diag.sum_r, interior);
    let refine = (0..n)
        .map(|a| {
            u32::from(
                interior(a)
                    && ((m00[a] - m_med).abs() > REFINE_SIGMAS * m_sig
                        || diag.sum_r[a] - r_med > REFINE_SIGMAS * r_sig),
            )
        })
        .collect();
    Flags { surface, refine }
}

/// Median and robust standard deviation (1.4826 MAD, at least 1e-12) over the selected rows.
fn robust(values: &[f64], select: impl Fn(usize) -> bool) -> (f64, f64) {
    let mut v: Vec<f64> = (0..values.len())
        .filter(|&a| select(a))
        .map(|a| values[a])
        .collect();
    if v.is_empty() {
        return (0.0, 1e-12);
    }
    v.sort_by(f64::total_cmp);
    let med = v[v.len() / 2];
    let mut dev: Vec<f64> = v.iter().map(|x| (x - med).abs()).collect();
    dev.sort_by(f64::total_cmp);
    (med, (1.4826 * dev[dev.len() / 2]).max(1e-12))
}

/// The snapshot table: id, position, velocity, pressure, density, wall, then (if given) the
/// moments columns of fluid rows and the flags.
pub fn snapshot_table<const D: usize>(
    p: &Particles<D>,
    moments: Option<(&Diagnostics, &Flags)>,
) -> Table {
    let axes = ["x", "y", "z"];
    let mut t = Table::default();
    t.push("id", Column::U32(p.id.clone()));
    for d in 0..D {
        t.push(
            axes[d],
            Column::F64(p.position.iter().map(|x| x[d]).collect()),
        );
    }
    for d in 0..D {
        t.push(
            format!("v{}", axes[d]),
            Column::F64(p.velocity.iter().map(|v| v[d]).collect()),
        );
    }
    t.push("pressure", Column::F64(p.pressure.clone()));
    t.push("density", Column::F64(p.density.clone()));
    t.push(
        "wall",
        Column::U32(p.is_wall.iter().map(|&w| u32::from(w)).collect()),
    );
    if let Some((diag, flags)) = moments {
        let fluid_f64 = |v: &dyn Fn(usize) -> f64| -> Column {
            Column::F64(
                (0..p.len())
                    .map(|a| if p.is_wall[a] { f64::NAN } else { v(a) })
                    .collect(),
            )
        };
        t.push(
            "n_h",
            Column::U32(
                (0..p.len())
                    .map(|a| if p.is_wall[a] { 0 } else { diag.n_h[a] })
                    .collect(),
            ),
        );
        t.push("sum_r", fluid_f64(&|a| diag.sum_r[a]));
        t.push("det_err", fluid_f64(&|a| diag.det_err[a]));
        t.push("lambda_min", fluid_f64(&|a| diag.lambda_min[a]));
        for i in 0..=D {
            for j in 0..=D {
                t.push(format!("m{i}{j}"), fluid_f64(&|a| diag.m(a, i, j)));
            }
        }
        t.push("surface", Column::U32(flags.surface.clone()));
        t.push("refine", Column::U32(flags.refine.clone()));
    }
    t
}

/// Write one snapshot as `stem` + extension; returns the file's path. The format is chosen
/// here only.
pub fn write_snapshot(stem: &Path, table: &Table) -> Result<PathBuf, Error> {
    let path = stem.with_extension("csv");
    crate::io::csv::write_table(&path, table)?;
    Ok(path)
}
