//! Variable resolution: particle splitting and merging with exact conservation of mass and
//! linear momentum, and particle shifting to regularise the daughters (see docs/adaptivity.md).
//!
//! [`adapt`] runs every K steps, after a completed step, on the solver's state:
//! 1. **triggers**: a fluid particle is *triggered* when it lies in the refinement box and/or
//!    carries the criterion's `refine` flag (moments diagnostics over fluid and walls,
//!    [`crate::criterion::classify`]); a particle counts its *calm* adaptations, those outside
//!    the box grown by a margin (region trigger) and/or with the criterion's `coarsen` flag
//!    (criterion trigger: diagnostics well inside the bulk band);
//! 2. **merge** ([`merge`]): refined particles calm for `merge_after` adaptations and older than
//!    `min_age` steps coalesce, a complete compact family of siblings back into its parent,
//!    other refined particles in mutual-nearest pairs, never beyond the coarsest mass;
//! 3. **split** ([`split`]): triggered particles older than `min_age` whose daughters stay at or
//!    above the finest mass are replaced by the stencil's daughters ([`stencil`]);
//! 4. **relax** ([`resolution`]): refined particles move h towards κ Δx as a graded field
//!    (`support_rule = "parent"` with `support_rate` > 0), or take the graded κ (m/ρ)^{1/d} at
//!    once (`support_rule = "spacing"`, [`resolution::from_spacing`]);
//! 5. **shift** ([`shifting`], optional): δ⁺-SPH particle shifting with the free-surface flags.
//!
//! The accelerations of the last evaluation travel with the particles (daughters take the
//! parent's, a merged particle the mass-weighted mean, so Σ m a is unchanged); the pair list is
//! rebuilt for the new set ([`super::Solver::refresh`]). Nothing changes, and the run stays bitwise
//! that of a uniform run, when no particle is split, merged or shifted.

pub mod controls;
pub mod merge;
pub mod resolution;
pub mod shifting;
pub mod split;
pub mod stencil;
pub mod stencil_error;
pub mod vorticity;

use super::Solver;
use super::output;
use super::particles::Particles;
use crate::case::{AdaptivitySpec, SupportRule, Trigger};
use crate::error::Error;
use std::collections::BTreeMap;

/// Adaptivity parameters (SI), built from a case's `[adaptivity]` section.
#[derive(Clone, Debug, PartialEq)]
pub struct Params<const D: usize> {
    /// What marks a particle for splitting.
    pub trigger: Trigger,
    /// Adapt every `every` steps.
    pub every: u64,
    /// The controls' budget: fraction of the fluid mass to refine (0 for other triggers).
    pub refined_fraction: f64,
    /// Refinement box (m), lower and upper corners.
    pub region: Option<([f64; D], [f64; D])>,
    /// Base particle mass m₀ = ρ₀ dx^D (kg per m^{3−D}).
    pub base_mass: f64,
    /// Smallest allowed daughter mass (kg per m^{3−D}).
    pub finest_mass: f64,
    /// Largest allowed merged mass (kg per m^{3−D}).
    pub coarsest_mass: f64,
    /// Steps a created particle must live before it is split or merged again.
    pub min_age: u64,
    /// Untriggered adaptations before a refined particle may merge.
    pub merge_after: u32,
    /// Region hysteresis margin (m).
    pub merge_margin: f64,
    /// Splitting stencil.
    pub stencil: stencil::Stencil<D>,
    /// Shifting, when enabled.
    pub shifting: Option<shifting::Params>,
    /// Support-radius relaxation of refined particles.
    pub relaxation: resolution::Params,
    /// How refined particles get their h.
    pub support_rule: SupportRule,
    /// With the spacing rule: the support radius (m) of refined particles within one base
    /// spacing of a base or wall particle, where their grading starts (`None`: h₀ there).
    pub interface_support: Option<f64>,
    /// No refinement nearer than this to a wall surface (m; 0: off).
    pub wall_clearance: f64,
}

