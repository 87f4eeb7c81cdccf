//! `run --pieces`: each rank writes its particles of a snapshot as one `.vtu` piece, under one
//! `.pvtu` index that rank 0 writes (and the `.pvd` series lists), so that no rank holds all
//! particles nor computes all moments.
//!
//! A piece holds the rank's own particles in id order, with the single-process snapshot's
//! columns: the moments of its fluid particles are computed over its own and ghost particles on
//! the cell grid of all particles for the radius h
//! ([`crate::moments::compute_variable_rows_on_grid`]), and the criterion's medians and spreads
//! over all ranks ([`crate::distributed::select::GlobalStats`]). Read together and ordered by
//! id, the pieces are the single-process snapshot's rows, value for value.

use super::halo::CurveHalo;
use crate::case::Case;
use crate::distributed::Comm;
use crate::distributed::select::GlobalStats;
use crate::error::Error;
use crate::io::pvtu;
use crate::solver::halo::Halo;
use crate::solver::run_files::Run;
use crate::solver::{Particles, Solver, output};
use std::path::Path;
use std::time::Instant;

/// This rank's own particles in id order, and the same with its ghosts (in id order), with the
/// places of the own fluid particles in the latter.
fn by_id<const D: usize>(
    p: &Particles<D>,
    owned: &[bool],
) -> (Particles<D>, Particles<D>, Vec<usize>) {
    let mut order: Vec<u32> = (0..p.len() as u32).collect();
    order.sort_unstable_by_key(|&a| p.id[a as usize]);
    let mut all = p.clone();
    all.permute(&order, &mut Particles::default());
    let own: Vec<bool> = order.iter().map(|&a| owned[a as usize]).collect();
    let rows: Vec<usize> = (0..all.len())
        .filter(|&a| own[a] && !all.is_wall[a])
        .collect();
    let mut mine = all.clone();
    mine.retain(&own);
    (mine, all, rows)
}

/// Write snapshot `run.next_output` as pieces (collective); rank 0 adds it to the series.
pub(super) fn write<const D: usize>(
    comm: &Comm,
    case: &Case,
    solver: &Solver<D>,
    halo: &CurveHalo<'_, D>,
    run: &mut Run,
    out: &Path,
) -> Result<(), Error> {
    let t0 = Instant::now();
    let (mine, all, rows) = by_id(&solver.particles, halo.owned());
    let kernel = solver.kernel();
    let h = kernel.support_radius();
    let moments = if case.file.output.moments {
        let grid = super::halo::global_grid(comm, &mine.position, h)?;
        let volumes: Vec<f64> = (0..all.len())
            .map(|a| all.mass[a] / all.density[a])
            .collect();
        let sub = comm.agree(crate::moments::compute_variable_rows_on_grid(
            &all.position,
            &volumes,
            &all.support_radius,
            kernel.kind(),
            false,
            &rows,
            grid,
        ))?;
        let fluid: Vec<usize> = (0..mine.len()).filter(|&a| !mine.is_wall[a]).collect();
        let diag = output::spread::<D>(&sub, &fluid, mine.len());
        let stats = GlobalStats { comm };
        let flags = comm.agree(output::criterion_flags_of_part(
            &mine,
            &diag,
            h,
            Some(&stats),
        ))?;
        Some((diag, flags))
    } else {
        None
    };
    let t1 = Instant::now();
    let table = output::snapshot_table(&mine, moments.as_ref().map(|(d, f)| (d, f)));
    let name = format!("snapshot_{:04}.pvtu", run.next_output);
    let index = out.join(&name);
    let piece = pvtu::piece_path(&index, comm.rank());
    comm.agree(crate::io::vtk_xml::write_vtu::<D>(
        &piece,
        &mine.position,
        &table,
    ))?;
    let r = if comm.is_root() {
        pvtu::write_index(&index, &table.view(), comm.size()).and_then(|()| {
            run.snapshots.push((solver.time, name));
            crate::solver::probes::write_with_series(case, &run.probe_rows, &run.snapshots, out)
        })
    } else {
        Ok(())
    };
    comm.agree(r)?;
    run.next_output += 1;
    run.phases.criterion += (t1 - t0).as_secs_f64();
    run.phases.output += t1.elapsed().as_secs_f64();
    Ok(())
}
