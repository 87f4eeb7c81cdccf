//! The arguments `moments` and `classify` share, assembled into the library's input: the
//! particles (arrays, or a table of columns), their volumes and support radii, boundary
//! particles and periodic images.

use crate::convert::{self, BoundaryArg, PerParticle};
use crate::table::{self, Columns};
use crate::{to_py, value_error};
use pyo3::prelude::*;
use sphmoments_core::io::VolumeSource;
use sphmoments_core::kernel::KernelKind;
use sphmoments_core::moments::MomentsInput;
use sphmoments_core::moments::support::{Length, Names, Support};
use sphmoments_core::neighbors::periodic::{self, PeriodicAxis};

/// The arguments `moments` and `classify` share.
pub struct SetArgs<'py, 'k> {
    pub positions: Bound<'py, PyAny>,
    pub volumes: Option<Bound<'py, PyAny>>,
    pub h: Option<Bound<'py, PyAny>>,
    pub dim: Option<usize>,
    pub kernel: &'k str,
    pub boundary: Option<Bound<'py, PyAny>>,
    pub boundary_where: Option<String>,
    pub smoothing_length: Option<Bound<'py, PyAny>>,
    pub support_factor: Option<f64>,
    pub volume_from: Option<String>,
    pub mass_from: Option<String>,
    pub density_from: Option<String>,
    pub periodic: Option<Bound<'py, PyAny>>,
    pub domain: Option<Vec<(f64, f64)>>,
}

/// The particles: their dimension and kernel, with the table when given as one.
pub struct Given<'py> {
    /// Flat row-major positions (arrays only; a table's come from its columns).
    pub flat: Vec<f64>,
    /// The spatial dimension.
    pub dim: usize,
    /// The kernel shape.
    pub kind: KernelKind,
    /// The table's columns.
    pub table: Option<Columns<'py>>,
}

impl<'py> SetArgs<'py, '_> {
    /// The particles' dimension and kernel (and the table's columns).
    pub fn given(&self) -> PyResult<Given<'py>> {
        let kind = KernelKind::from_name(self.kernel).map_err(to_py)?;
        if let Some(d) = self.dim
            && d != 2
            && d != 3
        {
            return Err(value_error(format!("dim must be 2 or 3, got {d}")));
        }
        if table::is_table(&self.positions) {
            let columns = Columns::from_py(&self.positions)?;
            let dim = self
                .dim
                .unwrap_or(if columns.get("z").is_some() { 3 } else { 2 });
            return Ok(Given {
                flat: Vec::new(),
                dim,
                kind,
                table: Some(columns),
            });
        }
        for (name, given) in [
            ("boundary_where", self.boundary_where.is_some()),
            ("volume_from", self.volume_from.is_some()),
            ("mass_from", self.mass_from.is_some()),
            ("density_from", self.density_from.is_some()),
        ] {
            if given {
                return Err(value_error(format!(
                    "{name} names a column: give the particles as a table (a dict of columns, \
                     as read() returns)"
                )));
            }
        }
        let (flat, dim) = convert::positions(&self.positions, "positions")?;
        if let Some(d) = self.dim
            && d != dim
        {
            return Err(value_error(format!(
                "dim is {d} but the positions are {dim}D"
            )));
        }
        Ok(Given {
            flat,
            dim,
            kind,
            table: None,
        })
    }
}

/// A length argument: a number, an array per particle, or (with a table) a column's name.
fn length(
    obj: Option<&Bound<'_, PyAny>>,
    table: Option<&Columns<'_>>,
    what: &str,
) -> PyResult<(Option<Length>, Option<Vec<f64>>)> {
    let Some(obj) = obj else {
        return Ok((None, None));
    };
    if let Ok(name) = obj.extract::<String>() {
        let Some(table) = table else {
            return Err(value_error(format!(
                "{what} names a column (`{name}`): give the particles as a table"
            )));
        };
        return Ok((Some(Length::PerParticle), Some(table.floats(&name, what)?)));
    }
    Ok(match PerParticle::from_py(obj, what)? {
        PerParticle::Scalar(v) => (Some(Length::One(v)), None),
        PerParticle::Array(v) => (Some(Length::PerParticle), Some(v)),
    })
}

