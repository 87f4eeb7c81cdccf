//! Particle shifting (δ⁺-SPH form of Sun et al. 2017, J. Comput. Phys. 335:254; the
//! free-surface treatment of Lind et al. 2012, J. Comput. Phys. 231:1499).
//!
//! For a fluid particle a with spacing Δx_a = (m_a/ρ_a)^{1/d}:
//!
//! δr_a = −β h_a² Σ_b [1 + R (W_ab / W(Δx_a, h_a))⁴] ∇_a W_ab V_b,   R = 0.2,
//!
//! (Sun et al. write CFL·Ma·(2h_s)²; 2h_s is our support radius h and β takes the place of
//! CFL·Ma, default 0.02), over fluid and wall neighbours (walls push particles away). On a
//! particle the criterion flags as free surface, the normal component is removed,
//! δr ← (I − n nᵀ) δr with n = −Σ_b V_b ∇_a W_ab / |…| (outward): no shift across the surface.
//! |δr_a| is capped at `max_shift` Δx_a. The density follows the particle to first order,
//! ρ_a ← ρ_a + ⟨∇ρ⟩ᴸ_a·δr_a (renormalised gradient of [`crate::solver::continuity`]), so a shift
//! in a stratified fluid does not disturb its pressure; mass is untouched. Shifting runs at
//! adaptations only and is off by default (the validated uniform results stay as they are).

use crate::solver::Solver;
use rayon::prelude::*;

/// R of the anti-clustering term.
const R: f64 = 0.2;

/// Shifting parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// β (dimensionless).
    pub coefficient: f64,
    /// Iterations per adaptation.
    pub iterations: u32,
    /// Largest shift per iteration, in spacings Δx_a.
    pub max_shift: f64,
}

/// One shifting iteration on the solver's current pair list; `surface` flags per particle
/// (current order). Returns true when some particle moved. The caller rebuilds the pairs.
pub fn shift<const D: usize>(solver: &mut Solver<D>, sp: &Params, surface: &[u32]) -> bool {
    let kind = solver.params.kernel;
    let p = &solver.particles;
    let pairs = &solver.pairs;
    let shifts: Vec<[f64; D]> = (0..p.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|a| {
            if p.is_wall[a] {
                return [0.0; D];
            }
            let h = p.support_radius[a];
            let dx = (p.mass[a] / p.density[a]).powf(1.0 / D as f64);
            let w_ref = crate::kernel::Kernel::<D>::new(kind, h)
                .map(|k| k.value(dx))
                .unwrap_or(0.0);
            let (mut g, mut nrm) = ([0.0; D], [0.0; D]);
            for pair in pairs.row(a) {
                let b = pair.b as usize;
                let v_b = p.mass[b] / p.density[b];
                let ratio = if w_ref > 0.0 { pair.w / w_ref } else { 0.0 };
                let f = (1.0 + R * ratio.powi(4)) * pair.s * v_b;
                for d in 0..D {
                    g[d] += f * pair.r[d];
                    nrm[d] -= pair.s * v_b * pair.r[d];
                }
            }
            let mut dr = g.map(|x| -sp.coefficient * h * h * x);
            if surface.get(a).is_some_and(|&s| s != 0) {
                let len = nrm.iter().map(|x| x * x).sum::<f64>().sqrt();
                if len > 0.0 {
                    let n = nrm.map(|x| x / len);
                    let dot: f64 = (0..D).map(|d| dr[d] * n[d]).sum();
                    for d in 0..D {
                        dr[d] -= dot * n[d];
                    }
                }
            }
            let len = dr.iter().map(|x| x * x).sum::<f64>().sqrt();
            let cap = sp.max_shift * dx;
            if len > cap {
                dr = dr.map(|x| x * cap / len);
            }
            dr
        })
        .collect();
    let gradient: Vec<[f64; D]> = {
        use crate::solver::pair_loop::PairLoop;
        let stage = crate::solver::continuity::DensityGradient { particles: p };
        (0..p.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|a| stage.particle(&solver.step_pairs, a))
            .collect()
    };
    let mut moved = false;
    let p = &mut solver.particles;
    for (a, dr) in shifts.iter().enumerate() {
        if dr.iter().any(|&x| x != 0.0) {
            moved = true;
            for d in 0..D {
                p.position[a][d] += dr[d];
                p.density[a] += gradient[a][d] * dr[d];
            }
        }
    }
    moved
}
