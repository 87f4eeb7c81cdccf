//! `sphmoments run`: a simulation case (dam break, hydrostatic tank).

use crate::case::Case;
use crate::solver::{self, RunOptions};
use anyhow::Context;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Arguments of `sphmoments run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Case file (TOML, see docs/solver.md). Not needed with --resume.
    case: Option<PathBuf>,
    /// Output directory (created if missing). Default: out/<case name>, or the --resume directory.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Resolution H/dx (reference length over particle spacing). Default: the case's value.
    #[arg(long, value_name = "H/dx")]
    resolution: Option<f64>,
    /// End time in s. Default: the case's value.
    #[arg(long, value_name = "SECONDS")]
    end_time: Option<f64>,
    /// Time between snapshots in s. Default: the case's value.
    #[arg(long, value_name = "SECONDS")]
    output_interval: Option<f64>,
    /// Continue the run whose output directory (with checkpoint.bin) is DIR; bitwise identical
    /// to an uninterrupted run. Only --end-time may change.
    #[arg(long, value_name = "DIR")]
    resume: Option<PathBuf>,
    /// Skip the figures at the end.
    #[arg(long)]
    no_figures: bool,
    /// Under mpirun with more than one rank: write each snapshot as one .vtu piece per rank
    /// under a .pvtu index (default: one .vtu gathered on rank 0). fig_moments.csv is not
    /// written.
    #[arg(long)]
    pieces: bool,
    /// Under mpirun with more than one rank: cut the particles into new pieces when the
    /// largest rank's work exceeds the mean by more than this fraction.
    #[arg(long, value_name = "FRACTION", default_value_t = 0.1)]
    rebalance: f64,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    super::refuse_ranks_without_mpi()?;
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    // A second Ctrl-C during the checkpoint is ignored; the run stops after the current step.
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    let mut options = RunOptions {
        progress: true,
        stop: Some(stop.clone()),
        figures: !args.no_figures,
        pieces: args.pieces,
        rebalance: args.rebalance,
        ..Default::default()
    };
    if !(args.rebalance.is_finite() && args.rebalance >= 0.0) {
        return Err(super::usage(
            "--rebalance is the tolerated imbalance, a fraction >= 0 (default 0.1)",
        ));
    }
    let case = if let Some(dir) = &args.resume {
        if args.resolution.is_some() || args.output_interval.is_some() {
            return Err(super::usage(
                "--resume continues the stored case: only --end-time may change",
            ));
        }
        options.out = args.out.clone().unwrap_or_else(|| dir.clone());
        options.resume = true;
        if options.out != *dir {
            std::fs::create_dir_all(&options.out)
                .with_context(|| format!("creating {}", options.out.display()))?;
            for f in ["checkpoint.bin", "probes.csv", "fig_moments.csv"] {
                if dir.join(f).exists() {
                    // through a temporary file renamed into place: under mpirun every rank
                    // copies, and every reader sees a whole file
                    let mut from =
                        std::fs::File::open(dir.join(f)).with_context(|| format!("opening {f}"))?;
                    crate::io::atomic_write(&options.out.join(f), |w| {
                        std::io::copy(&mut from, w).map(|_| ())
                    })
                    .with_context(|| format!("copying {f}"))?;
                }
            }
        }
        solver::driver::resumed_case(&options.out, args.end_time)?
    } else {
        let path = args
            .case
            .as_ref()
            .ok_or_else(|| super::usage("a case file is required (or --resume DIR)"))?;
        let case = Case::load(path)?.with_overrides(
            args.resolution,
            args.end_time,
            args.output_interval,
        )?;
        options.out = args
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(&case.file.name));
        case
    };
    #[cfg(feature = "mpi")]
    if let Some(r) = super::distributed_run::run(&case, &options) {
        if let Some(summary) = r? {
            print_summary(&summary, &options);
        }
        return Ok(());
    }
    let summary = solver::run_case(&case, &options)?;
    print_summary(&summary, &options);
    Ok(())
}

/// The run's last lines on stdout.
fn print_summary(summary: &solver::summary::RunSummary, options: &RunOptions) {
    println!(
        "{}: {} at t = {:.6} s after {} steps ({} fluid + {} wall particles), {:.1} s wall time, {:.3e} particle-steps/s; output in {}",
        summary.case,
        summary.status,
        summary.time,
        summary.steps,
        summary.n_fluid,
        summary.n_wall,
        summary.wall_time,
        summary.particle_steps_per_second,
        options.out.display()
    );
    if summary.status == solver::summary::RunStatus::Interrupted {
        println!(
            "checkpoint written; continue with: sphmoments run --resume {}",
            options.out.display()
        );
    }
}
