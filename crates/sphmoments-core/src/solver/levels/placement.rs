//! Zones placed as the flow goes (`[adaptivity] trigger = "criterion"`, `"criterion-or-surface"`
//! or `"vorticity"` with `method = "levels"`): the moments criterion, with no prior knowledge
//! of the flow, says where level ℓ is poor, and level ℓ + 1 covers it.
//!
//! Every `update_interval` (s), for ℓ = 0, 1, … below the finest level:
//! 1. **flags.** The particles that carry level ℓ's flow (its active ones and the passive ones
//!    whose families live above, [`Role::FromAbove`]; the buffer's particles that take their
//!    fields from below have truncated supports and are left out) are classified. A passive
//!    mother drifts with the velocity interpolated from her daughters and no pressure keeps
//!    her neighbours ordered, so her own position would soon be flagged `non-uniform` and hold
//!    the zone on itself: she is classified at her daughters' centroid instead ([`restricted`],
//!    the restriction of the finer level to level ℓ, finest level first), where level ℓ would
//!    stand if it carried the flow:
//!    * `criterion`: the paper's `refine` flag (low resolution or non-uniform, not the free
//!      surface; moments over the level's fluid and walls, [`crate::criterion::classify`]);
//!    * `criterion-or-surface`: `refine` or `free_surface`;
//!    * `vorticity` (the physical peer): |ω_a| h_ℓ / √(gH) above `vorticity_threshold`
//!      ([`crate::solver::adaptivity::vorticity::magnitude`]).
//! 2. **blocks.** A cubic block grid of side `block` (m), anchored at the origin, takes every
//!    block within r = h_ℓ + u_max · update_interval of a flagged particle (u_max the largest
//!    speed of those particles): the flow cannot carry a flagged region out of its blocks
//!    before the next placement.
//! 3. **hysteresis.** A block leaves the zone after `release_after` placements without a flag.
//! 4. **nesting.** Level ℓ's zone takes every block within w + dx_ℓ of level ℓ + 1's zone
//!    (w its removal width, [`Placer::nest`]): the mothers of every family of level ℓ + 1
//!    then lie in level ℓ's zone and carry their families; without it, a level-ℓ family removed
//!    under a level-(ℓ + 1) family would leave orphans, active beside their grandmother.
//! 5. **boxes.** The blocks are merged into cell-aligned boxes ([`boxes_of`]), each grown to at
//!    least `min_box` (m) per side, and the case's fixed boxes of the level are added.
//!
//! [`crate::solver::levels::Levels`] then spawns and removes the families of the new zones and
//! gives each fine level the wall dummies its new zone needs ([`super::walls`]).

pub use super::blocks::Block;
use super::blocks::{
    block_box, box_distance, boxes_of, dilate, for_each_block, grow_to, hysteresis,
};
use super::roles::{Role, Roles};
use super::walls::{self, WallSite};
use super::zone::{Aabb, Zone};
use crate::case::Trigger;
use crate::case::placement::Placement;
use crate::error::Error;
use crate::solver::adaptivity::vorticity;
use crate::solver::{Solver, output};
use std::collections::{BTreeMap, BTreeSet};
use std::time::Instant;

/// One placement of one level's zone, for the zone history (`zones.csv`).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ZoneRecord {
    /// Simulated time (s).
    pub time: f64,
    /// The level whose zone this is (≥ 1).
    pub level: u8,
    /// Particles of the level below that were flagged.
    pub flagged: u64,
    /// Blocks in the zone (after hysteresis).
    pub blocks: u64,
    /// Boxes the blocks were merged into (fixed boxes not counted).
    pub boxes: u64,
    /// Measure of the blocks (m^D: area in 2D, volume in 3D).
    pub measure: f64,
}

/// The state of the zones' placement.
#[derive(Clone, Debug, PartialEq)]
pub struct Placer<const D: usize> {
    /// The case's placement parameters.
    pub spec: Placement,
    /// √(gH) (m/s), the velocity scale of the vorticity threshold.
    pub velocity_scale: f64,
    /// The case's fixed boxes of levels 1, 2, … (kept in the zone whatever the flags).
    pub fixed: Vec<Vec<Aabb<D>>>,
    /// The time of the next placement (s).
    pub next_update: f64,
    /// Per level above the base: its blocks and the placements each has been unflagged.
    pub blocks: Vec<BTreeMap<Block<D>, u32>>,
    /// Every placement since t = 0, level by level.
    pub history: Vec<ZoneRecord>,
    /// Every wall site of levels 1, 2, … ([`super::walls`]).
    pub pools: Vec<Vec<WallSite<D>>>,
}

impl<const D: usize> Placer<D> {
    /// A placer before its first placement (at t = 0): `fixed` holds the case's boxes of each
    /// level above the base, `pools` each such level's wall sites.
    pub fn new(
        spec: Placement,
        velocity_scale: f64,
        fixed: Vec<Vec<Aabb<D>>>,
        pools: Vec<Vec<WallSite<D>>>,
    ) -> Self {
        Self {
            spec,
            velocity_scale,
            next_update: 0.0,
            blocks: vec![BTreeMap::new(); fixed.len()],
            fixed,
            history: Vec::new(),
            pools,
        }
    }

