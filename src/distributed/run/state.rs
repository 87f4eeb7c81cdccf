//! A particle's full state as `u64` words (floats by their bits), for the messages of a
//! distributed run: to a new owner, as a ghost, or gathered on rank 0.
//!
//! Per particle, in this order: position (D), velocity (D), acceleration of the last
//! evaluation (D), density, pressure, mass, support radius, wall flag, id, the refinement
//! bookkeeping (level, family, born, calm) and the work (Verlet candidates plus one).

use crate::solver::Particles;
use crate::solver::particles::Refinement;

/// Words per particle in dimension `d`.
pub const fn width(d: usize) -> usize {
    3 * d + 11
}

/// Packed particles, [`width`] words each.
#[derive(Clone, Debug, Default)]
pub struct Packed {
    words: Vec<u64>,
    width: usize,
}

impl Packed {
    /// The particles `a` with `keep[a]` of `p`, in their order, with their accelerations
    /// (zero where `acceleration` is short) and work (one where `cost` is `None`).
    pub fn of<const D: usize>(
        p: &Particles<D>,
        acceleration: &[[f64; D]],
        cost: Option<&[u32]>,
        keep: &[bool],
    ) -> Self {
        let width = width(D);
        let mut words = Vec::with_capacity(width * p.len());
        for a in (0..p.len()).filter(|&a| keep[a]) {
            let acc = acceleration.get(a).copied().unwrap_or([0.0; D]);
            words.extend(p.position[a].iter().map(|x| x.to_bits()));
            words.extend(p.velocity[a].iter().map(|x| x.to_bits()));
            words.extend(acc.iter().map(|x| x.to_bits()));
            let r = p.refinement[a];
            words.extend([
                p.density[a].to_bits(),
                p.pressure[a].to_bits(),
                p.mass[a].to_bits(),
                p.support_radius[a].to_bits(),
                u64::from(p.is_wall[a]),
                u64::from(p.id[a]),
                u64::from(r.level),
                u64::from(r.family),
                r.born,
                u64::from(r.calm),
                cost.map_or(1, |c| u64::from(c[a])),
            ]);
        }
        Self { words, width }
    }

    /// Particles received as words, [`width`] per particle.
    pub fn from_words(words: Vec<u64>, width: usize) -> Self {
        Self { words, width }
    }

    /// Words per particle.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.words.len().checked_div(self.width).unwrap_or(0)
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The words of particle `i`.
    pub fn row(&self, i: usize) -> &[u64] {
        &self.words[i * self.width..(i + 1) * self.width]
    }

    /// All words.
    pub fn words(&self) -> &[u64] {
        &self.words
    }

    /// The positions.
    pub fn positions<const D: usize>(&self) -> Vec<[f64; D]> {
        (0..self.len())
            .map(|i| std::array::from_fn(|k| f64::from_bits(self.row(i)[k])))
            .collect()
    }

    /// Particle `i`'s id.
    pub fn id(&self, i: usize) -> u32 {
        self.row(i)[self.width - 6] as u32
    }

    /// The particles' work.
    pub fn costs(&self) -> Vec<u64> {
        (0..self.len())
            .map(|i| self.row(i)[self.width - 1])
            .collect()
    }

    /// These particles followed by `other`'s.
    pub fn append(mut self, other: Packed) -> Self {
        self.words.extend(other.words);
        self
    }

    /// Replace `p` and `acceleration` by these particles, in order.
    pub fn unpack<const D: usize>(&self, p: &mut Particles<D>, acceleration: &mut Vec<[f64; D]>) {
        *p = Particles::default();
        acceleration.clear();
        let f = |w: u64| f64::from_bits(w);
        for i in 0..self.len() {
            let w = self.row(i);
            let vec = |at: usize| -> [f64; D] { std::array::from_fn(|k| f(w[at + k])) };
            p.position.push(vec(0));
            p.velocity.push(vec(D));
            acceleration.push(vec(2 * D));
            let s = &w[3 * D..];
            p.density.push(f(s[0]));
            p.pressure.push(f(s[1]));
            p.mass.push(f(s[2]));
            p.support_radius.push(f(s[3]));
            p.is_wall.push(s[4] != 0);
            p.id.push(s[5] as u32);
            p.refinement.push(Refinement {
                level: s[6] as u8,
                family: s[7] as u32,
                born: s[8],
                calm: s[9] as u32,
            });
        }
    }
}
