//! `sphmoments classify`: moments diagnostics plus the adaptivity criterion's flags.

use super::input::{InputArgs, write_output};
use super::series::{self, Kind, SeriesArgs};
use super::series_table::Summary;
use crate::criterion::{ColumnValues, Params, SurfaceMethod};
use crate::io::Column;
use std::path::{Path, PathBuf};

/// Arguments of `sphmoments classify`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    input: InputArgs,
    /// Free-surface detector: `paper` (diagonal of the first-order block against its set
    /// median), `marrone` (Marrone et al. 2010, λ_min and scan region) or `both` (surface where
    /// both agree; both sets of columns are written).
    #[arg(long, default_value = "paper", value_parser = parse_method)]
    surface_method: SurfaceMethod,
    /// Paper's method: surface when min_i M[1+i][1+i] < (1 − DROP)·median (dimensionless).
    #[arg(long, value_name = "DROP", default_value_t = Params::default().surface_drop)]
    surface_drop: f64,
    /// Marrone: candidate threshold on λ_min (dimensionless; the published value is 0.75).
    #[arg(long, value_name = "LAMBDA", default_value_t = Params::default().marrone_lambda_candidate)]
    lambda_candidate: f64,
    /// Marrone: λ_min at or below which a particle is surface without the scan test.
    #[arg(long, value_name = "LAMBDA", default_value_t = Params::default().marrone_lambda_isolated)]
    lambda_isolated: f64,
    /// Low resolution when the truncation-corrected neighbour ratio is below 1 − DROP.
    #[arg(long, value_name = "DROP", default_value_t = Params::default().resolution_drop)]
    resolution_drop: f64,
    /// Coarsen only particles whose resolution and uniformity diagnostics stay below this
    /// fraction (0 to 1) of the distance from the bulk median to their flag's threshold.
    #[arg(long, value_name = "FRACTION", default_value_t = Params::default().coarsen_margin)]
    coarsen_margin: f64,
    /// Output file (.csv, .vtu or .npz): the moments columns, then free_surface,low_resolution,
    /// nonuniform,refine,coarsen (0/1), surface_score,low_resolution_score,nonuniform_score,
    /// then the input's other columns. For a series input, a directory: one output per
    /// snapshot named after its input (--format), series.pvd, series.csv (time, particles, the
    /// count and fraction of each flag, det_err and lambda_min quantiles) and series.png.
    #[arg(short, long, value_name = "FILE|DIR")]
    output: PathBuf,
    #[command(flatten)]
    series: SeriesArgs,
}

fn parse_method(s: &str) -> Result<SurfaceMethod, String> {
    SurfaceMethod::from_name(s).map_err(|e| e.to_string())
}

pub fn run(args: Args) -> anyhow::Result<()> {
    super::refuse_ranks_without_mpi()?;
    #[cfg(feature = "mpi")]
    if let Some(r) = super::distributed::run(
        &args.input,
        super::distributed::Job::Classify(&params(&args)),
        &args.output,
    ) {
        return r;
    }
    if let Some(s) = series::Series::of(&args.input.input)? {
        let params = params(&args);
        let (input, flags, out) = (&args.input, &args.series, &args.output);
        return match args.input.dim {
            2 => series::run(&s, input, flags, out, Kind::Classify, |i, o| {
                snapshot::<2>(i, &params, o, true)
            }),
            _ => series::run(&s, input, flags, out, Kind::Classify, |i, o| {
                snapshot::<3>(i, &params, o, true)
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

fn params(args: &Args) -> Params {
    Params {
        surface_method: args.surface_method,
        surface_drop: args.surface_drop,
        marrone_lambda_candidate: args.lambda_candidate,
        marrone_lambda_isolated: args.lambda_isolated,
        resolution_drop: args.resolution_drop,
        coarsen_margin: args.coarsen_margin,
        ..Params::default()
    }
}

fn run_dim<const D: usize>(args: &Args) -> anyhow::Result<()> {
    let s = snapshot::<D>(&args.input, &params(args), &args.output, false)?;
    let n = s.particles.max(1) as f64;
    for (name, count) in s.flags {
        eprintln!(
            "{name}: {count} of {} ({:.2} %)",
            s.particles,
            100.0 * count as f64 / n
        );
    }
    eprintln!("{} particles -> {}", s.particles, args.output.display());
    Ok(())
}

/// Classify one file's particles and write them to `output`; returns the counts.
fn snapshot<const D: usize>(
    input: &InputArgs,
    params: &Params,
    output: &Path,
    stats: bool,
) -> anyhow::Result<Summary> {
    let input = input.load::<D>()?;
    let diag = input.diagnostics(false)?;
    let c = input.set.classify(&diag, params)?;
    let mut table = diag.to_table(&input.set.positions);
    for (name, values) in c.columns() {
        let column = match values {
            ColumnValues::Flag(v) => Column::U32(v.iter().map(|&b| u32::from(b)).collect()),
            ColumnValues::Score(v) => Column::F64(v.to_vec()),
        };
        table.push(name, column);
    }
    write_output(output, table, input.extra)?;
    Ok(Summary {
        flags: c.counts().to_vec(),
        ..Summary::of(&diag, stats)
    })
}
