//! Splitting stencils: where the daughters of a split particle sit, their masses and their
//! support radius (Vacondio et al. 2012, 2013, 2016; Feldman & Bonet 2007).
//!
//! A stencil places daughter k at x_p + ε h_p R e_k with mass λ_k m_p and support radius α h_p,
//! where h_p is the parent's **support radius** (this crate's convention; the cited papers
//! measure ε in smoothing lengths h_s = h/2, so their ε = 0.4 is ε = 0.2 here), e_k a unit
//! vector (or zero for the centre daughter) and R a rotation (2D: aligned with the velocity,
//! as Vacondio et al. 2012). Σ λ_k = 1 exactly in floating point (the centre daughter takes
//! the remainder), so a split conserves mass and, with the parent's velocity on every
//! daughter, linear momentum to rounding.

/// A splitting pattern in `D` dimensions.
#[derive(Clone, Debug, PartialEq)]
pub struct Stencil<const D: usize> {
    /// Unit directions e_k of the daughters (the zero vector for a daughter at the parent).
    pub directions: Vec<[f64; D]>,
    /// Mass fractions λ_k (sum exactly 1).
    pub mass_fractions: Vec<f64>,
    /// ε: daughter distance from the parent in units of the parent's support radius h_p.
    pub epsilon: f64,
    /// α = h_daughter / h_parent.
    pub support_ratio: f64,
    /// Rotate the stencil to align with the parent's velocity (2D).
    pub align_with_velocity: bool,
}

pub use crate::case::StencilPattern as Pattern;

/// Mass fraction of the centre daughter of the 2D hexagon (Vacondio et al. 2012, as coded in
/// pysph `swe/basic.py` ParticleSplit).
pub const HEXAGON_CENTRE_FRACTION: f64 = 0.178705766141917;

impl<const D: usize> Stencil<D> {
    /// Number of daughters.
    pub fn len(&self) -> usize {
        self.directions.len()
    }

    /// True for a stencil without daughters (never built by this module).
    pub fn is_empty(&self) -> bool {
        self.directions.is_empty()
    }

