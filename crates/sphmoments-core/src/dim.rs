//! Small dense linear algebra for the (D+1)×(D+1) moments matrix and its D×D block.
//!
//! `D + 1` is not a stable const expression, so the matrices are stored row-major in a
//! fixed `[f64; 16]` buffer of which the first (D+1)² entries are used; the two dimension
//! cases are dispatched here and nowhere else.

use nalgebra::{Matrix2, Matrix3, Matrix4};

/// Runtime dimension tag for the places where a user chooses 2D or 3D.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    /// Two dimensions.
    Two,
    /// Three dimensions.
    Three,
}

impl Dimension {
    /// From an integer 2 or 3.
    pub fn from_usize(d: usize) -> Option<Self> {
        match d {
            2 => Some(Dimension::Two),
            3 => Some(Dimension::Three),
            _ => None,
        }
    }

    /// As an integer.
    pub fn get(self) -> usize {
        match self {
            Dimension::Two => 2,
            Dimension::Three => 3,
        }
    }
}

/// Determinant of the n×n row-major matrix `m` (n = 2, 3 or 4). Inlined, so that a caller
/// with a constant n (the solver's renormalisation, per fluid particle and step) keeps one arm.
#[inline]
pub fn det(m: &[f64], n: usize) -> f64 {
    match n {
        2 => Matrix2::from_row_slice(&m[..4]).determinant(),
        3 => Matrix3::from_row_slice(&m[..9]).determinant(),
        4 => Matrix4::from_row_slice(&m[..16]).determinant(),
        _ => panic!("matrix size must be 2, 3 or 4"),
    }
}

/// Eigenvalues (ascending) of the symmetric part of the d×d row-major block `b` (d = 2 or 3).
/// The block is symmetrised as (B + Bᵀ)/2 first.
pub fn sym_eigenvalues(b: &[f64], d: usize) -> [f64; 3] {
    match d {
        2 => {
            let (a, c) = (b[0], b[3]);
            let off = 0.5 * (b[1] + b[2]);
            let mean = 0.5 * (a + c);
            let half = 0.5 * (a - c);
            let rad = (half * half + off * off).sqrt();
            [mean - rad, mean + rad, f64::NAN]
        }
        3 => {
            let m = Matrix3::from_row_slice(&b[..9]);
            let s = (m + m.transpose()) * 0.5;
            let mut e = s.symmetric_eigenvalues();
            e.as_mut_slice().sort_by(f64::total_cmp);
            [e[0], e[1], e[2]]
        }
        _ => panic!("block size must be 2 or 3"),
    }
}

/// Inverse of the d×d row-major block (d = 2 or 3), `None` when singular (inlined as [`det`]).
#[inline]
pub fn inverse(b: &[f64], d: usize) -> Option<[f64; 9]> {
    let mut out = [0.0; 9];
    match d {
        2 => {
            let inv = Matrix2::from_row_slice(&b[..4]).try_inverse()?;
            for i in 0..2 {
                for j in 0..2 {
                    out[i * 2 + j] = inv[(i, j)];
                }
            }
        }
        3 => {
            let inv = Matrix3::from_row_slice(&b[..9]).try_inverse()?;
            for i in 0..3 {
                for j in 0..3 {
                    out[i * 3 + j] = inv[(i, j)];
                }
            }
        }
        _ => panic!("block size must be 2 or 3"),
    }
    Some(out)
}

/// The first row of X in M X = R for the n×n row-major matrix `m` (n = 3 or 4) and the F
/// right-hand sides `rhs[i][k]` (row i, field k): by LU with partial pivoting; `None` when M
/// is singular. The corrected interpolation's solve ([`crate::moments::interpolate`]).
pub fn solve_first_row<const F: usize>(
    m: &[f64],
    n: usize,
    rhs: &[[f64; F]; 4],
) -> Option<[f64; F]> {
    let mut out = [0.0; F];
    match n {
        3 => {
            let lu = Matrix3::from_row_slice(&m[..9]).lu();
            for k in 0..F {
                let b = nalgebra::Vector3::new(rhs[0][k], rhs[1][k], rhs[2][k]);
                out[k] = lu.solve(&b)?[0];
            }
        }
        4 => {
            let lu = Matrix4::from_row_slice(&m[..16]).lu();
            for k in 0..F {
                let b = nalgebra::Vector4::new(rhs[0][k], rhs[1][k], rhs[2][k], rhs[3][k]);
                out[k] = lu.solve(&b)?[0];
            }
        }
        _ => panic!("matrix size must be 3 or 4"),
    }
    Some(out)
}
