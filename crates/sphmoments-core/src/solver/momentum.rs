//! Momentum equation: symmetric pressure gradient, Monaghan artificial viscosity, gravity.
//!
//! dv_a/dt = −Σ_b m_b (p_a/ρ_a² + p_b/ρ_b² + Π_ab) ∇_a W_ab + g   (Monaghan 1992, 2005),
//! Π_ab = −α c₀ μ_ab / ρ̄_ab when v_ab·r_ab < 0 (else 0), μ_ab = h_s v_ab·r_ab / (r² + 0.01 h_s²),
//! ρ̄_ab = (ρ_a + ρ_b)/2, α = 0.1 for the dam break (pysph, DualSPHysics), h_s = h/2 the
//! smoothing length of those codes (our h is the support radius). β = 0 (no shocks). The mean
//! sound speed c̄_ab is taken as c₀ (density variations are ~1 %).
//! Walls (Adami et al. 2012) take part with their extrapolated p_w and ρ_w in the pressure term;
//! in the viscous term only for no-slip walls, with the dummy velocity −ṽ_w (Eq. 23).
//!
//! The same loop accumulates the renormalised density gradient ⟨∇ρ⟩ᴸ_a of the continuity
//! equation ([`super::continuity`]): it needs the same pairs at the same positions and
//! densities, so the next step's continuity reads it instead of looping over the pairs again.
//!
//! Mixed resolution: W and ∇W use h_ab = (h_a + h_b)/2, and μ_ab, η and the viscous coefficient
//! use h_s,ab = h_ab/2. The pair force m_a m_b (…)∇_a W_ab is then antisymmetric in a and b,
//! so linear momentum is conserved exactly (up to rounding) with any mix of masses and h.
//! With [`super::PressureGradient::OwnSupport`] the pressure term is instead
//! −Σ_b m_b [p_a/ρ_a² ∇_a W(r_ab, h_a) + p_b/ρ_b² ∇_a W(r_ab, h_b)] (Price 2012, J. Comput.
//! Phys. 231:759, Eq. 83, Ω = 1) over the pairs within max(h_a, h_b): the pair force
//! m_a m_b [P_a ∇_aW(h_a) + P_b ∇_aW(h_b)] is again antisymmetric (∇_aW(r_ab, h) = −∇_bW(r_ba, h)).
//! The viscous term keeps h_ab.

use super::adami2012::{WallCondition, WallStage, WallState};
use super::continuity::{GradientSums, renormalise};
use super::pair_loop::{StepPairs, fluid_row, support_ratio};
use super::particles::Particles;
use super::rows::CHUNK;
use super::verlet::VerletList;
use crate::kernel::{Kernel, Shape, TypedKernel};
use rayon::prelude::*;

/// What the momentum loop reads of a neighbour, packed per particle so that a pair loads one
/// record instead of one entry of each of six arrays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Neighbor<const D: usize> {
    /// Position (m).
    pub x: [f64; D],
    /// Velocity (m/s) in the viscous term: the particle's own for fluid, the dummy velocity
    /// −ṽ_w for a no-slip wall (Adami et al. 2012, Eq. 23), zero for a free-slip wall.
    pub v: [f64; D],
    /// ρ (kg/m^D; walls ρ_w).
    pub rho: f64,
    /// p/ρ² (m^{D+2}/(kg s²)).
    pub pressure_term: f64,
    /// m (kg per m^{3−D}).
    pub mass: f64,
    /// V = m/ρ (m^D).
    pub volume: f64,
    /// Wall particle.
    pub wall: bool,
}

/// The state of every wall particle ([`WallStage`]; fluid rows get the default) into `walls`
/// and the momentum loop's [`Neighbor`] records of all particles into `out`, walls with their
/// new p_w and ρ_w: one pass over the particles instead of two. The particle arrays still hold
/// the walls' previous p and ρ; [`super::adami2012::apply`] copies the new ones in.
pub(crate) fn pack_with_walls<const D: usize>(
    stage: &WallStage<'_, D>,
    list: &VerletList<D>,
    kernel: &Kernel<D>,
    support: Option<&[f64]>,
    wall: WallCondition,
    walls: &mut Vec<WallState<D>>,
    out: &mut Vec<Neighbor<D>>,
) {
    let h0 = kernel.support_radius();
    let p = stage.particles;
    let n = p.len();
    let zero = Neighbor {
        x: [0.0; D],
        v: [0.0; D],
        rho: 0.0,
        pressure_term: 0.0,
        mass: 0.0,
        volume: 0.0,
        wall: false,
    };
    walls.resize(n, WallState::default());
    out.resize(n, zero);
    crate::with_typed_kernel!(kernel, |k| {
        walls
            .par_iter_mut()
            .zip(out.par_iter_mut())
            .enumerate()
            .with_min_len(CHUNK)
            .with_max_len(CHUNK)
            .for_each(|(a, (state, record))| {
                *record = if p.is_wall[a] {
                    *state = stage.wall_state(&k, list, support, h0, a);
                    wall_record(p, a, state, wall)
                } else {
                    *state = WallState::default();
                    self::record(p, a, p.density[a], p.pressure[a], p.velocity[a])
                };
            })
    })
}