impl<const D: usize> Params<D> {
    /// From a validated `[adaptivity]` section, base spacing dx (m), rest density (kg/m^D) and
    /// base support radius h₀ (m).
    pub fn from_spec(spec: &AdaptivitySpec, dx: f64, rest_density: f64, h0: f64) -> Self {
        let base_mass = rest_density * dx.powi(D as i32);
        let arr = |v: &Vec<f64>| -> [f64; D] { std::array::from_fn(|k| v[k]) };
        let region = match (&spec.region_min, &spec.region_max) {
            (Some(lo), Some(hi)) => Some((arr(lo), arr(hi))),
            _ => None,
        };
        Self {
            trigger: spec.trigger,
            every: spec.every,
            refined_fraction: spec.refined_fraction.unwrap_or(0.0),
            region,
            base_mass,
            finest_mass: spec.finest_mass * base_mass,
            coarsest_mass: spec.coarsest_mass * base_mass,
            min_age: spec.min_age,
            merge_after: spec.merge_after,
            merge_margin: spec.merge_margin * h0,
            stencil: stencil::build(spec.stencil, h0 / dx, spec.epsilon, spec.support_ratio)
                .unwrap_or_else(|| stencil::lattice(h0 / dx)),
            shifting: spec.shifting.then_some(shifting::Params {
                coefficient: spec.shifting_coefficient,
                iterations: spec.shifting_iterations,
                max_shift: spec.max_shift,
            }),
            relaxation: resolution::Params {
                slope: spec.support_slope,
                rate: spec.support_rate,
            },
            support_rule: spec.support_rule,
            interface_support: spec.interface_support.map(|a| a * h0),
            wall_clearance: spec.wall_clearance * h0,
        }
    }
}

/// Adaptivity state carried through a run (and its checkpoints).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct State {
    /// Particles split so far.
    pub splits: u64,
    /// Merge events so far (a family or a pair coalescing into one particle).
    pub merges: u64,
    /// Next fresh particle id.
    pub next_id: u32,
    /// For every particle that was split: its id → the family it belonged to itself, so that a
    /// family merging back restores the parent's id and family.
    pub lineage: BTreeMap<u32, u32>,
}

impl State {
    /// State at the start of a run whose largest particle id is `max_id`.
    pub fn new(max_id: u32) -> Self {
        Self {
            next_id: max_id.saturating_add(1),
            ..Default::default()
        }
    }

    /// A fresh particle id (an error once 2³² − 1 ids are used).
    fn fresh_id(&mut self) -> Result<u32, Error> {
        let id = self.next_id;
        if id == u32::MAX {
            return Err(Error::Simulation("particle ids exhausted".into()));
        }
        self.next_id += 1;
        Ok(id)
    }
}

/// What one adaptation did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Particles split.
    pub splits: usize,
    /// Merge events.
    pub merges: usize,
    /// True when shifting moved particles.
    pub shifted: bool,
}

/// True when some fluid particle is lighter than the base mass (kg per m^{3−D}).
fn has_refined<const D: usize>(p: &super::Particles<D>, base_mass: f64) -> bool {
    (0..p.len()).any(|a| !p.is_wall[a] && p.mass[a] < base_mass * (1.0 - 1e-9))
}

/// Distance (m) from `x` to the nearest wall surface: the floor, a side wall's inner face or
/// an obstacle's box (0 on or behind a surface).
fn wall_distance<const D: usize>(tank: &super::tank::TankWalls<D>, x: &[f64; D]) -> f64 {
    let v = D - 1;
    let mut d = x[v];
    for k in 0..v {
        d = d.min(x[k]).min(tank.size[k] - x[k]);
    }
    for o in &tank.obstacles {
        d = d.min(o.distance_and_normal(x).0);
    }
    d.max(0.0)
}

fn inside<const D: usize>(x: &[f64; D], lo: &[f64; D], hi: &[f64; D], margin: f64) -> bool {
    (0..D).all(|k| x[k] >= lo[k] - margin && x[k] <= hi[k] + margin)
}

/// The run-time criterion's flags of the solver's current particles (moments over fluid and
/// walls, base h₀ for the criterion's thresholds).
fn flags_of<const D: usize>(solver: &Solver<D>) -> Result<output::Flags, Error> {
    let diag = output::diagnostics(&solver.particles, solver.kernel())?;
    output::criterion_flags(&solver.particles, &diag, solver.kernel().support_radius())
}

