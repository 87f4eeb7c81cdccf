//! `moments` and `classify` under `mpirun` (cargo feature `mpi`): the flags turned into a
//! [`crate::distributed::Spec`], the library's distributed run, the serial messages on rank 0.

use super::input::InputArgs;
use super::usage;
use crate::criterion::Params;
use crate::distributed::{self, Part, Session};
use crate::io::{self, VolumeSource};
use crate::neighbors::resolution::Check;
use std::path::Path;

/// What the distributed run computes.
pub enum Job<'a> {
    /// `moments`, with det_err_con when true.
    Moments(bool),
    /// `classify` with these parameters.
    Classify(&'a Params),
}

/// Run `job` on all ranks; `None` when the flags need the serial path and there is one rank,
/// or when SPHMOMENTS_NO_MPI is set (the single-process code, MPI not started).
pub fn run(input: &InputArgs, job: Job, output: &Path) -> Option<anyhow::Result<()>> {
    if std::env::var_os("SPHMOMENTS_NO_MPI").is_some() {
        return None;
    }
    let session = match Session::start() {
        Ok(s) => s,
        Err(e) => return Some(Err(e.into())),
    };
    let comm = session.comm();
    let unsupported = unsupported(input);
    if let Some(flag) = unsupported {
        if comm.size() == 1 {
            return None;
        }
        return Some(reported(
            comm,
            Err(usage(format!(
                "{flag} is not supported with more than one MPI rank"
            ))),
        ));
    }
    let r = match input.dim {
        2 => run_dim::<2>(&session, input, job, output),
        _ => run_dim::<3>(&session, input, job, output),
    };
    Some(reported(comm, r))
}

/// Errors are the same on every rank ([`distributed::Comm::agree`]): rank 0 prints the error
/// and exits with its code; the other ranks wait for it and exit quietly with 0, so that no
/// other rank's exit ends the job before the message is out (mpirun returns rank 0's code).
pub(super) fn reported(comm: &distributed::Comm, r: anyhow::Result<()>) -> anyhow::Result<()> {
    let Err(e) = r else { return Ok(()) };
    if comm.is_root() {
        eprintln!("error: {}", super::one_line(&e));
    }
    comm.barrier();
    let code = if comm.is_root() {
        super::exit_code(&e)
    } else {
        0
    };
    Err(super::Quiet(code).into())
}

fn unsupported(input: &InputArgs) -> Option<&'static str> {
    if super::series::names_series(&input.input) {
        Some("a series input (.pvd, directory or glob)")
    } else if input.smoothing_length_from.is_some() {
        Some("--smoothing-length-from")
    } else if !input.periodic.is_empty() || !input.domain.is_empty() {
        Some("--periodic")
    } else {
        None
    }
}

fn run_dim<const D: usize>(
    session: &Session,
    input: &InputArgs,
    job: Job,
    output: &Path,
) -> anyhow::Result<()> {
    let comm = session.comm();
    let ok = matches!(
        io::Format::of(output),
        Some(io::Format::Csv | io::Format::Vtu | io::Format::Npz)
    ) || io::pvtu::is_pvtu(output);
    if !ok {
        return Err(usage(format!(
            "{}: unsupported output format (use .csv, .vtu, .npz or .pvtu)",
            output.display()
        )));
    }
    let spec = distributed::Spec {
        input: input.input.clone(),
        source: VolumeSource {
            volume: input.volume_from.clone(),
            mass: input.mass_from.clone(),
            density: input.density_from.clone(),
        },
        volume: input.volume,
        boundary: input.boundary.clone(),
        kind: input.kernel,
        h: input.support_radius()?,
        boundary_where: input.boundary_where()?.map(|b| (b.name, b.values)),
    };
    let mut part = Part::<D>::load(comm, &spec)?;
    match part.resolution() {
        Some(Check::TooMany(m)) if !input.force => {
            return Err(usage(format!("{m} Pass --force to run anyway")));
        }
        Some(Check::TooFew(m)) if comm.is_root() => eprintln!("warning: {m}"),
        _ => {}
    }
    let diag = part.diagnostics(matches!(job, Job::Moments(true)))?;
    let mut counts = Vec::new();
    let class = match job {
        Job::Classify(params) => {
            let c = part.classify(&diag, params)?;
            counts = distributed::global_counts(comm, &c);
            Some(c)
        }
        Job::Moments(_) => None,
    };
    let home = part.home_table(diag, class.as_ref())?;
    drop(class);
    let skipped = distributed::output::write(comm, output, home)?;
    report(&part);
    if comm.is_root() {
        if !skipped.is_empty() {
            eprintln!(
                "note: text columns left out of {} (not numbers): {}",
                output.display(),
                skipped.join(", ")
            );
        }
        let n = part.n_main();
        for (name, count) in counts {
            eprintln!(
                "{name}: {count} of {n} ({:.2} %)",
                100.0 * count as f64 / n.max(1) as f64
            );
        }
        eprintln!("{n} particles -> {}", output.display());
    }
    Ok(())
}

/// With SPHMOMENTS_MPI_REPORT set, one line per rank (printed by rank 0): sizes, bytes sent,
/// peak memory.
fn report<const D: usize>(part: &Part<D>) {
    if std::env::var_os("SPHMOMENTS_MPI_REPORT").is_none() {
        return;
    }
    let comm = part.comm();
    let s = part.sizes();
    let line = format!(
        "rank {}/{}: home {} owned {} halo {} sent_bytes {} peak_rss_mib {:.1}",
        comm.rank(),
        comm.size(),
        s.home,
        s.owned,
        s.halo,
        comm.bytes_sent(),
        distributed::peak_rss_mib()
    );
    let words: Vec<u64> = line.bytes().map(u64::from).collect();
    if let Ok(Some((bytes, counts))) = comm.gather_to_root(&words) {
        let mut at = 0;
        for c in counts {
            let line: Vec<u8> = bytes[at..at + c].iter().map(|&b| b as u8).collect();
            eprintln!("{}", String::from_utf8_lossy(&line));
            at += c;
        }
    }
}
