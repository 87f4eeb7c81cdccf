//! Continuity equation with δ-SPH density diffusion (Antuono et al. 2010, Comput. Phys. Commun.
//! 181:532; Marrone et al. 2011, CMAME 200:1526).
//!
//! dρ_a/dt = ρ_a Σ_b (v_a − v_b)·∇_a W_ab V_b + δ h_s c₀ Σ_{b fluid} ψ_ab·∇_a W_ab V_b,
//! ψ_ab = 2 (ρ_b − ρ_a) r_ba / |r_ba|² − (⟨∇ρ⟩ᴸ_a + ⟨∇ρ⟩ᴸ_b), r_ba = r_b − r_a,
//! with the renormalised density gradient ⟨∇ρ⟩ᴸ_a = L_a Σ_b (ρ_b − ρ_a) ∇_a W_ab V_b,
//! L_a = [Σ_b r_ba ⊗ ∇_a W_ab V_b]⁻¹ (sums over fluid neighbours), V_b = m_b/ρ_b, δ = 0.1.
//! h_s = h/2 is the smoothing length of the δ-SPH papers (their support is 2h_s; ours is h).
//! Wall particles enter the velocity-divergence term with their (zero) wall velocity; the
//! diffusion acts between fluid particles only. Where L_a is near-singular (isolated particles,
//! det < 0.01), the unrenormalised gradient is used.
//!
//! Mixed resolution: every kernel value is W(r_ab, h_ab) with h_ab = (h_a + h_b)/2 (symmetric,
//! see `super::pair_loop`), and the diffusion of a pair uses h_s,ab = h_ab/2.

use super::pair_loop::{PairLoop, StepPairs, separation, support_ratio};
use super::particles::Particles;
use super::rows::PASS_TASK;
use rayon::prelude::*;

/// Below this determinant of L_a⁻¹ the density gradient is not renormalised.
const MIN_DET: f64 = 1e-2;

/// Stage computing ⟨∇ρ⟩ᴸ_a (kg/m^{D+1}) of fluid particles (zero on walls), on its own (the
/// solver's steps take it from the momentum loop; this serves the first step after the
/// particle set changed, and the splitting).
pub(crate) struct DensityGradient<'a, const D: usize> {
    /// Particles (cell-sorted).
    pub particles: &'a Particles<D>,
}

impl<const D: usize> PairLoop<D> for DensityGradient<'_, D> {
    type Out = [f64; D];

    fn particle(&self, pairs: &StepPairs<D>, a: usize) -> [f64; D] {
        let p = self.particles;
        if p.is_wall[a] {
            return [0.0; D];
        }
        let rho_a = p.density[a];
        let mut sums = GradientSums::<D>::default();
        let (nb, s) = pairs.row(a);
        for (&b, &s) in nb.iter().zip(s) {
            let b = b as usize;
            if p.is_wall[b] {
                continue;
            }
            let r_ab = separation(&p.position, a, b);
            let v_b = p.mass[b] / p.density[b];
            sums.add(r_ab, s, (p.density[b] - rho_a) * v_b, v_b);
        }
        renormalise(&sums.matrix(), sums.g)
    }
}

/// The sums of ⟨∇ρ⟩ᴸ_a over the fluid neighbours: B = Σ_b r_ba ⊗ ∇_a W_ab V_b and
/// g = Σ_b (ρ_b − ρ_a) ∇_a W_ab V_b (also accumulated by [`super::momentum::Acceleration`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct GradientSums<const D: usize> {
    /// B (dimensionless), upper triangle (see [`Self::matrix`]).
    pub b: [[f64; D]; D],
    /// g (kg/m^{D+1}).
    pub g: [f64; D],
}

impl<const D: usize> Default for GradientSums<D> {
    fn default() -> Self {
        Self {
            b: [[0.0; D]; D],
            g: [0.0; D],
        }
    }
}

impl<const D: usize> GradientSums<D> {
    /// Add the fluid neighbour b: r_ab (m), s_ab (∇_a W_ab = s_ab r_ab), (ρ_b − ρ_a) V_b
    /// (kg) and V_b (m^D).
    #[inline(always)]
    pub fn add(&mut self, r_ab: [f64; D], s: f64, drho_v: f64, v_b: f64) {
        let drho = drho_v * s;
        for i in 0..D {
            self.g[i] += drho * r_ab[i];
            // r_ba^i ∂_j W V_b = −r_ab^i s r_ab^j V_b: symmetric, so the upper triangle
            // (r^i r^j = r^j r^i exactly) and its mirror in [`Self::matrix`]
            for j in i..D {
                self.b[i][j] -= r_ab[i] * r_ab[j] * s * v_b;
            }
        }
    }

    /// B with its lower triangle filled from the upper one.
    #[inline(always)]
    pub fn matrix(&self) -> [[f64; D]; D] {
        let mut b = self.b;
        for i in 0..D {
            for j in 0..i {
                b[i][j] = b[j][i];
            }
        }
        b
    }
}

/// Solve Bᵀ x = g for the renormalised gradient (B symmetric for radial kernels).
pub fn renormalise<const D: usize>(b: &[[f64; D]; D], g: [f64; D]) -> [f64; D] {
    let mut flat = [0.0; 9];
    for i in 0..D {
        for j in 0..D {
            flat[i * D + j] = b[j][i];
        }
    }
    if crate::dim::det(&flat[..D * D], D) < MIN_DET {
        return g;
    }
    match crate::dim::inverse(&flat[..D * D], D) {
        Some(inv) => {
            let mut x = [0.0; D];
            for i in 0..D {
                for j in 0..D {
                    x[i] += inv[i * D + j] * g[j];
                }
            }
            x
        }
        None => g,
    }
}

