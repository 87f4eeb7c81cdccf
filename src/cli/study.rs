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
    /// Skip the evaluation of the adaptivity criterion (recall / false positives of the
    /// free-surface, low-resolution and non-uniformity flags, about 10 s).
    #[arg(long)]
    no_criterion: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let options = StudyOptions {
        progress: true,
        sweeps: !args.no_sweeps,
    };
    let mut sections = vec![run_study(&args.out, &options)?];
    if !args.no_criterion {
        eprintln!("criterion evaluation …");
        let mut c = crate::study::criterion_evaluation::run(&args.out)?;
        for (path, _) in &mut c.figures {
            if let Ok(rel) = path.strip_prefix(&args.out) {
                *path = rel.to_path_buf();
            }
        }
        sections.push(c);
    }
    let (md, html) = crate::report::write(&args.out, "sphmoments study", &sections)?;
    let n_fig: usize = sections.iter().map(|s| s.figures.len()).sum();
    println!(
        "wrote {n_fig} figures, {} and {} ({:.1} s)",
        md.display(),
        html.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
