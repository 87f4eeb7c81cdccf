//! The run's record of lost particles: after every step the driver excludes the fluid particles
//! that left the tank or ended inside a wall (`sphmoments_core::solver::lost`), names each on
//! stderr, keeps it in the run's totals (summary and checkpoint) and stops the run when the
//! excluded mass passes the case's limit.

use super::checkpoint::{Excluded, Totals};
use super::{LostParticle, Solver};
use crate::case::Case;
use crate::error::Error;
use serde::Serialize;
use sphmoments_core::solver::lost::{Cause, place};
use sphmoments_core::solver::tank::TankWalls;
use std::collections::BTreeMap;

/// The excluded particles counted by cause and by the wall face they went through
/// (`summary.json`'s `excluded_by`; [`sphmoments_core::solver::lost::place`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ExclusionTally {
    /// Per cause (`through_wall`, `below_floor`, `in_obstacle`, `out_of_tank`; every cause
    /// listed, zero included).
    pub cause: BTreeMap<&'static str, u64>,
    /// Per face (`floor`, `x_min`, …, `obstacle[i].z_max`; the faces with exclusions only).
    pub face: BTreeMap<String, u64>,
}

impl ExclusionTally {
    /// The tally of `excluded` in the tank `tank` (the base level's walls: every level's walls
    /// have the same faces).
    pub fn of<const D: usize>(tank: &TankWalls<D>, excluded: &[Excluded]) -> Self {
        let mut t = Self::default();
        for c in [
            Cause::ThroughWall,
            Cause::BelowFloor,
            Cause::InObstacle,
            Cause::OutOfTank,
        ] {
            t.cause.insert(c.name(), 0);
        }
        for e in excluded {
            let Ok(x) = <[f64; D]>::try_from(e.position.as_slice()) else {
                continue;
            };
            let (cause, face) = place(tank, &x);
            *t.cause.entry(cause.name()).or_default() += 1;
            *t.face.entry(face.to_string()).or_default() += 1;
        }
        t
    }
}

impl<const D: usize> From<&LostParticle<D>> for Excluded {
    fn from(l: &LostParticle<D>) -> Self {
        Self {
            id: l.id,
            time: l.time,
            position: l.position.to_vec(),
            velocity: l.velocity.to_vec(),
            mass: l.mass,
        }
    }
}

/// The run's exclusion step (after every step of [`super::driver`]): exclude the fluid particles
/// that left the tank or ended inside a wall
/// ([`Solver::exclude_lost`]): each is named on stderr and recorded in `totals`, and
/// `fluid_now` is the new fluid count. The message when the excluded mass exceeds the case's
/// `max_excluded_fraction` of the fluid mass at t = 0 (the run then stops as failed).
pub(super) fn exclude_and_record<const D: usize>(
    case: &Case,
    solver: &mut Solver<D>,
    totals: &mut Totals,
    fluid_now: &mut u64,
) -> Result<Option<String>, Error> {
    let lost = solver.exclude_lost()?;
    if lost.is_empty() {
        return Ok(None);
    }
    *fluid_now = solver.particles.n_fluid() as u64;
    Ok(record(case, &lost, totals, solver.steps, solver.time))
}

/// Name the particles `lost` at step `steps`, time `time` (s) on stderr and record them in
/// `totals`; the message of [`exclude_and_record`] when the excluded mass is above the limit.
pub(crate) fn record<const D: usize>(
    case: &Case,
    lost: &[LostParticle<D>],
    totals: &mut Totals,
    steps: u64,
    time: f64,
) -> Option<String> {
    for l in lost {
        eprintln!(
            "excluded particle {} at t = {:.6} s: position {:?} m, velocity {:?} m/s (left the tank or inside a wall)",
            l.id, l.time, l.position, l.velocity
        );
        totals.excluded.push(l.into());
    }
    let limit = case.file.numerics.max_excluded_fraction;
    let fraction = totals.excluded_mass() / totals.mass_start;
    (fraction > limit).then(|| {
        format!(
            "step {steps}, t = {time:.6e} s: {} fluid particles excluded so far, {:.4} % of the fluid mass, above `numerics.max_excluded_fraction` = {} %",
            totals.excluded.len(),
            100.0 * fraction,
            100.0 * limit
        )
    })
}
