//! Case files: versioned TOML (`version = 1`), unknown keys rejected, every error naming the key.
//!
//! A case describes a fluid column in an open tank of wall particles (dam break, hydrostatic
//! tank). All quantities are SI. Layout (`cases/*.toml` are complete examples):
//!
//! ```toml
//! version = 1
//! name = "dambreak_colagrossi_2d"
//! dimension = 2                         # 2 or 3; the last axis is vertical
//! # experiment = "koshizuka-oka-1996"   # optional: the experiment the run is compared with
//! [geometry]
//! tank = [3.2196, 1.8]                  # inner tank size (m), open at the top
//! column_min = [0.0, 0.0]               # fluid block corners (m)
//! column_max = [1.2, 0.6]
//! walls = "free-slip"                   # or "no-slip"
//! [fluid]
//! rest_density = 1000.0                 # kg/m³
//! gravity = 9.81                        # m/s², along −e_last
//! speed_of_sound = 48.52                # m/s, ≥ 10 √(2 g H_column)
//! [discretization]
//! reference_length = 0.6                # m; dx = reference_length / resolution
//! resolution = 50                       # reference_length / dx
//! kernel = "wendland-c2"                # any of the seven kernels
//! support_over_spacing = 3.0            # h / dx (h = support radius), default 3
//! [numerics]                            # optional; defaults shown
//! delta = 0.1                           # δ-SPH coefficient
//! artificial_viscosity = 0.1            # Monaghan α
//! cfl = 1.0                             # factor on the time-step limits
//! max_density_deviation = 0.3           # stop when |ρ/ρ₀ − 1| exceeds it
//! max_excluded_fraction = 0.01          # stop when the fluid mass that left the tank exceeds it
//! no_penetration = 0.25                 # no-penetration guard reach, in dx (0: off)
//! [output]
//! end_time = 1.978                      # s
//! output_interval = 0.0989              # s between snapshots
//! probe_interval = 0.001                # s between probe samples
//! moments = true                        # moments diagnostics and flags in snapshots
//! [scaling]                             # dimensionless columns of probes.csv
//! length = 0.6                          # L_ref (m): Z = x/L_ref, P = p/(ρ₀ g L_ref)
//! time_factor = 1.0                     # T = t √(time_factor · g / L_ref)
//! [[probe]]
//! name = "P1"
//! position = [3.2196, 0.12]             # m; clamped into the discretised tank
//! # diameter = 0.04, sample_rate = 1000.0: a disc sensor (m) read at a rate (Hz), case::probe
//! # [[gauge]] name = "H1", position = [1.5]: water height, m; [x] in 2D, [x, y] in 3D
//! ```

mod adaptivity;
mod gauge;
pub mod levels;
mod numerics;
mod obstacle;
pub mod placement;
pub mod probe;

pub use adaptivity::{AdaptivitySpec, PressureGradient, StencilPattern, SupportRule, Trigger};
pub use gauge::GaugeSpec;
pub use levels::{Method, ZoneSpec};
pub use numerics::NumericsSpec;
pub use obstacle::ObstacleSpec;
pub use probe::ProbeSpec;

use crate::error::Error;
use crate::kernel::KernelKind;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Velocity condition at the walls.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallCondition {
    /// No tangential stress: no fluid–wall viscous term (Adami et al. 2012; the paper's choice).
    FreeSlip,
    /// Zero wall velocity: viscous term with the dummy velocity −ṽ_w (Adami et al. 2012, Eq. 23).
    NoSlip,
}

/// An experiment a run is compared with (the case's optional `experiment` key, kebab-case).
///
/// A case names its experiment: nothing is derived from the scalings. Without the key a run
/// is compared with the experiments its probes name (the wall pressure of a probe `P1` against
/// Buchner 2002) and nothing else.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Experiment {
    /// Koshizuka & Oka (1996): the surge front Z = x/L against T = t√(2g/L)
    /// (`cases/data/dambreak_front_koshizuka_oka_1996.csv`); needs `scaling.time_factor = 2`.
    #[serde(rename = "koshizuka-oka-1996")]
    KoshizukaOka1996,
}

impl Experiment {
    /// The name in case files.
    pub fn name(self) -> &'static str {
        match self {
            Experiment::KoshizukaOka1996 => "koshizuka-oka-1996",
        }
    }

    /// The `scaling.time_factor` of the experiment's data.
    pub fn time_factor(self) -> f64 {
        match self {
            Experiment::KoshizukaOka1996 => 2.0,
        }
    }
}

/// The Colagrossi & Landrini (2003) case, compiled in (`bench`, `reproduce`).
pub const COLAGROSSI: &str = include_str!("../../../../cases/dambreak_colagrossi_2d.toml");
/// The Koshizuka & Oka (1996) case file, compiled in for `reproduce`.
pub const KOSHIZUKA: &str = include_str!("../../../../cases/dambreak_koshizuka_2d.toml");

