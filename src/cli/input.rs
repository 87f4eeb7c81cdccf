//! The particle-input flags shared by `moments` and `classify`.

use super::usage;
use crate::io::{Table, csv};
use crate::kernel::{Kernel, KernelKind};
use std::path::{Path, PathBuf};

/// Input file, dimension, kernel, support radius and volumes.
#[derive(clap::Args, Debug, Clone)]
pub struct InputArgs {
    /// Particle file (CSV with header: x,y[,z] and optionally volume, or mass and density).
    #[arg(short, long, value_name = "FILE")]
    pub input: PathBuf,
    /// Spatial dimension: 2 (columns x,y) or 3 (columns x,y,z).
    #[arg(long, value_parser = super::parse_dim)]
    pub dim: usize,
    /// Kernel: wendland-c2, wendland-c4, wendland-c6, poly6, cubic-spline, quintic-spline, gaussian.
    #[arg(long, default_value = "wendland-c2", value_parser = super::parse_kernel)]
    pub kernel: KernelKind,
    /// Kernel support radius h (length unit of the positions; W = 0 for r ≥ h).
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    pub h: f64,
    /// Particle volume V = m/ρ (length^dim) for every particle; required when the file has no
    /// volume (or mass and density) columns, ignored otherwise.
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub volume: Option<f64>,
}

/// Particles loaded and checked.
pub struct Loaded<const D: usize> {
    pub positions: Vec<[f64; D]>,
    pub volumes: Vec<f64>,
    pub extra: Table,
    pub kernel: Kernel<D>,
}

impl InputArgs {
    /// Read and validate the input.
    pub fn load<const D: usize>(&self) -> anyhow::Result<Loaded<D>> {
        if !(self.h.is_finite() && self.h > 0.0) {
            return Err(usage(format!(
                "--h must be a positive length, got {}",
                self.h
            )));
        }
        let kernel = Kernel::<D>::new(self.kernel, self.h)?;
        let file = csv::read_particles::<D>(&self.input)?;
        let volumes = match (file.volumes, self.volume) {
            (Some(v), _) => v,
            (None, Some(v)) if v.is_finite() && v > 0.0 => vec![v; file.positions.len()],
            (None, Some(v)) => return Err(usage(format!("--volume must be positive, got {v}"))),
            (None, None) => {
                return Err(usage(format!(
                    "{}: no volume (or mass and density) column; pass --volume V",
                    self.input.display()
                )));
            }
        };
        Ok(Loaded {
            positions: file.positions,
            volumes,
            extra: file.extra,
            kernel,
        })
    }
}

/// Append the carried-through columns and write `table` to `path` (format by extension).
pub fn write_output(path: &Path, mut table: Table, extra: Table) -> anyhow::Result<()> {
    for (name, col) in extra.names.into_iter().zip(extra.columns) {
        if table.names.contains(&name) {
            continue;
        }
        table.push(name, col);
    }
    match path.extension().and_then(|e| e.to_str()) {
        Some("csv") => csv::write_table(path, &table)?,
        _ => {
            return Err(usage(format!(
                "{}: unsupported output format (use .csv)",
                path.display()
            )));
        }
    }
    Ok(())
}
