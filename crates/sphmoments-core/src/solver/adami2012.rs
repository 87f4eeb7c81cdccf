//! Wall boundary condition of Adami, Hu & Adams (2012), "A generalized wall boundary condition
//! for smoothed particle hydrodynamics", J. Comput. Phys. 231:7057–7075.
//!
//! Fixed dummy particles fill the wall to the depth of the kernel support. Before every force
//! evaluation each wall particle w takes, from its fluid neighbours f (r_wf = r_w − r_f):
//! * pressure (Eq. 27): p_w = [Σ_f p_f W_wf + (g − a_w)·Σ_f ρ_f r_wf W_wf] / Σ_f W_wf,
//!   the extrapolated fluid pressure plus the hydrostatic (and wall-acceleration) head; the walls
//!   here are at rest, a_w = 0;
//! * density from the inverse equation of state (Eq. 28): ρ_w = ρ₀ (p_w/B + 1)^{1/γ};
//! * extrapolated velocity (Eq. 22): ṽ_w = Σ_f v_f W_wf / Σ_f W_wf, used for no-slip walls as
//!   the dummy velocity 2 v_wall − ṽ_w = −ṽ_w in the viscous term (Eq. 23).
//!
//! Free-slip (the paper's choice for the bursting dam) omits the fluid–wall viscous interaction;
//! no-penetration comes from the wall pressure.

use super::eos::Tait;
use super::pair_loop::{distance2, pair_kernel, separation};
use super::particles::Particles;
use super::verlet::VerletList;
use crate::kernel::{Shape, TypedKernel};

pub use crate::case::WallCondition;

/// State of one wall particle: pressure (Pa), density (kg/m^D), extrapolated velocity (m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallState<const D: usize> {
    /// p_w (Pa).
    pub pressure: f64,
    /// ρ_w (kg/m^D).
    pub density: f64,
    /// ṽ_w (m/s).
    pub velocity: [f64; D],
}

impl<const D: usize> Default for WallState<D> {
    fn default() -> Self {
        Self {
            pressure: 0.0,
            density: 0.0,
            velocity: [0.0; D],
        }
    }
}

/// The wall stage: computes the [`WallState`] of wall particles (run by
/// `super::momentum::pack_with_walls`, which packs the momentum records on the way).
pub struct WallStage<'a, const D: usize> {
    /// Particles (cell-sorted).
    pub particles: &'a Particles<D>,
    /// Gravity (m/s²).
    pub gravity: [f64; D],
    /// Equation of state (for ρ_w).
    pub eos: Tait,
}

impl<const D: usize> WallStage<'_, D> {
    /// The state of wall particle `w` from its fluid candidates in `list` within h₀ = the
    /// kernel's h `h0` (m), or h_ab with `support` (h_a per particle, m) for mixed resolution.
    /// (The list holds no wall–wall pairs: every candidate of a wall is fluid.)
    #[inline(always)]
    pub fn wall_state<S: Shape>(
        &self,
        k: &TypedKernel<D, S>,
        list: &VerletList<D>,
        support: Option<&[f64]>,
        h0: f64,
        w: usize,
    ) -> WallState<D> {
        let p = self.particles;
        let xw = p.position[w];
        let fluid = list.row(w).iter().filter_map(|&f| {
            let f = f as usize;
            let r2 = distance2(xw, p.position[f]);
            pair_kernel(k, support, h0, w, f, r2).map(|(wk, _)| (f, wk))
        });
        self.state(w, fluid)
    }

    /// The state of wall particle `w` from its fluid neighbours `(f, W_wf)`.
    #[inline(always)]
    fn state(&self, w: usize, fluid: impl Iterator<Item = (usize, f64)>) -> WallState<D> {
        let p = self.particles;
        let (mut sum_w, mut sum_pw) = (0.0, 0.0);
        let mut sum_rho_r = [0.0; D];
        let mut sum_v = [0.0; D];
        for (f, wk) in fluid {
            let r_wf = separation(&p.position, w, f);
            sum_w += wk;
            sum_pw += p.pressure[f] * wk;
            for d in 0..D {
                sum_rho_r[d] += p.density[f] * r_wf[d] * wk;
                sum_v[d] += p.velocity[f][d] * wk;
            }
        }
        if sum_w <= 0.0 {
            return WallState {
                pressure: 0.0,
                density: self.eos.rest_density,
                velocity: [0.0; D],
            };
        }
        let mut head = 0.0;
        for d in 0..D {
            head += self.gravity[d] * sum_rho_r[d];
        }
        let pressure = (sum_pw + head) / sum_w;
        WallState {
            pressure,
            density: self.eos.density(pressure),
            velocity: sum_v.map(|v| v / sum_w),
        }
    }
}

/// Copy the wall states into the particle arrays (pressure, density) of the wall particles.
pub fn apply<const D: usize>(states: &[WallState<D>], particles: &mut Particles<D>) {
    for (a, s) in states.iter().enumerate() {
        if particles.is_wall[a] {
            particles.pressure[a] = s.pressure;
            particles.density[a] = s.density;
        }
    }
}