/// The case-file format version this build reads.
pub const VERSION: u32 = 1;

/// A case file, as written (see the module docs for the keys and units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Format version, must be 1.
    pub version: u32,
    /// Case name (used in outputs).
    pub name: String,
    /// Dimension, 2 or 3.
    pub dimension: usize,
    /// The experiment the run is compared with; absent for none (see [`Experiment`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub experiment: Option<Experiment>,
    /// Tank and fluid column.
    pub geometry: GeometrySpec,
    /// Fluid properties.
    pub fluid: FluidSpec,
    /// Resolution and kernel.
    pub discretization: DiscretizationSpec,
    /// Numerical coefficients.
    #[serde(default)]
    pub numerics: NumericsSpec,
    /// Output times.
    pub output: OutputSpec,
    /// Dimensionless scalings.
    pub scaling: ScalingSpec,
    /// Pressure probes.
    #[serde(default)]
    pub probe: Vec<ProbeSpec>,
    /// Solid boxes inside the tank ([`ObstacleSpec`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacle: Vec<ObstacleSpec>,
    /// Water-height gauges.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gauge: Vec<GaugeSpec>,
    /// Variable resolution (splitting, merging, shifting); absent for uniform runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adaptivity: Option<AdaptivitySpec>,
}

/// `[geometry]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySpec {
    /// Inner tank size (m), one value per axis.
    pub tank: Vec<f64>,
    /// Lower corner of the fluid column (m).
    pub column_min: Vec<f64>,
    /// Upper corner of the fluid column (m).
    pub column_max: Vec<f64>,
    /// Wall velocity condition (`free-slip` or `no-slip`).
    pub walls: WallCondition,
}

/// `[fluid]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// ρ₀ (kg/m^D).
    pub rest_density: f64,
    /// |g| (m/s²), acting along the negative last axis.
    pub gravity: f64,
    /// c₀ (m/s).
    pub speed_of_sound: f64,
}

/// `[discretization]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiscretizationSpec {
    /// Reference length (m); dx = reference_length / resolution.
    pub reference_length: f64,
    /// reference_length / dx.
    pub resolution: f64,
    /// Kernel name.
    #[serde(default = "default_kernel")]
    pub kernel: String,
    /// h/dx with h the support radius (default 3).
    #[serde(default = "default_support")]
    pub support_over_spacing: f64,
}

fn default_kernel() -> String {
    "wendland-c2".into()
}

fn default_support() -> f64 {
    3.0
}

/// `[output]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// End time (s).
    pub end_time: f64,
    /// Time between snapshots (s).
    pub output_interval: f64,
    /// Time between probe samples (s).
    pub probe_interval: f64,
    /// Moments diagnostics and flags in the snapshots (default true).
    #[serde(default = "default_true")]
    pub moments: bool,
}

fn default_true() -> bool {
    true
}

/// `[scaling]`: T = t √(time_factor g / length), Z = x / length, P = p / (ρ₀ g length).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScalingSpec {
    /// Reference length (m).
    pub length: f64,
    /// Factor in the time scale (1 for Buchner's t√(g/H), 2 for Koshizuka–Oka's t√(2g/L)).
    pub time_factor: f64,
}

/// A validated case with its source.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The file's contents, validated.
    pub file: CaseFile,
    /// Where it was read from.
    pub path: PathBuf,
}

