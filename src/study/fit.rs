//! Least-squares lines, and the kernel constants of the relation ∇W ≈ −c r W (paper Eq. 9).
//!
//! Pointwise, ∇_a W_ab = (dW/dr) r_ab / r = −c(ζ)/h² · r_ab · W_ab with
//! c(ζ) = −f′(ζ) / (ζ f(ζ)) (dimensionless; h = support radius). The relation holds with one
//! constant exactly when c(ζ) is constant, which among the seven kernels is the Gaussian only
//! (c ≡ 2a = 18). For the others the pointwise error of replacing ∇W by −(c/h²) r W is
//!
//! ```text
//! |∇W + (c/h²) r W| = (α_d / h^{d+1}) · |f′(ζ) + c ζ f(ζ)|,
//! ```
//!
//! and δ(c) = sup_ζ |f′(ζ) + c ζ f(ζ)| / sup_ζ |f′(ζ)| is its size relative to the largest
//! gradient. The minimax constant c* minimises δ; with it, every particle a satisfies
//!
//! ```text
//! |M[1+i][0] − (c*/h²) M[0][1+i]| ≤ δ* · (α_d / h^{d+1}) · sup|f′| · Σ_{b≠a, r<h} V_b
//! ```
//!
//! (sum the pointwise bound times |r^i|/r ≤ 1 over the neighbours). The suprema are taken on a
//! grid of 20 001 points of (0, 1); the bound is checked against every particle of the study.

use crate::kernel::KernelKind;

/// y = intercept + slope·x fitted by least squares, with its coefficient of determination.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFit {
    /// Slope (unit of y / unit of x).
    pub slope: f64,
    /// Intercept (unit of y).
    pub intercept: f64,
    /// R² = 1 − SS_res / SS_tot (1 when SS_tot = 0 and the fit is exact).
    pub r2: f64,
    /// Number of points.
    pub n: usize,
}

/// Least-squares line through the points (x, y). Sums in input order (deterministic).
pub fn line_fit(points: &[(f64, f64)]) -> LineFit {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for &(x, y) in points {
        sxx += (x - mx) * (x - mx);
        sxy += (x - mx) * (y - my);
        syy += (y - my) * (y - my);
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let intercept = my - slope * mx;
    let ss_res: f64 = points
        .iter()
        .map(|&(x, y)| (y - intercept - slope * x).powi(2))
        .sum();
    let r2 = if syy > 0.0 { 1.0 - ss_res / syy } else { 1.0 };
    LineFit {
        slope,
        intercept,
        r2,
        n: points.len(),
    }
}

/// Grid of ζ in (0, 1) on which the suprema are taken.
fn zeta_grid() -> impl Iterator<Item = f64> {
    const N: usize = 20_001;
    (1..N).map(|i| i as f64 / N as f64)
}

/// c(ζ) = −f′(ζ) / (ζ f(ζ)) for 0 < ζ < 1 (dimensionless).
pub fn c_of_zeta(kind: KernelKind, z: f64) -> f64 {
    -kind.shape_derivative(z) / (z * kind.shape(z))
}

/// Kernel constants of ∇W ≈ −c r W (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradientRelation {
    /// lim_{ζ→0} c(ζ).
    pub c_at_0: f64,
    /// min over ζ ∈ (0, 1) of c(ζ).
    pub c_min: f64,
    /// c(ζ) at ζ = 1/2.
    pub c_half: f64,
    /// The continuum-consistent constant c_K = d/μ̂₂.
    pub c_k: f64,
    /// The minimax constant c*.
    pub c_star: f64,
    /// δ* = δ(c*): relative pointwise error bound with c*.
    pub delta_star: f64,
    /// δ(c_K): the same bound with c_K.
    pub delta_ck: f64,
    /// sup_ζ |f′(ζ)|.
    pub max_df: f64,
}

/// δ(c) = sup |f′ + c ζ f| / sup |f′|.
pub fn delta(kind: KernelKind, c: f64) -> f64 {
    Samples::new(kind).delta(c)
}

/// ζ, f(ζ) and f′(ζ) on the grid, sampled once.
struct Samples {
    z: Vec<f64>,
    f: Vec<f64>,
    df: Vec<f64>,
    max_df: f64,
}

impl Samples {
    fn new(kind: KernelKind) -> Self {
        let z: Vec<f64> = zeta_grid().collect();
        let f: Vec<f64> = z.iter().map(|&z| kind.shape(z)).collect();
        let df: Vec<f64> = z.iter().map(|&z| kind.shape_derivative(z)).collect();
        let max_df = df.iter().map(|d| d.abs()).fold(0.0, f64::max);
        Self { z, f, df, max_df }
    }

    fn delta(&self, c: f64) -> f64 {
        let worst = (0..self.z.len())
            .map(|i| (self.df[i] + c * self.z[i] * self.f[i]).abs())
            .fold(0.0, f64::max);
        worst / self.max_df
    }
}

/// The constants of `kind` in dimension `dim` (c_K depends on it; c(ζ) does not).
pub fn gradient_relation(kind: KernelKind, dim: usize) -> GradientRelation {
    let s = Samples::new(kind);
    // δ(c) is a maximum of |affine in c| functions: convex, so golden-section search finds c*.
    let (mut a, mut b) = (0.0f64, 60.0f64);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..100 {
        let c1 = b - g * (b - a);
        let c2 = a + g * (b - a);
        if s.delta(c1) <= s.delta(c2) {
            b = c2;
        } else {
            a = c1;
        }
    }
    let c_star = 0.5 * (a + b);
    let c_min = (0..s.z.len())
        .map(|i| -s.df[i] / (s.z[i] * s.f[i]))
        .fold(f64::INFINITY, f64::min);
    GradientRelation {
        c_at_0: c_of_zeta(kind, 1e-9),
        c_min,
        c_half: c_of_zeta(kind, 0.5),
        c_k: kind.c_k(dim),
        c_star,
        delta_star: s.delta(c_star),
        delta_ck: s.delta(kind.c_k(dim)),
        max_df: s.max_df,
    }
}
