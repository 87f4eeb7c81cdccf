//! `run` under `mpirun` with more than one rank (cargo feature `mpi`): the library's
//! distributed run ([`crate::distributed::run`]), the single-process messages on rank 0.

use super::run::print_summary;
use crate::case::Case;
use crate::distributed::Session;
use crate::solver::RunOptions;

/// Run `case` on all ranks; `None` when there is one rank or SPHMOMENTS_NO_MPI is set (the
/// single-process run).
pub fn run(case: &Case, options: &RunOptions) -> Option<anyhow::Result<()>> {
    if std::env::var_os("SPHMOMENTS_NO_MPI").is_some() {
        return None;
    }
    let session = match Session::start() {
        Ok(s) => s,
        Err(e) => return Some(Err(e.into())),
    };
    let comm = session.comm();
    if comm.size() == 1 {
        return None;
    }
    let r = crate::distributed::run::run_case(comm, case, options).map_err(anyhow::Error::from);
    let r = r.map(|summary| {
        if let Some(s) = summary {
            print_summary(&s, options);
        }
    });
    Some(super::distributed::reported(comm, r))
}
