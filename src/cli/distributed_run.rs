//! `run` under `mpirun` with more than one rank (cargo feature `mpi`): the library's
//! distributed run ([`crate::distributed::run`]), the single-process messages on rank 0.

use crate::case::Case;
use crate::distributed::Session;
use crate::solver::RunOptions;
use crate::solver::summary::RunSummary;

/// Run `case` on all ranks: rank 0's summary; `None` when there is one rank or
/// SPHMOMENTS_NO_MPI is set (the single-process run).
pub fn run(case: &Case, options: &RunOptions) -> Option<anyhow::Result<Option<RunSummary>>> {
    if std::env::var_os("SPHMOMENTS_NO_MPI").is_some() {
        return None;
    }
    // MPI starts on the thread that runs the time loop (the solver's pool, as the
    // single-process run), so that every MPI call comes from the thread that initialised it
    crate::solver::in_pool(|| {
        let session = match Session::start() {
            Ok(s) => s,
            Err(e) => return Some(Err(e.into())),
        };
        let comm = session.comm();
        if comm.size() == 1 {
            return None;
        }
        let r = crate::distributed::run::run_case(comm, case, options).map_err(anyhow::Error::from);
        let mut summary = None;
        let r = r.map(|s| summary = s);
        Some(super::distributed::reported(comm, r).map(|()| summary))
    })
}
