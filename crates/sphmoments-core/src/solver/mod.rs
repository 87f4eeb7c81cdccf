//! Weakly compressible SPH (WCSPH) solver with Adami et al. (2012) walls.
//!
//! Equations (support radius h, smoothing length h_s = h/2 of the cited papers):
//! * equation of state: Tait, γ = 7 ([`eos`]);
//! * continuity with δ-SPH density diffusion and the renormalised density gradient
//!   ([`continuity`], Antuono et al. 2010, Marrone et al. 2011, δ = 0.1);
//! * momentum: symmetric pressure gradient, Monaghan artificial viscosity, gravity ([`momentum`]);
//! * walls: dummy particles with extrapolated pressure and inverse-EOS density, free-slip or
//!   no-slip ([`adami2012`]);
//! * kick–drift–kick integration ([`integrator`]) with an adaptive time step ([`time_step`]).
//!
//! Neighbours: a `verlet::VerletList` holds the candidates within h + skin; it is rebuilt
//! from the core [`CellList`] (and the particle arrays are reordered into its order, the cells
//! along the curve of [`crate::neighbors::curve`] and by id inside a cell, so every loop walks
//! memory nearly in order and the order follows from the positions and ids alone) only when some particle has moved more than skin/2, after the
//! set changed, and after every output. Each force evaluation computes the wall states from the
//! candidates, then one loop over the fluid particles forms their compact pairs
//! (`pair_loop::StepPairs`) and uses them at once for momentum and the density gradient;
//! the next step's continuity reads the same pairs (the positions have not changed). Per-particle
//! sums run in the list's fixed neighbour order, so results are bitwise independent of the
//! thread count.

// Index loops over the dimension (`for d in 0..D`) mirror the formulas; keep them.
#![allow(clippy::needless_range_loop)]

pub mod adami2012;
pub mod adaptivity;
pub mod continuity;
pub mod eos;
pub mod gauge;
pub mod halo;
mod health;
pub mod integrator;
pub mod levels;
pub mod lost;
pub mod momentum;
pub mod output;
pub(crate) mod pair_loop;
pub mod params;
pub mod particles;
pub mod pool;
pub(crate) mod rows;
pub mod sensor;
pub mod serde_arrays;
pub mod setup;
pub mod tank;
pub mod time_step;
pub mod timings;
pub(crate) mod verlet;

#[cfg(test)]
mod momentum_tests;
#[cfg(test)]
mod physics_tests;
#[cfg(test)]
mod tests;

pub use lost::LostParticle;
pub use params::{NoPenetration, Params, PressureGradient};
pub use particles::Particles;
pub use pool::{busy_wait_enabled, in_pool};
use timings::Phase;
pub use timings::Timings;

use crate::error::Error;
use crate::kernel::Kernel;
use crate::neighbors::CellList;
use adami2012::{WallStage, WallState};
use continuity::{DensityGradient, DensityRate};
use momentum::Acceleration;
use pair_loop::{PairList, StepPairs};
use verlet::VerletList;

/// Skin of the Verlet list as a fraction of the smallest support radius (dimensionless).
pub const SKIN: f64 = 0.15;

/// The solver state: particles, time, the neighbour pairs and the rates of the last evaluation.
pub struct Solver<const D: usize> {
    /// Parameters.
    pub params: Params<D>,
    /// Particles (cell-sorted).
    pub particles: Particles<D>,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Time per phase.
    pub timings: Timings,
    kernel: Kernel<D>,
    verlet: VerletList<D>,
    /// Verlet list rebuilds so far.
    pub rebuilds: u64,
    /// The pairs with r_ab, W and ∇W of the current positions, for adaptivity (filled by
    /// [`Solver::fill_full_pairs`]; empty in runs without adaptivity).
    pairs: PairList<D>,
    /// The compact pairs of the current positions, for the step's loops. With `gradient`, they
    /// always belong to the current positions and densities: the last force evaluation forms
    /// both, and [`Solver::refresh`] renews both after the particles were edited, so the next
    /// step's continuity reads them without a flag.
    step_pairs: StepPairs<D>,
    scratch: Particles<D>,
    acceleration: Vec<[f64; D]>,
    density_rate: Vec<f64>,
    gradient: Vec<[f64; D]>,
    momentum_neighbors: Vec<momentum::Neighbor<D>>,
    rate_neighbors: Vec<continuity::RateNeighbor<D>>,
    walls: Vec<WallState<D>>,
    /// Largest fluid |v| and |a| as the last step left them (m/s, m/s²), for
    /// [`Solver::stable_dt`]; `None` after the particles were edited.
    maxima: Option<(f64, f64)>,
    /// Smallest and largest support radius of the particles (m).
    h_range: (f64, f64),
}

