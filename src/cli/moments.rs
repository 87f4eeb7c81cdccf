//! `sphmoments moments`: per-particle moments matrix and diagnostics.

use super::input::{InputArgs, write_output_view};
use std::path::PathBuf;

/// Arguments of `sphmoments moments`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    input: InputArgs,
    /// Also compute det_err_con of the cheap matrix M_con (∇W ≈ −(c_K/h²) r W, paper Eq. 13).
    #[arg(long)]
    cheap: bool,
    /// Output file, format by extension: .csv, .vtu (ParaView) or .npz (NumPy). Columns: id,x,y[,z],n_h,sum_r,det_err,lambda_min,m00…m{d}{d}[,det_err_con],
    /// then the input's other columns.
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    #[cfg(feature = "mpi")]
    if let Some(r) = super::distributed::run(
        &args.input,
        super::distributed::Job::Moments(args.cheap),
        &args.output,
    ) {
        return r;
    }
    match args.input.dim {
        2 => run_dim::<2>(&args),
        _ => run_dim::<3>(&args),
    }
}

fn run_dim<const D: usize>(args: &Args) -> anyhow::Result<()> {
    let input = args.input.load::<D>()?;
    let diag = input.diagnostics(args.cheap)?;
    let table = diag.table_view(&input.set.positions);
    write_output_view(&args.output, &input.set.positions, table, &input.extra)?;
    eprintln!("{} particles -> {}", diag.len(), args.output.display());
    Ok(())
}
