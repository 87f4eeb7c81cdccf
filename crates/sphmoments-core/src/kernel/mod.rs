//! SPH kernels in the support-radius-h convention (paper Eq. 5–6, docs/conventions.md § 1).
//!
//! `W(r, h) = α_d / h^d · f(ζ)`, ζ = r/h, W = 0 for ζ ≥ 1, and
//! `∇_a W_ab = (dW/dr) · r_ab / r` with r_ab = r_a − r_b (0 at r = 0).
//!
//! Each kernel provides its closed-form normalisation α_d (∫ W dV = 1), its dimensionless second
//! moment μ̂₂ = (1/h²) ∫ r² W dV and the consistency constant c_K = d / μ̂₂, with which
//! ∇W ≈ −(c_K/h²) r W reproduces the identity in the continuum limit (paper Eq. 9, made
//! dimensionally consistent).
//!
//! # Example
//! ```
//! use sphmoments_core::kernel::{Kernel, KernelKind};
//! let k = Kernel::<2>::new(KernelKind::WendlandC2, 0.1).unwrap();
//! // W(0) = α₂/h² = 7/(π h²)
//! assert!((k.value(0.0) - 7.0 / (std::f64::consts::PI * 0.01)).abs() < 1e-12);
//! assert_eq!(k.value(0.1), 0.0);
//! ```

pub mod quadrature;
mod shapes;

pub use shapes::{GAUSSIAN_A, Shape, StaticShape};

use crate::error::Error;
use std::f64::consts::PI;

/// Evaluate `$body` with `$k` bound to the [`TypedKernel`] of `$kernel` (a [`Kernel`]): the
/// body is compiled once per kernel shape, so a hot loop inside it has no run-time match per
/// pair. The closure-like form of [`Kernel::dispatch`]:
///
/// ```
/// use sphmoments_core::kernel::{Kernel, KernelKind};
/// let kernel = Kernel::<2>::new(KernelKind::QuinticSpline, 0.3).unwrap();
/// let sum: f64 = sphmoments_core::with_typed_kernel!(kernel, |k| {
///     (1..100).map(|i| k.value_and_gradient_factor((0.003 * i as f64).powi(2)).0).sum()
/// });
/// let direct: f64 = (1..100).map(|i| kernel.value(0.003 * i as f64)).sum();
/// assert!((sum - direct).abs() <= 1e-12 * direct);
/// ```
#[macro_export]
macro_rules! with_typed_kernel {
    ($kernel:expr, |$k:ident| $body:expr) => {{
        let kernel = &$kernel;
        match kernel.kind() {
            $crate::kernel::KernelKind::WendlandC2 => {
                let $k = kernel.typed::<0>();
                $body
            }
            $crate::kernel::KernelKind::WendlandC4 => {
                let $k = kernel.typed::<1>();
                $body
            }
            $crate::kernel::KernelKind::WendlandC6 => {
                let $k = kernel.typed::<2>();
                $body
            }
            $crate::kernel::KernelKind::Poly6 => {
                let $k = kernel.typed::<3>();
                $body
            }
            $crate::kernel::KernelKind::CubicSpline => {
                let $k = kernel.typed::<4>();
                $body
            }
            $crate::kernel::KernelKind::QuinticSpline => {
                let $k = kernel.typed::<5>();
                $body
            }
            $crate::kernel::KernelKind::Gaussian => {
                let $k = kernel.typed::<6>();
                $body
            }
        }
    }};
}

/// The seven kernels of docs/conventions.md § 2 (CLI names in [`KernelKind::name`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum KernelKind {
    /// Wendland C2, f = (1−ζ)⁴(1+4ζ) (Wendland 1995; the paper's main kernel, Eq. 5).
    WendlandC2,
    /// Wendland C4, f = (1−ζ)⁶(1+6ζ+35ζ²/3) (Wendland 1995).
    WendlandC4,
    /// Wendland C6, f = (1−ζ)⁸(1+8ζ+25ζ²+32ζ³) (Wendland 1995).
    WendlandC6,
    /// Poly6, f = (1−ζ²)³ (Müller et al. 2003).
    Poly6,
    /// Cubic M4 B-spline with q = 2ζ (Monaghan & Lattanzio 1985), support h.
    CubicSpline,
    /// Quintic M6 B-spline with q = 3ζ (Morris 1996), support h.
    QuinticSpline,
    /// Gaussian f = exp(−9ζ²) truncated at ζ = 1 (cut at three smoothing lengths).
    Gaussian,
}

