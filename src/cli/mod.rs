//! The `sphmoments` command line: parses arguments (clap) and calls the library.
//!
//! Exit codes (docs/conventions.md § 6): 0 success, 2 bad input or usage, 1 internal failure.

mod bench;
mod classify;
#[cfg(feature = "mpi")]
mod distributed;
#[cfg(feature = "mpi")]
mod distributed_run;
mod generate;
mod input;
mod kernels;
mod moments;
mod reproduce;
mod run;
mod series;
mod series_table;
mod study;

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::process::ExitCode;

/// Where is a particle discretization poor, and which particles should be refined?
///
/// Computes the SPH interpolation moments matrix of every particle and the diagnostics of
/// Heinzelmann et al. (det_err, ‖Σr_ab‖, N_h, λ_min, cheap matrix). The kernel support radius is
/// h (W = 0 for r ≥ h); codes whose support is k·h_s pass h = k·h_s.
#[derive(Parser, Debug)]
#[command(name = "sphmoments", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print the kernel table (name, α_d, μ̂₂, c_K) and optionally write W and dW/dr curves.
    Kernels(kernels::Args),
    /// Generate a particle arrangement (lattice, jittered, Poisson-disk; with modifiers).
    Generate(generate::Args),
    /// Compute the moments matrix and diagnostics of every particle of a file.
    Moments(moments::Args),
    /// Classify every particle: free surface, low resolution, non-uniform, refine.
    Classify(classify::Args),
    /// Throughput benchmarks.
    Bench(bench::Args),
    /// Run a simulation case (TOML): snapshots, probes, summary, figures.
    Run(run::Args),
    /// The paper's analysis on built-in particle sets: Figs. 1–4, tables, sweeps, report.md.
    Study(study::Args),
    /// Run everything the project reproduces and write a report (default into out/).
    Reproduce(reproduce::Args),
}

/// Run the command line with the given arguments (the first is the program name).
pub fn run(args: impl IntoIterator<Item = impl Into<OsString> + Clone>) -> ExitCode {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Kernels(a) => kernels::run(a),
        Command::Generate(a) => generate::run(a),
        Command::Moments(a) => moments::run(a),
        Command::Classify(a) => classify::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Run(a) => run::run(a),
        Command::Study(a) => study::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(Quiet(code)) = e.downcast_ref::<Quiet>() {
                return ExitCode::from(*code);
            }
            eprintln!("error: {}", one_line(&e));
            ExitCode::from(exit_code(&e))
        }
    }
}

/// The error and its causes on one line; a cause whose text the message before it already ends
/// with (an `Error::Io` shows its `io::Error`, which is also its source) is said once.
fn one_line(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !parts.last().is_some_and(|p| p.ends_with(&text)) {
            parts.push(text);
        }
    }
    parts.join(": ")
}

/// 2 for input errors, 1 for internal failures.
fn exit_code(e: &anyhow::Error) -> u8 {
    for cause in e.chain() {
        if let Some(err) = cause.downcast_ref::<crate::Error>() {
            return if err.is_user_error() { 2 } else { 1 };
        }
        if cause.downcast_ref::<UsageError>().is_some() {
            return 2;
        }
    }
    1
}

/// An error another process reports (an MPI rank other than 0): exit with this code, silently.
#[derive(Debug, thiserror::Error)]
#[error("exit code {0}")]
pub struct Quiet(pub u8);

/// A usage problem found after parsing (e.g. a flag combination), exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Shorthand for a usage error.
pub(crate) fn usage(msg: impl Into<String>) -> anyhow::Error {
    UsageError(msg.into()).into()
}

/// An error when this process is one of several that an MPI launcher started but the build has
/// no MPI (without the `mpi` feature every rank would run the whole job alone, all writing the
/// same files). The launcher is recognised by the world size it puts in the environment (Open
/// MPI's `OMPI_COMM_WORLD_SIZE`, MPICH's and Slurm's `PMI_SIZE`).
pub(crate) fn refuse_ranks_without_mpi() -> anyhow::Result<()> {
    if cfg!(feature = "mpi") {
        return Ok(());
    }
    let ranks = ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE"]
        .iter()
        .filter_map(|v| std::env::var(v).ok()?.trim().parse::<u64>().ok())
        .max()
        .unwrap_or(1);
    if ranks > 1 {
        return Err(usage(format!(
            "started as one of {ranks} MPI ranks, but this build has no MPI: build it with `cargo build --release --features mpi` (docs/mpi.md)"
        )));
    }
    Ok(())
}

/// Parse a kernel name for clap.
pub(crate) fn parse_kernel(s: &str) -> Result<crate::kernel::KernelKind, String> {
    crate::kernel::KernelKind::from_name(s).map_err(|e| e.to_string())
}

/// Parse a dimension (2 or 3) for clap.
pub(crate) fn parse_dim(s: &str) -> Result<usize, String> {
    match s {
        "2" => Ok(2),
        "3" => Ok(3),
        _ => Err(format!("dimension must be 2 or 3, got `{s}`")),
    }
}

#[cfg(test)]
mod tests {
    use super::exit_code;
    use crate::Error;
    use anyhow::Context;
    use std::io::ErrorKind;

    fn io(kind: ErrorKind) -> anyhow::Error {
        Err::<(), _>(Error::io(
            "out/run/summary.json",
            std::io::Error::from(kind),
        ))
        .context("writing the summary")
        .unwrap_err()
    }

    #[test]
    fn a_missing_input_file_exits_2() {
        assert_eq!(exit_code(&io(ErrorKind::NotFound)), 2);
        assert_eq!(exit_code(&io(ErrorKind::PermissionDenied)), 2);
    }

    #[test]
    fn an_io_error_is_said_once() {
        let e = io(ErrorKind::NotFound);
        let text = super::one_line(&e);
        assert!(
            text.starts_with("writing the summary: out/run/summary.json: "),
            "{text}"
        );
        let reason = std::io::Error::from(ErrorKind::NotFound).to_string();
        assert_eq!(text.matches(&reason).count(), 1, "{text}");
    }

    #[test]
    fn a_full_disk_exits_1() {
        assert_eq!(exit_code(&io(ErrorKind::StorageFull)), 1);
        assert_eq!(exit_code(&io(ErrorKind::QuotaExceeded)), 1);
    }

    #[test]
    fn encoding_and_mpi_failures_exit_1() {
        let encode = Error::Encode {
            what: "summary.json".into(),
            message: "a map key is not a string".into(),
        };
        assert_eq!(exit_code(&encode.into()), 1);
        assert_eq!(exit_code(&Error::Distributed("truncated".into()).into()), 1);
        assert_eq!(exit_code(&Error::Simulation("NaN".into()).into()), 1);
        let plot = Error::Plot {
            path: "out/series.png".into(),
            message: "the backend failed".into(),
        };
        assert_eq!(exit_code(&anyhow::Error::from(plot).context("drawing")), 1);
        assert_eq!(exit_code(&Error::InvalidInput("h <= 0".into()).into()), 2);
        assert_eq!(exit_code(&super::usage("--resume and a case")), 2);
    }
}