    /// True when a placement is due at time `t` (s).
    pub fn due(&self, t: f64) -> bool {
        t >= self.next_update
    }

    /// Place the zone of level `l` ≥ 1 from the flags of `coarse` (level l − 1, with
    /// `coarse_roles` its roles, classified at `positions`, [`restricted`]) at time `t` (s),
    /// for support radius h (m) of level `l` and spacing (m) of the level below; `zones` holds the zones placed so far (level l − 1's already
    /// anew). Returns level l's zone.
    pub fn place(
        &mut self,
        l: usize,
        coarse: &mut Solver<D>,
        coarse_roles: &[Option<Role>],
        positions: &[[f64; D]],
        t: f64,
        (h, parent_dx): (f64, f64),
    ) -> Result<Zone<D>, Error> {
        let (points, u_max) = self.flagged(coarse, coarse_roles, positions)?;
        let radius = coarse.params.support_radius + u_max * self.spec.update_interval;
        let now = dilate(&points, radius, self.spec.block);
        let b = self.spec.block;
        let map = &mut self.blocks[l - 1];
        hysteresis(map, &now, self.spec.release_after);
        let (zone, merged) = self.zone(l, h, parent_dx);
        let blocks = self.blocks[l - 1].len();
        self.history.push(ZoneRecord {
            time: t,
            level: l as u8,
            flagged: points.len() as u64,
            blocks: blocks as u64,
            boxes: merged as u64,
            measure: blocks as f64 * b.powi(D as i32),
        });
        Ok(zone)
    }

    /// Nest level `l`'s zone about level l + 1's, `inner` (step 4 of the module docs): every
    /// block within `margin` (m) of it joins level `l`'s blocks as if flagged now; returns
    /// true when a block was added.
    pub fn nest(&mut self, l: usize, inner: &Zone<D>, margin: f64) -> bool {
        let b = self.spec.block;
        let map = &mut self.blocks[l - 1];
        let mut added = false;
        for bx in &inner.boxes {
            let lo: [i64; D] = std::array::from_fn(|k| ((bx.min[k] - margin) / b).floor() as i64);
            let hi: [i64; D] = std::array::from_fn(|k| ((bx.max[k] + margin) / b).floor() as i64);
            for_each_block(lo, hi, |c| {
                if box_distance(&block_box(&c, b), bx) <= margin {
                    let count = map.entry(c).or_insert_with(|| {
                        added = true;
                        0
                    });
                    *count = 0;
                }
            });
        }
        added
    }

    /// Level `l`'s zone as its blocks stand, with the fixed boxes, for support radius `h` (m)
    /// of the level and spacing `parent_dx` (m) of the level below; and the number of boxes
    /// the blocks were merged into.
    pub fn zone(&self, l: usize, h: f64, parent_dx: f64) -> (Zone<D>, usize) {
        let cells: BTreeSet<Block<D>> = self.blocks[l - 1].keys().copied().collect();
        let mut boxes = boxes_of(&cells, self.spec.block);
        for bx in &mut boxes {
            grow_to(bx, self.spec.min_box);
        }
        let merged = boxes.len();
        boxes.extend(self.fixed.get(l - 1).cloned().unwrap_or_default());
        (Zone::from_boxes(boxes, h, parent_dx), merged)
    }

    /// Schedule the next placement after one at time `t` (s).
    pub fn placed(&mut self, t: f64) {
        self.next_update = t + self.spec.update_interval;
    }

    /// The positions of `coarse`'s flagged particles among those carrying its flow, and the
    /// largest speed (m/s) of those.
    fn flagged(
        &self,
        coarse: &mut Solver<D>,
        roles: &[Option<Role>],
        positions: &[[f64; D]],
    ) -> Result<(Vec<[f64; D]>, f64), Error> {
        let carries = |a: usize| matches!(roles.get(a), Some(Some(Role::Active | Role::FromAbove)));
        let n = coarse.particles.len();
        let flags: Vec<bool> = match self.spec.trigger {
            Trigger::Vorticity => {
                coarse.fill_full_pairs();
                let omega = vorticity::magnitude(coarse);
                let scale = coarse.params.support_radius / self.velocity_scale.max(1e-300);
                omega
                    .iter()
                    .map(|w| w * scale > self.spec.vorticity_threshold)
                    .collect()
            }
            trigger => {
                if coarse.particles.n_fluid() == 0 {
                    vec![false; n]
                } else {
                    let mut p = coarse.particles.clone();
                    p.position.copy_from_slice(positions);
                    let diag = output::diagnostics(&p, coarse.kernel())?;
                    let f = output::criterion_flags(&p, &diag, coarse.params.support_radius)?;
                    let surface = trigger == Trigger::CriterionOrSurface;
                    (0..n)
                        .map(|a| f.refine[a] != 0 || (surface && f.surface[a] != 0))
                        .collect()
                }
            }
        };
        let p = &coarse.particles;
        let mut u_max: f64 = 0.0;
        let mut points = Vec::new();
        for a in 0..n {
            if p.is_wall[a] || !carries(a) {
                continue;
            }
            let v = &p.velocity[a];
            u_max = u_max.max((0..D).map(|k| v[k] * v[k]).sum::<f64>().sqrt());
            if flags[a] {
                points.push(positions[a]);
            }
        }
        Ok((points, u_max))
    }
}

