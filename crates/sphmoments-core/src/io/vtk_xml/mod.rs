//! VTK XML files: [`mod@read`] reads `.vtu` and `.vtp` (points and point data), [`mod@write`] writes
//! `.vtu` snapshots and `.pvd` time series, [`mod@pvd`] reads `.pvd` time series; [`decode`] turns a
//! data array's bytes into numbers.

pub mod decode;
mod document;
pub mod pvd;
pub mod read;
pub mod write;

pub use pvd::read_pvd;
pub use read::{parse, read};
pub use write::{Encoding, write_pvd, write_vtu, write_vtu_to, write_vtu_view};
