//! Observables sampled during a run: surge front, water height at the left wall, pressure at
//! probe points.
//!
//! * front: x_front = max_fluid x_a + Δx_a/2 (the edge of the outermost particle's cell, so the
//!   undisturbed column gives exactly its width), Δx_a the particle's own spacing: dx for the
//!   base particles, (m_a/ρ_a)^{1/D} for split ones (a refined particle at the front reaches
//!   Δx_a/2, not dx/2, beyond its centre);
//! * height at the left wall: max y + dx/2 over the fluid particles of the first lattice column
//!   (x < dx);
//! * pressure at a point x: Shepard interpolation over fluid particles,
//!   p(x) = Σ_b p_b V_b W(x − x_b) / Σ_b V_b W(x − x_b) (0 when no fluid particle is within h),
//!   as the probes of pysph's `db_2d_buchner.py` (the wall half of the support is left out);
//!   a probe with a `diameter` reads the area-mean over its disc, one with a `sample_rate` the
//!   time mean over the sample interval ([`super::sensors`]);
//! * water height at a gauge (`[[gauge]]`, column `h_NAME`): the highest z on the vertical line
//!   where the kernel-interpolated fluid fraction reaches ½ ([`super::gauge::water_height`]);
//!   the wire reading (column `hw_NAME`): the solid's top under the line (0, or an obstacle's
//!   top) plus the wetted length ∫ φ dz ([`super::gauge::wetted_length`]); the columns exist
//!   only in cases with gauges.

use super::Solver;
use super::particles::Particles;
use crate::case::Case;
use crate::error::Error;
use crate::kernel::Kernel;
use std::path::Path;

/// Surge-front position (m) along the first axis; `dx` (m) is the base spacing.
pub fn front<const D: usize>(p: &Particles<D>, dx: f64) -> f64 {
    let Some(a) = (0..p.len())
        .filter(|&a| !p.is_wall[a])
        .max_by(|&a, &b| p.position[a][0].total_cmp(&p.position[b][0]))
    else {
        return f64::NEG_INFINITY;
    };
    let spacing = if p.refinement[a].level == 0 {
        dx
    } else {
        (p.mass[a] / p.density[a]).powf(1.0 / D as f64)
    };
    p.position[a][0] + 0.5 * spacing
}

/// Water height (m) at the left wall: top of the first particle column (x < dx).
pub fn height_at_left_wall<const D: usize>(p: &Particles<D>, dx: f64) -> f64 {
    let y = (0..p.len())
        .filter(|&a| !p.is_wall[a] && p.position[a][0] < dx)
        .map(|a| p.position[a][D - 1])
        .fold(f64::NEG_INFINITY, f64::max);
    if y.is_finite() { y + 0.5 * dx } else { 0.0 }
}

pub use super::sensors::pressure_at;

/// Column names of probes.csv.
pub fn header(case: &crate::case::Case) -> Vec<String> {
    let mut h: Vec<String> = [
        "t",
        "T",
        "front",
        "front_scaled",
        "height_left",
        "height_left_scaled",
    ]
    .map(String::from)
    .to_vec();
    for p in &case.file.probe {
        h.push(format!("p_{}", p.name));
        h.push(format!("P_{}", p.name));
    }
    for g in &case.file.gauge {
        h.push(format!("h_{}", g.name));
    }
    for g in &case.file.gauge {
        h.push(format!("hw_{}", g.name));
    }
    h
}

/// One probes.csv row: t, T, front, Z, height, height/L, then p and P per probe (at the row's
/// time; the driver puts the means of the probes with a sample rate in), then the water height
/// per gauge, then the wire reading per gauge (NaN where a gauge's position does not fit the
/// dimension, which case validation rules out).
pub fn row<const D: usize>(case: &Case, solver: &Solver<D>) -> Vec<f64> {
    let set = (&solver.particles, solver.kernel());
    let dx = case.spacing();
    row_from(case, solver.time, set, |_| (set.0, set.1, dx))
}

