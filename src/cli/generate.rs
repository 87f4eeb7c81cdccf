//! `sphmoments generate`: a particle arrangement written as a CSV file with a `volume` column.

use super::usage;
use crate::generators::{ArrangementName, FreeSurface, Options, ParticleSet, Spec};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use std::path::PathBuf;

/// The arrangement argument: the library's names, each with its help on the command line.
fn arrangement_parser() -> impl TypedValueParser<Value = ArrangementName> {
    let values = ArrangementName::ALL.map(|a| PossibleValue::new(a.name()).help(help(a)));
    PossibleValuesParser::new(values).try_map(|s| ArrangementName::from_name(&s))
}

/// The help of an arrangement in `sphmoments generate --help`.
fn help(a: ArrangementName) -> &'static str {
    match a {
        ArrangementName::Cartesian => "Square (2D) / cubic (3D) lattice, particles at cell centres",
        ArrangementName::Hexagonal => "Hexagonal lattice (2D only), nearest-neighbour distance dx",
        ArrangementName::Fcc => {
            "Face-centred cubic lattice (3D only), nearest-neighbour distance dx"
        }
        ArrangementName::Jittered => {
            "Cartesian lattice, each coordinate displaced uniformly by up to --jitter × dx"
        }
        ArrangementName::Poisson => {
            "Random positions at least --min-dist apart (Bridson's Poisson-disk sampling)"
        }
    }
}

/// Arguments of `sphmoments generate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Arrangement.
    #[arg(value_parser = arrangement_parser())]
    arrangement: ArrangementName,
    /// Spatial dimension: 2 or 3.
    #[arg(long, value_parser = super::parse_dim)]
    dim: usize,
    /// Particle spacing dx (length; the lattice's nearest-neighbour distance).
    #[arg(long, value_name = "DX", allow_negative_numbers = true)]
    dx: f64,
    /// Box extent LX,LY[,LZ] (length): particles fill [0, L) on each axis.
    #[arg(long, value_name = "LX,LY[,LZ]", value_delimiter = ',', num_args = 1.., allow_negative_numbers = true)]
    extent: Vec<f64>,
    /// Seed of every random step (same seed ⇒ same file, byte for byte).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output file, format by extension (.csv, .vtu, …): columns x,y[,z], volume, spacing,
    /// boundary_distance.
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// Jitter amplitude as a fraction of dx, for `jittered` (0 ≤ F < 1).
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.25,
        help_heading = "Arrangement"
    )]
    jitter: f64,
    /// Minimum distance for `poisson` (length) [default: 0.8·dx, which gives about the
    /// lattice's particle density].
    #[arg(long, value_name = "M", help_heading = "Arrangement")]
    min_dist: Option<f64>,
    /// Right half of the box at spacing DX2 (length), same h: the paper's low resolution.
    #[arg(long, value_name = "DX2", help_heading = "Modifiers")]
    two_resolution: Option<f64>,
    /// Cut the set (repeatable, applied in order): `plane:PX,PY[,PZ]:NX,NY[,NZ]` keeps
    /// (x−P)·N ≤ 0; `ball:CX,CY[,CZ]:R` keeps a disk/sphere; `hole:CX,CY[,CZ]:R` removes one;
    /// `block:X0,Y0[,Z0]:X1,Y1[,Z1]` keeps a box; `film:AXIS:LAYERS` keeps LAYERS layers normal
    /// to AXIS (x, y or z). Lengths in the unit of dx.
    #[arg(long, value_name = "SPEC", help_heading = "Modifiers")]
    free_surface: Vec<String>,
    /// Rearrange the particles of the sub-box X0,Y0[,Z0],X1,Y1[,Z1] (length) at random
    /// positions, at least --add-min-dist from all others.
    #[arg(long, value_name = "BOX", value_delimiter = ',', num_args = 1.., help_heading = "Modifiers")]
    perturb_region: Option<Vec<f64>>,
    /// Delete this fraction of the particles at random (0 ≤ F < 1).
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.0,
        help_heading = "Modifiers"
    )]
    remove_fraction: f64,
    /// Insert this fraction of particles at random positions, at least --add-min-dist from all
    /// others (0 ≤ F < 1).
    #[arg(long, value_name = "F", help_heading = "Modifiers")]
    add_fraction: Option<f64>,
    /// Minimum distance of inserted and rearranged particles (length) [default: 0.5·dx; a
    /// square lattice's largest gap is dx/√2].
    #[arg(long, value_name = "M", help_heading = "Modifiers")]
    add_min_dist: Option<f64>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let spec = spec(&args)?;
    let table = match args.dim {
        2 => summary(spec.build::<2>()?),
        _ => summary(spec.build::<3>()?),
    };
    super::input::write_output(&args.output, table.0, crate::io::Table::default())?;
    println!("wrote {} particles to {}", table.1, args.output.display());
    Ok(())
}

fn summary<const D: usize>(set: ParticleSet<D>) -> (crate::io::Table, usize) {
    (set.to_table(), set.len())
}

/// Turn the flags into a [`Spec`], checking what the library cannot know (flag spellings).
fn spec(a: &Args) -> anyhow::Result<Spec> {
    if a.extent.len() != a.dim {
        return Err(usage(format!(
            "--extent needs {} values for --dim {}, got {}",
            a.dim,
            a.dim,
            a.extent.len()
        )));
    }
    if let Some(b) = &a.perturb_region
        && b.len() != 2 * a.dim
    {
        return Err(usage(format!(
            "--perturb-region needs {} values (two corners), got {}",
            2 * a.dim,
            b.len()
        )));
    }
    let mut free_surface = Vec::new();
    for s in &a.free_surface {
        free_surface.push(FreeSurface::parse(s).map_err(|e| usage(format!("--free-surface {e}")))?);
    }
    let options = Options {
        seed: a.seed,
        jitter: a.jitter,
        min_dist: a.min_dist,
        two_resolution: a.two_resolution,
        free_surface,
        perturb_region: a.perturb_region.clone(),
        remove_fraction: a.remove_fraction,
        add_fraction: a.add_fraction,
        add_min_dist: a.add_min_dist,
        ..Options::new(a.arrangement, a.dim, a.dx, a.extent.clone())
    };
    Ok(options.spec()?)
}
