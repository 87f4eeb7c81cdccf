//! # sphmoments-core
//!
//! Where is a particle discretization poor, and which particles should be refined?
//! `sphmoments-core` computes the SPH interpolation moments matrix M_a of every particle
//! (Heinzelmann et al., "Analysis of the SPH interpolation moments matrix…", Eq. 3) together with
//! the paper's diagnostics (det_err, ‖Σ r_ab‖, N_h, λ_min and the cheap matrix M_con), classifies
//! the particles with the paper's adaptivity criterion, and holds the physics of a weakly
//! compressible SPH solver that refines where the criterion says.
//!
//! This is the library without a command line: it compiles no argument parser, plotting or
//! terminal code (the `progress` feature adds progress bars for large files). The `sphmoments`
//! crate is the application built on it: the command line, the paper's study and report, and the
//! run control of the solver (driver, checkpoints, probes, summaries, figures).
//!
//! Entry points:
//! * [`kernel`] — the seven kernels (support radius h), with α_d, μ̂₂ and c_K;
//! * [`neighbors`] — exact fixed-radius neighbour search (cell list + brute-force reference);
//! * [`moments`] — [`moments::compute`] gives per-particle [`moments::Diagnostics`];
//! * [`criterion`] — the paper's flags (free surface, low resolution, non-uniform, refine);
//! * [`io`] — particle files (CSV, VTK XML and legacy, NPZ);
//! * [`generators`] — lattices, Poisson-disk sets and their modifiers;
//! * [`case`] — validated simulation cases (TOML);
//! * [`solver`] — the WCSPH equations, walls, integrator and variable resolution.
//!
//! Dimensions: positions are `[f64; D]` with `const D` ∈ {2, 3}; the (D+1)×(D+1) matrices are
//! handled in [`dim`]. All quantities are `f64`, in the user's consistent unit system.
#![warn(missing_docs)]

pub mod case;
pub mod criterion;
pub mod dim;
pub mod error;
pub mod generators;
pub mod io;
pub mod kernel;
pub mod moments;
pub mod neighbors;
pub mod solver;

pub use error::{Error, Result};
