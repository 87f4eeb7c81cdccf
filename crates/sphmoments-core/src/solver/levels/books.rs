//! The mass books of the levels: the active fluid mass and every term that changes it.
//!
//! A particle's mass counts as *active* while the particle is active ([`super::roles`]). The active mass changes only by the terms booked here, so
//!
//! ```text
//! active = initial + created + activated − deactivated − removed − excluded
//! ```
//!
//! holds to rounding ([`MassBooks::residual`]). Every daughter family carries its mother's
//! mass and changes role with her, so the mass that goes passive on one level comes active on
//! the other in the same step: `activated` and `deactivated` differ only by the particles
//! created active (a mother in a zone whose daughters were not yet spawned), by exclusions and
//! by orphans (daughters whose mother was excluded).

use super::Level;
use super::roles::Roles;

/// The active fluid mass and the terms that changed it (kg per m^{3−D}).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MassBooks {
    /// Active fluid mass at t = 0.
    pub initial: f64,
    /// Mass of particles created active.
    pub created: f64,
    /// Mass of particles that became active (crossed into their level's active part).
    pub activated: f64,
    /// Mass of particles that became passive.
    pub deactivated: f64,
    /// Mass of active particles removed.
    pub removed: f64,
    /// Mass of active particles excluded (left the tank or ended in a wall).
    pub excluded: f64,
    /// Mass of passive particles removed (daughters of removed families and passive particles
    /// without support); no effect on the active mass.
    pub removed_passive: f64,
    /// Mass of passive particles excluded; no effect on the active mass.
    pub excluded_passive: f64,
}

impl MassBooks {
    /// The active mass the books give.
    pub fn booked(&self) -> f64 {
        self.initial + self.created + self.activated
            - self.deactivated
            - self.removed
            - self.excluded
    }

    /// |booked − actual| / initial for the actual active mass `active`.
    pub fn residual(&self, active: f64) -> f64 {
        (self.booked() - active).abs() / self.initial.abs().max(f64::MIN_POSITIVE)
    }
}

/// Each particle's last booked status, per level and id.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Status {
    active: Vec<Vec<bool>>,
}

impl Status {
    /// Book a particle of `level` with `id` (created, or at the set-up) with its status.
    pub fn set(&mut self, level: usize, id: u32, active: bool) {
        if self.active.len() <= level {
            self.active.resize(level + 1, Vec::new());
        }
        let v = &mut self.active[level];
        if v.len() <= id as usize {
            v.resize(id as usize + 1, false);
        }
        v[id as usize] = active;
    }

    /// The booked status of a particle (false if never booked).
    pub fn get(&self, level: usize, id: u32) -> bool {
        self.active
            .get(level)
            .and_then(|v| v.get(id as usize))
            .copied()
            .unwrap_or(false)
    }
}

/// The actual active fluid mass of `levels` with `roles`, summed per level in id order.
pub fn active_mass<const D: usize>(levels: &[Level<D>], roles: &Roles) -> f64 {
    levels
        .iter()
        .enumerate()
        .map(|(l, lv)| {
            let p = &lv.solver.particles;
            let mut by_id: Vec<(u32, f64)> = (0..p.len())
                .filter(|&a| roles.is_active(l, a))
                .map(|a| (p.id[a], p.mass[a]))
                .collect();
            by_id.sort_unstable_by_key(|e| e.0);
            by_id.iter().map(|e| e.1).sum::<f64>()
        })
        .sum()
}

/// Book the particles whose status changed since the last call (in id order per level).
pub fn book_transfers<const D: usize>(
    levels: &[Level<D>],
    roles: &Roles,
    status: &mut Status,
    books: &mut MassBooks,
) {
    for (l, lv) in levels.iter().enumerate() {
        let p = &lv.solver.particles;
        let mut changed: Vec<(u32, bool, f64)> = (0..p.len())
            .filter(|&a| !p.is_wall[a])
            .filter_map(|a| {
                let now = roles.is_active(l, a);
                (now != status.get(l, p.id[a])).then_some((p.id[a], now, p.mass[a]))
            })
            .collect();
        changed.sort_unstable_by_key(|e| e.0);
        for (id, now, m) in changed {
            if now {
                books.activated += m;
            } else {
                books.deactivated += m;
            }
            status.set(l, id, now);
        }
    }
}