/// The support radius: one for all (`Ok(Err(h))`) or one per particle for `n` particles.
fn radii(
    h: Option<&Bound<'_, PyAny>>,
    smoothing_length: Option<&Bound<'_, PyAny>>,
    support_factor: Option<f64>,
    table: Option<&Columns<'_>>,
    n: usize,
    prefix: &str,
) -> PyResult<Result<Vec<f64>, f64>> {
    let err = |e: String| value_error(format!("{prefix}{e}"));
    let (hl, hv) = length(h, table, "h")?;
    let (sl, sv) = length(smoothing_length, table, "smoothing_length")?;
    let rule =
        Support::new(hl, sl, support_factor, &Names::PYTHON).map_err(|e| err(e.to_string()))?;
    let (name, values) = match (rule, hv, sv) {
        (Support::Radius(h), _, _) => return Ok(Err(h)),
        (_, Some(v), _) => ("h", v),
        (_, _, Some(v)) => ("smoothing_length", v),
        _ => unreachable!("a per-particle rule comes from an array"),
    };
    if values.len() != n {
        let what = if name == "h" {
            "support radii"
        } else {
            "smoothing lengths"
        };
        return Err(err(format!("{} {what} for {n} particles", values.len())));
    }
    let r = rule
        .per_particle(&values, name)
        .map_err(|e| err(e.to_string()))?;
    Ok(Ok(r))
}

/// The periodic axes: `periodic` a string `"x,y"` or a sequence of axis names, `domain` one
/// (min, max) pair per axis.
fn periodic_axes<const D: usize>(
    periodic: Option<&Bound<'_, PyAny>>,
    domain: &[(f64, f64)],
) -> PyResult<Vec<PeriodicAxis>> {
    let names: Vec<String> = match periodic {
        None => Vec::new(),
        Some(p) => match p.extract::<String>() {
            Ok(s) => s.split(',').map(str::to_string).collect(),
            Err(_) => p.extract::<Vec<String>>().map_err(|_| {
                value_error("periodic must be a string such as \"x,y\" or a list of axis names")
            })?,
        },
    };
    if names.len() != domain.len() {
        return Err(value_error(format!(
            "periodic names {} axes but {} domain (min, max) pairs were given (one per axis)",
            names.len(),
            domain.len()
        )));
    }
    names
        .iter()
        .zip(domain)
        .map(|(name, &(min, max))| {
            let axis = periodic::axis_index::<D>(name)
                .map_err(|e| value_error(format!("periodic: {e}")))?;
            Ok(PeriodicAxis { axis, min, max })
        })
        .collect()
}

/// The particles' positions, volumes and the table's carried-through column names.
type Rows<const D: usize> = (Vec<[f64; D]>, Vec<f64>, Vec<String>);

/// Positions and volumes of the particles given (from the arrays, or the table's columns).
fn rows<const D: usize>(a: &SetArgs<'_, '_>, given: &Given<'_>) -> PyResult<Rows<D>> {
    let Some(table) = &given.table else {
        let positions = convert::rows::<D>(&given.flat);
        let n = positions.len();
        let Some(v) = &a.volumes else {
            return Err(value_error(
                "volumes are needed when the positions are an array",
            ));
        };
        return Ok((positions, convert::volumes(v, n, "volumes")?, Vec::new()));
    };
    if a.volume_from.is_some() && (a.mass_from.is_some() || a.density_from.is_some()) {
        return Err(value_error(
            "give volume_from, or mass_from and density_from, not both",
        ));
    }
    let named = a.volume_from.is_some() || a.mass_from.is_some() || a.density_from.is_some();
    if named && a.volumes.is_some() {
        return Err(value_error(
            "give volumes, or the columns that hold them (volume_from, mass_from and \
             density_from), not both",
        ));
    }
    let source = VolumeSource {
        volume: a.volume_from.clone(),
        mass: a.mass_from.clone(),
        density: a.density_from.clone(),
    };
    let (positions, own, carried) = table.particles::<D>(&source)?;
    let n = positions.len();
    let volumes = match (&a.volumes, own) {
        (Some(v), _) => convert::volumes(v, n, "volumes")?,
        (None, Some(v)) => v,
        (None, None) => {
            return Err(value_error(
                "the table has no volume (or mass and density) columns: pass volumes, or name \
                 the columns with volume_from, or mass_from and density_from",
            ));
        }
    };
    Ok((positions, volumes, carried))
}

/// Split `v` into the rows kept and the boundary rows.
fn split<T: Copy>(v: &[T], boundary: &[bool]) -> (Vec<T>, Vec<T>) {
    let mut kept = Vec::with_capacity(v.len());
    let mut out = Vec::new();
    for (x, &b) in v.iter().zip(boundary) {
        if b { out.push(*x) } else { kept.push(*x) }
    }
    (kept, out)
}

