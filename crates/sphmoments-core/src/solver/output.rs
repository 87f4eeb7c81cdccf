//! Snapshots: one table per output time with position, velocity, pressure, density, the wall
//! flag, mass, support radius h_a and refinement level and, on fluid particles, every moments diagnostic and the criterion flags.
//!
//! The moments of the fluid particles are summed over fluid and wall particles together (walls
//! complete the kernel support, so only the free surface truncates it); wall rows carry NaN
//! diagnostics and zero flags, and are not computed. Snapshots are written by [`write_snapshot`] (VTU), the one place that picks the format;
//! the run writes them from [`in_id_order`], one row per particle in ascending id.

use super::particles::Particles;
use crate::error::Error;
use crate::io::{Column, Table};
use crate::kernel::Kernel;
use crate::moments::{self, Diagnostics};
use std::path::{Path, PathBuf};

/// A copy of the particles in ascending id, the order in which snapshots are written: the
/// solver keeps its particles in the cell list's order ([`crate::neighbors::CellList`]), which
/// changes as they move, so a file in id order lists the same particle on the same row at every
/// output, and the moments computed on the copy ([`diagnostics`]) visit each particle's
/// neighbours in an order fixed by positions and ids alone.
pub fn in_id_order<const D: usize>(p: &Particles<D>) -> Particles<D> {
    let mut order: Vec<u32> = (0..p.len() as u32).collect();
    order.sort_unstable_by_key(|&a| p.id[a as usize]);
    let mut copy = p.clone();
    if order.iter().enumerate().any(|(s, &a)| s != a as usize) {
        copy.permute(&order, &mut Particles::default());
    }
    copy
}

/// Per-particle flags of the run-time criterion (fluid rows; walls 0).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Flags {
    /// 1 for free-surface (edge) particles.
    pub surface: Vec<u32>,
    /// 1 for particles marked for refinement.
    pub refine: Vec<u32>,
    /// 1 for particles well inside the bulk band (candidates for coarsening).
    pub coarsen: Vec<u32>,
}

/// Moments diagnostics of the fluid particles (volumes m/ρ) with the run's kernel shape and each
/// particle's support radius, summed over fluid and wall particles
/// ([`moments::compute_variable_rows`]: pairs use h_ab = (h_a + h_b)/2; with every h_a equal,
/// the rows of [`moments::compute`] bit for bit). The result holds a row per particle; the wall
/// rows, which no output uses, are NaN (n_h 0) and not computed.
pub fn diagnostics<const D: usize>(
    p: &Particles<D>,
    kernel: &Kernel<D>,
) -> Result<Diagnostics, Error> {
    let volumes: Vec<f64> = (0..p.len()).map(|a| p.mass[a] / p.density[a]).collect();
    let fluid: Vec<usize> = (0..p.len()).filter(|&a| !p.is_wall[a]).collect();
    let (h, kind) = (&p.support_radius, kernel.kind());
    let sub = moments::compute_variable_rows(&p.position, &volumes, h, kind, false, &fluid)?;
    Ok(spread::<D>(&sub, &fluid, p.len()))
}

/// The diagnostics `sub` of the particles `rows` as rows of a set of `n` particles, the others
/// NaN (n_h 0).
/// The diagnostics `sub` of the rows `rows` of a set of `n` particles placed at those rows
/// (NaN, and no neighbours, elsewhere).
pub fn spread<const D: usize>(sub: &Diagnostics, rows: &[usize], n: usize) -> Diagnostics {
    let side = (D + 1) * (D + 1);
    let column = |v: &[f64]| {
        let mut out = vec![f64::NAN; n];
        for (k, &a) in rows.iter().enumerate() {
            out[a] = v[k];
        }
        out
    };
    let mut m = vec![f64::NAN; n * side];
    for (k, &a) in rows.iter().enumerate() {
        m[a * side..(a + 1) * side].copy_from_slice(&sub.m[k * side..(k + 1) * side]);
    }
    let mut n_h = vec![0; n];
    for (k, &a) in rows.iter().enumerate() {
        n_h[a] = sub.n_h[k];
    }
    Diagnostics {
        dim: D,
        m,
        det_err: column(&sub.det_err),
        sum_r: column(&sub.sum_r),
        n_h,
        lambda_min: column(&sub.lambda_min),
        det_err_con: sub.det_err_con.as_deref().map(column),
        mean_offset: sub.mean_offset.as_deref().map(column),
    }
}

