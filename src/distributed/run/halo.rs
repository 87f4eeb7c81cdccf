//! The solver's [`Halo`] over MPI: the particles cut along the cell curve into P pieces of
//! equal work, the ghosts of every piece, and their renewal by point-to-point messages.
//!
//! * **Pieces.** The cells of the solver's grid (the grid of all particles, search radius
//!   h + skin) are ordered along [`crate::neighbors::curve`]; rank r owns the particles whose
//!   cell lies in its range of the curve, `cuts[r]..cuts[r + 1]`. The cuts put the same work on
//!   every rank, a particle's work being its Verlet candidates plus one (fluid, walls alike);
//!   they are kept while the grid keeps its shape and the imbalance (the largest rank's work over
//!   the mean, minus one) stays within [`Balance::threshold`].
//! * **Ghosts.** Rank q holds a copy of every particle in a cell next to one of its own cells (the
//!   3^D cells around it): every particle within the Verlet reach of one of its own.
//! * **Renewal.** Each owner sends the ghosts' words to the ranks holding them, ordered by id on
//!   both sides, by non-blocking sends.

use super::state::Packed;
use crate::distributed::Comm;
use crate::error::Error;
use crate::neighbors::curve::curve_ranks;
use crate::neighbors::grid::GridShape;
use crate::solver::Particles;
use crate::solver::halo::{Halo, Received};

/// When the pieces are cut anew.
#[derive(Clone, Copy, Debug)]
pub struct Balance {
    /// Largest tolerated imbalance (the largest rank's work over the mean, minus one; the
    /// run's `--rebalance`, [`crate::solver::RunOptions::rebalance`]).
    pub threshold: f64,
}

/// What the halo has done so far (for the run's report).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HaloStats {
    /// Repartitions (one per Verlet list rebuild).
    pub repartitions: u64,
    /// Times the curve was cut anew.
    pub cuts: u64,
    /// The imbalance after the last repartition (after its cuts, when it cut anew).
    pub imbalance: f64,
    /// Ghosts held at the last repartition.
    pub ghosts: u64,
    /// Particles owned at the last repartition.
    pub owned: u64,
    /// Ghost renewals (three per step).
    pub exchanges: u64,
    /// Wall time in the renewals, waiting for the other ranks included (s).
    pub exchange_time: f64,
    /// Wall time in the repartitions (s).
    pub repartition_time: f64,
}

/// The solver's halo of one rank (see the module docs).
pub struct CurveHalo<'c, const D: usize> {
    comm: &'c Comm,
    balance: Balance,
    /// Curve ranges: rank r owns the cells at curve places `cuts[r]..cuts[r + 1]`.
    cuts: Vec<u64>,
    /// The grid's cells per axis the cuts and `curve` belong to.
    dims: [usize; D],
    /// Curve place of every cell (row-major cell index).
    curve: Vec<u32>,
    owned: Vec<bool>,
    /// Per peer rank: the ids this rank sends, and the ids of its ghosts from that rank.
    send_ids: Vec<Vec<u32>>,
    ghost_ids: Vec<Vec<u32>>,
    /// Per peer with traffic: (rank, local indices to send, local indices received), by id.
    links: Vec<(usize, Vec<u32>, Vec<u32>)>,
    /// All received ghosts' local indices, in the order of the received words.
    ghosts: Vec<u32>,
    words: Vec<f64>,
    stats: HaloStats,
}

impl<'c, const D: usize> CurveHalo<'c, D> {
    /// The halo of this rank; every local particle counts as owned until the first
    /// repartition hands it to its owner.
    pub fn new(comm: &'c Comm, balance: Balance) -> Self {
        Self {
            comm,
            balance,
            cuts: Vec::new(),
            dims: [0; D],
            curve: Vec::new(),
            owned: Vec::new(),
            send_ids: vec![Vec::new(); comm.size()],
            ghost_ids: vec![Vec::new(); comm.size()],
            links: Vec::new(),
            ghosts: Vec::new(),
            words: Vec::new(),
            stats: HaloStats::default(),
        }
    }

    /// Count all `n` particles held as owned, as before the first repartition (after the
    /// arrays were replaced by a share of a new set: the next repartition hands them to their
    /// owners).
    pub fn hold_all(&mut self, n: usize) {
        self.owned = vec![true; n];
        self.links.clear();
        self.ghosts.clear();
    }