/// The library input and the carried-through columns (name, array of the rows output).
pub type Assembled<'py, const D: usize> = (MomentsInput<D>, Vec<(String, Bound<'py, PyAny>)>);

/// Assemble the library input: particles, boundary (`boundary_where` rows first, then
/// `boundary`, as the command line), periodic images.
pub fn assemble<'py, const D: usize>(
    a: &SetArgs<'py, '_>,
    given: &Given<'py>,
) -> PyResult<Assembled<'py, D>> {
    let (positions, volumes, carried) = rows::<D>(a, given)?;
    let n = positions.len();
    let table = given.table.as_ref();
    let h = radii(
        a.h.as_ref(),
        a.smoothing_length.as_ref(),
        a.support_factor,
        table,
        n,
        "",
    )?;
    let per_particle = h.is_ok();
    let mut boundary = (Vec::new(), Vec::new(), Vec::new());
    let (positions, volumes, h, carried) = match (&a.boundary_where, table) {
        (Some(spec), Some(t)) => {
            let is_boundary = t.boundary_rows(spec)?;
            let (p, bp) = split(&positions, &is_boundary);
            let (v, bv) = split(&volumes, &is_boundary);
            let h = match h {
                Ok(h) => {
                    let (h, bh) = split(&h, &is_boundary);
                    boundary.2 = bh;
                    Ok(h)
                }
                Err(h) => Err(h),
            };
            boundary.0 = bp;
            boundary.1 = bv;
            let py = a.positions.py();
            let np = py.import("numpy")?;
            let keep = np.call_method1(
                "array",
                (is_boundary.iter().map(|b| !b).collect::<Vec<bool>>(),),
            )?;
            let mut columns = Vec::new();
            for name in carried {
                if let Some(c) = t.get(&name) {
                    columns.push((name, c.get_item(&keep)?));
                }
            }
            (p, v, h, columns)
        }
        _ => {
            let columns = carried
                .into_iter()
                .filter_map(|name| table.and_then(|t| t.get(&name)).map(|c| (name, c.clone())))
                .collect();
            (positions, volumes, h, columns)
        }
    };
    let mut set = match h {
        Err(h) => MomentsInput::new(positions, volumes, given.kind, h),
        Ok(h) => MomentsInput::with_support(positions, volumes, given.kind, h),
    }
    .map_err(to_py)?;
    if let Some(b) = &a.boundary {
        add_explicit_boundary::<D>(a, b, per_particle, &mut boundary)?;
    }
    let support = per_particle.then_some(boundary.2.as_slice());
    set.add_boundary(&boundary.0, &boundary.1, support)
        .map_err(to_py)?;
    let axes = periodic_axes::<D>(a.periodic.as_ref(), a.domain.as_deref().unwrap_or(&[]))?;
    set.add_periodic_images(&axes)
        .map_err(|e| value_error(format!("periodic: {e}")))?;
    Ok((set, carried))
}

/// The boundary positions, volumes and (per particle) support radii.
type Boundary<const D: usize> = (Vec<[f64; D]>, Vec<f64>, Vec<f64>);

/// Append the `boundary` argument's particles to `out`.
fn add_explicit_boundary<const D: usize>(
    a: &SetArgs<'_, '_>,
    b: &Bound<'_, PyAny>,
    per_particle: bool,
    out: &mut Boundary<D>,
) -> PyResult<()> {
    let b = BoundaryArg::from_py(b)?;
    let (bflat, bdim) = convert::positions(&b.positions, "boundary positions")?;
    if bdim != D {
        return Err(value_error(format!(
            "boundary positions are {bdim}D but the particles {D}D"
        )));
    }
    let bpos = convert::rows::<D>(&bflat);
    let m = bpos.len();
    let bvol = convert::volumes(&b.volumes, m, "boundary volumes")?;
    match (b.h.as_ref(), b.smoothing_length.as_ref()) {
        (None, None) if per_particle => {
            return Err(value_error(
                "the particles have a support radius each: the boundary needs \"h\" (or \
                 \"smoothing_length\") too",
            ));
        }
        (None, None) => {}
        (h, hs) => {
            let factor = if hs.is_some() { a.support_factor } else { None };
            let bh = match radii(h, hs, factor, None, m, "boundary: ")? {
                Ok(v) => v,
                Err(h) => vec![h; m],
            };
            if !per_particle {
                return Err(value_error(
                    "the boundary has its own h but the particles one for all: give h per \
                     particle",
                ));
            }
            out.2.extend(bh);
        }
    }
    out.0.extend(bpos);
    out.1.extend(bvol);
    Ok(())
}
