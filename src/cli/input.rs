//! The particle-input flags shared by `moments` and `classify`.

use super::usage;
use crate::io::{self, Column, Table, TableView, VolumeSource};
use crate::kernel::{Kernel, KernelKind};
use std::path::{Path, PathBuf};

/// Input file, dimension, kernel, support radius and volumes.
#[derive(clap::Args, Debug, Clone)]
pub struct InputArgs {
    /// Particle file by extension: .csv (header x,y[,z] and optionally volume, or mass and
    /// density), .vtu/.vtp (VTK XML) or .vtk (legacy VTK, POLYDATA or UNSTRUCTURED_GRID).
    #[arg(short, long, value_name = "FILE")]
    pub input: PathBuf,
    /// Spatial dimension: 2 (columns x,y; VTK points in the x-y or x-z plane) or 3.
    #[arg(long, value_parser = super::parse_dim)]
    pub dim: usize,
    /// Kernel: wendland-c2, wendland-c4, wendland-c6, poly6, cubic-spline, quintic-spline, gaussian.
    #[arg(long, default_value = "wendland-c2", value_parser = super::parse_kernel)]
    pub kernel: KernelKind,
    /// Kernel support radius h (length unit of the positions; W = 0 for r ≥ h). Give either
    /// --h or --smoothing-length with --support-factor.
    #[arg(
        long,
        value_name = "H",
        required_unless_present = "smoothing_length",
        allow_hyphen_values = true
    )]
    pub h: Option<f64>,
    /// Smoothing length h_s of a code whose kernel support is F·h_s (length); the support
    /// radius used is h = F·h_s. See docs/io.md for F of common codes.
    #[arg(
        long,
        value_name = "HS",
        conflicts_with = "h",
        requires = "support_factor"
    )]
    pub smoothing_length: Option<f64>,
    /// Support factor F = support radius / smoothing length (dimensionless): 2 for the cubic
    /// spline and Wendland kernels of DualSPHysics, pysph and SPHinXsys; 3 for pysph's quintic
    /// spline and Gaussian.
    #[arg(long, value_name = "F", requires = "smoothing_length")]
    pub support_factor: Option<f64>,
    /// Particle volume V = m/ρ (length^dim) for every particle; required when the file has no
    /// volume (or mass and density) data, ignored otherwise.
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub volume: Option<f64>,
    /// Name of the input column/array holding the particle volume (default: recognised names
    /// volume, vol, VolumetricMeasure, any case).
    #[arg(long, value_name = "NAME", conflicts_with_all = ["mass_from", "density_from"])]
    pub volume_from: Option<String>,
    /// Name of the column/array holding the mass (default: mass, Mass, m).
    #[arg(long, value_name = "NAME")]
    pub mass_from: Option<String>,
    /// Name of the column/array holding the density (default: density, rho, Rhop, dens, any case).
    #[arg(long, value_name = "NAME")]
    pub density_from: Option<String>,
    /// Run even when h gives far more neighbours than SPH uses (more than 10³ per particle in
    /// 2D, 10⁴ in 3D: usually h or the positions in the wrong unit).
    #[arg(long)]
    pub force: bool,
}

/// Largest estimated neighbour count per particle accepted without --force, per dimension.
pub fn neighbour_limit(dim: usize) -> f64 {
    if dim == 2 { 1e3 } else { 1e4 }
}

/// Particles loaded and checked.
pub struct Loaded<const D: usize> {
    pub positions: Vec<[f64; D]>,
    pub volumes: Vec<f64>,
    pub extra: Table,
    pub kernel: Kernel<D>,
}

