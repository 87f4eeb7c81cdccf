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
//! Mixed resolution: W and ∇W use h_ab = (h_a + h_b)/2, and μ_ab, η and the viscous coefficient
//! use h_s,ab = h_ab/2. The pair force m_a m_b (…)∇_a W_ab is then antisymmetric in a and b,
//! so linear momentum is conserved exactly (up to rounding) with any mix of masses and h.

use super::adami2012::{WallCondition, WallState};
use super::pair_loop::{PairList, PairLoop, support_ratio};
use super::particles::Particles;

/// Stage computing dv_a/dt (m/s²) of fluid particles (zero on walls).
pub struct Acceleration<'a, const D: usize> {
    /// Particles (cell-sorted); wall rows carry p_w and ρ_w.
    pub particles: &'a Particles<D>,
    /// Wall states (for the no-slip dummy velocity).
    pub walls: &'a [WallState<D>],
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
    /// Wall velocity condition.
    pub wall: WallCondition,
}

impl<const D: usize> PairLoop<D> for Acceleration<'_, D> {
    type Out = [f64; D];

    fn particle(&self, pairs: &PairList<D>, a: usize) -> [f64; D] {
        let p = self.particles;
        if p.is_wall[a] {
            return [0.0; D];
        }
        let (rho_a, v_a) = (p.density[a], p.velocity[a]);
        let p_a = p.pressure[a] / (rho_a * rho_a);
        let eta2 = 0.01 * self.smoothing_length * self.smoothing_length;
        let no_slip = self.wall == WallCondition::NoSlip;
        let mut acc = [0.0; D];
        let (part, range) = pairs.row(a);
        for q in range {
            let (b, r_ab) = (part.pairs[q].b as usize, part.pairs[q].r);
            let r2: f64 = r_ab.iter().map(|x| x * x).sum();
            let s = part.pairs[q].s;
            let rho_b = p.density[b];
            let mut coef = p_a + p.pressure[b] / (rho_b * rho_b);
            let wall = p.is_wall[b];
            if !wall || no_slip {
                let v_b = if wall {
                    self.walls[b].velocity.map(|v| -v)
                } else {
                    p.velocity[b]
                };
                let mut vr = 0.0;
                for d in 0..D {
                    vr += (v_a[d] - v_b[d]) * r_ab[d];
                }
                if vr < 0.0 {
                    let k = if self.mixed {
                        support_ratio(&p.support_radius, a, b, self.base_support)
                    } else {
                        1.0
                    };
                    coef +=
                        -(self.viscosity * k) * vr / ((r2 + eta2 * k * k) * 0.5 * (rho_a + rho_b));
                }
            }
            let f = -p.mass[b] * coef * s;
            for d in 0..D {
                acc[d] += f * r_ab[d];
            }
        }
        for d in 0..D {
            acc[d] += self.gravity[d];
        }
        acc
    }
}
