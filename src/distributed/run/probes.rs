//! The probes of a distributed run: the particles that a probes.csv row reads, gathered on
//! rank 0 in the single-process order, where the single-process functions read them.
//!
//! A row reads, of the fluid particles: the one farthest along x and the highest of the first
//! column (the front and the height at the left wall), and those within reach of a probe (its
//! support radius, the sensor's radius and a spacing) or of a gauge's vertical line. Each
//! rank sends its own such particles; every sum of the row then adds the same terms in the same
//! order as over all particles, and the maxima are the same.

use crate::case::Case;
use crate::distributed::Comm;
use crate::error::Error;
use crate::solver::halo::Halo;
use crate::solver::sensors::Acquisition;
use crate::solver::{Particles, Solver, setup};

/// Per particle held: true for the owned fluid particles a probes.csv row reads.
fn read_by_row<const D: usize>(case: &Case, solver: &Solver<D>, owned: &[bool]) -> Vec<bool> {
    let p = &solver.particles;
    let dx = case.spacing();
    let tank = setup::geometry::<D>(case).tank_size();
    let points: Vec<([f64; D], f64)> = (0..case.file.probe.len())
        .map(|i| {
            let radius = case.file.probe[i].diameter.map_or(0.0, |d| 0.5 * d);
            (
                crate::solver::sensors::point(case, i, &tank),
                radius + 2.0 * dx,
            )
        })
        .collect();
    let columns: Vec<Vec<f64>> = (case.file.gauge.iter())
        .map(|g| {
            (g.position.iter().zip(tank))
                .map(|(&x, t)| x.clamp(0.0, t))
                .collect()
        })
        .collect();
    let fluid = |a: usize| owned[a] && !p.is_wall[a];
    let mut keep = vec![false; p.len()];
    // the last of the largest x, as `probes::front` picks it, and the highest of the first column
    let front = (0..p.len())
        .filter(|&a| fluid(a))
        .max_by(|&a, &b| p.position[a][0].total_cmp(&p.position[b][0]));
    let top = (0..p.len())
        .filter(|&a| fluid(a) && p.position[a][0] < dx)
        .max_by(|&a, &b| p.position[a][D - 1].total_cmp(&p.position[b][D - 1]));
    for a in front.into_iter().chain(top) {
        keep[a] = true;
    }
    for a in (0..p.len()).filter(|&a| fluid(a)) {
        let x = &p.position[a];
        let h = 1.01 * p.support_radius[a];
        let near_point = points.iter().any(|(c, extra)| {
            let r2: f64 = (0..D).map(|k| (x[k] - c[k]).powi(2)).sum();
            r2 < (h + extra).powi(2)
        });
        let near_line = columns.iter().any(|c| {
            let r2: f64 = (0..D - 1).map(|k| (x[k] - c[k]).powi(2)).sum();
            r2 < h * h
        });
        keep[a] |= near_point || near_line;
    }
    keep
}

/// The particles a row reads, on rank 0 in the single-process order.
fn gathered<const D: usize>(
    comm: &Comm,
    case: &Case,
    solver: &Solver<D>,
    halo: &impl Halo<D>,
) -> Result<Option<Particles<D>>, Error> {
    let keep = read_by_row(case, solver, halo.owned());
    Ok(super::gather(comm, &solver.particles, &[], &keep)?.map(|(p, _)| p))
}

/// One probes.csv row on rank 0 (`None` on the other ranks), collective.
pub(super) fn row<const D: usize>(
    comm: &Comm,
    case: &Case,
    solver: &Solver<D>,
    halo: &impl Halo<D>,
) -> Result<Option<Vec<f64>>, Error> {
    let dx = case.spacing();
    Ok(gathered(comm, case, solver, halo)?.map(|p| {
        let k = solver.kernel();
        crate::solver::probes::row_from(case, solver.time, (&p, k), |_| (&p, k, dx))
    }))
}

/// The sensors with a sample rate after a step of `dt` (s), summed on rank 0, collective.
pub(super) fn acquire<const D: usize>(
    comm: &Comm,
    case: &Case,
    solver: &Solver<D>,
    halo: &impl Halo<D>,
    acquisition: &mut Acquisition,
    dt: f64,
) -> Result<(), Error> {
    if let Some(p) = gathered(comm, case, solver, halo)? {
        acquisition.add_set(case, &p, solver.kernel(), dt);
    }
    Ok(())
}
