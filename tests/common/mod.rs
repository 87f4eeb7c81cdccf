//! Small helpers shared by the integration tests.
#![allow(dead_code)]

pub mod levels;
#[cfg(feature = "mpi")]
pub mod mpi;

/// Square lattice of n×n particles with spacing dx, centred at the origin (n odd ⇒ a particle
/// sits at the origin), x fastest.
pub fn square(n: usize, dx: f64) -> Vec<[f64; 2]> {
    let c = (n / 2) as f64;
    (0..n * n)
        .map(|k| [((k % n) as f64 - c) * dx, ((k / n) as f64 - c) * dx])
        .collect()
}

/// Cubic lattice of n³ particles, spacing dx, centred at the origin.
pub fn cube(n: usize, dx: f64) -> Vec<[f64; 3]> {
    let c = (n / 2) as f64;
    (0..n * n * n)
        .map(|k| {
            [
                ((k % n) as f64 - c) * dx,
                (((k / n) % n) as f64 - c) * dx,
                ((k / n / n) as f64 - c) * dx,
            ]
        })
        .collect()
}

/// Hexagonal (triangular) lattice with nearest-neighbour distance dx, rows of n particles,
/// centred near the origin; particle volume √3/2 dx².
pub fn hexagonal(n: usize, dx: f64) -> Vec<[f64; 2]> {
    let dy = dx * 3f64.sqrt() / 2.0;
    let c = (n / 2) as f64;
    let mut out = Vec::new();
    for j in 0..n {
        let shift = if (j as i64 - (n / 2) as i64).rem_euclid(2) == 1 {
            0.5
        } else {
            0.0
        };
        for i in 0..n {
            out.push([((i as f64 - c) + shift) * dx, (j as f64 - c) * dy]);
        }
    }
    out
}

/// Index of the particle closest to `p`.
pub fn closest<const D: usize>(pos: &[[f64; D]], p: [f64; D]) -> usize {
    let d = |q: &[f64; D]| (0..D).map(|k| (q[k] - p[k]).powi(2)).sum::<f64>();
    (0..pos.len())
        .min_by(|&a, &b| d(&pos[a]).total_cmp(&d(&pos[b])))
        .unwrap()
}

/// max_ij |M_ij − I_ij| of a (d+1)² row-major matrix.
pub fn dev_from_identity(m: &[f64], side: usize) -> f64 {
    (0..side * side)
        .map(|k| (m[k] - if k / side == k % side { 1.0 } else { 0.0 }).abs())
        .fold(0.0, f64::max)
}

/// Give every fluid particle of `s` the velocity `v` (m/s), then refresh the solver's pairs.
pub fn launch<const D: usize>(s: &mut sphmoments::solver::Solver<D>, v: [f64; D]) {
    let (p, _) = s.state_mut();
    for a in 0..p.len() {
        if !p.is_wall[a] {
            p.velocity[a] = v;
        }
    }
    s.refresh().unwrap();
}

/// The shipped case `cases/<file>` at `resolution` (H/dx).
pub fn shipped_case(file: &str, resolution: f64) -> sphmoments::case::Case {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(file);
    sphmoments::case::Case::load(&path)
        .unwrap()
        .with_overrides(Some(resolution), None, None)
        .unwrap()
}

/// The shipped case `cases/<file>` at `resolution` and its solver at t = 0.
pub fn shipped_solver<const D: usize>(
    file: &str,
    resolution: f64,
) -> (sphmoments::case::Case, sphmoments::solver::Solver<D>) {
    let case = shipped_case(file, resolution);
    let solver = sphmoments::solver::setup::solver::<D>(&case).unwrap();
    (case, solver)
}

/// A case of fluid box [`lo`, `hi`] (m) in a tank of inner size `tank` (m; its length gives the
/// dimension) at dx = 0.01 m (reference length 0.1 m, resolution 10), free-slip walls,
/// ρ₀ = 1000 kg/m³, g = 9.81 m/s², speed of sound `c0` (m/s), to `end_time` (s) with one output
/// and one probe sample at the end, no moments; `extra` is appended (whole tables:
/// `[numerics]`, `[[obstacle]]`, …).
pub fn box_case(
    tank: &[f64],
    (lo, hi): (&[f64], &[f64]),
    c0: f64,
    end_time: f64,
    extra: &str,
) -> sphmoments::case::Case {
    let toml = format!(
        r#"version = 1
name = "box"
dimension = {dim}
[geometry]
tank = [{tank}]
column_min = [{lo}]
column_max = [{hi}]
walls = "free-slip"
[fluid]
rest_density = 1000.0
gravity = 9.81
speed_of_sound = {c0}
[discretization]
reference_length = 0.1
resolution = 10
kernel = "wendland-c2"
support_over_spacing = 3.0
[output]
end_time = {end_time}
output_interval = {end_time}
probe_interval = {end_time}
moments = false
[scaling]
length = 0.1
time_factor = 1.0
{extra}"#,
        dim = tank.len(),
        tank = list(tank),
        lo = list(lo),
        hi = list(hi),
    );
    sphmoments::case::Case::parse(&toml, std::path::Path::new("box.toml")).unwrap()
}

/// `[[obstacle]]` with the corners `min`, `max` (m), for [`box_case`]'s `extra`.
pub fn obstacle(min: &[f64], max: &[f64]) -> String {
    format!(
        "[[obstacle]]\nmin = [{}]\nmax = [{}]\n",
        list(min),
        list(max)
    )
}

/// Values as a TOML array's body: `0.1, 0.2`.
fn list(x: &[f64]) -> String {
    x.iter()
        .map(|c| format!("{c}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `f` run on a pool of `threads` threads (the thread-count checks of determinism).
pub fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}