impl KernelKind {
    /// All kernels, in table order.
    pub const ALL: [KernelKind; 7] = [
        KernelKind::WendlandC2,
        KernelKind::WendlandC4,
        KernelKind::WendlandC6,
        KernelKind::Poly6,
        KernelKind::CubicSpline,
        KernelKind::QuinticSpline,
        KernelKind::Gaussian,
    ];

    /// CLI name (`wendland-c2`, …).
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::WendlandC2 => "wendland-c2",
            KernelKind::WendlandC4 => "wendland-c4",
            KernelKind::WendlandC6 => "wendland-c6",
            KernelKind::Poly6 => "poly6",
            KernelKind::CubicSpline => "cubic-spline",
            KernelKind::QuinticSpline => "quintic-spline",
            KernelKind::Gaussian => "gaussian",
        }
    }

    /// Parse a CLI name.
    pub fn from_name(name: &str) -> Result<Self, Error> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                Error::InvalidInput(format!(
                    "unknown kernel `{name}` (expected one of: {})",
                    Self::names()
                ))
            })
    }

    /// Comma-separated list of all names.
    pub fn names() -> String {
        Self::ALL.map(|k| k.name()).join(", ")
    }

    /// Closed-form normalisation α_d with ∫ W dV = 1 (docs/conventions.md § 2).
    /// Dimension `dim` ∈ {1, 2, 3}; panics otherwise (programmer error).
    pub fn alpha(self, dim: usize) -> f64 {
        assert!((1..=3).contains(&dim), "dimension must be 1, 2 or 3");
        let d = dim - 1;
        match self {
            KernelKind::WendlandC2 => [1.5, 7.0 / PI, 21.0 / (2.0 * PI)][d],
            KernelKind::WendlandC4 => [27.0 / 16.0, 9.0 / PI, 495.0 / (32.0 * PI)][d],
            KernelKind::WendlandC6 => [15.0 / 8.0, 78.0 / (7.0 * PI), 1365.0 / (64.0 * PI)][d],
            KernelKind::Poly6 => [35.0 / 32.0, 4.0 / PI, 315.0 / (64.0 * PI)][d],
            KernelKind::CubicSpline => [4.0 / 3.0, 40.0 / (7.0 * PI), 8.0 / PI][d],
            KernelKind::QuinticSpline => {
                [243.0 / 40.0, 15309.0 / (478.0 * PI), 2187.0 / (40.0 * PI)][d]
            }
            KernelKind::Gaussian => 1.0 / (sphere_area(dim) * gaussian_moment(dim - 1)),
        }
    }

    /// Dimensionless second moment μ̂₂ = (1/h²) ∫ r² W dV = α_d |S^{d−1}| ∫₀¹ f(ζ) ζ^{d+1} dζ.
    ///
    /// Exact up to rounding: polynomial pieces are integrated by a Gauss–Legendre rule exact for
    /// their degree; the Gaussian uses the closed form with erf.
    pub fn mu2(self, dim: usize) -> f64 {
        let radial = match self {
            KernelKind::Gaussian => gaussian_moment(dim + 1),
            _ => quadrature::integrate_pieces(
                |z| self.shape(z) * z.powi(dim as i32 + 1),
                self.breakpoints(),
                16,
            ),
        };
        self.alpha(dim) * sphere_area(dim) * radial
    }

    /// Consistency constant c_K = d / μ̂₂ (units: none; the gradient factor is c_K / h²).
    pub fn c_k(self, dim: usize) -> f64 {
        dim as f64 / self.mu2(dim)
    }

    /// Continuum value of −∫ r_j ∂_i W dV / δ_ij: 1 for kernels with W(1) = 0, and
    /// 1 − α_d e^{−a} |B_d| for the truncated Gaussian (the missing boundary term of the jump).
    pub fn gradient_moment(self, dim: usize) -> f64 {
        // f(1⁻): zero for every compact kernel, e^{−a} for the truncated Gaussian.
        let f_at_cut = if self == KernelKind::Gaussian {
            (-GAUSSIAN_A).exp()
        } else {
            0.0
        };
        1.0 - self.alpha(dim) * f_at_cut * ball_volume(dim)
    }
}

/// Surface area |S^{d−1}| of the unit sphere in d dimensions (2, 2π, 4π).
pub fn sphere_area(dim: usize) -> f64 {
    match dim {
        1 => 2.0,
        2 => 2.0 * PI,
        3 => 4.0 * PI,
        _ => panic!("dimension must be 1, 2 or 3"),
    }
}

/// Volume |B_d| of the unit ball (2, π, 4π/3).
pub fn ball_volume(dim: usize) -> f64 {
    sphere_area(dim) / dim as f64
}

