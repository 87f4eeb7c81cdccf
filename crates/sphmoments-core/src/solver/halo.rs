//! The step of one part of a particle set that several processes share (a distributed run):
//! each process *owns* the particles of its part and holds copies (*ghosts*) of the other
//! parts' particles that its own particles can reach; [`Halo`] is how it talks to the others.
//!
//! The step is [`Solver::step`]'s, phase by phase, with the ghosts' fields renewed from their
//! owners wherever a phase reads a neighbour's field that a phase before it changed:
//!
//! | after | renewed on the ghosts |
//! |---|---|
//! | the drift | ρ and p (their rates need the ghosts' own neighbours) |
//! | the wall states | the walls' p_w, ρ_w and v_w (Adami et al. 2012) |
//! | the forces | dv/dt and ⟨∇ρ⟩ᴸ |
//!
//! Everything else a ghost needs follows from these by the same per-particle operations its
//! owner applies (the kicks, the drift of x, the no-penetration guard), so it has the same bits.
//! A ghost's own rates are never needed: its Verlet row is left empty, so the step's loops pass
//! over it at no cost, and whatever they leave in its rates is replaced by its owner's.
//! Every collective decision is global: the Verlet list is rebuilt on every part when some
//! particle of any part has moved too far, the time step's maxima are those of all owned
//! particles. With all particles within the Verlet reach of an owned particle present, on the
//! cell grid of the whole set ([`crate::neighbors::CellList::on_grid`]) and ordered by id inside
//! a cell, an owned particle's neighbour rows are the single-process run's, and so are its sums,
//! bit for bit.

use super::integrator::kick_and_report;
use super::time_step::norm;
use super::{Error, Phase, Solver, eos};
use crate::neighbors::CellList;
use crate::neighbors::grid::GridShape;
use crate::solver::particles::Particles;

/// What the shared step asks of the other processes. Every method is collective: every
/// process calls it at the same point of the step.
pub trait Halo<const D: usize> {
    /// True when `local` is true on some process.
    fn any(&mut self, local: bool) -> Result<bool, Error>;

    /// The element-wise maxima over the processes.
    fn max(&mut self, local: [f64; 2]) -> Result<[f64; 2], Error>;

    /// Hand the particles over to their new owners and bring in the new ghosts (at a rebuild of
    /// the Verlet list). On entry `particles` and `acceleration` (empty, or one per particle)
    /// hold this process's owned particles and its old ghosts ([`Halo::owned`]); on exit its
    /// new owned particles and ghosts, in any order. `cost` holds each particle's work (its
    /// Verlet candidates plus one) when known. Returns the cell grid of all particles for the
    /// search radius `radius` (m).
    fn repartition(
        &mut self,
        particles: &mut Particles<D>,
        acceleration: &mut Vec<[f64; D]>,
        cost: Option<&[u32]>,
        radius: f64,
    ) -> Result<GridShape<D>, Error>;

    /// The particles after they were sorted into the cell list's order (the ghosts' places).
    fn sorted(&mut self, particles: &Particles<D>) -> Result<(), Error>;

    /// Per particle of this process: true when it owns it.
    fn owned(&self) -> &[bool];

    /// Remove the particles whose `keep` entry is false from the ownership table (they were
    /// removed from the arrays).
    fn retain(&mut self, keep: &[bool]);

    /// Renew the ghosts: `pack(i, words)` appends `width` words of owned particle i for the
    /// processes that hold it as a ghost; returns the words the owners sent for this process's
    /// ghosts.
    fn exchange(
        &mut self,
        width: usize,
        pack: &dyn Fn(usize, &mut Vec<f64>),
    ) -> Result<Received<'_>, Error>;
}

/// The words the owners sent for a process's ghosts ([`Halo::exchange`]).
#[derive(Clone, Copy, Debug)]
pub struct Received<'a> {
    /// The ghosts' indices, in the order of their words.
    pub ghosts: &'a [u32],
    /// `width` words per ghost.
    pub words: &'a [f64],
    /// Words per ghost.
    pub width: usize,
}

impl<'a> Received<'a> {
    /// Each ghost's index with its words.
    pub fn iter(&self) -> impl Iterator<Item = (usize, &'a [f64])> + 'a {
        let (ghosts, words, width) = (self.ghosts, self.words, self.width);
        ghosts
            .iter()
            .enumerate()
            .map(move |(j, &g)| (g as usize, &words[j * width..(j + 1) * width]))
    }
}

impl<const D: usize> Solver<D> {
    /// [`Solver::from_state`] for one part of a shared set: `particles` and `acceleration` are
    /// this process's share (any share: the first rebuild hands them to their owners). The
    /// accelerations are those of the last evaluation (a resumed run), or empty before the
    /// first one ([`Solver::evaluate_shared`]).
    pub fn from_state_shared(
        params: super::Params<D>,
        particles: Particles<D>,
        acceleration: Vec<[f64; D]>,
        time: f64,
        steps: u64,
        halo: &mut impl Halo<D>,
    ) -> Result<Self, Error> {
        let mut s = Self::unsorted(params, particles, acceleration, time, steps)?;
        s.refresh_shared(halo)?;
        Ok(s)
    }