/// The momentum loop's record of wall particle `a` with its state (Adami et al. 2012): ρ_w,
/// p_w, and the wall velocity v_w = −ṽ of the no-slip condition (zero otherwise).
pub(crate) fn wall_record<const D: usize>(
    p: &Particles<D>,
    a: usize,
    state: &WallState<D>,
    wall: WallCondition,
) -> Neighbor<D> {
    let v = match wall {
        WallCondition::NoSlip => state.velocity.map(|v| -v),
        _ => [0.0; D],
    };
    record(p, a, state.density, state.pressure, v)
}

/// The record of particle `a` with density `rho`, pressure and velocity `v`.
#[inline]
fn record<const D: usize>(
    p: &Particles<D>,
    a: usize,
    rho: f64,
    pressure: f64,
    v: [f64; D],
) -> Neighbor<D> {
    Neighbor {
        x: p.position[a],
        v,
        rho,
        pressure_term: pressure / (rho * rho),
        mass: p.mass[a],
        volume: p.mass[a] / rho,
        wall: p.is_wall[a],
    }
}

/// Stage computing dv_a/dt (m/s²) and ⟨∇ρ⟩ᴸ_a (kg/m^{D+1}) of fluid particles (zero on
/// walls).
pub(crate) struct Acceleration<'a, const D: usize> {
    /// Particles (cell-sorted); wall rows carry p_w and ρ_w.
    pub particles: &'a Particles<D>,
    /// The particles' [`Neighbor`] records ([`pack_with_walls`]).
    pub neighbors: &'a [Neighbor<D>],
    /// Gravity (m/s²).
    pub gravity: [f64; D],
    /// α c₀ h_s (m²/s): artificial-viscosity coefficient α times c₀ times h_s.
    pub viscosity: f64,
    /// Smoothing length h_s = h₀/2 (m) of the base resolution, for μ_ab.
    pub smoothing_length: f64,
    /// Base support radius h₀ (m); a pair of mixed resolution scales `viscosity` and
    /// `smoothing_length` by h_ab/h₀.
    pub base_support: f64,
    /// True when some particle's h differs from h₀ (otherwise no per-pair factor is formed).
    pub mixed: bool,
    /// With `mixed`: the pressure term uses each particle's own support
    /// ([`super::PressureGradient::OwnSupport`]).
    pub own_support: bool,
    /// Wall velocity condition.
    pub wall: WallCondition,
    /// The tank, whose nearest inner face gives a fluid particle the wall normal of the wall's
    /// acoustic dissipation; `None`: no dissipation.
    pub tank: Option<&'a super::tank::TankWalls<D>>,
    /// Speed of sound c₀ (m/s), for the wall's acoustic dissipation.
    pub sound_speed: f64,
}

/// The wall's acoustic pressure against a fluid particle approaching it at normal speed
/// u_n (m/s): Δp = ρ_a c₀ u_n min(6 u_n / c₀, 1) for u_n > 0, else 0 (Pa). It is the
/// dissipative part of the Riemann-solver pressure p* between the particle and its mirror image
/// behind the wall (relative normal speed 2u_n), with the low-dissipation limiter of Zhang, Hu &
/// Adams (2017, J. Comput. Phys. 335:605–620), as SPHinXsys applies it at walls: quadratic in
/// u_n for slow approach, the acoustic impedance ρc₀u_n for fast impact, nothing for tangential
/// motion or motion away from the wall.
#[inline(always)]
pub fn wall_dissipation(rho_a: f64, sound_speed: f64, u_n: f64) -> f64 {
    if u_n > 0.0 {
        rho_a * sound_speed * u_n * (6.0 * u_n / sound_speed).min(1.0)
    } else {
        0.0
    }
}

