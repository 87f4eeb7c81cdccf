//! The particle-input flags shared by `moments` and `classify`.

use super::usage;
use crate::io::{self, Column, Table, TableView, VolumeSource};
use crate::kernel::{Kernel, KernelKind};
use crate::moments::MomentsInput;
use crate::moments::boundary_where::BoundaryWhere;
use crate::moments::support::{Length, Names, Support};
use crate::neighbors::periodic::{self, PeriodicAxis};
use crate::neighbors::resolution::{self, Check};
use std::path::{Path, PathBuf};

/// Input file, dimension, kernel, support radius and volumes.
#[derive(clap::Args, Debug, Clone)]
pub struct InputArgs {
    /// Particle file by extension: .csv (header x,y[,z] and optionally volume, or mass and
    /// density), .vtu/.vtp (VTK XML) or .vtk (legacy VTK, POLYDATA or UNSTRUCTURED_GRID).
    /// Or a series of snapshots, processed one at a time with the same options: a .pvd (its
    /// times are kept), a directory (its snapshot files of one extension, sorted by name) or a
    /// quoted glob pattern such as 'out/snap_*.vtu' (sorted by path); -o then names a directory.
    #[arg(short, long, value_name = "FILE|SERIES")]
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
        required_unless_present_any = ["smoothing_length", "smoothing_length_from"],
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
    #[arg(long, value_name = "F")]
    pub support_factor: Option<f64>,
    /// Name of the array holding a smoothing length h_s per particle (PySPH writes `h` on every
    /// particle; variable-h codes differ per particle): h_a = F·h_s,a with F from
    /// --support-factor, and every pair uses h_ab = (h_a + h_b)/2 (as the solver's variable
    /// resolution). Boundary files need the same array.
    #[arg(
        long,
        value_name = "NAME",
        conflicts_with_all = ["h", "smoothing_length"],
        requires = "support_factor"
    )]
    pub smoothing_length_from: Option<String>,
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
    /// Boundary (wall) particles in another file, any input format (repeatable): they complete
    /// the kernel supports and take part in M_a, but only the main input's rows are output.
    /// Their volumes come from the same --volume-from/--mass-from/--density-from names (or the
    /// recognised ones, or --volume). For a series input each --boundary is one file for every
    /// snapshot, or a series (.pvd, directory or glob) of as many files, matched by position.
    #[arg(long, value_name = "FILE|SERIES")]
    pub boundary: Vec<PathBuf>,
    /// Rows of the main input that are boundary particles, by an array value:
    /// NAME=V[,V...] (e.g. `type=1` or `Type=0,1`); they act like --boundary particles.
    #[arg(long, value_name = "NAME=V[,V...]")]
    pub boundary_where: Option<String>,
    /// Periodic axes (x, y, z; comma-separated): particles within h of one end of the domain
    /// are neighbours of those at the other end (PySPH and DualSPHysics periodic cases).
    #[arg(long, value_name = "AXES", value_delimiter = ',')]
    pub periodic: Vec<String>,
    /// The periodic domain MIN,MAX (length) of each --periodic axis, one --domain per axis in
    /// the same order; every particle must lie in [MIN, MAX].
    #[arg(long, value_name = "MIN,MAX", allow_hyphen_values = true)]
    pub domain: Vec<String>,
    /// Run even when h gives far more neighbours than SPH uses (more than 10³ per particle in
    /// 2D, 10⁴ in 3D: usually h or the positions in the wrong unit).
    #[arg(long)]
    pub force: bool,
}

/// Particles loaded and checked.
pub struct Loaded<const D: usize> {
    /// The main rows (output), the boundary particles and periodic images, the support radii.
    pub set: MomentsInput<D>,
    /// The main rows' carried-through columns.
    pub extra: Table,
}

impl<const D: usize> Loaded<D> {
    /// Moments diagnostics of the main rows, with the boundary particles completing the supports.
    pub fn diagnostics(&self, cheap: bool) -> anyhow::Result<crate::moments::Diagnostics> {
        Ok(self.set.diagnostics(cheap)?)
    }
}