/// [`row`] from particle sets: the front and the height at the left wall read `base`; each
/// pressure probe reads the set `at(x)` gives for its point x (with the resolution levels: the
/// finest level whose zone holds x, with that level's spacing); each gauge reads `base` first,
/// and when the surface point found there lies where `at` gives a finer set, reads that set
/// (its own spacing sets the sampling step) at the same column. A finer set that finds the
/// gauge dry there (its zone ends below the surface) leaves the base's height. The wire reading
/// integrates along the whole line, so it reads `base` alone.
pub fn row_from<'a, const D: usize>(
    case: &Case,
    t: f64,
    base: (&'a Particles<D>, &'a Kernel<D>),
    at: impl Fn(&[f64; D]) -> (&'a Particles<D>, &'a Kernel<D>, f64),
) -> Vec<f64> {
    let f = &case.file;
    let (g, l, rho0) = (f.fluid.gravity, f.scaling.length, f.fluid.rest_density);
    let dx = case.spacing();
    let (p, kernel) = base;
    let front = front(p, dx);
    let height = height_at_left_wall(p, dx);
    let mut row = vec![
        t,
        t * (f.scaling.time_factor * g / l).sqrt(),
        front,
        front / l,
        height,
        height / l,
    ];
    let tank = super::setup::geometry::<D>(case).tank_size();
    for i in 0..f.probe.len() {
        let (set, k, spacing) = at(&super::sensors::point(case, i, &tank));
        let pr = super::sensors::read(case, i, &tank, set, k, spacing);
        row.push(pr);
        row.push(pr / (rho0 * g * l));
    }
    let columns: Vec<Vec<f64>> = (f.gauge.iter())
        .map(|gauge| {
            (gauge.position.iter().zip(tank))
                .map(|(&x, t)| x.clamp(0.0, t))
                .collect()
        })
        .collect();
    for column in &columns {
        row.push(gauge_height(p, kernel, column, dx, &at).unwrap_or(f64::NAN));
    }
    for column in &columns {
        let wet = super::gauge::wetted_length(p, kernel, column);
        row.push(wet.map_or(f64::NAN, |w| solid_top(case, column) + w));
    }
    row
}

/// The top (m) of the solid under the vertical line through `column` (m, the horizontal
/// coordinates): the highest obstacle whose horizontal extent holds the line, else the floor.
fn solid_top(case: &Case, column: &[f64]) -> f64 {
    let d = column.len();
    (case.file.obstacle.iter())
        .filter(|o| (0..d).all(|k| (o.min[k]..=o.max[k]).contains(&column[k])))
        .map(|o| o.max[d])
        .fold(0.0, f64::max)
}

/// The water height of one gauge (see [`row_from`]): the base set's, or the finer set's that
/// `at` gives at the base's surface point.
fn gauge_height<'a, const D: usize>(
    p: &'a Particles<D>,
    kernel: &Kernel<D>,
    column: &[f64],
    dx: f64,
    at: &impl Fn(&[f64; D]) -> (&'a Particles<D>, &'a Kernel<D>, f64),
) -> Result<f64, Error> {
    let h = super::gauge::water_height(p, kernel, column, dx)?;
    let surface: [f64; D] = std::array::from_fn(|k| if k + 1 < D { column[k] } else { h });
    let (fine, fine_kernel, fine_dx) = at(&surface);
    if std::ptr::eq(fine, p) {
        return Ok(h);
    }
    let hf = super::gauge::water_height(fine, fine_kernel, column, fine_dx)?;
    Ok(if hf > 0.0 { hf } else { h })
}

/// The files rewritten after every output: `probes.csv` ([`write`]) and the snapshot series
/// `snapshots.pvd` (`snapshots`: time (s) and file name in `out` of each snapshot so far).
pub(crate) fn write_with_series(
    case: &Case,
    rows: &[Vec<f64>],
    snapshots: &[(f64, String)],
    out: &Path,
) -> Result<(), Error> {
    let series: Vec<(f64, std::path::PathBuf)> =
        snapshots.iter().map(|(t, f)| (*t, out.join(f))).collect();
    crate::io::vtk_xml::write_pvd(&out.join("snapshots.pvd"), &series)?;
    write(case, rows, out)
}

/// Write `probes.csv` (the header line with the scalings, the column names, the rows).
pub fn write(case: &Case, rows: &[Vec<f64>], out: &Path) -> Result<(), Error> {
    let header = header(case);
    crate::io::atomic_write(&out.join("probes.csv"), |w| {
        use std::io::Write;
        writeln!(
            w,
            "# {}: t in s, lengths in m, pressures in Pa; T = t*sqrt({}*g/L), scaled = /L, P = p/(rho0*g*L), L = {} m",
            case.file.name, case.file.scaling.time_factor, case.file.scaling.length
        )?;
        writeln!(w, "{}", header.join(","))?;
        for r in rows {
            let cells: Vec<String> = r.iter().map(|x| x.to_string()).collect();
            writeln!(w, "{}", cells.join(","))?;
        }
        Ok(())
    })
}
