//! `sphmoments moments`: per-particle moments matrix and diagnostics.

use super::input::{InputArgs, write_output_view};
use super::series::{self, Kind, SeriesArgs};
use super::series_table::Summary;
use std::path::{Path, PathBuf};

/// Arguments of `sphmoments moments`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    input: InputArgs,
    /// Also compute det_err_con of the cheap matrix M_con (∇W ≈ −(c_K/h²) r W, paper Eq. 13).
    #[arg(long)]
    cheap: bool,
    /// Output file, format by extension: .csv, .vtu (ParaView) or .npz (NumPy). Columns: id,x,y[,z],n_h,sum_r,det_err,lambda_min,m00…m{d}{d}[,det_err_con],
    /// then the input's other columns. For a series input, a directory: one output per
    /// snapshot named after its input (--format), series.pvd, series.csv (time, particles,
    /// det_err and lambda_min quantiles) and series.png.
    #[arg(short, long, value_name = "FILE|DIR")]
    output: PathBuf,
    #[command(flatten)]
    series: SeriesArgs,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    super::refuse_ranks_without_mpi()?;
    #[cfg(feature = "mpi")]
    if let Some(r) = super::distributed::run(
        &args.input,
        super::distributed::Job::Moments(args.cheap),
        &args.output,
    ) {
        return r;
    }
    if let Some(s) = series::Series::of(&args.input.input)? {
        let (input, flags, out, cheap) = (&args.input, &args.series, &args.output, args.cheap);
        return match args.input.dim {
            2 => series::run(&s, input, flags, out, Kind::Moments, |i, o| {
                snapshot::<2>(i, cheap, o, true)
            }),
            _ => series::run(&s, input, flags, out, Kind::Moments, |i, o| {
                snapshot::<3>(i, cheap, o, true)
            }),
        };
    }
    if args.series.format.is_some() {
        return Err(super::usage(
            "--format is for a series input; a single file's output takes its format from -o",
        ));
    }
    match args.input.dim {
        2 => run_dim::<2>(&args),
        _ => run_dim::<3>(&args),
    }
}

fn run_dim<const D: usize>(args: &Args) -> anyhow::Result<()> {
    let s = snapshot::<D>(&args.input, args.cheap, &args.output, false)?;
    eprintln!("{} particles -> {}", s.particles, args.output.display());
    Ok(())
}

/// The moments of one file's particles, written to `output`; returns the counts.
fn snapshot<const D: usize>(
    input: &InputArgs,
    cheap: bool,
    output: &Path,
    stats: bool,
) -> anyhow::Result<Summary> {
    let input = input.load::<D>()?;
    let diag = input.diagnostics(cheap)?;
    let table = diag.table_view(&input.set.positions);
    write_output_view(output, &input.set.positions, table, &input.extra)?;
    Ok(Summary::of(&diag, stats))
}
