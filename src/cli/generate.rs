//! `sphmoments generate`: a particle arrangement written as a CSV file with a `volume` column.

use super::usage;
use crate::generators::{Arrangement, FreeSurface, LatticeKind, ParticleSet, Spec};
use std::path::PathBuf;

/// Arrangement names on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArrangementName {
    /// Square (2D) / cubic (3D) lattice, particles at cell centres.
    Cartesian,
    /// Hexagonal lattice (2D only), nearest-neighbour distance dx.
    Hexagonal,
    /// Face-centred cubic lattice (3D only), nearest-neighbour distance dx.
    Fcc,
    /// Cartesian lattice, each coordinate displaced uniformly by up to --jitter × dx.
    Jittered,
    /// Random positions at least --min-dist apart (Bridson's Poisson-disk sampling).
    Poisson,
}

/// Arguments of `sphmoments generate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Arrangement.
    #[arg(value_enum)]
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
    let arrangement = match a.arrangement {
        ArrangementName::Cartesian => Arrangement::Lattice(LatticeKind::Cartesian),
        ArrangementName::Hexagonal => Arrangement::Lattice(LatticeKind::Hexagonal),
        ArrangementName::Fcc => Arrangement::Lattice(LatticeKind::Fcc),
        ArrangementName::Jittered => Arrangement::Jittered { fraction: a.jitter },
        ArrangementName::Poisson => Arrangement::Poisson {
            min_dist: a.min_dist.unwrap_or(0.8 * a.dx),
        },
    };
    let mut spec = Spec::new(arrangement, a.dx, a.extent.clone(), a.seed);
    let min_dist = a.add_min_dist.unwrap_or(0.5 * a.dx);
    spec.two_resolution = a.two_resolution;
    spec.remove_fraction = a.remove_fraction;
    spec.add_fraction = a.add_fraction.map(|f| (f, min_dist));
    if let Some(b) = &a.perturb_region {
        if b.len() != 2 * a.dim {
            return Err(usage(format!(
                "--perturb-region needs {} values (two corners), got {}",
                2 * a.dim,
                b.len()
            )));
        }
        spec.perturb_region = Some((b[..a.dim].to_vec(), b[a.dim..].to_vec(), min_dist));
    }
    for s in &a.free_surface {
        spec.free_surface.push(parse_free_surface(s)?);
    }
    Ok(spec)
}

/// Parse `kind:ARG[:ARG]` of --free-surface.
fn parse_free_surface(s: &str) -> anyhow::Result<FreeSurface> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = || {
        usage(format!(
            "--free-surface `{s}`: expected plane:P:N, ball:C:R, hole:C:R, block:LO:HI or film:AXIS:LAYERS"
        ))
    };
    if parts.len() != 3 {
        return Err(bad());
    }
    let list = |t: &str| -> anyhow::Result<Vec<f64>> {
        t.split(',')
            .map(|v| v.trim().parse::<f64>().map_err(|_| bad()))
            .collect()
    };
    let number = |t: &str| t.trim().parse::<f64>().map_err(|_| bad());
    Ok(match parts[0] {
        "plane" => FreeSurface::Plane {
            point: list(parts[1])?,
            normal: list(parts[2])?,
        },
        "ball" => FreeSurface::Ball {
            centre: list(parts[1])?,
            radius: number(parts[2])?,
        },
        "hole" => FreeSurface::Hole {
            centre: list(parts[1])?,
            radius: number(parts[2])?,
        },
        "block" => FreeSurface::Block {
            lo: list(parts[1])?,
            hi: list(parts[2])?,
        },
        "film" => FreeSurface::Film {
            axis: match parts[1] {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                _ => return Err(bad()),
            },
            layers: parts[2].trim().parse().map_err(|_| bad())?,
        },
        _ => return Err(bad()),
    })
}
