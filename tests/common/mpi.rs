//! Running the `sphmoments` binary under `mpirun` and alone, for the `mpi` feature's tests.

use std::path::Path;
use std::process::{Command, Output};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_sphmoments");

/// `program args` under `mpirun --oversubscribe -np p` in `dir`, one thread per rank (Open MPI
/// allowed to run as root, shared-memory copies without ptrace rights).
pub fn mpirun(p: usize, program: &Path, args: &[&str], dir: &Path) -> Output {
    Command::new("mpirun")
        .args(["--oversubscribe", "-np", &p.to_string()])
        .arg(program)
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        // shared-memory copies without ptrace rights (containers)
        .env("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
        .env("OMPI_MCA_rmaps_base_oversubscribe", "1")
        .output()
        .expect("mpirun (Open MPI) must be installed for the mpi feature's tests")
}

/// The binary alone in `dir`, MPI not started (SPHMOMENTS_NO_MPI).
pub fn serial(args: &[&str], dir: &Path) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env("SPHMOMENTS_NO_MPI", "1")
        .output()
        .unwrap()
}

/// Assert that `o` succeeded.
pub fn ok(o: &Output, what: &str) {
    assert!(
        o.status.success(),
        "{what} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}