/// [`adapt`] of a set given by its state (a distributed run's particles gathered from its
/// parts, with the accelerations of the last evaluation): the solver set up on them and
/// adapted. Its first neighbour search is the adaptation's own, so the solver's `rebuilds` are
/// those the adaptation made in a running solver.
#[allow(clippy::too_many_arguments)]
pub fn adapt_state<const D: usize>(
    solver_params: super::Params<D>,
    particles: Particles<D>,
    acceleration: Vec<[f64; D]>,
    time: f64,
    steps: u64,
    params: &Params<D>,
    state: &mut State,
) -> Result<Solver<D>, Error> {
    let mut solver = Solver::unsorted(solver_params, particles, acceleration, time, steps)?;
    adapt(&mut solver, params, state)?;
    Ok(solver)
}

/// One adaptation of the solver's fluid particles (see the module docs).
pub fn adapt<const D: usize>(
    solver: &mut Solver<D>,
    params: &Params<D>,
    state: &mut State,
) -> Result<Outcome, Error> {
    // the plans read the pairs in the order of a fresh neighbour search, so that they depend on
    // the particles alone, not on when the Verlet list was last rebuilt (a distributed run plans
    // on a set gathered from its parts)
    solver.refresh()?;
    solver.fill_full_pairs();
    // 1. triggers
    let triggered = triggers(solver, params, state)?;
    let steps = solver.steps;
    // 2. merge (decided on the current arrays and pair list), 3. split
    let merged = merge::plan(solver, params, &triggered)?;
    let splits = split::plan(solver, params, &triggered, &merged.removed);
    let outcome_merges = merged.groups.len();
    let outcome_splits = splits.len();
    // support radii of the refined particles relax on the current pairs (merged and split
    // particles get theirs below)
    let gradients = split::parent_gradients(solver, &splits);
    let relaxed = params.support_rule == SupportRule::Parent
        && params.relaxation.rate > 0.0
        && resolution::relax(solver, &params.relaxation, params.base_mass);
    // the full pairs of step 1 still hold unless the set is refreshed here
    let refreshed = outcome_merges > 0 || outcome_splits > 0 || relaxed;
    if outcome_merges > 0 || outcome_splits > 0 {
        let h0 = solver.params.support_radius;
        let (p, acc) = solver.state_mut();
        let mut keep = vec![true; p.len()];
        let mut added = Vec::new();
        merge::apply(
            p, acc, &merged, params, state, steps, h0, &mut keep, &mut added,
        )?;
        split::apply(
            p, acc, &splits, &gradients, params, state, steps, &mut keep, &mut added,
        )?;
        solver.retain(&keep);
        let (p, acc) = solver.state_mut();
        for (particle, a) in added {
            particle.push_into(p);
            acc.push(a);
        }
        state.splits += outcome_splits as u64;
        state.merges += outcome_merges as u64;
    }
    if refreshed {
        solver.refresh()?;
    }
    // 4. h from the particles' own spacing, graded (on the new set's pairs)
    if params.support_rule == SupportRule::Spacing
        && has_refined(&solver.particles, params.base_mass)
    {
        if refreshed {
            solver.fill_full_pairs();
        }
        let (slope, anchor) = (params.relaxation.slope, params.interface_support);
        if resolution::from_spacing(solver, slope, anchor, params.base_mass) {
            solver.refresh()?;
        }
    }
    // 5. shifting
    let shifted = shift(solver, params)?;
    Ok(Outcome {
        splits: outcome_splits,
        merges: outcome_merges,
        shifted,
    })
}

