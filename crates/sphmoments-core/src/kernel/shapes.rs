//! Kernel shape functions f(ζ) and their derivatives f′(ζ) on the support 0 ≤ ζ < 1.
//!
//! Every kernel is `W(r, h) = α_d / h^d · f(ζ)` with ζ = r/h and support radius h
//! (paper Eq. 5; docs/conventions.md § 1). The formulas here are the table of
//! docs/conventions.md § 2;
//! their normalisations are in [`super::KernelKind::alpha`].

use super::KernelKind;

/// Exponent a of the truncated Gaussian f(ζ) = exp(−a ζ²): a = 9 is the usual cut at three
/// smoothing lengths (σ-form h_s = h/3).
pub const GAUSSIAN_A: f64 = 9.0;

#[inline(always)]
fn pos(x: f64) -> f64 {
    if x > 0.0 { x } else { 0.0 }
}

#[inline(always)]
fn pow4(x: f64) -> f64 {
    let x2 = x * x;
    x2 * x2
}

#[inline(always)]
fn pow5(x: f64) -> f64 {
    pow4(x) * x
}

impl KernelKind {
    /// Shape f(ζ) for 0 ≤ ζ < 1 and 0 for ζ ≥ 1 (dimensionless).
    #[inline(always)]
    pub fn shape(self, z: f64) -> f64 {
        if z >= 1.0 {
            return 0.0;
        }
        let q = 1.0 - z;
        match self {
            KernelKind::WendlandC2 => pow4(q) * (1.0 + 4.0 * z),
            KernelKind::WendlandC4 => {
                let q2 = q * q;
                q2 * q2 * q2 * (1.0 + 6.0 * z + (35.0 / 3.0) * z * z)
            }
            KernelKind::WendlandC6 => {
                let q4 = pow4(q);
                q4 * q4 * (1.0 + z * (8.0 + z * (25.0 + 32.0 * z)))
            }
            KernelKind::Poly6 => {
                let s = 1.0 - z * z;
                s * s * s
            }
            KernelKind::CubicSpline => {
                if z <= 0.5 {
                    1.0 + z * z * (6.0 * z - 6.0)
                } else {
                    2.0 * q * q * q
                }
            }
            KernelKind::QuinticSpline => {
                pow5(q) - 6.0 * pow5(pos(2.0 / 3.0 - z)) + 15.0 * pow5(pos(1.0 / 3.0 - z))
            }
            KernelKind::Gaussian => (-GAUSSIAN_A * z * z).exp(),
        }
    }

    /// Derivative f′(ζ) = df/dζ for 0 ≤ ζ < 1 and 0 for ζ ≥ 1 (dimensionless).
    ///
    /// The truncated Gaussian's jump at ζ = 1 is not a derivative term here: f′ is the classical
    /// derivative inside the support (see docs/conventions.md § 4 on the resulting moment deficit).
    #[inline(always)]
    pub fn shape_derivative(self, z: f64) -> f64 {
        if z >= 1.0 {
            return 0.0;
        }
        let q = 1.0 - z;
        match self {
            KernelKind::WendlandC2 => -20.0 * z * q * q * q,
            KernelKind::WendlandC4 => -(56.0 / 3.0) * z * (1.0 + 5.0 * z) * pow5(q),
            KernelKind::WendlandC6 => {
                let q7 = pow4(q) * q * q * q;
                -22.0 * z * (1.0 + z * (7.0 + 16.0 * z)) * q7
            }
            KernelKind::Poly6 => {
                let s = 1.0 - z * z;
                -6.0 * z * s * s
            }
            KernelKind::CubicSpline => {
                if z <= 0.5 {
                    z * (18.0 * z - 12.0)
                } else {
                    -6.0 * q * q
                }
            }
            KernelKind::QuinticSpline => {
                -5.0 * (pow4(q) - 6.0 * pow4(pos(2.0 / 3.0 - z)) + 15.0 * pow4(pos(1.0 / 3.0 - z)))
            }
            KernelKind::Gaussian => -2.0 * GAUSSIAN_A * z * (-GAUSSIAN_A * z * z).exp(),
        }
    }