impl<const D: usize> Acceleration<'_, D> {
    /// dv/dt and ⟨∇ρ⟩ᴸ of every particle (zero on walls) into `acceleration` and `gradient`,
    /// filling `pairs` with the fluid rows' (b, s_ab) from the candidates of `list` on the way
    /// (one pass: the pairs are formed and used while in cache; the continuity loop of the
    /// next step reads them). Pairs use h₀ = the kernel's h, or h_ab when `mixed`.
    pub fn run(
        &self,
        list: &VerletList<D>,
        kernel: &Kernel<D>,
        pairs: &mut StepPairs<D>,
        acceleration: &mut Vec<[f64; D]>,
        gradient: &mut Vec<[f64; D]>,
    ) {
        let h0 = kernel.support_radius();
        let p = self.particles;
        let support = self.mixed.then_some(p.support_radius.as_slice());
        crate::with_typed_kernel!(kernel, |k| {
            pairs.fill_with(p.len(), acceleration, gradient, |a, b_out, s_out| {
                if p.is_wall[a] {
                    return ([0.0; D], [0.0; D]);
                }
                let start = b_out.len();
                let own = self.own_support;
                fluid_row(
                    &k,
                    list.row(a),
                    &p.position,
                    support,
                    own,
                    h0,
                    a,
                    b_out,
                    s_out,
                );
                self.particle_row(&k, h0, a, &b_out[start..], &s_out[start..])
            })
        })
    }

    /// dv/dt and ⟨∇ρ⟩ᴸ of particle `a` from its neighbours `nb` with their s_ab (kernel `k`
    /// of support `h0`, for the own-support pressure term).
    #[inline(always)]
    fn particle_row<S: Shape>(
        &self,
        k: &TypedKernel<D, S>,
        h0: f64,
        a: usize,
        nb: &[u32],
        s: &[f64],
    ) -> ([f64; D], [f64; D]) {
        let p = self.particles;
        if p.is_wall[a] {
            return ([0.0; D], [0.0; D]);
        }
        let me = &self.neighbors[a];
        let (rho_a, v_a, p_a) = (me.rho, me.v, me.pressure_term);
        // the wall's acoustic pressure against a particle approaching the nearest wall face at
        // u_n = −v_a·n (inside the tank only; the same for all of a's wall pairs)
        let dp_wall = match self.tank {
            Some(t) if t.is_inside_tank(&me.x) => {
                let n = t.nearest_face_normal(&me.x);
                let mut vn = 0.0;
                for d in 0..D {
                    vn += v_a[d] * n[d];
                }
                wall_dissipation(rho_a, self.sound_speed, -vn)
            }
            _ => 0.0,
        };
        let mut gradient = GradientSums::<D>::default();
        let eta2 = 0.01 * self.smoothing_length * self.smoothing_length;
        let no_slip = self.wall == WallCondition::NoSlip;
        let mut acc = [0.0; D];
        for (&b, &s) in nb.iter().zip(s) {
            let b = b as usize;
            let n = &self.neighbors[b];
            let mut r_ab = [0.0; D];
            for d in 0..D {
                r_ab[d] = me.x[d] - n.x[d];
            }
            let r2: f64 = r_ab.iter().map(|x| x * x).sum();
            let rho_b = n.rho;
            // pressure: (P_a + P_b) ∇W(h_ab), or P_a ∇W(h_a) + P_b ∇W(h_b) with own supports;
            // `coef` multiplies s_ab, `own` is the own-support part (a factor of r_ab)
            let (mut coef, own) = if self.own_support {
                let mut p_b = n.pressure_term;
                if n.wall {
                    p_b += dp_wall / (rho_b * rho_b);
                }
                let h = &p.support_radius;
                let s_a = k.gradient_factor_with(h0, h[a], r2);
                let s_b = k.gradient_factor_with(h0, h[b], r2);
                (0.0, p_a * s_a + p_b * s_b)
            } else {
                let mut coef = p_a + n.pressure_term;
                if n.wall {
                    coef += dp_wall / (rho_b * rho_b);
                }
                (coef, 0.0)
            };
            if !n.wall {
                gradient.add(r_ab, s, (rho_b - rho_a) * n.volume, n.volume);
            }
            if !n.wall || no_slip {
                let mut vr = 0.0;
                for d in 0..D {
                    vr += (v_a[d] - n.v[d]) * r_ab[d];
                }
                let q = if self.mixed {
                    support_ratio(&p.support_radius, a, b, self.base_support)
                } else {
                    1.0
                };
                // evaluated for every pair and selected (no branch on the sign of v_ab·r_ab)
                let viscous = coef
                    - (self.viscosity * q) * vr / ((r2 + eta2 * q * q) * 0.5 * (rho_a + rho_b));
                coef = if vr < 0.0 { viscous } else { coef };
            }
            let f = if self.own_support {
                -n.mass * (coef * s + own)
            } else {
                -n.mass * coef * s
            };
            for d in 0..D {
                acc[d] += f * r_ab[d];
            }
        }
        for d in 0..D {
            acc[d] += self.gravity[d];
        }
        (acc, renormalise(&gradient.matrix(), gradient.g))
    }
}

#[cfg(test)]
mod tests {
    use super::wall_dissipation;

    #[test]
    fn wall_dissipation_is_the_limited_acoustic_impedance() {
        let (rho, c) = (1000.0, 50.0);
        // moving away from the wall, or along it: nothing
        assert_eq!(wall_dissipation(rho, c, -3.0), 0.0);
        assert_eq!(wall_dissipation(rho, c, 0.0), 0.0);
        // slow approach: 6 ρ u², quadratic
        for u in [1e-3, 0.1, 1.0] {
            let dp = wall_dissipation(rho, c, u);
            assert!((dp - 6.0 * rho * u * u).abs() <= 1e-12 * dp, "{u}: {dp}");
        }
        // fast approach (u ≥ c/6): the acoustic impedance ρ c u
        for u in [c / 6.0, 10.0, 40.0] {
            let dp = wall_dissipation(rho, c, u);
            assert!((dp - rho * c * u).abs() <= 1e-12 * dp, "{u}: {dp}");
        }
        // monotone in u
        let mut last = 0.0;
        for k in 1..200 {
            let dp = wall_dissipation(rho, c, 0.1 * k as f64);
            assert!(dp > last);
            last = dp;
        }
    }
}