    /// The first force evaluation of a shared run ([`Solver::new`]'s).
    pub fn evaluate_shared(&mut self, halo: &mut impl Halo<D>) -> Result<(), Error> {
        let moved = self.timed(Phase::Integration, |s| {
            let p = &mut s.particles;
            eos::pressure(&s.params.eos, &p.density, &mut p.pressure);
            s.verlet.needs_rebuild(&p.position)
        });
        let moved = halo.any(moved)?;
        self.forces_shared(moved, halo)
    }

    /// [`Solver::refresh`] of a shared run (collective): the particles handed to their owners,
    /// the cell order, the pairs and the density gradient, the ghosts' gradients renewed.
    pub fn refresh_shared(&mut self, halo: &mut impl Halo<D>) -> Result<(), Error> {
        self.maxima = None;
        self.h_range = self.global_support_range(halo)?;
        self.rebuild_shared(true, halo)?;
        self.fill_pairs();
        self.density_gradient();
        let gradient = &self.gradient;
        let received = halo.exchange(D, &|i, w| w.extend_from_slice(&gradient[i]))?;
        for (g, w) in received.iter() {
            self.gradient[g].copy_from_slice(w);
        }
        Ok(())
    }

    /// [`Particles::support_range`] of all processes' owned particles (collective; every held
    /// particle counts as owned before the first repartition), with [`Solver::refresh`]'s
    /// fallback to the base h for an empty or degenerate set. Minima and maxima are exact, so
    /// every process gets the single-process range.
    fn global_support_range(&self, halo: &mut impl Halo<D>) -> Result<(f64, f64), Error> {
        let owned = halo.owned();
        let p = &self.particles;
        let all = owned.len() != p.len();
        let mut local = [f64::NEG_INFINITY, 0.0f64];
        for a in (0..p.len()).filter(|&a| all || owned[a]) {
            local[0] = local[0].max(-p.support_radius[a]);
            local[1] = local[1].max(p.support_radius[a]);
        }
        let [lo, hi] = halo.max(local)?;
        let h0 = self.params.support_radius;
        if !(hi > 0.0 && -lo > 0.0 && hi.is_finite()) {
            return Ok((h0, h0));
        }
        Ok((-lo, hi))
    }

    /// [`Solver::stable_dt`] of a shared run (collective): the maxima of |v| and |a| over all
    /// processes' owned fluid particles.
    pub fn stable_dt_shared(&mut self, halo: &mut impl Halo<D>) -> Result<f64, Error> {
        if self.maxima.is_none() {
            self.global_maxima(halo)?;
        }
        Ok(self.stable_dt())
    }

    /// The maxima of |v| and |a| over all processes' owned fluid particles (collective).
    fn global_maxima(&mut self, halo: &mut impl Halo<D>) -> Result<(), Error> {
        let owned = halo.owned();
        let p = &self.particles;
        let mut local = [0.0f64; 2];
        for a in (0..p.len()).filter(|&a| owned[a] && !p.is_wall[a]) {
            local[0] = local[0].max(norm(&p.velocity[a]));
            local[1] = local[1].max(norm(&self.acceleration[a]));
        }
        let [v_max, a_max] = halo.max(local)?;
        self.maxima = Some((v_max, a_max));
        Ok(())
    }

    /// [`Solver::step`] of a shared run (collective). Errors when an owned particle fails the
    /// health check (the other processes return `Ok`: the caller makes them agree).
    pub fn step_shared(&mut self, dt: f64, halo: &mut impl Halo<D>) -> Result<(), Error> {
        if halo.any(!self.verlet.is_current_for(self.particles.len()))? {
            self.refresh_shared(halo)?;
        }
        let moved = self.kick_and_drift(dt);
        let p = &self.particles;
        let received = halo.exchange(2, &|i, w| w.extend([p.density[i], p.pressure[i]]))?;
        for (g, w) in received.iter() {
            self.particles.density[g] = w[0];
            self.particles.pressure[g] = w[1];
        }
        let moved = halo.any(moved)?;
        self.forces_shared(moved, halo)?;
        let first = self.timed(Phase::Integration, |s| {
            s.closing_kick_shared(0.5 * dt, halo)
        })?;
        self.time += dt;
        self.steps += 1;
        match first {
            None => Ok(()),
            Some(a) => Err(self.unhealthy(a)),
        }
    }

