//! # sphmoments
//!
//! Where is a particle discretization poor, and which particles should be refined?
//! `sphmoments` computes the SPH interpolation moments matrix M_a of every particle
//! (Heinzelmann et al., "Analysis of the SPH interpolation moments matrix…", Eq. 3) together with
//! the paper's diagnostics (det_err, ‖Σ r_ab‖, N_h, λ_min and the cheap matrix M_con).
//!
//! Entry points:
//! * [`kernel`] — the seven kernels (support radius h), with α_d, μ̂₂ and c_K;
//! * [`neighbors`] — exact fixed-radius neighbour search (cell list + brute-force reference);
//! * [`moments`] — [`moments::compute`] gives per-particle [`moments::Diagnostics`];
//! * [`io`] — particle files (CSV);
//! * [`cli`] — the `sphmoments` command line (the binary is a thin wrapper over [`cli::run`]).
//!
//! Dimensions: positions are `[f64; D]` with `const D` ∈ {2, 3}; the (D+1)×(D+1) matrices are
//! handled in [`dim`]. All quantities are `f64`, in the user's consistent unit system.
#![warn(missing_docs)]

pub mod bench;
pub mod case;
pub mod cli;
pub mod criterion;
pub mod dim;
#[cfg(feature = "mpi")]
pub mod distributed;
pub mod error;
pub mod generators;
pub mod io;
pub mod kernel;
pub mod moments;
pub mod neighbors;
pub mod plot;
pub mod report;
pub mod solver;
pub mod study;

pub use error::{Error, Result};