/// I_n = ∫₀¹ ζⁿ exp(−a ζ²) dζ in closed form: I₀ = √π erf(√a)/(2√a), I₁ = (1 − e^{−a})/(2a),
/// I_n = ((n−1) I_{n−2} − e^{−a}) / (2a).
fn gaussian_moment(n: usize) -> f64 {
    let a = GAUSSIAN_A;
    let ea = (-a).exp();
    match n {
        0 => PI.sqrt() * libm::erf(a.sqrt()) / (2.0 * a.sqrt()),
        1 => (1.0 - ea) / (2.0 * a),
        _ => ((n as f64 - 1.0) * gaussian_moment(n - 2) - ea) / (2.0 * a),
    }
}

/// A kernel of kind `kind` with support radius `h` in `D` dimensions.
#[derive(Clone, Copy, Debug)]
pub struct Kernel<const D: usize> {
    kind: KernelKind,
    h: f64,
    inv_h: f64,
    /// α_d / h^D
    norm: f64,
    /// α_d / h^{D+1}
    norm_grad: f64,
}

impl<const D: usize> Kernel<D> {
    /// Kernel with support radius `h` (length unit of the positions). Errors if h is not a
    /// positive finite number.
    pub fn new(kind: KernelKind, h: f64) -> Result<Self, Error> {
        const { assert!(D >= 1 && D <= 3, "kernels exist in 1, 2 and 3 dimensions") };
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::InvalidInput(format!(
                "support radius h must be positive and finite, got {h}"
            )));
        }
        let alpha = kind.alpha(D);
        let inv_h = 1.0 / h;
        let norm = alpha * inv_h.powi(D as i32);
        Ok(Self {
            kind,
            h,
            inv_h,
            norm,
            norm_grad: norm * inv_h,
        })
    }

    /// Which kernel.
    pub fn kind(&self) -> KernelKind {
        self.kind
    }

    /// Support radius h (length).
    pub fn support_radius(&self) -> f64 {
        self.h
    }

    /// W(r) (1/length^D).
    #[inline(always)]
    pub fn value(&self, r: f64) -> f64 {
        self.norm * self.kind.shape(r * self.inv_h)
    }

    /// dW/dr (1/length^{D+1}).
    #[inline(always)]
    pub fn dwdr(&self, r: f64) -> f64 {
        self.norm_grad * self.kind.shape_derivative(r * self.inv_h)
    }

    /// (W, dW/dr) at distance r.
    #[inline(always)]
    pub fn value_and_dwdr(&self, r: f64) -> (f64, f64) {
        let z = r * self.inv_h;
        (
            self.norm * self.kind.shape(z),
            self.norm_grad * self.kind.shape_derivative(z),
        )
    }

    /// ∇_a W_ab = (dW/dr) r_ab / r for r_ab = r_a − r_b; zero at r = 0.
    #[inline(always)]
    pub fn gradient(&self, r_ab: [f64; D]) -> [f64; D] {
        let r = r_ab.iter().map(|x| x * x).sum::<f64>().sqrt();
        if r == 0.0 {
            return [0.0; D];
        }
        let s = self.dwdr(r) / r;
        r_ab.map(|x| s * x)
    }

    /// W(r) and ∇_a W for r_ab = r_a − r_b given r² = |r_ab|²: (1/length^D, 1/length^{D+1}).
    #[inline(always)]
    pub fn value_and_gradient(&self, r_ab: [f64; D], r2: f64) -> (f64, [f64; D]) {
        let (f, g) = self
            .kind
            .shape_and_derivative_over_z(r2.sqrt() * self.inv_h);
        let s = self.norm_grad * self.inv_h * g;
        (self.norm * f, r_ab.map(|x| s * x))
    }

    /// The same kernel with its shape fixed at compile time, for hot loops:
    /// `visitor.visit(TypedKernel<D, StaticShape<K>>)` is monomorphised per kernel. Code that
    /// needs no visitor type uses [`with_typed_kernel!`](crate::with_typed_kernel).
    pub fn dispatch<V: KernelVisitor<D>>(&self, visitor: V) -> V::Output {
        crate::with_typed_kernel!(self, |k| visitor.visit(k))
    }

    /// The typed kernel of shape index `K` (the position of [`Self::kind`] in
    /// [`KernelKind::ALL`]); only [`with_typed_kernel!`](crate::with_typed_kernel) calls it, with
    /// the index that matches the kind.
    #[doc(hidden)]
    pub fn typed<const K: usize>(&self) -> TypedKernel<D, StaticShape<K>> {
        debug_assert_eq!(KernelKind::ALL[K], self.kind);
        let alpha = self.kind.alpha(D);
        TypedKernel::new(
            (self.norm, self.norm_grad * self.inv_h, self.inv_h, alpha),
            StaticShape::<K>,
        )
    }

    /// Consistency factor c = c_K / h² (1/length²) of the cheap matrix (docs/conventions.md § 3).
    pub fn consistency_factor(&self) -> f64 {
        self.kind.c_k(D) * self.inv_h * self.inv_h
    }
}