    /// The closing kick on every particle held (a ghost's acceleration is its owner's, so its
    /// velocity is too); the maxima and the health check of the owned particles. Returns the
    /// first owned particle that fails the check.
    fn closing_kick_shared(
        &mut self,
        tau: f64,
        halo: &mut impl Halo<D>,
    ) -> Result<Option<usize>, Error> {
        let healthy = self.health_check();
        kick_and_report(&mut self.particles, &self.acceleration, tau, healthy);
        let owned = halo.owned();
        let p = &self.particles;
        let first = (0..p.len()).find(|&a| {
            owned[a] && !p.is_wall[a] && !healthy(&p.position[a], &p.velocity[a], p.density[a])
        });
        self.global_maxima(halo)?;
        Ok(first)
    }

    /// [`Solver::forces`] of a shared run: the wall states, the ghost walls' states from their
    /// owners, the momentum and density gradient, and the ghosts' rates from their owners.
    fn forces_shared(&mut self, moved: bool, halo: &mut impl Halo<D>) -> Result<(), Error> {
        if moved {
            self.timed(Phase::Neighbors, |s| s.rebuild_shared(false, halo))?;
        }
        let start = std::time::Instant::now();
        self.wall_states();
        let states = &self.walls;
        let received = halo.exchange(D + 2, &|i, w| {
            let s = &states[i];
            w.extend([s.pressure, s.density]);
            w.extend_from_slice(&s.velocity);
        })?;
        let condition = self.params.wall;
        for (g, w) in received.iter() {
            if !self.particles.is_wall[g] {
                continue;
            }
            let s = &mut self.walls[g];
            s.pressure = w[0];
            s.density = w[1];
            s.velocity.copy_from_slice(&w[2..]);
            self.particles.pressure[g] = s.pressure;
            self.particles.density[g] = s.density;
            self.momentum_neighbors[g] =
                super::momentum::wall_record(&self.particles, g, s, condition);
        }
        self.momentum();
        let (acc, grad) = (&self.acceleration, &self.gradient);
        let received = halo.exchange(2 * D, &|i, w| {
            w.extend_from_slice(&acc[i]);
            w.extend_from_slice(&grad[i]);
        })?;
        for (g, w) in received.iter() {
            self.acceleration[g].copy_from_slice(&w[..D]);
            self.gradient[g].copy_from_slice(&w[D..]);
        }
        self.timings.forces += start.elapsed().as_secs_f64();
        Ok(())
    }

    /// [`Solver::rebuild_neighbors`] of a shared run: the particles handed to their owners
    /// with their work, the cell list on the grid of all particles, the Verlet list.
    fn rebuild_shared(
        &mut self,
        carry_acceleration: bool,
        halo: &mut impl Halo<D>,
    ) -> Result<(), Error> {
        let n = self.particles.len();
        let cost: Option<Vec<u32>> = self.verlet.is_current_for(n).then(|| {
            (0..n)
                .map(|a| self.verlet.row(a).len() as u32 + 1)
                .collect()
        });
        if !carry_acceleration || self.acceleration.len() != n {
            self.acceleration = vec![[0.0; D]; n];
        }
        let skin = self.skin();
        let radius = self.h_range.1 + skin;
        let grid = halo.repartition(
            &mut self.particles,
            &mut self.acceleration,
            cost.as_deref(),
            radius,
        )?;
        let cells = CellList::on_grid(&self.particles.position, radius, &self.particles.id, grid)?;
        self.apply_cell_order(&cells, true);
        halo.sorted(&self.particles)?;
        let own = self.own_support();
        let support = self
            .is_mixed()
            .then_some(self.particles.support_radius.as_slice());
        // the ghosts' rows stay empty: their rates come from their owners
        self.verlet.rebuild_rows_of(
            &cells,
            &self.particles.is_wall,
            support,
            own,
            skin,
            Some(halo.owned()),
        );
        self.rebuilds += 1;
        Ok(())
    }

    /// [`Solver::exclude_lost`] of a shared run (collective): the lost particles this process
    /// owns, in id order; the parts refreshed when some process lost one.
    pub fn exclude_lost_shared(
        &mut self,
        halo: &mut impl Halo<D>,
    ) -> Result<Vec<super::LostParticle<D>>, Error> {
        let lost = self.lost_where(Some(halo.owned()));
        let removed = halo.any(lost.iter().any(|&l| l))?;
        if !removed {
            return Ok(Vec::new());
        }
        let keep: Vec<bool> = lost.iter().map(|&l| !l).collect();
        let out = self.lost_particles(&keep);
        self.retain(&keep);
        halo.retain(&keep);
        self.refresh_shared(halo)?;
        Ok(out)
    }
}