    /// What the halo has done so far.
    pub fn stats(&self) -> HaloStats {
        self.stats
    }

    /// The rank owning curve place `key`.
    fn owner(&self, key: u64) -> usize {
        self.cuts[1..self.comm.size()].partition_point(|&c| c <= key)
    }

    /// Cut the curve anew when the grid changed shape or the work is out of balance
    /// (collective).
    fn balance(&mut self, keys: &[u64], cost: &[u64]) -> Result<(), Error> {
        let p = self.comm.size();
        let fresh = self.cuts.len() != p + 1 || {
            self.stats.imbalance = self.imbalance(keys, cost);
            self.stats.imbalance > self.balance.threshold
        };
        if !fresh {
            return Ok(());
        }
        // the work per curve place, merged on rank 0, cut into P equal parts
        let mut per_place: Vec<(u64, u64)> =
            keys.iter().copied().zip(cost.iter().copied()).collect();
        per_place.sort_unstable();
        let mut words = Vec::new();
        for (k, c) in merge(per_place) {
            words.extend([k, c]);
        }
        let mut bytes = Vec::new();
        if let Some((all, _)) = self.comm.gather_to_root(&words)? {
            let mut pairs: Vec<(u64, u64)> = all.chunks_exact(2).map(|w| (w[0], w[1])).collect();
            pairs.sort_unstable();
            let pairs = merge(pairs);
            let total: u64 = pairs.iter().map(|e| e.1).sum();
            let mut cuts = vec![0u64];
            let mut sum = 0u64;
            for &(k, c) in &pairs {
                // a piece starts at the first place whose work before it reaches its share
                while cuts.len() < p
                    && (sum as u128) * (p as u128) >= (cuts.len() as u128) * (total as u128)
                {
                    cuts.push(k);
                }
                sum += c;
            }
            while cuts.len() < p {
                cuts.push(u64::MAX);
            }
            cuts.push(u64::MAX);
            bytes = cuts.iter().flat_map(|c| c.to_le_bytes()).collect();
        }
        self.comm.broadcast_bytes(0, &mut bytes);
        self.cuts = bytes
            .chunks_exact(8)
            .map(|b| u64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
            .collect();
        self.cuts[0] = 0;
        self.stats.cuts += 1;
        self.stats.imbalance = self.imbalance(keys, cost);
        Ok(())
    }

    /// The largest rank's work over the mean, minus one, with the current cuts (collective).
    fn imbalance(&self, keys: &[u64], cost: &[u64]) -> f64 {
        let mut load = vec![0u64; self.comm.size()];
        for (&k, &c) in keys.iter().zip(cost) {
            load[self.owner(k)] += c;
        }
        let load = self.comm.sum_u64(&load);
        let total: u64 = load.iter().sum();
        let mean = total as f64 / load.len() as f64;
        let max = load.iter().copied().max().unwrap_or(0) as f64;
        if mean > 0.0 { max / mean - 1.0 } else { 0.0 }
    }

    /// The ranks other than `me` owning a cell next to (or at) cell `c` of `grid`.
    fn neighbour_ranks(&self, grid: &GridShape<D>, c: [usize; D], me: usize, out: &mut Vec<usize>) {
        out.clear();
        let offsets = 3usize.pow(D as u32);
        for o in 0..offsets {
            let mut idx = 0usize;
            let mut inside = true;
            let mut rest = o;
            let mut cell = [0usize; D];
            for k in 0..D {
                let d = rest % 3;
                rest /= 3;
                let x = c[k] as isize + d as isize - 1;
                if x < 0 || x >= grid.dims[k] as isize {
                    inside = false;
                    break;
                }
                cell[k] = x as usize;
            }
            if !inside {
                continue;
            }
            for k in (0..D).rev() {
                idx = idx * grid.dims[k] + cell[k];
            }
            let r = self.owner(self.curve[idx] as u64);
            if r != me && !out.contains(&r) {
                out.push(r);
            }
        }
    }
}

/// The cell grid of all ranks' `positions` (each rank's own) for the search radius `radius`
/// (collective): the single-process grid of the global bounding box and count.
pub(super) fn global_grid<const D: usize>(
    comm: &Comm,
    positions: &[[f64; D]],
    radius: f64,
) -> Result<GridShape<D>, Error> {
    let finite = positions.iter().flatten().all(|x| x.is_finite());
    comm.agree(if finite {
        Ok(())
    } else {
        Err(Error::Simulation(
            "a particle has a non-finite position".into(),
        ))
    })?;
    let mut bounds = vec![f64::INFINITY; 2 * D];
    for x in positions {
        for k in 0..D {
            bounds[k] = bounds[k].min(x[k]);
            bounds[D + k] = bounds[D + k].min(-x[k]);
        }
    }
    let bounds = comm.min_f64(&bounds);
    let n = comm.sum_u64(&[positions.len() as u64])[0] as usize;
    let lo: [f64; D] = std::array::from_fn(|k| bounds[k]);
    let hi: [f64; D] = std::array::from_fn(|k| -bounds[D + k]);
    comm.agree(GridShape::new(lo, hi, n, radius))
}

/// Merge the entries of equal place (sorted by place), adding their work.
fn merge(sorted: Vec<(u64, u64)>) -> Vec<(u64, u64)> {
    let mut out: Vec<(u64, u64)> = Vec::with_capacity(sorted.len());
    for (k, c) in sorted {
        match out.last_mut() {
            Some(last) if last.0 == k => last.1 += c,
            _ => out.push((k, c)),
        }
    }
    out
}

/// Send every packed particle to the ranks `dest(i)` names (collective); the particles
/// received, with the rank each came from.
fn send_to(
    comm: &Comm,
    packed: &Packed,
    dest: &[Vec<usize>],
) -> Result<(Packed, Vec<usize>), Error> {
    let p = comm.size();
    let mut per_rank: Vec<Vec<u64>> = vec![Vec::new(); p];
    for (i, ranks) in dest.iter().enumerate() {
        for &r in ranks {
            per_rank[r].extend_from_slice(packed.row(i));
        }
    }
    let counts: Vec<usize> = per_rank.iter().map(Vec::len).collect();
    let send: Vec<u64> = per_rank.concat();
    let (recv, from) = comm.all_to_all(&send, &counts)?;
    let mut source = Vec::with_capacity(recv.len() / packed.width());
    for (q, &n) in from.iter().enumerate() {
        source.extend(std::iter::repeat_n(q, n / packed.width()));
    }
    let width = packed.width();
    Ok((Packed::from_words(recv, width), source))
}

impl<const D: usize> Halo<D> for CurveHalo<'_, D> {
    fn any(&mut self, local: bool) -> Result<bool, Error> {
        Ok(self.comm.sum_u64(&[u64::from(local)])[0] > 0)
    }