/// The symmetric support radius h_ab = (h_a + h_b)/2 (length) of a pair of particles with
/// support radii `h_a` and `h_b`: with it, W_ab = W_ba and ∇_a W_ab = −∇_b W_ba, so pair forces
/// stay antisymmetric and momentum is conserved with any mix of h.
#[inline(always)]
pub fn pair_support(h_a: f64, h_b: f64) -> f64 {
    0.5 * (h_a + h_b)
}

/// A kernel whose shape is a compile-time type (see [`Kernel::dispatch`]).
#[derive(Clone, Copy, Debug)]
pub struct TypedKernel<const D: usize, S: Shape> {
    norm: f64,
    norm_grad_over_r: f64,
    inv_h: f64,
    alpha: f64,
    shape: S,
}

impl<const D: usize, S: Shape> TypedKernel<D, S> {
    fn new((norm, norm_grad_over_r, inv_h, alpha): (f64, f64, f64, f64), shape: S) -> Self {
        Self {
            norm,
            norm_grad_over_r,
            inv_h,
            alpha,
            shape,
        }
    }

    /// The same shape with support radius `h` (length, positive): the constants are formed
    /// exactly as [`Kernel::new`] forms them, so `k.with_support(k_h)` equals `k` bit for bit.
    /// Used for the symmetric pair support h_ab = (h_a + h_b)/2 of variable resolution.
    #[inline(always)]
    pub fn with_support(&self, h: f64) -> Self {
        let inv_h = 1.0 / h;
        let norm = self.alpha * inv_h.powi(D as i32);
        Self {
            norm,
            norm_grad_over_r: norm * inv_h * inv_h,
            inv_h,
            alpha: self.alpha,
            shape: self.shape,
        }
    }

    /// W_ab and s_ab (∇_a W_ab = s_ab r_ab) of a pair of particles with support radii `h_a`
    /// and `h_b` (length) at squared distance `r2` (length²), with the pair support
    /// h_ab = [`pair_support`]`(h_a, h_b)`; `None` when r² ≥ h_ab². `h0` is this kernel's own
    /// support radius: where h_ab equals it, the values are the kernel's own bit for bit, so a
    /// uniform set gives the same bits on the variable-resolution path. The one rule of every
    /// mixed-resolution pair (moments, criterion scale and solver).
    #[inline(always)]
    pub fn pair_values(&self, h0: f64, h_a: f64, h_b: f64, r2: f64) -> Option<(f64, f64)> {
        let h_ab = pair_support(h_a, h_b);
        if r2 >= h_ab * h_ab {
            None
        } else if h_ab == h0 {
            Some(self.value_and_gradient_factor(r2))
        } else {
            Some(self.with_support(h_ab).value_and_gradient_factor(r2))
        }
    }

    /// s with ∇_a W(r_ab, h) = s r_ab (1/m^{D+2}) for a support radius `h` (m) at squared
    /// distance `r2` (m²), 0 for r² ≥ h². `h0` is this kernel's own support radius: where h
    /// equals it, the kernel's own constants are used (bit for bit).
    #[inline(always)]
    pub fn gradient_factor_with(&self, h0: f64, h: f64, r2: f64) -> f64 {
        if r2 >= h * h {
            0.0
        } else if h == h0 {
            self.value_and_gradient_factor(r2).1
        } else {
            self.with_support(h).value_and_gradient_factor(r2).1
        }
    }

    /// W and ∇_a W for r_ab with r² = |r_ab|² (same values as [`Kernel::value_and_gradient`]).
    #[inline(always)]
    pub fn value_and_gradient(&self, r_ab: [f64; D], r2: f64) -> (f64, [f64; D]) {
        let (w, s) = self.value_and_gradient_factor(r2);
        (w, r_ab.map(|x| s * x))
    }

    /// W and the scalar s with ∇_a W = s · r_ab (1/length^D, 1/length^{D+2}).
    #[inline(always)]
    pub fn value_and_gradient_factor(&self, r2: f64) -> (f64, f64) {
        let (f, g) = self.shape.eval(r2.sqrt() * self.inv_h);
        (self.norm * f, self.norm_grad_over_r * g)
    }
}

/// Code generic over the kernel shape, called through [`Kernel::dispatch`].
pub trait KernelVisitor<const D: usize> {
    /// Result type.
    type Output;
    /// Run with a compile-time kernel.
    fn visit<S: Shape>(self, kernel: TypedKernel<D, S>) -> Self::Output;
}