impl Case {
    /// Read and validate a case file.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::parse(&text, path)
    }

    /// Parse and validate case text (`path` names it in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self, Error> {
        let config = |message: String| Error::Config {
            path: path.to_path_buf(),
            message,
        };
        let file: CaseFile =
            toml::from_str(text).map_err(|e| config(e.to_string().trim_end().to_string()))?;
        let case = Self {
            file,
            path: path.to_path_buf(),
        };
        case.validate().map_err(config)?;
        Ok(case)
    }

    /// Apply command-line overrides (resolution = reference_length/dx, times in s) and validate.
    pub fn with_overrides(
        mut self,
        resolution: Option<f64>,
        end_time: Option<f64>,
        output_interval: Option<f64>,
    ) -> Result<Self, Error> {
        if let Some(r) = resolution {
            self.file.discretization.resolution = r;
        }
        if let Some(t) = end_time {
            self.file.output.end_time = t;
        }
        if let Some(t) = output_interval {
            self.file.output.output_interval = t;
        }
        self.validate().map_err(|message| Error::Config {
            path: self.path.clone(),
            message,
        })?;
        Ok(self)
    }

    /// The case as TOML text (for checkpoints and summaries).
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.file).unwrap_or_default()
    }

    /// Particle spacing dx (m).
    pub fn spacing(&self) -> f64 {
        self.file.discretization.reference_length / self.file.discretization.resolution
    }

    /// The kernel.
    pub fn kernel(&self) -> KernelKind {
        KernelKind::from_name(&self.file.discretization.kernel).unwrap_or(KernelKind::WendlandC2)
    }

    fn validate(&self) -> Result<(), String> {
        let f = &self.file;
        if f.version != VERSION {
            return Err(format!(
                "`version` = {} is not supported (this build reads version {VERSION})",
                f.version
            ));
        }
        if f.dimension != 2 && f.dimension != 3 {
            return Err(format!("`dimension` must be 2 or 3, got {}", f.dimension));
        }
        validate_geometry(&f.geometry, f.dimension)?;
        validate_fluid(f)?;
        validate_discretization(&f.discretization)?;
        f.numerics.validate()?;
        positive("output.end_time", f.output.end_time)?;
        positive("output.output_interval", f.output.output_interval)?;
        positive("output.probe_interval", f.output.probe_interval)?;
        positive("scaling.length", f.scaling.length)?;
        positive("scaling.time_factor", f.scaling.time_factor)?;
        if let Some(a) = &f.adaptivity {
            a.validate(f.dimension)?;
            placement::validate(a, f.dimension)?;
        }
        obstacle::validate(&f.obstacle, &f.geometry, f.dimension, self.spacing())?;
        let levels = f
            .adaptivity
            .as_ref()
            .is_some_and(|a| a.method == Method::Levels);
        probe::validate(
            &f.probe,
            &f.geometry,
            &f.obstacle,
            f.output.probe_interval,
            levels,
        )?;
        gauge::validate(&f.gauge, &f.geometry.tank, f.dimension)?;
        if let Some(e) = f.experiment
            && f.scaling.time_factor != e.time_factor()
        {
            return Err(format!(
                "`experiment` = \"{}\" compares in its data's scaling: `scaling.time_factor` must be {}, got {}",
                e.name(),
                e.time_factor(),
                f.scaling.time_factor
            ));
        }
        Ok(())
    }
}

/// `[geometry]`: d finite values per corner, a positive tank holding the column.
fn validate_geometry(g: &GeometrySpec, d: usize) -> Result<(), String> {
    for (key, v) in [
        ("tank", &g.tank),
        ("column_min", &g.column_min),
        ("column_max", &g.column_max),
    ] {
        if v.len() != d {
            return Err(format!(
                "`geometry.{key}` needs {d} values (dimension = {d}), got {}",
                v.len()
            ));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(format!("`geometry.{key}` must be finite"));
        }
    }
    for k in 0..d {
        if g.tank[k] <= 0.0 {
            return Err(format!(
                "`geometry.tank` must be positive, got {:?}",
                g.tank
            ));
        }
        if !(0.0 <= g.column_min[k]
            && g.column_min[k] < g.column_max[k]
            && g.column_max[k] <= g.tank[k])
        {
            return Err(format!(
                "`geometry.column_min`/`column_max` must satisfy 0 ≤ min < max ≤ tank on axis {k}"
            ));
        }
    }
    Ok(())
}

/// `[fluid]`: positive values, a speed of sound of at least 10 U_max for the column's height.
fn validate_fluid(f: &CaseFile) -> Result<(), String> {
    positive("fluid.rest_density", f.fluid.rest_density)?;
    positive("fluid.gravity", f.fluid.gravity)?;
    positive("fluid.speed_of_sound", f.fluid.speed_of_sound)?;
    let d = f.dimension;
    let g = &f.geometry;
    let column_height = g.column_max[d - 1] - g.column_min[d - 1];
    let u_max = (2.0 * f.fluid.gravity * column_height).sqrt();
    if f.fluid.speed_of_sound < 10.0 * u_max {
        return Err(format!(
            "`fluid.speed_of_sound` = {} m/s is below 10·√(2 g H) = {:.3} m/s (weak compressibility needs c₀ ≥ 10 U_max)",
            f.fluid.speed_of_sound,
            10.0 * u_max
        ));
    }
    Ok(())
}

/// `[discretization]`: positive lengths, a known kernel, 1 ≤ h/dx ≤ 8.
fn validate_discretization(disc: &DiscretizationSpec) -> Result<(), String> {
    positive("discretization.reference_length", disc.reference_length)?;
    positive("discretization.resolution", disc.resolution)?;
    KernelKind::from_name(&disc.kernel).map_err(|_| {
        format!(
            "`discretization.kernel` = \"{}\" is not one of {}",
            disc.kernel,
            KernelKind::names()
        )
    })?;
    if !(disc.support_over_spacing >= 1.0 && disc.support_over_spacing <= 8.0) {
        return Err(format!(
            "`discretization.support_over_spacing` must lie in [1, 8], got {}",
            disc.support_over_spacing
        ));
    }
    Ok(())
}

fn positive(key: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("`{key}` must be positive and finite, got {v}"))
    }
}

fn nonneg(key: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!("`{key}` must be non-negative and finite, got {v}"))
    }
}