    fn max(&mut self, local: [f64; 2]) -> Result<[f64; 2], Error> {
        let m = self.comm.max_f64(&local);
        Ok([m[0], m[1]])
    }

    fn repartition(
        &mut self,
        particles: &mut Particles<D>,
        acceleration: &mut Vec<[f64; D]>,
        cost: Option<&[u32]>,
        radius: f64,
    ) -> Result<GridShape<D>, Error> {
        let start = std::time::Instant::now();
        let me = self.comm.rank();
        let n = particles.len();
        // this rank's own particles, with their work
        let keep: Vec<bool> = if self.owned.len() == n {
            self.owned.clone()
        } else {
            vec![true; n]
        };
        let own = Packed::of(particles, acceleration, cost, &keep);
        let positions = own.positions::<D>();
        let grid = global_grid(self.comm, &positions, radius)?;
        if grid.dims != self.dims {
            self.curve = curve_ranks(grid.dims);
            self.dims = grid.dims;
            self.cuts.clear();
        }
        let keys: Vec<u64> = positions
            .iter()
            .map(|x| self.curve[grid.index_of(x)] as u64)
            .collect();
        self.balance(&keys, &own.costs())?;
        // the particles to their owners
        let dest: Vec<Vec<usize>> = keys.iter().map(|&k| vec![self.owner(k)]).collect();
        let (mine, _) = send_to(self.comm, &own, &dest)?;
        // the ghosts from their owners
        let positions = mine.positions::<D>();
        let mut ghost_dest = Vec::with_capacity(positions.len());
        let mut near = Vec::new();
        let mut last: Option<(usize, Vec<usize>)> = None;
        for x in &positions {
            let idx = grid.index_of(x);
            match &last {
                Some((i, ranks)) if *i == idx => ghost_dest.push(ranks.clone()),
                _ => {
                    self.neighbour_ranks(&grid, grid.cell_of(x), me, &mut near);
                    near.sort_unstable();
                    ghost_dest.push(near.clone());
                    last = Some((idx, near.clone()));
                }
            }
        }
        let (ghosts, source) = send_to(self.comm, &mine, &ghost_dest)?;
        for ids in self.send_ids.iter_mut().chain(self.ghost_ids.iter_mut()) {
            ids.clear();
        }
        for (i, ranks) in ghost_dest.iter().enumerate() {
            for &r in ranks {
                self.send_ids[r].push(mine.id(i));
            }
        }
        for (g, &q) in source.iter().enumerate() {
            self.ghost_ids[q].push(ghosts.id(g));
        }
        let n_own = mine.len();
        self.stats.repartitions += 1;
        self.stats.owned = n_own as u64;
        self.stats.ghosts = ghosts.len() as u64;
        let all = mine.append(ghosts);
        all.unpack(particles, acceleration);
        self.owned = (0..particles.len()).map(|i| i < n_own).collect();
        self.stats.repartition_time += start.elapsed().as_secs_f64();
        Ok(grid)
    }