impl<const D: usize> Solver<D> {
    /// A solver at t = 0: sorts the particles and evaluates the initial forces.
    pub fn new(params: Params<D>, particles: Particles<D>) -> Result<Self, Error> {
        let mut s = Self::from_state(params, particles, Vec::new(), 0.0, 0)?;
        s.forces_from_positions()?;
        Ok(s)
    }

    /// A solver continuing from a saved state (the application's checkpoints): `acceleration` as evaluated
    /// at the end of the last step, so the continuation is bitwise that of the uninterrupted run.
    pub fn from_state(
        params: Params<D>,
        particles: Particles<D>,
        acceleration: Vec<[f64; D]>,
        time: f64,
        steps: u64,
    ) -> Result<Self, Error> {
        let mut s = Self::unsorted(params, particles, acceleration, time, steps)?;
        s.refresh()?;
        Ok(s)
    }

    /// The state before its first sort and neighbour search.
    fn unsorted(
        params: Params<D>,
        particles: Particles<D>,
        acceleration: Vec<[f64; D]>,
        time: f64,
        steps: u64,
    ) -> Result<Self, Error> {
        let kernel = Kernel::new(params.kernel, params.support_radius)?;
        Ok(Self {
            params,
            particles,
            time,
            steps,
            timings: Timings::default(),
            kernel,
            verlet: VerletList::default(),
            rebuilds: 0,
            pairs: PairList::default(),
            step_pairs: StepPairs::default(),
            scratch: Particles::default(),
            acceleration,
            density_rate: Vec::new(),
            gradient: Vec::new(),
            momentum_neighbors: Vec::new(),
            rate_neighbors: Vec::new(),
            walls: Vec::new(),
            maxima: None,
            h_range: (0.0, 0.0),
        })
    }

    /// After particles were added, removed or moved outside [`Solver::step`] (adaptivity):
    /// the resolution range, the cell order (the accelerations travel with their particles)
    /// and the pair list.
    pub fn refresh(&mut self) -> Result<(), Error> {
        let n = self.particles.len();
        if self.acceleration.len() != n && !self.acceleration.is_empty() {
            return Err(Error::Simulation(format!(
                "{} accelerations for {n} particles",
                self.acceleration.len()
            )));
        }
        self.maxima = None;
        self.h_range = self.particles.support_range();
        if n == 0 || !(self.h_range.0 > 0.0 && self.h_range.1.is_finite()) {
            self.h_range = (self.params.support_radius, self.params.support_radius);
        }
        self.rebuild_neighbors(true)?;
        self.fill_pairs();
        self.density_gradient();
        Ok(())
    }

    /// True when some particle's support radius differs from the base h.
    pub fn is_mixed(&self) -> bool {
        let h0 = self.params.support_radius;
        self.h_range.0 != h0 || self.h_range.1 != h0
    }

    /// Remove the particles whose `keep` flag is false, with their accelerations (call
    /// [`Solver::refresh`] afterwards).
    pub fn retain(&mut self, keep: &[bool]) {
        self.maxima = None;
        self.particles.retain(keep);
        crate::io::retain_rows(&mut self.acceleration, keep);
    }

    /// Particles and the accelerations of the last evaluation, for adaptivity to edit
    /// together; call [`Solver::refresh`] afterwards.
    pub fn state_mut(&mut self) -> (&mut Particles<D>, &mut Vec<[f64; D]>) {
        self.maxima = None;
        (&mut self.particles, &mut self.acceleration)
    }

    /// Skin of the Verlet list (m): [`SKIN`] times the smallest support radius.
    fn skin(&self) -> f64 {
        SKIN * self.h_range.0
    }

    /// Reorder the particles by cell and rebuild the Verlet list.
    fn rebuild_neighbors(&mut self, carry_acceleration: bool) -> Result<(), Error> {
        let skin = self.skin();
        let cells = self.sort_by_cell(skin, carry_acceleration)?;
        let support = self
            .is_mixed()
            .then_some(self.particles.support_radius.as_slice());
        let own = self.own_support();
        self.verlet
            .rebuild(&cells, &self.particles.is_wall, support, own, skin);
        self.rebuilds += 1;
        Ok(())
    }

    fn fill_pairs(&mut self) {
        let support = self
            .is_mixed()
            .then_some(self.particles.support_radius.as_slice());
        self.step_pairs.fill(
            &self.verlet,
            &self.particles.position,
            &self.kernel,
            &self.particles.is_wall,
            support,
            self.own_support(),
        );
    }