    /// Smallest mass fraction.
    pub fn min_fraction(&self) -> f64 {
        self.mass_fractions
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    /// Daughter offsets from the parent (m) for a parent of support radius `h` (m), rotated
    /// by `rotation` (row-major D×D; identity for none).
    pub fn offsets(&self, h: f64, rotation: &[[f64; D]; D]) -> Vec<[f64; D]> {
        self.directions
            .iter()
            .map(|e| {
                let mut x = [0.0; D];
                for i in 0..D {
                    for j in 0..D {
                        x[i] += rotation[i][j] * e[j];
                    }
                    x[i] *= self.epsilon * h;
                }
                x
            })
            .collect()
    }

    /// Daughter masses (kg) of a parent of mass `m` (kg): λ_k m, the first (centre) daughter
    /// taking m − Σ_{k>0} λ_k m so that the masses sum to m up to one rounding.
    pub fn masses(&self, m: f64) -> Vec<f64> {
        let mut out: Vec<f64> = self.mass_fractions.iter().map(|l| l * m).collect();
        let rest: f64 = out[1..].iter().sum();
        out[0] = m - rest;
        out
    }
}

/// Normalise fractions so the first takes the remainder 1 − Σ_{k>0} λ_k.
fn with_remainder(mut fractions: Vec<f64>) -> Vec<f64> {
    let rest: f64 = fractions[1..].iter().sum();
    fractions[0] = 1.0 - rest;
    fractions
}

/// The 2D hexagon + centre of Vacondio et al. (2012): 7 daughters, ε = 0.4 smoothing lengths
/// (0.2 support radii), α = 0.9, centre fraction 0.178705766141917 and each vertex
/// (1 − 0.178705766141917)/6 (the published vertex value 0.136882287617319 sums to
/// 1 − 5.1·10⁻⁷ with the centre; it is renormalised so that mass is conserved exactly).
pub fn hexagon() -> Stencil<2> {
    let mut directions = vec![[0.0, 0.0]];
    let mut fractions = vec![HEXAGON_CENTRE_FRACTION];
    let vertex = (1.0 - HEXAGON_CENTRE_FRACTION) / 6.0;
    for k in 0..6 {
        let t = std::f64::consts::FRAC_PI_3 * k as f64;
        directions.push([t.cos(), t.sin()]);
        fractions.push(vertex);
    }
    Stencil {
        directions,
        mass_fractions: with_remainder(fractions),
        epsilon: 0.2,
        support_ratio: 0.9,
        align_with_velocity: true,
    }
}

/// The lattice stencil: 2^D daughters of mass 1/2^D at x_p + (Δx_p/4)(±1, …, ±1), support
/// radius 0.9 h_p (relaxing later towards h/dx of the base, see [`super::resolution`]), where
/// Δx_p = h_p / `support_over_spacing` is the parent's spacing. A block of the lattice of
/// spacing Δx split entirely is exactly the lattice of spacing Δx/2: no disorder, and two
/// levels give m₀/16 in 2D (m₀/64 in 3D).
/// Not aligned with the velocity (the daughters keep the lattice axes).
pub fn lattice<const D: usize>(support_over_spacing: f64) -> Stencil<D> {
    let n = 1usize << D;
    let directions: Vec<[f64; D]> = (0..n)
        .map(|k| {
            std::array::from_fn(|d| {
                let s = if (k >> d) & 1 == 1 { 1.0 } else { -1.0 };
                s / (D as f64).sqrt()
            })
        })
        .collect();
    Stencil {
        directions,
        mass_fractions: with_remainder(vec![1.0 / n as f64; n]),
        epsilon: (D as f64).sqrt() / (4.0 * support_over_spacing),
        support_ratio: 0.9,
        align_with_velocity: false,
    }
}

/// ε (support radii) of the 3D icosahedron stencil, chosen by minimising the Feldman–Bonet
/// density error for Wendland C2 at α = 0.7: the minimiser 0.31905 of the relative error
/// e(ε) of `stencil_error::continuous_error`, rounded (e = 0.0570; e = 0.0610 at the 0.325,
/// i.e. 0.65 smoothing lengths, of one public GPU code). See `docs/adaptivity.md`.
pub const ICOSAHEDRON_EPSILON: f64 = 0.319;

/// α of the 3D icosahedron stencil (the value of one public GPU implementation of Vacondio
/// et al. 2016).
pub const ICOSAHEDRON_SUPPORT_RATIO: f64 = 0.7;

/// The 3D icosahedron + centre of Vacondio et al. (2016): 13 daughters of equal mass 1/13,
/// at the 12 vertices of a regular icosahedron and the parent position.
pub fn icosahedron() -> Stencil<3> {
    let phi = 0.5 * (1.0 + 5f64.sqrt());
    let n = (1.0 + phi * phi).sqrt();
    let mut directions = vec![[0.0; 3]];
    for s1 in [-1.0, 1.0] {
        for s2 in [-1.0, 1.0] {
            directions.push([0.0, s1 / n, s2 * phi / n]);
            directions.push([s1 / n, s2 * phi / n, 0.0]);
            directions.push([s2 * phi / n, 0.0, s1 / n]);
        }
    }
    Stencil {
        mass_fractions: with_remainder(vec![1.0 / 13.0; 13]),
        directions,
        epsilon: ICOSAHEDRON_EPSILON,
        support_ratio: ICOSAHEDRON_SUPPORT_RATIO,
        align_with_velocity: false,
    }
}

/// The stencil of `pattern` in `D` dimensions (the hexagon is 2D only, the icosahedron 3D
/// only: `None` otherwise), with optional overrides of ε and α; `support_over_spacing` is the
/// base h/dx (for the lattice pattern).
pub fn build<const D: usize>(
    pattern: Pattern,
    support_over_spacing: f64,
    epsilon: Option<f64>,
    support_ratio: Option<f64>,
) -> Option<Stencil<D>> {
    let mut s: Stencil<D> = match (pattern, D) {
        (Pattern::Lattice, _) => lattice(support_over_spacing),
        (Pattern::Hexagon, 2) => in_dimension(hexagon()),
        (Pattern::Icosahedron, 3) => in_dimension(icosahedron()),
        _ => return None,
    };
    if let Some(e) = epsilon {
        s.epsilon = e;
    }
    if let Some(a) = support_ratio {
        s.support_ratio = a;
    }
    Some(s)
}

/// A stencil of dimension `A` as one of dimension `D` (only called with A = D, where the
/// compiler cannot see that the types agree).
fn in_dimension<const A: usize, const D: usize>(s: Stencil<A>) -> Stencil<D> {
    Stencil {
        directions: s
            .directions
            .iter()
            .map(|d| std::array::from_fn(|k| d[k]))
            .collect(),
        mass_fractions: s.mass_fractions,
        epsilon: s.epsilon,
        support_ratio: s.support_ratio,
        align_with_velocity: s.align_with_velocity,
    }
}

/// The rotation of a parent moving with velocity `v` for this stencil.
pub fn rotation_for<const D: usize>(stencil: &Stencil<D>, v: &[f64; D]) -> [[f64; D]; D] {
    if stencil.align_with_velocity {
        rotation_along(v)
    } else {
        rotation_along(&[0.0; D])
    }
}

/// Rotation aligning the stencil's first axis with `v` (2D; identity for v = 0 and in 3D).
pub fn rotation_along<const D: usize>(v: &[f64; D]) -> [[f64; D]; D] {
    let mut r = [[0.0; D]; D];
    for (i, row) in r.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    if D == 2 {
        let n = (v[0] * v[0] + v[1] * v[1]).sqrt();
        if n > 0.0 {
            let (c, s) = (v[0] / n, v[1] / n);
            r[0][0] = c;
            r[0][1] = -s;
            r[1][0] = s;
            r[1][1] = c;
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractions_sum_to_one_and_directions_are_unit() {
        let h = hexagon();
        assert_eq!(h.len(), 7);
        assert!((h.mass_fractions.iter().sum::<f64>() - 1.0).abs() <= 2.0 * f64::EPSILON);
        let i = icosahedron();
        assert_eq!(i.len(), 13);
        assert!((i.mass_fractions.iter().sum::<f64>() - 1.0).abs() <= 2.0 * f64::EPSILON);
        for d in i.directions.iter().skip(1) {
            assert!((d.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-15);
        }
        // icosahedron: each vertex has 5 nearest vertices at edge length 1.0515 (unit radius)
        let edge = 4.0 / (10.0 + 2.0 * 5f64.sqrt()).sqrt();
        for a in 1..13 {
            let near = (1..13)
                .filter(|&b| {
                    let d: f64 = (0..3)
                        .map(|k| (i.directions[a][k] - i.directions[b][k]).powi(2))
                        .sum();
                    b != a && (d.sqrt() - edge).abs() < 1e-12
                })
                .count();
            assert_eq!(near, 5);
        }
    }

    #[test]
    fn a_split_lattice_block_is_the_lattice_of_half_the_spacing() {
        // parents on the lattice of spacing 1 with h = 3: the daughters are the points
        // (i + 1/4, j + 1/4) + {0, 1/2}², i.e. the lattice of spacing 1/2 shifted by 1/4
        let s = lattice::<2>(3.0);
        assert_eq!(s.len(), 4);
        let o = s.offsets(3.0, &rotation_for(&s, &[1.0, 2.0]));
        let mut seen: Vec<(i64, i64)> = Vec::new();
        for i in 0..3 {
            for j in 0..3 {
                for d in &o {
                    let x = (i as f64 + d[0] - 0.25) * 2.0;
                    let y = (j as f64 + d[1] - 0.25) * 2.0;
                    assert!((x - x.round()).abs() < 1e-14 && (y - y.round()).abs() < 1e-14);
                    seen.push((x.round() as i64, y.round() as i64));
                }
            }
        }
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), 36, "every fine lattice point exactly once");
        assert_eq!(s.support_ratio, 0.9);
        let c = lattice::<3>(3.0);
        assert_eq!(c.len(), 8);
        assert_eq!(c.mass_fractions.iter().sum::<f64>(), 1.0);
        for d in &c.directions {
            assert!((d.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn daughter_masses_sum_to_the_parent() {
        for m in [1.0, 0.36, 1e-3 / 7.0, 2.5e4] {
            let s = hexagon().masses(m);
            let sum: f64 = s.iter().sum();
            assert!((sum - m).abs() <= 2.0 * f64::EPSILON * m, "{sum} vs {m}");
        }
    }

    #[test]
    fn rotation_aligns_the_first_vertex_with_the_velocity() {
        let s = hexagon();
        let r = rotation_along(&[0.0, 2.0]);
        let o = s.offsets(1.0, &r);
        assert!((o[1][0]).abs() < 1e-15 && (o[1][1] - 0.2).abs() < 1e-15);
        // the centre of mass of the daughters is the parent position
        let m = s.masses(1.0);
        for d in 0..2 {
            let c: f64 = (0..7).map(|k| m[k] * o[k][d]).sum();
            assert!(c.abs() < 1e-15);
        }
    }
}