    /// Points in (0, 1) where f or one of its derivatives changes formula (piece boundaries).
    pub fn breakpoints(self) -> &'static [f64] {
        match self {
            KernelKind::CubicSpline => &[0.5],
            KernelKind::QuinticSpline => &[1.0 / 3.0, 2.0 / 3.0],
            _ => &[],
        }
    }
}

impl KernelKind {
    /// f(ζ) and f′(ζ)/ζ together (0 and 0 for ζ ≥ 1), sharing their common factors.
    ///
    /// f′(ζ)/ζ is finite at ζ = 0 for every kernel (f′(0) = 0), so the gradient
    /// ∇_a W = α_d/h^{d+2} · (f′(ζ)/ζ) · r_ab needs no division by r and no special case at r = 0.
    #[inline(always)]
    pub fn shape_and_derivative_over_z(self, z: f64) -> (f64, f64) {
        if z >= 1.0 {
            return (0.0, 0.0);
        }
        let q = 1.0 - z;
        match self {
            KernelKind::WendlandC2 => {
                let q3 = q * q * q;
                (q3 * q * (1.0 + 4.0 * z), -20.0 * q3)
            }
            KernelKind::WendlandC4 => {
                let q5 = pow5(q);
                (
                    q5 * q * (1.0 + 6.0 * z + (35.0 / 3.0) * z * z),
                    -(56.0 / 3.0) * (1.0 + 5.0 * z) * q5,
                )
            }
            KernelKind::WendlandC6 => {
                let q7 = pow4(q) * q * q * q;
                (
                    q7 * q * (1.0 + z * (8.0 + z * (25.0 + 32.0 * z))),
                    -22.0 * (1.0 + z * (7.0 + 16.0 * z)) * q7,
                )
            }
            KernelKind::Poly6 => {
                let s = 1.0 - z * z;
                let s2 = s * s;
                (s2 * s, -6.0 * s2)
            }
            KernelKind::CubicSpline => {
                if z <= 0.5 {
                    (1.0 + z * z * (6.0 * z - 6.0), 18.0 * z - 12.0)
                } else {
                    let q2 = q * q;
                    (2.0 * q2 * q, -6.0 * q2 / z)
                }
            }
            KernelKind::QuinticSpline => {
                let (a, b) = (pos(2.0 / 3.0 - z), pos(1.0 / 3.0 - z));
                let (q4, a4, b4) = (pow4(q), pow4(a), pow4(b));
                let f = q4 * q - 6.0 * a4 * a + 15.0 * b4 * b;
                let fdz = if z < 1.0 / 3.0 {
                    // the inner piece's f′ has no constant term: f′/ζ = −5 (8/9 − 8ζ² + 10ζ³),
                    // finite at ζ = 0 (no 0/0 for coincident particles)
                    -5.0 * (8.0 / 9.0 + z * z * (10.0 * z - 8.0))
                } else {
                    -5.0 * (q4 - 6.0 * a4 + 15.0 * b4) / z
                };
                (f, fdz)
            }
            KernelKind::Gaussian => {
                let e = (-GAUSSIAN_A * z * z).exp();
                (e, -2.0 * GAUSSIAN_A * e)
            }
        }
    }
}

/// A kernel shape known at compile time (`K` = index in [`KernelKind::ALL`]), so that hot loops
/// are compiled once per kernel without a run-time match per pair.
#[derive(Clone, Copy, Debug, Default)]
pub struct StaticShape<const K: usize>;

/// Shape evaluation used by the hot loops.
pub trait Shape: Copy + Send + Sync {
    /// (f(ζ), f′(ζ)/ζ), see [`KernelKind::shape_and_derivative_over_z`].
    fn eval(self, z: f64) -> (f64, f64);
}

impl<const K: usize> Shape for StaticShape<K> {
    #[inline(always)]
    fn eval(self, z: f64) -> (f64, f64) {
        KernelKind::ALL[K].shape_and_derivative_over_z(z)
    }
}