/// The run-time criterion: [`crate::criterion::classify`] with its default parameters (the
/// paper's Sec. III-D), applied to the fluid rows of `diag` (computed over fluid and walls, so
/// the walls complete the support); `h` is the support radius (m). With mixed resolution
/// (diagnostics carrying the volume-weighted offsets), [`crate::criterion::classify_variable`]
/// with each particle's h_a and V_a = m_a/ρ_a.
pub fn criterion_flags<const D: usize>(
    p: &Particles<D>,
    diag: &Diagnostics,
    h: f64,
) -> Result<Flags, Error> {
    criterion_flags_of_part(p, diag, h, None)
}

/// [`criterion_flags`] of one part of a uniform set (a distributed run's rank), the robust
/// statistics taken over all parts by `stats` (the same flags as over the whole set).
pub fn criterion_flags_of_part<const D: usize>(
    p: &Particles<D>,
    diag: &Diagnostics,
    h: f64,
    stats: Option<&dyn crate::criterion::StatSource>,
) -> Result<Flags, Error> {
    let fluid: Vec<usize> = (0..p.len()).filter(|&a| !p.is_wall[a]).collect();
    let side = (D + 1) * (D + 1);
    let sub = Diagnostics {
        dim: D,
        m: fluid
            .iter()
            .flat_map(|&a| diag.m[a * side..(a + 1) * side].iter().copied())
            .collect(),
        det_err: fluid.iter().map(|&a| diag.det_err[a]).collect(),
        sum_r: fluid.iter().map(|&a| diag.sum_r[a]).collect(),
        n_h: fluid.iter().map(|&a| diag.n_h[a]).collect(),
        lambda_min: fluid.iter().map(|&a| diag.lambda_min[a]).collect(),
        det_err_con: None,
        mean_offset: diag
            .mean_offset
            .as_ref()
            .map(|o| fluid.iter().map(|&a| o[a]).collect()),
    };
    let positions: Vec<[f64; D]> = fluid.iter().map(|&a| p.position[a]).collect();
    let params = crate::criterion::Params::default();
    let c = if let Some(stats) = stats {
        if sub.mean_offset.is_some() {
            return Err(Error::InvalidInput(
                "the criterion of a part is for sets of one resolution".into(),
            ));
        }
        crate::criterion::classify_part(&positions, &sub, h, &params, stats)?
    } else if sub.mean_offset.is_some() {
        let support: Vec<f64> = fluid.iter().map(|&a| p.support_radius[a]).collect();
        let volume: Vec<f64> = fluid.iter().map(|&a| p.mass[a] / p.density[a]).collect();
        crate::criterion::classify_variable(&positions, &sub, &support, &volume, &params)?
    } else {
        crate::criterion::classify(&positions, &sub, h, &params)?
    };
    let mut flags = Flags {
        surface: vec![0; p.len()],
        refine: vec![0; p.len()],
        coarsen: vec![0; p.len()],
    };
    for (k, &a) in fluid.iter().enumerate() {
        flags.surface[a] = u32::from(c.free_surface[k]);
        flags.refine[a] = u32::from(c.refine[k]);
        flags.coarsen[a] = u32::from(c.coarsen[k]);
    }
    Ok(flags)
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
    t.push("mass", Column::F64(p.mass.clone()));
    t.push("support_radius", Column::F64(p.support_radius.clone()));
    t.push(
        "level",
        Column::U32(p.refinement.iter().map(|r| u32::from(r.level)).collect()),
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
        t.push("coarsen", Column::U32(flags.coarsen.clone()));
    }
    t
}

/// Write one snapshot of `positions` (m) with the point data `table` as `stem.vtu` (VTK XML,
/// ParaView); returns the file's path. The format is chosen here only.
pub fn write_snapshot<const D: usize>(
    stem: &Path,
    positions: &[[f64; D]],
    table: &Table,
) -> Result<PathBuf, Error> {
    let path = stem.with_extension("vtu");
    crate::io::vtk_xml::write_vtu::<D>(&path, positions, table)?;
    Ok(path)
}
