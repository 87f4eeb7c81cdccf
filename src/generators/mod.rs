//! Particle arrangements for the paper's analysis (Sec. II-B): lattices and their perturbations.
//!
//! Every generator is deterministic: the same parameters and seed give the same positions.

mod lattice;

pub use lattice::{cartesian, jitter};