    /// True when the pressure term of mixed pairs uses each particle's own support
    /// ([`PressureGradient::OwnSupport`]) and the set is mixed.
    fn own_support(&self) -> bool {
        self.params.pressure_gradient == PressureGradient::OwnSupport && self.is_mixed()
    }

    /// Fill the full pair list (r_ab, W_ab, s_ab per pair) at the current positions, for the
    /// adaptivity's planning (the step's own loops use the compact pairs).
    pub fn fill_full_pairs(&mut self) {
        let support = self
            .is_mixed()
            .then_some(self.particles.support_radius.as_slice());
        self.pairs.fill(
            &self.verlet,
            &self.particles.position,
            &self.kernel,
            support,
        );
    }

    /// The kernel (support radius h).
    pub fn kernel(&self) -> &Kernel<D> {
        &self.kernel
    }

    /// dv/dt (m/s²) of the last evaluation, per particle.
    pub fn acceleration(&self) -> &[[f64; D]] {
        &self.acceleration
    }

    /// The stable time step (s) for the current state ([`time_step`]); the maxima of |v| and
    /// |a| come from the last step's closing kick (recomputed after the particles were edited
    /// through [`Solver::state_mut`] or [`Solver::refresh`]).
    pub fn stable_dt(&self) -> f64 {
        let (v_max, a_max) = self.maxima.unwrap_or_else(|| {
            let p = &self.particles;
            time_step::maxima(&p.velocity, &self.acceleration, &p.is_wall)
        });
        self.params.limits(self.h_range.0).dt(v_max, a_max)
    }

    /// One kick–drift–kick step of length `dt` (s), see [`integrator`]:
    ///
    /// 1. half kick v += dt/2 · a (a of the last force evaluation);
    /// 2. continuity dρ/dt at the current positions with the half-step velocities, on the pairs
    ///    and density gradient of the last force evaluation (the positions have not changed);
    /// 3. drift x += dt · v, ρ += dt · dρ/dt, p = EOS(ρ);
    /// 4. forces at the new positions: wall states, then dv/dt and the density gradient
    ///    (forming the new pairs on the way);
    /// 5. closing half kick v += dt/2 · a, with the next time step's maxima and the health check.
    ///
    /// Passes are fused where they walk the same particles: the half kick packs the continuity
    /// records, the drift applies the equation of state and the Verlet list's reach check, and
    /// the closing kick finds the maxima.
    pub fn step(&mut self, dt: f64) -> Result<(), Error> {
        if !self.verlet.is_current_for(self.particles.len()) {
            self.refresh()?;
        }
        let moved = self.kick_and_drift(dt);
        self.forces(moved)?;
        let report = self.timed(Phase::Integration, |s| s.closing_kick(0.5 * dt));
        self.maxima = Some((report.v_max, report.a_max));
        self.time += dt;
        self.steps += 1;
        match report.first_unhealthy {
            None => Ok(()),
            Some(a) => Err(self.unhealthy(a)),
        }
    }

    /// Steps 1–3 of [`Solver::step`] (the half kick, continuity, the drift); true when some
    /// particle left the Verlet list's reach.
    fn kick_and_drift(&mut self, dt: f64) -> bool {
        self.maxima = None;
        self.timed(Phase::Forces, |s| {
            s.half_kick(0.5 * dt);
            s.continuity();
        });
        self.timed(Phase::Integration, |s| s.drift(dt))
    }

    /// Half kick v += τ a of the fluid particles (τ in s), packing the continuity loop's
    /// records with the kicked velocities in the same pass.
    fn half_kick(&mut self, tau: f64) {
        let guard = self.params.tank.as_ref().zip(self.params.no_penetration);
        let mixed = self.is_mixed();
        continuity::kick_and_pack(
            &mut self.particles,
            &self.acceleration,
            tau,
            &self.gradient,
            guard,
            mixed,
            &mut self.rate_neighbors,
        );
    }

    /// dρ/dt of every particle (δ-SPH continuity) on the step's pairs.
    fn continuity(&mut self) {
        let prm = &self.params;
        let rate = DensityRate {
            particles: &self.particles,
            neighbors: &self.rate_neighbors,
            diffusion: prm.delta * prm.smoothing_length() * prm.eos.speed_of_sound,
            base_support: prm.support_radius,
            mixed: self.is_mixed(),
        };
        pair_loop::run(&rate, &self.step_pairs, &mut self.density_rate);
    }

    /// Drift x += Δt v, ρ += Δt dρ/dt and p = EOS(ρ) ([`integrator::drift`]); true when some
    /// particle left the Verlet list's reach.
    fn drift(&mut self, dt: f64) -> bool {
        integrator::drift(
            &mut self.particles,
            &self.density_rate,
            dt,
            &self.params.eos,
            self.verlet.displacement(),
        )
    }