impl InputArgs {
    /// The support rule of --h, --smoothing-length, --smoothing-length-from and
    /// --support-factor (the library's, with the flags' names).
    pub fn support(&self) -> anyhow::Result<Support> {
        let smoothing_length = match (self.smoothing_length, &self.smoothing_length_from) {
            (Some(hs), _) => Some(Length::One(hs)),
            (None, Some(_)) => Some(Length::PerParticle),
            (None, None) => None,
        };
        Support::new(
            self.h.map(Length::One),
            smoothing_length,
            self.support_factor,
            &Names::CLI,
        )
        .map_err(|e| usage(e.to_string()))
    }

    /// The support radius h from --h or --smoothing-length × --support-factor (with
    /// --smoothing-length-from: the support factor, to be multiplied by each particle's h_s).
    pub fn support_radius(&self) -> anyhow::Result<f64> {
        Ok(match self.support()? {
            Support::Radius(h) | Support::Factor(h) => h,
            Support::RadiusPerParticle => unreachable!("the command line has no radius array"),
        })
    }

    /// The parsed --boundary-where NAME=V[,V...].
    pub fn boundary_where(&self) -> anyhow::Result<Option<BoundaryWhere>> {
        self.boundary_where
            .as_deref()
            .map(|spec| {
                BoundaryWhere::parse_for(spec, "--boundary-where").map_err(|e| usage(e.to_string()))
            })
            .transpose()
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
        let volumes = self.volumes_of(&self.input, file.volumes, file.positions.len())?;
        let mut support = self.support_of(&self.input, &file.extra)?;
        let (mut positions, mut volumes, mut extra) = (file.positions, volumes, file.extra);
        let mut boundary = (Vec::new(), Vec::new());
        let mut boundary_support = Vec::new();
        if let Some(select) = self.boundary_where()? {
            let name = &select.name;
            let column = extra.get(name).ok_or_else(|| {
                usage(format!(
                    "{}: --boundary-where names the array `{name}`, which the file does not have \
                     (its other arrays: {})",
                    self.input.display(),
                    if extra.names.is_empty() {
                        "none".to_string()
                    } else {
                        extra.names.join(", ")
                    }
                ))
            })?;
            let is_boundary = select.rows(column);
            let keep: Vec<bool> = is_boundary.iter().map(|b| !b).collect();
            for (i, &b) in is_boundary.iter().enumerate() {
                if b {
                    boundary.0.push(positions[i]);
                    boundary.1.push(volumes[i]);
                    if let Some(h) = &support {
                        boundary_support.push(h[i]);
                    }
                }
            }
            if let Some(h) = &mut support {
                io::retain_rows(h, &keep);
            }
            io::retain_rows(&mut positions, &keep);
            io::retain_rows(&mut volumes, &keep);
            extra = extra.select_rows(&keep);
        }
        for path in &self.boundary {
            let b = io::read_particles::<D>(path, &source)?;
            let v = self.volumes_of(path, b.volumes, b.positions.len())?;
            if let Some(h) = self.support_of(path, &b.extra)? {
                boundary_support.extend(h);
            }
            boundary.0.extend(b.positions);
            boundary.1.extend(v);
        }
        let mut set = match support {
            Some(h) => MomentsInput::with_support(positions, volumes, kernel.kind(), h)?,
            None => MomentsInput::new(positions, volumes, kernel.kind(), kernel.support_radius())?,
        };
        let boundary_support = set.support.is_some().then_some(boundary_support.as_slice());
        set.add_boundary(&boundary.0, &boundary.1, boundary_support)?;
        set.add_periodic_images(&self.periodic_axes::<D>()?)
            .map_err(|e| usage(format!("--periodic: {e}")))?;
        // the resolution check and the criterion use the median support radius
        let kernel = set.kernel()?;
        self.check_resolution(&set.positions, kernel.support_radius())?;
        Ok(Loaded { set, extra })
    }

