//! `sphmoments study`: the paper's analysis on built-in particle sets, Figs. 1–4 and tables.

use crate::study::{StudyOptions, run as run_study};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `sphmoments study`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory for figures (PNG + SVG) and report.md (created if missing).
    #[arg(long, default_value = "out/study")]
    out: PathBuf,
    /// Skip the sweeps over h/dx, jitter amplitude and removed fraction.
    #[arg(long)]
    no_sweeps: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let options = StudyOptions {
        progress: true,
        sweeps: !args.no_sweeps,
    };
    let section = run_study(&args.out, &options)?;
    println!(
        "wrote {} figures and {} ({:.1} s)",
        section.figures.len(),
        args.out.join("report.md").display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