/// Step 1 of an adaptation: which fluid particles split now (their `calm` counts updated:
/// restarted for a refined particle that stays fine, else counted up).
fn triggers<const D: usize>(
    solver: &mut Solver<D>,
    params: &Params<D>,
    state: &mut State,
) -> Result<Vec<bool>, Error> {
    let n = solver.particles.len();
    let flags = if params.trigger.uses_criterion() {
        Some(flags_of(solver)?)
    } else {
        None
    };
    let control = match (params.trigger, &flags) {
        (Trigger::SurfaceBand, Some(f)) => Some(controls::surface_band(
            &solver.particles,
            &f.surface,
            params.refined_fraction,
            solver.params.support_radius,
        )),
        (Trigger::Random, _) => Some(controls::random(
            &solver.particles,
            state,
            params.refined_fraction,
        )),
        (Trigger::Vorticity, _) => Some(vorticity::largest(
            &solver.particles,
            &vorticity::magnitude(solver),
            params.refined_fraction,
        )),
        _ => None,
    };
    let tank = solver.params.tank.as_ref();
    let p = &mut solver.particles;
    let mut triggered = vec![false; n];
    for a in 0..n {
        if p.is_wall[a] {
            continue;
        }
        if params.wall_clearance > 0.0
            && tank.is_some_and(|t| wall_distance(t, &p.position[a]) < params.wall_clearance)
        {
            // too near a wall: no split, and a refined particle counts as calm
            let r = &mut p.refinement[a];
            r.calm = r.calm.saturating_add(1);
            continue;
        }
        let in_box = |margin: f64| {
            params
                .region
                .as_ref()
                .is_some_and(|(lo, hi)| inside(&p.position[a], lo, hi, margin))
        };
        let flagged = flags.as_ref().is_some_and(|f| f.refine[a] != 0);
        let coarsen = flags.as_ref().is_some_and(|f| f.coarsen[a] != 0);
        // `now`: split trigger; `keep`: a refined particle stays fine (its calm count restarts)
        let (now, keep) = match params.trigger {
            Trigger::Region => (in_box(0.0), in_box(params.merge_margin)),
            Trigger::Criterion => (flagged, !coarsen),
            Trigger::RegionOrCriterion => (
                in_box(0.0) || flagged,
                in_box(params.merge_margin) || !coarsen,
            ),
            Trigger::RegionAndCriterion => (
                in_box(0.0) && flagged,
                in_box(params.merge_margin) && !coarsen,
            ),
            Trigger::CriterionOrSurface => {
                let surface = flags.as_ref().is_some_and(|f| f.surface[a] != 0);
                (flagged || surface, !coarsen)
            }
            Trigger::SurfaceBand | Trigger::Random | Trigger::Vorticity => {
                let chosen = control.as_ref().is_some_and(|c| c[a]);
                (chosen, chosen)
            }
        };
        triggered[a] = now;
        let r = &mut p.refinement[a];
        r.calm = if keep { 0 } else { r.calm.saturating_add(1) };
    }
    Ok(triggered)
}

/// Step 4: the shifting iterations (pairs and criterion flags renewed for each); true when a
/// particle moved.
fn shift<const D: usize>(solver: &mut Solver<D>, params: &Params<D>) -> Result<bool, Error> {
    let mut shifted = false;
    if let Some(sp) = &params.shifting {
        for _ in 0..sp.iterations {
            solver.fill_full_pairs();
            let flags = flags_of(solver)?;
            shifted |= shifting::shift(solver, sp, &flags.surface);
            solver.refresh()?;
        }
    }
    Ok(shifted)
}

/// One particle's complete state, for particles created by splitting or merging.
#[derive(Clone, Copy, Debug)]
pub struct NewParticle<const D: usize> {
    /// Position (m).
    pub position: [f64; D],
    /// Velocity (m/s).
    pub velocity: [f64; D],
    /// Density (kg/m^D).
    pub density: f64,
    /// Pressure (Pa).
    pub pressure: f64,
    /// Mass (kg per m^{3−D}).
    pub mass: f64,
    /// Support radius (m).
    pub support_radius: f64,
    /// Id.
    pub id: u32,
    /// Bookkeeping.
    pub refinement: super::particles::Refinement,
}

impl<const D: usize> NewParticle<D> {
    fn push_into(self, p: &mut super::Particles<D>) {
        p.position.push(self.position);
        p.velocity.push(self.velocity);
        p.density.push(self.density);
        p.pressure.push(self.pressure);
        p.mass.push(self.mass);
        p.is_wall.push(false);
        p.id.push(self.id);
        p.support_radius.push(self.support_radius);
        p.refinement.push(self.refinement);
    }
}

/// Level shown for a particle of mass `m`: round(log(m₀/m) / log(n)), n = daughters per split.
pub fn mass_level(m: f64, base_mass: f64, daughters: usize) -> u8 {
    let l = ((base_mass / m).ln() / (daughters as f64).ln()).round();
    l.clamp(0.0, 255.0) as u8
}