    fn sorted(&mut self, particles: &Particles<D>) -> Result<(), Error> {
        let mut by_id: Vec<(u32, u32)> = (particles.id.iter().copied()).zip(0u32..).collect();
        by_id.sort_unstable();
        let index = |id: u32| -> Result<u32, Error> {
            by_id
                .binary_search_by_key(&id, |e| e.0)
                .map(|j| by_id[j].1)
                .map_err(|_| Error::Distributed(format!("particle {id} is not held here")))
        };
        self.owned = vec![true; particles.len()];
        self.links.clear();
        self.ghosts.clear();
        for q in 0..self.comm.size() {
            let (send, recv) = (&mut self.send_ids[q], &mut self.ghost_ids[q]);
            if send.is_empty() && recv.is_empty() {
                continue;
            }
            send.sort_unstable();
            recv.sort_unstable();
            let send: Vec<u32> = send.iter().map(|&id| index(id)).collect::<Result<_, _>>()?;
            let recv: Vec<u32> = recv.iter().map(|&id| index(id)).collect::<Result<_, _>>()?;
            for &g in &recv {
                self.owned[g as usize] = false;
            }
            self.ghosts.extend_from_slice(&recv);
            self.links.push((q, send, recv));
        }
        Ok(())
    }

    fn owned(&self) -> &[bool] {
        &self.owned
    }

    fn retain(&mut self, keep: &[bool]) {
        crate::io::retain_rows(&mut self.owned, keep);
        // the indices are renewed by the repartition that follows every removal
        self.links.clear();
        self.ghosts.clear();
    }

    fn exchange(
        &mut self,
        width: usize,
        pack: &dyn Fn(usize, &mut Vec<f64>),
    ) -> Result<Received<'_>, Error> {
        let start = std::time::Instant::now();
        let sends: Vec<(usize, Vec<f64>)> = (self.links.iter())
            .filter(|l| !l.1.is_empty())
            .map(|(q, send, _)| {
                let mut words = Vec::with_capacity(width * send.len());
                for &i in send {
                    pack(i as usize, &mut words);
                }
                (*q, words)
            })
            .collect();
        if sends
            .iter()
            .zip(self.links.iter().filter(|l| !l.1.is_empty()))
            .any(|(s, l)| s.1.len() != width * l.1.len())
        {
            return Err(Error::Distributed(format!(
                "a ghost's record is not {width} words"
            )));
        }
        self.words.clear();
        self.words.resize(width * self.ghosts.len(), 0.0);
        let mut rest = &mut self.words[..];
        let mut recvs = Vec::new();
        for (q, _, recv) in &self.links {
            let (buffer, tail) = std::mem::take(&mut rest).split_at_mut(width * recv.len());
            rest = tail;
            if !recv.is_empty() {
                recvs.push((*q, buffer));
            }
        }
        self.comm.exchange_f64(&sends, &mut recvs);
        self.stats.exchanges += 1;
        self.stats.exchange_time += start.elapsed().as_secs_f64();
        Ok(Received {
            ghosts: &self.ghosts,
            words: &self.words,
            width,
        })
    }
}