/// What the continuity loop reads of a neighbour, packed per particle so that a pair loads
/// one record instead of one entry of each of five arrays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RateNeighbor<const D: usize> {
    /// Position (m).
    pub x: [f64; D],
    /// Velocity (m/s); zero for walls (at rest).
    pub v: [f64; D],
    /// ⟨∇ρ⟩ᴸ (kg/m^{D+1}); zero for walls.
    pub gradient: [f64; D],
    /// ρ (kg/m^D).
    pub rho: f64,
    /// V = m/ρ (m^D).
    pub volume: f64,
    /// Wall particle.
    pub wall: bool,
}

/// The half kick v += τ a of the fluid particles (τ in s, see [`super::integrator`]) and then
/// the continuity loop's [`RateNeighbor`] records of all particles, with the kicked velocity:
/// one pass over the particles instead of two. With `guard`, the kicked velocity of a fluid
/// particle near a wall face loses a slow approach into the face
/// ([`super::tank::TankWalls::hold_off`], [`super::params::NoPenetration`]), so the continuity
/// rate and the drift both use the guarded velocity; with `mixed` (a set of mixed resolution)
/// the guard takes each particle's own spacing (m_a/ρ_a)^{1/D}.
pub(crate) fn kick_and_pack<const D: usize>(
    p: &mut Particles<D>,
    acceleration: &[[f64; D]],
    tau: f64,
    gradient: &[[f64; D]],
    guard: Option<(&super::tank::TankWalls<D>, super::params::NoPenetration)>,
    mixed: bool,
    out: &mut Vec<RateNeighbor<D>>,
) {
    let Particles {
        position,
        velocity,
        density,
        mass,
        is_wall,
        ..
    } = p;
    velocity
        .par_iter_mut()
        .enumerate()
        .with_min_len(PASS_TASK)
        .with_max_len(PASS_TASK)
        .map(|(a, v)| {
            let wall = is_wall[a];
            if !wall {
                super::integrator::kick(v, &acceleration[a], tau);
                if let Some((tank, g)) = guard {
                    let (reach, speed) = if mixed {
                        g.at_spacing((mass[a] / density[a]).powf(1.0 / D as f64))
                    } else {
                        (g.reach, g.speed)
                    };
                    tank.hold_off(&position[a], reach, speed, v);
                }
            }
            RateNeighbor {
                x: position[a],
                v: if wall { [0.0; D] } else { *v },
                gradient: gradient[a],
                rho: density[a],
                volume: mass[a] / density[a],
                wall,
            }
        })
        .collect_into_vec(out);
}

/// Stage computing dρ_a/dt (kg/(m^D s)) of fluid particles (zero on walls).
pub(crate) struct DensityRate<'a, const D: usize> {
    /// Particles (cell-sorted).
    pub particles: &'a Particles<D>,
    /// The particles' [`RateNeighbor`] records ([`kick_and_pack`], with ⟨∇ρ⟩ᴸ from
    /// [`DensityGradient`] or the momentum loop).
    pub neighbors: &'a [RateNeighbor<D>],
    /// δ h_s c₀ (m²/s): δ-SPH coefficient times the base smoothing length h_s = h₀/2 times the
    /// speed of sound; a pair of mixed resolution uses h_ab = (h_a + h_b)/2 instead of h₀.
    pub diffusion: f64,
    /// Base support radius h₀ (m).
    pub base_support: f64,
    /// True when some particle's h differs from h₀ (otherwise no per-pair factor is formed).
    pub mixed: bool,
}

impl<const D: usize> PairLoop<D> for DensityRate<'_, D> {
    type Out = f64;

    fn particle(&self, pairs: &StepPairs<D>, a: usize) -> f64 {
        let p = self.particles;
        if p.is_wall[a] {
            return 0.0;
        }
        let me = &self.neighbors[a];
        let (rho_a, v_a, g_a) = (me.rho, me.v, me.gradient);
        let (mut div, mut diff) = (0.0, 0.0);
        let (nb, s) = pairs.row(a);
        for (&b, &s) in nb.iter().zip(s) {
            let b = b as usize;
            let n = &self.neighbors[b];
            let mut r_ab = [0.0; D];
            for d in 0..D {
                r_ab[d] = me.x[d] - n.x[d];
            }
            let v_b = n.volume;
            let mut dv_r = 0.0;
            for d in 0..D {
                dv_r += (v_a[d] - n.v[d]) * r_ab[d];
            }
            div += dv_r * s * v_b;
            if !n.wall {
                // ψ_ab·∇_aW = [−2(ρ_b − ρ_a) r_ab/r² − (g_a + g_b)]·r_ab s
                let mut psi_r = -2.0 * (n.rho - rho_a);
                for d in 0..D {
                    psi_r -= (g_a[d] + n.gradient[d]) * r_ab[d];
                }
                let r2: f64 = r_ab.iter().map(|x| x * x).sum();
                let psi_r = if r2 > 0.0 { psi_r } else { 0.0 };
                if self.mixed {
                    let ratio = support_ratio(&p.support_radius, a, b, self.base_support);
                    diff += psi_r * s * v_b * ratio;
                } else {
                    diff += psi_r * s * v_b;
                }
            }
        }
        rho_a * div + self.diffusion * diff
    }
}
