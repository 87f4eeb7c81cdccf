//! Points and named point-data arrays read from a VTK file, and their conversion to particles:
//! positions in `D` dimensions and volumes from the arrays named like those of common SPH codes.

use super::csv::ParticleFile;
use super::{Column, Table};
use crate::error::Error;
use std::path::Path;

/// Array names recognised as particle volume (compared case-insensitively).
pub const VOLUME_NAMES: &[&str] = &["volume", "vol", "volumetricmeasure"];
/// Array names recognised as particle mass (`Mass`: DualSPHysics, SPHinXsys; `m`: pysph).
pub const MASS_NAMES: &[&str] = &["mass", "m"];
/// Array names recognised as density (`Rhop`: DualSPHysics; `rho`: pysph; `Density`:
/// SPHinXsys; `density`: SPlisHSPlasH).
pub const DENSITY_NAMES: &[&str] = &["density", "rho", "rhop", "dens"];

/// Which arrays hold the volume, or the mass and density; `None` = recognise by name
/// ([`VOLUME_NAMES`], [`MASS_NAMES`], [`DENSITY_NAMES`]).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct VolumeSource {
    /// Array holding the particle volume V (length^D).
    pub volume: Option<String>,
    /// Array holding the particle mass m.
    pub mass: Option<String>,
    /// Array holding the density ρ (mass / length^D).
    pub density: Option<String>,
}

/// One named point-data array with `components` values per point.
#[derive(Clone, Debug, PartialEq)]
pub struct Array {
    /// Name as in the file.
    pub name: String,
    /// Values per point.
    pub components: usize,
    /// Values, point-major (`values[p * components + c]`).
    pub values: Vec<f64>,
}

/// Points (always three coordinates, as in VTK) and point data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointSet {
    /// Coordinates.
    pub points: Vec<[f64; 3]>,
    /// Point-data arrays, in file order.
    pub arrays: Vec<Array>,
}

fn err(path: &Path, message: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line: 0,
        column: String::new(),
        message: message.into(),
    }
}

impl PointSet {
    /// Every point-data array has one value per point and component (an error naming the
    /// array otherwise).
    pub fn check_arrays(&self, path: &Path) -> Result<(), Error> {
        let n = self.points.len();
        match self
            .arrays
            .iter()
            .find(|a| a.components == 0 || a.values.len() != n * a.components)
        {
            Some(a) => Err(err(
                path,
                format!(
                    "point-data array `{}` has {} values, expected {} points × {} components",
                    a.name,
                    a.values.len(),
                    n,
                    a.components
                ),
            )),
            None => Ok(()),
        }
    }

    fn find(
        &self,
        path: &Path,
        explicit: &Option<String>,
        known: &[&str],
    ) -> Result<Option<usize>, Error> {
        if let Some(name) = explicit {
            return match self.arrays.iter().position(|a| &a.name == name) {
                Some(i) => Ok(Some(i)),
                None => Err(err(
                    path,
                    format!(
                        "no point-data array `{name}` (arrays: {})",
                        self.array_names()
                    ),
                )),
            };
        }
        Ok(self
            .arrays
            .iter()
            .position(|a| known.iter().any(|k| a.name.eq_ignore_ascii_case(k))))
    }

    fn array_names(&self) -> String {
        let names: Vec<&str> = self.arrays.iter().map(|a| a.name.as_str()).collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join(", ")
        }
    }

    /// Check array lengths, pick positions in `D` dimensions and volumes, and carry the other
    /// arrays through as float columns (`name` for one component, `name_0`, `name_1`, … else).
    ///
    /// 2D: the plane is x-y when every z is 0, else x-z when every y is 0 (2D DualSPHysics runs
    /// lie in the x-z plane); anything else is an error.
    pub fn into_particles<const D: usize>(
        self,
        path: &Path,
        source: &VolumeSource,
    ) -> Result<ParticleFile<D>, Error> {
        let n = self.points.len();
        if n == 0 {
            return Err(err(path, "the file has no points"));
        }
        self.check_arrays(path)?;
        let positions = self.positions::<D>(path)?;
        let (volumes, used) = self.volumes(path, source)?;
        let mut extra = Table::default();
        for (i, a) in self.arrays.into_iter().enumerate() {
            if used.contains(&i) {
                continue;
            }
            if a.components == 1 {
                extra.push(a.name, Column::F64(a.values));
                continue;
            }
            for c in 0..a.components {
                let col = a.values.iter().skip(c).step_by(a.components).copied();
                extra.push(format!("{}_{c}", a.name), Column::F64(col.collect()));
            }
        }
        Ok(ParticleFile {
            positions,
            volumes,
            extra,
        })
    }

    fn positions<const D: usize>(&self, path: &Path) -> Result<Vec<[f64; D]>, Error> {
        if let Some(p) = self
            .points
            .iter()
            .position(|p| p.iter().any(|v| !v.is_finite()))
        {
            return Err(err(
                path,
                format!("point {p} has a coordinate that is not finite"),
            ));
        }
        let axes: [usize; D] = if D == 3 {
            std::array::from_fn(|k| k)
        } else if self.points.iter().all(|p| p[2] == 0.0) {
            std::array::from_fn(|k| k)
        } else if self.points.iter().all(|p| p[1] == 0.0) {
            std::array::from_fn(|k| 2 * k)
        } else {
            return Err(err(
                path,
                "the points are not in the x-y or x-z plane, but the dimension is 2 (use --dim 3)",
            ));
        };
        Ok(self
            .points
            .iter()
            .map(|p| std::array::from_fn(|k| p[axes[k]]))
            .collect())
    }

    /// Volumes and the indices of the arrays they came from.
    fn volumes(
        &self,
        path: &Path,
        src: &VolumeSource,
    ) -> Result<(Option<Vec<f64>>, Vec<usize>), Error> {
        let explicit_md = src.mass.is_some() || src.density.is_some();
        if (src.volume.is_some() || !explicit_md)
            && let Some(v) = self.find(path, &src.volume, VOLUME_NAMES)?
        {
            let vol = self.positive(path, v)?.to_vec();
            return Ok((Some(vol), vec![v]));
        }
        let m = self.find(path, &src.mass, MASS_NAMES)?;
        let d = self.find(path, &src.density, DENSITY_NAMES)?;
        match (m, d) {
            (Some(m), Some(d)) => {
                let (mv, dv) = (self.positive(path, m)?, self.positive(path, d)?);
                let vol = mv.iter().zip(dv).map(|(m, r)| m / r).collect();
                Ok((Some(vol), vec![m, d]))
            }
            (Some(_), None) if explicit_md => Err(err(
                path,
                format!(
                    "no density array found (arrays: {}); name it with --density-from",
                    self.array_names()
                ),
            )),
            (None, Some(_)) if explicit_md => Err(err(
                path,
                format!(
                    "no mass array found (arrays: {}); name it with --mass-from",
                    self.array_names()
                ),
            )),
            _ => Ok((None, vec![])),
        }
    }

    /// The values of array `i`, checked to be one component, finite and positive.
    fn positive(&self, path: &Path, i: usize) -> Result<&[f64], Error> {
        let a = &self.arrays[i];
        if a.components != 1 {
            return Err(err(
                path,
                format!(
                    "array `{}` has {} components, expected 1",
                    a.name, a.components
                ),
            ));
        }
        if let Some(p) = a.values.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(err(
                path,
                format!(
                    "array `{}` must be positive and finite, point {p} has {}",
                    a.name, a.values[p]
                ),
            ));
        }
        Ok(&a.values)
    }
}
