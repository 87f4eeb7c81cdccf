//! Initial particles: a fluid block at hydrostatic density in a tank of dummy wall particles.
//!
//! Everything lies on one lattice of spacing dx with particles at cell centres ((i + ½) dx),
//! so fluid and walls match without gaps. The tank is [0, L_0] × … × [0, L_{D−1}], open at the
//! top (the last axis is vertical, gravity along −e_{D−1}); its sizes are rounded to whole
//! multiples of dx. The walls are `wall_layers` particles thick (enough to fill the support:
//! ⌈h/dx⌉). Fluid densities start hydrostatic, ρ = ρ₀ (ρ₀|g|(H − y)/B + 1)^{1/7}, masses are
//! ρ dx^D, so every particle starts with the volume dx^D.

use super::Params;
use super::eos::Tait;
use super::particles::Particles;
use super::tank::Obstacle;
use crate::case::Case;
use crate::error::Error;

/// Tank and column geometry (lengths in m).
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry<const D: usize> {
    /// Inner tank size (m), before rounding to multiples of the spacing.
    pub tank: [f64; D],
    /// Lower corner of the fluid column (m).
    pub column_min: [f64; D],
    /// Upper corner of the fluid column (m).
    pub column_max: [f64; D],
    /// Particle spacing dx (m).
    pub spacing: f64,
    /// Number of wall layers.
    pub wall_layers: usize,
    /// Kernel support radius h (m) of every particle at the start.
    pub support_radius: f64,
    /// Solid boxes inside the tank, filled with wall particles.
    pub obstacles: Vec<Obstacle<D>>,
}

impl<const D: usize> Geometry<D> {
    /// Number of lattice cells of the tank along each axis.
    pub fn tank_cells(&self) -> [usize; D] {
        self.tank
            .map(|l| (l / self.spacing).round().max(1.0) as usize)
    }

    /// The tank's walls (inner size rounded to whole cells, thickness = layers × dx).
    pub fn walls(&self) -> super::tank::TankWalls<D> {
        super::tank::TankWalls {
            size: self.tank_size(),
            thickness: self.wall_layers as f64 * self.spacing,
            spacing: self.spacing,
            obstacles: self.obstacles.clone(),
        }
    }

    /// Tank size after rounding to whole cells (m).
    pub fn tank_size(&self) -> [f64; D] {
        self.tank_cells().map(|n| n as f64 * self.spacing)
    }
}

/// Visit every multi-index of the box `lo..hi` (per axis), first axis fastest.
fn for_each_index<const D: usize>(lo: [i64; D], hi: [i64; D], mut f: impl FnMut([i64; D])) {
    if (0..D).any(|k| hi[k] <= lo[k]) {
        return;
    }
    let mut idx = lo;
    loop {
        f(idx);
        let mut k = 0;
        loop {
            idx[k] += 1;
            if idx[k] < hi[k] {
                break;
            }
            idx[k] = lo[k];
            k += 1;
            if k == D {
                return;
            }
        }
    }
}

/// Build the fluid block and the tank walls. `gravity_magnitude` in m/s².
pub fn build<const D: usize>(
    geometry: &Geometry<D>,
    eos: &Tait,
    gravity_magnitude: f64,
) -> Result<Particles<D>, Error> {
    let dx = geometry.spacing;
    if !(dx.is_finite() && dx > 0.0) {
        return Err(Error::InvalidInput(format!(
            "particle spacing must be positive, got {dx}"
        )));
    }
    let vol = dx.powi(D as i32);
    let mut particles = Particles::default();
    let mut lo = [0i64; D];
    let mut hi = [0i64; D];
    for k in 0..D {
        lo[k] = (geometry.column_min[k] / dx).round() as i64;
        hi[k] = (geometry.column_max[k] / dx).round() as i64;
    }
    let top = hi[D - 1] as f64 * dx;
    for_each_index(lo, hi, |i| {
        let x = i.map(|c| (c as f64 + 0.5) * dx);
        let p = eos.rest_density * gravity_magnitude * (top - x[D - 1]);
        let rho = eos.density(p);
        particles.push(x, rho, rho * vol, geometry.support_radius, false);
    });
    if particles.is_empty() {
        return Err(Error::InvalidInput(
            "the fluid column holds no particle".into(),
        ));
    }
    let cells = geometry.tank_cells();
    let n_w = geometry.wall_layers as i64;
    let mut wlo = [-n_w; D];
    let mut whi = [0i64; D];
    for k in 0..D {
        whi[k] = cells[k] as i64 + n_w;
    }
    wlo[D - 1] = -n_w;
    whi[D - 1] = cells[D - 1] as i64;
    for_each_index(wlo, whi, |i| {
        let inside = (0..D).all(|k| i[k] >= 0 && i[k] < cells[k] as i64);
        if !inside {
            let x = i.map(|c| (c as f64 + 0.5) * dx);
            particles.push(
                x,
                eos.rest_density,
                eos.rest_density * vol,
                geometry.support_radius,
                true,
            );
        }
    });
    for o in &geometry.obstacles {
        obstacle_particles(
            o,
            dx,
            eos.rest_density,
            geometry.support_radius,
            &mut particles,
        );
    }
    Ok(particles)
}