    /// The --periodic axes with their --domain.
    fn periodic_axes<const D: usize>(&self) -> anyhow::Result<Vec<PeriodicAxis>> {
        if self.periodic.len() != self.domain.len() {
            return Err(usage(format!(
                "--periodic names {} axes but {} --domain MIN,MAX were given (one per axis)",
                self.periodic.len(),
                self.domain.len()
            )));
        }
        let mut axes = Vec::new();
        for (axis, range) in self.periodic.iter().zip(&self.domain) {
            let axis =
                periodic::axis_index::<D>(axis).map_err(|e| usage(format!("--periodic: {e}")))?;
            let bounds: Vec<f64> = range
                .split(',')
                .map(|v| v.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| usage(format!("--domain needs MIN,MAX numbers, got `{range}`")))?;
            let [min, max] = bounds[..] else {
                return Err(usage(format!("--domain needs MIN,MAX, got `{range}`")));
            };
            axes.push(PeriodicAxis { axis, min, max });
        }
        Ok(axes)
    }

    /// h_a = F·h_s,a from the --smoothing-length-from array of a file (None without the flag).
    fn support_of(&self, path: &Path, extra: &Table) -> anyhow::Result<Option<Vec<f64>>> {
        let Some(name) = &self.smoothing_length_from else {
            return Ok(None);
        };
        let rule = self.support()?;
        let column = extra.get(name).ok_or_else(|| {
            usage(format!(
                "{}: --smoothing-length-from names the array `{name}`, which the file does not have",
                path.display()
            ))
        })?;
        let values: Vec<f64> = match column {
            Column::F64(v) => v.clone(),
            Column::U32(v) => v.iter().map(|&v| f64::from(v)).collect(),
            Column::Text(v) => v
                .iter()
                .map(|s| s.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect(),
        };
        let h = rule
            .per_particle(&values, name)
            .map_err(|e| usage(format!("{}: {e}", path.display())))?;
        Ok(Some(h))
    }

    /// The volumes of a file: its own, or --volume, or an error naming the file.
    fn volumes_of(&self, path: &Path, own: Option<Vec<f64>>, n: usize) -> anyhow::Result<Vec<f64>> {
        match (own, self.volume) {
            (Some(v), _) => Ok(v),
            (None, Some(v)) if v.is_finite() && v > 0.0 => Ok(vec![v; n]),
            (None, Some(v)) => Err(usage(format!("--volume must be positive, got {v}"))),
            (None, None) => Err(usage(format!(
                "{}: no volume (or mass and density) data; pass --volume V or name the \
                 arrays with --volume-from / --mass-from and --density-from",
                path.display()
            ))),
        }
    }

    /// Stop (exit 2) when h gives far more neighbours than SPH uses, unless --force; warn when
    /// it gives fewer than 4 (see `neighbors::resolution`).
    fn check_resolution<const D: usize>(
        &self,
        positions: &[[f64; D]],
        h: f64,
    ) -> anyhow::Result<()> {
        match resolution::check(positions, h)? {
            Some(Check::TooMany(m)) if !self.force => {
                Err(usage(format!("{m} Pass --force to run anyway")))
            }
            Some(Check::TooFew(m)) => {
                eprintln!("warning: {m}");
                Ok(())
            }
            _ => Ok(()),
        }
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
    note_skipped(path, &skipped);
    Ok(())
}

/// Append the carried-through columns and write `table` to `path` (format by extension); the
/// positions for .vtu are taken from the table's x, y[, z] columns.
pub fn write_output(path: &Path, table: Table, extra: Table) -> anyhow::Result<()> {
    check_extension(path)?;
    let mut view = table.view();
    view.extend_from(&extra);
    let skipped = io::write_table(path, &view)?;
    note_skipped(path, &skipped);
    Ok(())
}

fn note_skipped(path: &Path, skipped: &[String]) {
    if !skipped.is_empty() {
        eprintln!(
            "note: text columns left out of {} (not numbers): {}",
            path.display(),
            skipped.join(", ")
        );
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