    /// The renormalised density gradient ⟨∇ρ⟩ᴸ of the current pairs and densities, in its own
    /// loop (a force evaluation computes it together with the momentum).
    fn density_gradient(&mut self) {
        let stage = DensityGradient {
            particles: &self.particles,
        };
        pair_loop::run(&stage, &self.step_pairs, &mut self.gradient);
    }

    /// An evaluation without a drift before it (the first one, or after positions were
    /// edited): the pressures from the densities and the Verlet list's reach check, then
    /// [`Solver::forces`].
    fn forces_from_positions(&mut self) -> Result<(), Error> {
        let moved = self.timed(Phase::Integration, |s| {
            let p = &mut s.particles;
            eos::pressure(&s.params.eos, &p.density, &mut p.pressure);
            s.verlet.needs_rebuild(&p.position)
        });
        self.forces(moved)
    }

    /// Forces at the new positions, whose pressures the drift has set: the neighbours anew when
    /// `moved` (some particle left the Verlet list's reach), then wall states → momentum and
    /// density gradient (which also forms the step's compact pairs).
    fn forces(&mut self, moved: bool) -> Result<(), Error> {
        if moved {
            self.timed(Phase::Neighbors, |s| s.rebuild_neighbors(false))?;
        }
        self.timed(Phase::Forces, |s| {
            s.wall_states();
            s.momentum();
        });
        Ok(())
    }

    /// The wall particles' states (Adami et al. 2012) from the fluid among their candidates,
    /// packing the momentum loop's records of all particles in the same pass; then the walls'
    /// p_w and ρ_w into the particle arrays.
    fn wall_states(&mut self) {
        let prm = &self.params;
        let p = &self.particles;
        let walls = WallStage {
            particles: p,
            gravity: prm.gravity,
            eos: prm.eos,
        };
        let support = self.is_mixed().then_some(p.support_radius.as_slice());
        momentum::pack_with_walls(
            &walls,
            &self.verlet,
            &self.kernel,
            support,
            prm.wall,
            &mut self.walls,
            &mut self.momentum_neighbors,
        );
        adami2012::apply(&self.walls, &mut self.particles);
    }

    /// dv/dt and the density gradient of every fluid particle, forming the step's compact pairs
    /// from the Verlet candidates in the same loop.
    fn momentum(&mut self) {
        let prm = &self.params;
        let acc = Acceleration {
            particles: &self.particles,
            neighbors: &self.momentum_neighbors,
            gravity: prm.gravity,
            viscosity: prm.alpha * prm.eos.speed_of_sound * prm.smoothing_length(),
            smoothing_length: prm.smoothing_length(),
            base_support: prm.support_radius,
            mixed: self.is_mixed(),
            own_support: self.own_support(),
            wall: prm.wall,
            tank: prm.tank.as_ref(),
            sound_speed: prm.eos.speed_of_sound,
        };
        acc.run(
            &self.verlet,
            &self.kernel,
            &mut self.step_pairs,
            &mut self.acceleration,
            &mut self.gradient,
        );
    }

    /// Build the cell list (cell size from the largest support radius) and reorder the
    /// particles into its order: cells along the curve of [`crate::neighbors::curve`], by id inside a cell, so that the
    /// cell list's sorted indices are the particle indices. The order, and with it every
    /// neighbour row, depends on the positions and ids only, not on the order the particles
    /// were in before. With `carry_acceleration` the accelerations of the last evaluation move
    /// with their particles (otherwise they are about to be recomputed).
    fn sort_by_cell(&mut self, skin: f64, carry_acceleration: bool) -> Result<CellList<D>, Error> {
        let cells = CellList::with_keys(
            &self.particles.position,
            self.h_range.1 + skin,
            &self.particles.id,
        )?;
        self.apply_cell_order(&cells, carry_acceleration);
        Ok(cells)
    }

    /// Reorder the particles into the order of `cells` (built on their current positions),
    /// with the accelerations when `carry_acceleration`.
    fn apply_cell_order(&mut self, cells: &CellList<D>, carry_acceleration: bool) {
        if cells
            .order()
            .iter()
            .enumerate()
            .any(|(s, &i)| s != i as usize)
        {
            // After this, array index s is the cell list's sorted index s.
            self.particles.permute(cells.order(), &mut self.scratch);
            if carry_acceleration && self.acceleration.len() == cells.len() {
                let acc: Vec<[f64; D]> = cells
                    .order()
                    .iter()
                    .map(|&i| self.acceleration[i as usize])
                    .collect();
                self.acceleration = acc;
            }
        }
    }
}