/// Fill the box `o` with wall particles at the centres of a lattice whose cells tile the box
/// exactly: n_k = max(1, round(L_k/dx)) cells of L_k/n_k on each axis (within a factor
/// 1 ± 1/(2 n_k) of dx), so the box's faces are the wall surfaces where its corners say.
fn obstacle_particles<const D: usize>(
    o: &Obstacle<D>,
    dx: f64,
    rho0: f64,
    support_radius: f64,
    particles: &mut Particles<D>,
) {
    let cells: [i64; D] =
        std::array::from_fn(|k| ((o.max[k] - o.min[k]) / dx).round().max(1.0) as i64);
    let side: [f64; D] = std::array::from_fn(|k| (o.max[k] - o.min[k]) / cells[k] as f64);
    let vol: f64 = side.iter().product();
    for_each_index([0; D], cells, |i| {
        let x: [f64; D] = std::array::from_fn(|k| o.min[k] + (i[k] as f64 + 0.5) * side[k]);
        particles.push(x, rho0, rho0 * vol, support_radius, true);
    });
}

/// The solver of a case at t = 0: its parameters, the tank and column particles, the initial
/// forces.
pub fn solver<const D: usize>(case: &Case) -> Result<super::Solver<D>, Error> {
    let prm = params::<D>(case);
    let particles = build(&geometry::<D>(case), &prm.eos, case.file.fluid.gravity)?;
    super::Solver::new(prm, particles)
}

/// Solver parameters of a case.
pub fn params<const D: usize>(case: &Case) -> Params<D> {
    let f = &case.file;
    let mut gravity = [0.0; D];
    gravity[D - 1] = -f.fluid.gravity;
    let dx = case.spacing();
    Params {
        eos: Tait {
            rest_density: f.fluid.rest_density,
            speed_of_sound: f.fluid.speed_of_sound,
        },
        gravity,
        kernel: case.kernel(),
        spacing: dx,
        support_radius: f.discretization.support_over_spacing * dx,
        delta: f.numerics.delta,
        alpha: f.numerics.artificial_viscosity,
        wall: f.geometry.walls,
        cfl: f.numerics.cfl,
        max_density_deviation: f.numerics.max_density_deviation,
        no_penetration: super::params::NoPenetration::of_case(
            f.numerics.no_penetration,
            dx,
            f.fluid.gravity,
        ),
        tank: Some(geometry::<D>(case).walls()),
        pressure_gradient: f
            .adaptivity
            .as_ref()
            .map_or(Default::default(), |a| a.pressure_gradient),
    }
}

/// Tank geometry of a case.
pub fn geometry<const D: usize>(case: &Case) -> Geometry<D> {
    let g = &case.file.geometry;
    let arr = |v: &[f64]| -> [f64; D] { std::array::from_fn(|k| v[k]) };
    Geometry {
        tank: arr(&g.tank),
        column_min: arr(&g.column_min),
        column_max: arr(&g.column_max),
        spacing: case.spacing(),
        wall_layers: case.file.discretization.support_over_spacing.ceil() as usize,
        support_radius: case.file.discretization.support_over_spacing * case.spacing(),
        obstacles: case
            .file
            .obstacle
            .iter()
            .map(|o| Obstacle {
                min: arr(&o.min),
                max: arr(&o.max),
            })
            .collect(),
    }
}

/// Adaptivity parameters of a case (`None` for a uniform run).
pub fn adaptivity_params<const D: usize>(
    case: &Case,
) -> Option<crate::solver::adaptivity::Params<D>> {
    let f = &case.file;
    f.adaptivity.as_ref().map(|spec| {
        crate::solver::adaptivity::Params::from_spec(
            spec,
            case.spacing(),
            f.fluid.rest_density,
            f.discretization.support_over_spacing * case.spacing(),
        )
    })
}
