//! # sphmoments
//!
//! Where is a particle discretization poor, and which particles should be refined?
//! `sphmoments` is the application built on [`sphmoments_core`]: the `sphmoments` command line
//! ([`cli`]), the paper's analysis ([`study`]), the run control of the solver ([`solver`]: driver,
//! checkpoints, probes, summaries, figures), plots ([`plot`]), reports ([`report`]), throughput
//! benchmarks ([`mod@bench`]) and, with the `mpi` feature, distributed `moments` and `classify`.
//!
//! The core's modules are re-exported under the same names, so `sphmoments::moments::compute`
//! is [`sphmoments_core::moments::compute`]; a program that needs only the diagnostics, the
//! criterion or the solver's physics depends on `sphmoments-core` alone.
//!
//! Dimensions: positions are `[f64; D]` with `const D` ∈ {2, 3}; the (D+1)×(D+1) matrices are
//! handled in [`dim`]. All quantities are `f64`, in the user's consistent unit system.
#![warn(missing_docs)]

pub use sphmoments_core::{
    case, criterion, dim, error, generators, io, kernel, moments, neighbors,
};

pub mod bench;
pub mod cli;
#[cfg(feature = "mpi")]
pub mod distributed;
pub mod plot;
pub mod report;
pub mod solver;
pub mod study;

pub use error::{Error, Result};
