//! Running the solver: the run control and reporting around the physics of
//! [`sphmoments_core::solver`] (re-exported here, so `solver::Solver`, `solver::eos` and the other
//! physics modules keep their paths).
//!
//! * [`driver`] — a case from its file to its outputs: time loop, adaptivity, exclusions,
//!   outputs, interruption and resume ([`run_case`]);
//! * [`checkpoint`] — the state for a bitwise resume;
//! * `levels_run` — the same for a case with resolution levels, with its checkpoints in
//!   [`levels_checkpoint`] (both kinds in the file of `checkpoint_file`);
//! * [`exclusion`] — the run's record of excluded (lost) particles;
//! * [`probes`] — front, height and pressure probes;
//! * [`sensors`] — pressure sensors on a disc and at a sample rate;
//! * [`summary`] — `summary.json`;
//! * [`validation`] — the experiments' data and the measures a run is compared by;
//! * [`figures`] — the run's figures;
//! * [`mod@bench`] — `sphmoments bench solver`;
//! * [`bench_levels`] — `sphmoments bench levels`.

pub use sphmoments_core::solver::*;

pub mod bench;
pub mod bench_levels;
pub mod checkpoint;
mod checkpoint_file;
pub mod driver;
pub mod exclusion;
pub mod figures;
pub mod levels_checkpoint;
mod levels_figure;
mod levels_run;
mod levels_summary;
mod levels_zones;
pub mod probes;
pub(crate) mod progress;
pub(crate) mod run_files;
pub mod sensors;
pub mod summary;
pub mod validation;

pub use driver::{RunOptions, reproduce_case_section, reproduce_section, run_case};
pub use summary::{RunStatus, RunSummary};
