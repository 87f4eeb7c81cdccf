//! Pressure sensors as a run reads them: a point probe or a disc on a wall face
//! (`[[probe]] diameter`), read at the row's time or as the time mean over the sample
//! interval (`[[probe]] sample_rate`).
//!
//! * A point probe is read as before the keys existed: the Shepard interpolation at its
//!   position clamped into the discretised tank ([`pressure_at`]).
//! * A disc lies in the face its position is on (`case::probe::face_at`, on the case's
//!   geometry); on the discretised tank a tank face keeps its side and moves with the rounded
//!   tank size, and the disc's points are clamped into the tank like a point probe. The
//!   reading is the area-mean of [`sphmoments_core::solver::sensor`]'s quadrature with points
//!   at most half the reading set's spacing apart. No offset into the fluid: as the point
//!   probe, the disc lies on the face and its kernel support reaches into the fluid.
//! * A sensor with a `sample_rate` f (= 1/`output.probe_interval`, checked by the case) is
//!   read after every step; the row at t_k holds the mean Σ p_n Δt_n / Σ Δt_n over the steps
//!   n that ended in (t_{k−1}, t_k] (p_n the reading at the step's end, Δt_n its length), the
//!   output of an integrating acquisition whose interval ends at the row. The row at t = 0,
//!   with no step before it, holds the reading at t = 0. The running sums are part of the
//!   checkpoint, so a resumed run continues them.

use super::Solver;
use crate::case::Case;
use crate::case::probe::{FaceOwner, face_at};
use crate::kernel::Kernel;
use crate::solver::particles::Particles;
use crate::solver::sensor::{disc_points, disc_pressure};

/// Shepard-interpolated fluid pressure (Pa) at `x` (m); each particle contributes with its own
/// support radius h_b (the run's kernel where h_b is the base value).
pub fn pressure_at<const D: usize>(p: &Particles<D>, kernel: &Kernel<D>, x: [f64; D]) -> f64 {
    let h0 = kernel.support_radius();
    let (mut num, mut den) = (0.0, 0.0);
    for a in 0..p.len() {
        if p.is_wall[a] {
            continue;
        }
        let own;
        let kernel = if p.support_radius[a] == h0 {
            kernel
        } else {
            match Kernel::new(kernel.kind(), p.support_radius[a]) {
                Ok(k) => {
                    own = k;
                    &own
                }
                Err(_) => continue,
            }
        };
        let h2 = kernel.support_radius().powi(2);
        let mut r = [0.0; D];
        let mut r2 = 0.0;
        for d in 0..D {
            r[d] = x[d] - p.position[a][d];
            r2 += r[d] * r[d];
        }
        if r2 < h2 {
            let w = kernel.value(r2.sqrt()) * p.mass[a] / p.density[a];
            num += p.pressure[a] * w;
            den += w;
        }
    }
    if den > 0.0 { num / den } else { 0.0 }
}

/// The first probes.csv column of the probes (`p_NAME`, `P_NAME` per probe after it).
pub const FIRST_PROBE_COLUMN: usize = 6;

/// The reading (Pa) of probe `i` of `case` on the particle set `p` with its kernel, the set's
/// spacing `dx` (m) and the discretised tank size `tank` (m).
pub fn read<const D: usize>(
    case: &Case,
    i: usize,
    tank: &[f64; D],
    p: &Particles<D>,
    kernel: &Kernel<D>,
    dx: f64,
) -> f64 {
    match disc::<D>(case, i, tank, dx) {
        Some(points) => disc_pressure(p, kernel, &points),
        None => pressure_at(p, kernel, point::<D>(case, i, tank)),
    }
}

/// Probe `i`'s position clamped into the tank `tank` (m): the point of a point probe, the
/// point where [`read`] picks the particle set of a disc.
pub fn point<const D: usize>(case: &Case, i: usize, tank: &[f64; D]) -> [f64; D] {
    let x = &case.file.probe[i].position;
    std::array::from_fn(|k| x[k].clamp(0.0, tank[k]))
}

/// The quadrature of probe `i`'s disc on the discretised tank `tank` (m) with points at most
/// `dx`/2 apart; `None` for a point probe (or a disc off the walls, which the case rules out).
fn disc<const D: usize>(
    case: &Case,
    i: usize,
    tank: &[f64; D],
    dx: f64,
) -> Option<Vec<([f64; D], f64)>> {
    let f = &case.file;
    let probe = &f.probe[i];
    let diameter = probe.diameter?;
    let face = face_at(&probe.position, &f.geometry.tank, &f.obstacle).ok()?;
    let mut centre = point::<D>(case, i, tank);
    centre[face.axis] = match face.owner {
        FaceOwner::Tank if face.plane > 0.0 => tank[face.axis],
        _ => face.plane,
    };
    let mut points = disc_points(centre, face.axis, diameter, 0.5 * dx);
    for (x, _) in &mut points {
        for k in 0..D {
            x[k] = x[k].clamp(0.0, tank[k]);
        }
    }
    Some(points)
}

/// The running sums of the sensors with a sample rate since the last row: per probe the
/// time integral of its reading (Pa s) and the time it covers (s); empty in cases without a
/// sample rate.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Acquisition {
    /// ∫ p dt and Σ Δt, interleaved, two values per probe of the case.
    pub sums: Vec<f64>,
}

impl Acquisition {
    /// Add the readings after a step of `dt` (s) to the sums of the probes with a rate.
    pub fn add<const D: usize>(&mut self, case: &Case, solver: &Solver<D>, dt: f64) {
        self.add_set(case, &solver.particles, solver.kernel(), dt);
    }

    /// [`Acquisition::add`] reading the particle set `p` with its kernel (a distributed run's
    /// particles near the sensors, gathered in the single-process order).
    pub fn add_set<const D: usize>(
        &mut self,
        case: &Case,
        p: &Particles<D>,
        kernel: &Kernel<D>,
        dt: f64,
    ) {
        let probes = &case.file.probe;
        if !probes.iter().any(|p| p.sample_rate.is_some()) {
            return;
        }
        self.sums.resize(2 * probes.len(), 0.0);
        let tank = crate::solver::setup::geometry::<D>(case).tank_size();
        let dx = case.spacing();
        for (i, probe) in probes.iter().enumerate() {
            if probe.sample_rate.is_some() {
                let p = read(case, i, &tank, p, kernel, dx);
                self.sums[2 * i] += p * dt;
                self.sums[2 * i + 1] += dt;
            }
        }
    }

    /// Put the means of the probes with a rate into the probes.csv `row` (`p_NAME` in Pa and
    /// `P_NAME`) where the sums cover some time, and start the next interval.
    pub fn fill(&mut self, case: &Case, row: &mut [f64]) {
        let f = &case.file;
        let scale = f.fluid.rest_density * f.fluid.gravity * f.scaling.length;
        for i in 0..f.probe.len() {
            let Some(&span) = self.sums.get(2 * i + 1) else {
                break;
            };
            if span > 0.0 {
                let mean = self.sums[2 * i] / span;
                row[FIRST_PROBE_COLUMN + 2 * i] = mean;
                row[FIRST_PROBE_COLUMN + 2 * i + 1] = mean / scale;
            }
            self.sums[2 * i] = 0.0;
            self.sums[2 * i + 1] = 0.0;
        }
    }
}