impl InputArgs {
    /// The support radius h from --h or --smoothing-length × --support-factor.
    pub fn support_radius(&self) -> anyhow::Result<f64> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        match (self.h, self.smoothing_length, self.support_factor) {
            (Some(h), _, _) if positive(h) => Ok(h),
            (Some(h), _, _) => Err(usage(format!("--h must be a positive length, got {h}"))),
            (None, Some(hs), Some(f)) if positive(hs) && positive(f) => Ok(hs * f),
            (None, Some(hs), Some(f)) => Err(usage(format!(
                "--smoothing-length and --support-factor must be positive, got {hs} and {f}"
            ))),
            _ => Err(usage(
                "give --h, or --smoothing-length with --support-factor",
            )),
        }
    }

    /// Read and validate the input.
    pub fn load<const D: usize>(&self) -> anyhow::Result<Loaded<D>> {
        let kernel = Kernel::<D>::new(self.kernel, self.support_radius()?)?;
        let source = VolumeSource {
            volume: self.volume_from.clone(),
            mass: self.mass_from.clone(),
            density: self.density_from.clone(),
        };
        let file = io::read_particles::<D>(&self.input, &source)?;
        let volumes = match (file.volumes, self.volume) {
            (Some(v), _) => v,
            (None, Some(v)) if v.is_finite() && v > 0.0 => vec![v; file.positions.len()],
            (None, Some(v)) => return Err(usage(format!("--volume must be positive, got {v}"))),
            (None, None) => {
                return Err(usage(format!(
                    "{}: no volume (or mass and density) data; pass --volume V or name the \
                     arrays with --volume-from / --mass-from and --density-from",
                    self.input.display()
                )));
            }
        };
        self.check_resolution(&file.positions, kernel.support_radius())?;
        Ok(Loaded {
            positions: file.positions,
            volumes,
            extra: file.extra,
            kernel,
        })
    }

    /// Stop (exit 2) when h gives far more neighbours than SPH uses, unless --force; warn when
    /// it gives fewer than 4 (see `neighbors::resolution`).
    fn check_resolution<const D: usize>(
        &self,
        positions: &[[f64; D]],
        h: f64,
    ) -> anyhow::Result<()> {
        let Some(r) = crate::neighbors::resolution::estimate(positions, h)? else {
            return Ok(());
        };
        let what = format!(
            "h = {h} with a particle spacing of about {:.4}: {:.0} spacings per support, about \
             {:.2e} neighbours per particle (SPH uses 2–4 spacings, 10–300 neighbours)",
            r.spacing, r.spacings_per_support, r.neighbours
        );
        if r.neighbours > neighbour_limit(D) && !self.force {
            let hint = if r.spacings_per_support > 300.0 {
                "; is h in mm (or the positions in m)?"
            } else {
                "; is h in the unit of the positions?"
            };
            return Err(usage(format!("{what}{hint} Pass --force to run anyway")));
        }
        if r.neighbours < 4.0 {
            eprintln!("warning: {what}; the moments will be far from the identity");
        }
        Ok(())
    }
}

/// Append the carried-through columns and write `table` to `path` (format by extension:
/// .csv, .vtu or .npz), without copying the columns.
pub fn write_output_view<'a, const D: usize>(
    path: &Path,
    positions: &[[f64; D]],
    mut table: TableView<'a>,
    extra: &'a Table,
) -> anyhow::Result<()> {
    check_extension(path)?;
    table.extend_from(extra);
    let skipped = io::write_view(path, positions, &table)?;
    if !skipped.is_empty() {
        eprintln!(
            "note: text columns left out of {} (not numbers): {}",
            path.display(),
            skipped.join(", ")
        );
    }
    Ok(())
}

/// Append the carried-through columns and write `table` to `path` (format by extension); the
/// positions for .vtu are taken from the table's x, y[, z] columns.
pub fn write_output(path: &Path, table: Table, extra: Table) -> anyhow::Result<()> {
    let axis = |name: &str| match table.get(name) {
        Some(Column::F64(v)) => Some(v.as_slice()),
        _ => None,
    };
    match (axis("x"), axis("y"), axis("z")) {
        (Some(x), Some(y), Some(z)) => {
            let pos: Vec<[f64; 3]> = (0..x.len()).map(|i| [x[i], y[i], z[i]]).collect();
            write_output_view(path, &pos, table.view(), &extra)
        }
        (Some(x), Some(y), None) => {
            let pos: Vec<[f64; 2]> = x.iter().zip(y).map(|(&x, &y)| [x, y]).collect();
            write_output_view(path, &pos, table.view(), &extra)
        }
        _ => write_output_view::<3>(path, &[], table.view(), &extra),
    }
}

fn check_extension(path: &Path) -> anyhow::Result<()> {
    match io::Format::of(path) {
        Some(io::Format::Csv | io::Format::Vtu | io::Format::Npz) => Ok(()),
        _ => Err(usage(format!(
            "{}: unsupported output format (use .csv, .vtu or .npz)",
            path.display()
        ))),
    }
}