/// The positions (m) at which level `upto`'s particles are classified: a particle whose
/// family lives above ([`Role::FromAbove`]) at the centroid of her daughters (each daughter at
/// her own restricted position, finest level first), every other particle where it is.
pub fn restricted<const D: usize>(
    levels: &[super::Level<D>],
    roles: &Roles,
    upto: usize,
) -> Vec<[f64; D]> {
    let n = levels.len();
    let mut finer: Vec<[f64; D]> = Vec::new();
    for l in (upto..n).rev() {
        let p = &levels[l].solver.particles;
        let mut here = p.position.clone();
        if l + 1 < n {
            let fine = &levels[l + 1].solver.particles;
            // Σ x and count of each mother's daughters, by mother id (ids in order)
            let mut sums: BTreeMap<u32, ([f64; D], u32)> = BTreeMap::new();
            for b in 0..fine.len() {
                if fine.is_wall[b] {
                    continue;
                }
                let e = sums
                    .entry(fine.refinement[b].family)
                    .or_insert(([0.0; D], 0));
                for k in 0..D {
                    e.0[k] += finer[b][k];
                }
                e.1 += 1;
            }
            let r = roles_of(roles, l);
            for a in 0..p.len() {
                if r.get(a) == Some(&Some(Role::FromAbove))
                    && let Some((sum, count)) = sums.get(&p.id[a])
                {
                    here[a] = std::array::from_fn(|k| sum[k] / f64::from(*count));
                }
            }
        }
        finer = here;
    }
    finer
}

/// The roles of level `l` as a slice (empty where the roles hold no such level).
pub fn roles_of(roles: &Roles, l: usize) -> &[Option<Role>] {
    roles.roles.get(l).map_or(&[], |r| &r[..])
}

/// The placement as the levels' step calls it.
impl<const D: usize> super::Levels<D> {
    /// One placement of every level's zone ([`super::placement`]), each level's families spawned and
    /// removed after its zone moved, so that the next level is placed from it as it stands.
    pub(super) fn place(&mut self) -> Result<(), Error> {
        let t0 = Instant::now();
        for l in 1..self.levels.len() {
            self.place_level(l)?;
        }
        self.nest_and_wall()?;
        let t = self.time();
        if let Some(p) = self.placer.as_mut() {
            p.placed(t);
        }
        self.placement_time += t0.elapsed().as_secs_f64();
        self.adapt()
    }

    /// Place level `l`'s zone from level l − 1's flags and give level `l` the wall dummies
    /// that the new zone reaches.
    pub(super) fn place_level(&mut self, l: usize) -> Result<(), Error> {
        let Some(placer) = self.placer.as_mut() else {
            return Ok(());
        };
        let t = self.levels[0].solver.time;
        let (h, parent_dx) = (
            self.levels[l].solver.params.support_radius,
            self.levels[l - 1].spacing,
        );
        let roles = roles_of(&self.roles, l - 1).to_vec();
        let positions = restricted(&self.levels, &self.roles, l - 1);
        let zone = placer.place(
            l,
            &mut self.levels[l - 1].solver,
            &roles,
            &positions,
            t,
            (h, parent_dx),
        )?;
        self.zones.zones[l - 1] = zone;
        Ok(())
    }

    /// Nest every zone about the next finer one ([`Placer::nest`]), finest first, and give
    /// each level the wall dummies its zone now reaches.
    pub(super) fn nest_and_wall(&mut self) -> Result<(), Error> {
        let Some(placer) = self.placer.as_mut() else {
            return Ok(());
        };
        let n = self.levels.len();
        for l in (1..n.saturating_sub(1)).rev() {
            let inner = &self.zones.zones[l];
            let margin = inner.removal_width + self.levels[l].spacing;
            if placer.nest(l, inner, margin) {
                let (h, parent_dx) = (
                    self.levels[l].solver.params.support_radius,
                    self.levels[l - 1].spacing,
                );
                self.zones.zones[l - 1] = placer.zone(l, h, parent_dx).0;
            }
        }
        for l in 1..n {
            if let Some(pool) = placer.pools.get(l - 1) {
                walls::sync(&mut self.levels[l], l as u8, pool, &self.zones.zones[l - 1])?;
            }
        }
        Ok(())
    }
}
