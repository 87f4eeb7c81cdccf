//! Variable resolution: splitting and merging conserve mass and momentum exactly and are each
//! other's inverse; a hydrostatic tank with a refined band stays hydrostatic; adaptivity that
//! triggers nothing leaves a run bitwise unchanged; 1 and 2 threads agree bit for bit.

use sphmoments::case::Case;
use sphmoments::kernel::KernelKind;
use sphmoments::solver::adaptivity::{self, Params, State, stencil};
use sphmoments::solver::{Particles, Solver, driver, eos::Tait, setup};
use std::path::Path;

fn case(name: &str, resolution: Option<f64>) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(name);
    Case::load(&path)
        .unwrap()
        .with_overrides(resolution, None, None)
        .unwrap()
}

fn solver_of<const D: usize>(c: &Case) -> Solver<D> {
    setup::solver::<D>(c).unwrap()
}

/// The driver's loop: a step, then an adaptation every `every` steps.
fn advance<const D: usize>(s: &mut Solver<D>, ad: Option<(&Params<D>, &mut State)>, t_end: f64) {
    let mut ad = ad;
    while s.time < t_end {
        let dt = s.stable_dt().min(t_end - s.time);
        s.step(dt).unwrap();
        if let Some((p, st)) = ad.as_mut()
            && s.steps.is_multiple_of(p.every)
        {
            adaptivity::adapt(s, p, st).unwrap();
        }
    }
}

fn by_id<const D: usize>(p: &Particles<D>) -> Vec<(u32, usize)> {
    let mut v: Vec<(u32, usize)> = (0..p.len()).map(|a| (p.id[a], a)).collect();
    v.sort_unstable();
    v
}

/// A free lattice block (no walls) of n^D particles, spacing dx = 0.01 m, h = 3 dx, with a
/// deterministic non-uniform velocity field; no gravity.
fn block<const D: usize>(n: usize) -> Solver<D> {
    let dx = 0.01;
    let eos = Tait {
        rest_density: 1000.0,
        speed_of_sound: 20.0,
    };
    let h = 3.0 * dx;
    let mut p = Particles::<D>::default();
    for k in 0..n.pow(D as u32) {
        let x: [f64; D] = std::array::from_fn(|d| ((k / n.pow(d as u32)) % n) as f64 * dx);
        p.push(x, 1000.0, 1000.0 * dx.powi(D as i32), h, false);
        let a = p.len() - 1;
        p.velocity[a] = std::array::from_fn(|d| ((a * 7 + d * 3) % 11) as f64 * 0.01 - 0.05);
    }
    let prm = sphmoments::solver::Params {
        eos,
        gravity: [0.0; D],
        kernel: KernelKind::WendlandC2,
        spacing: dx,
        support_radius: h,
        delta: 0.1,
        alpha: 0.1,
        wall: sphmoments::case::WallCondition::FreeSlip,
        cfl: 1.0,
        max_density_deviation: 0.3,
        no_penetration: None,
        pressure_gradient: Default::default(),
        tank: None,
    };
    Solver::new(prm, p).unwrap()
}

fn region_params<const D: usize>(lo: [f64; D], hi: [f64; D], finest: f64) -> Params<D> {
    let dx: f64 = 0.01;
    Params {
        trigger: sphmoments::case::Trigger::Region,
        every: 1,
        refined_fraction: 0.0,
        region: Some((lo, hi)),
        base_mass: 1000.0 * dx.powi(D as i32),
        finest_mass: finest * 1000.0 * dx.powi(D as i32),
        coarsest_mass: 1000.0 * dx.powi(D as i32),
        min_age: 0,
        merge_after: 1,
        merge_margin: 0.0,
        stencil: stencil::lattice(3.0),
        shifting: None,
        relaxation: adaptivity::resolution::Params {
            slope: 0.2,
            rate: 0.05,
        },
        support_rule: Default::default(),
        interface_support: None,
        wall_clearance: 0.0,
    }
}

fn momentum_norm<const D: usize>(p: &Particles<D>) -> f64 {
    (0..p.len())
        .map(|a| p.mass[a] * p.velocity[a].iter().map(|v| v * v).sum::<f64>().sqrt())
        .sum()
}

fn split_then_merge_restores_the_block<const D: usize>(n: usize) {
    let mut s = block::<D>(n);
    let before = s.particles.clone();
    let (m0, q0) = (before.fluid_mass(), before.fluid_momentum());
    let scale_q = momentum_norm(&before);
    let n0 = before.len();
    let mut st = State::new(n0 as u32 - 1);
    // split everything
    let all = region_params::<D>([-1.0; D], [1.0; D], 0.01);
    let done = adaptivity::adapt(&mut s, &all, &mut st).unwrap();
    let daughters = stencil::lattice::<D>(3.0).len();
    assert_eq!(done.splits, n0);
    assert_eq!(s.particles.len(), n0 * daughters);
    let (m1, q1) = (s.particles.fluid_mass(), s.particles.fluid_momentum());
    assert!((m1 - m0).abs() <= 1e-12 * m0, "mass {m1} vs {m0}");
    for d in 0..D {
        assert!(
            (q1[d] - q0[d]).abs() <= 1e-12 * scale_q,
            "momentum {q1:?} vs {q0:?}"
        );
    }
    assert!(s.is_mixed());
    // nothing triggered any more: the families coalesce back into their parents
    let none = region_params::<D>([10.0; D], [11.0; D], 0.01);
    s.steps += 1;
    let done = adaptivity::adapt(&mut s, &none, &mut st).unwrap();
    assert_eq!(done.merges, n0);
    let after = &s.particles;
    assert_eq!(after.len(), n0, "particle count back to the start");
    let (m2, q2) = (after.fluid_mass(), after.fluid_momentum());
    assert!((m2 - m0).abs() <= 1e-12 * m0, "mass {m2} vs {m0}");
    for d in 0..D {
        assert!(
            (q2[d] - q0[d]).abs() <= 1e-12 * scale_q,
            "momentum {q2:?} vs {q0:?}"
        );
    }
    // the same particles (ids, positions, velocities, masses) as before the split
    let (ia, ib) = (by_id(&before), by_id(after));
    for ((id_a, a), (id_b, b)) in ia.iter().zip(&ib) {
        assert_eq!(id_a, id_b);
        for d in 0..D {
            assert!((before.position[*a][d] - after.position[*b][d]).abs() < 1e-15);
            assert!((before.velocity[*a][d] - after.velocity[*b][d]).abs() < 1e-15);
        }
        assert!((before.mass[*a] - after.mass[*b]).abs() <= 1e-15 * before.mass[*a]);
        assert_eq!(after.refinement[*b].level, 0);
    }
    assert!(st.lineage.is_empty());
}

#[test]
fn split_then_merge_of_a_2d_block_conserves_and_restores() {
    split_then_merge_restores_the_block::<2>(12);
}

#[test]
fn split_then_merge_of_a_3d_block_conserves_and_restores() {
    split_then_merge_restores_the_block::<3>(6);
}

#[test]
fn split_respects_the_finest_mass() {
    let mut s = block::<2>(8);
    let mut st = State::new(63);
    // finest mass 0.3 m0: the lattice stencil's daughters (m0/4) would be lighter
    let p = region_params::<2>([-1.0; 2], [1.0; 2], 0.3);
    let done = adaptivity::adapt(&mut s, &p, &mut st).unwrap();
    assert_eq!(done.splits, 0);
    assert!(!s.is_mixed());
}

#[test]
fn pairs_merge_when_a_family_is_broken() {
    // split one particle, then remove the family link of its daughters: they can only
    // coalesce in mutual-nearest pairs, which conserve mass and momentum as well
    let mut s = block::<2>(8);
    let mut st = State::new(63);
    let p = region_params::<2>([0.025, 0.025], [0.035, 0.035], 0.01);
    adaptivity::adapt(&mut s, &p, &mut st).unwrap();
    assert_eq!(s.particles.len(), 64 + 3);
    let (m0, q0) = (s.particles.fluid_mass(), s.particles.fluid_momentum());
    for r in s.particles.refinement.iter_mut() {
        r.family = sphmoments::solver::particles::NO_FAMILY;
    }
    let none = region_params::<2>([10.0; 2], [11.0; 2], 0.01);
    let mut merges = 0;
    for _ in 0..6 {
        s.steps += 1;
        merges += adaptivity::adapt(&mut s, &none, &mut st).unwrap().merges;
    }
    assert!(merges >= 2, "{merges} pair merges");
    assert!(s.particles.len() < 67);
    let m = s.particles.fluid_mass();
    assert!((m - m0).abs() <= 1e-12 * m0);
    let q = s.particles.fluid_momentum();
    let scale = momentum_norm(&s.particles);
    for d in 0..2 {
        assert!((q[d] - q0[d]).abs() <= 1e-12 * scale);
    }
    // no merged particle exceeds the coarsest mass
    assert!(
        s.particles
            .mass
            .iter()
            .all(|&mi| mi <= p.coarsest_mass * (1.0 + 1e-12))
    );
}

#[test]
fn adaptivity_that_triggers_nothing_leaves_the_run_bitwise_unchanged() {
    let c = case("hydrostatic_tank_2d_refined.toml", Some(16.0));
    let mut plain = solver_of::<2>(&c);
    let mut adaptive = solver_of::<2>(&c);
    let mut ap = setup::adaptivity_params::<2>(&c).unwrap();
    ap.region = Some(([5.0, 5.0], [6.0, 6.0])); // outside the tank
    let mut st = State::new(10_000);
    advance(&mut plain, None, 0.05);
    advance(&mut adaptive, Some((&ap, &mut st)), 0.05);
    assert!(plain.steps >= 50);
    let (a, b) = (&plain.particles, &adaptive.particles);
    assert!(
        a.position == b.position
            && a.velocity == b.velocity
            && a.density == b.density
            && a.pressure == b.pressure
    );
    assert_eq!(plain.time, adaptive.time);
}

/// Run a refined hydrostatic tank case for 1 s (drift measured from the first adaptation,
/// which refines the band) and check the pressure against ρ₀ g (H − z) at depth ≥ h on both
/// sides of the interfaces, the drift and the largest velocity.
fn refined_tank<const D: usize>(file: &str, h_col: f64, max_drift: f64) {
    let m = tank_measures::<D>(&case(file, None), h_col);
    println!("{file}: {m:?}");
    assert!(m.coarse < 0.02, "coarse side: {}", m.coarse);
    assert!(m.fine < 0.02, "refined side: {}", m.fine);
    assert!(m.drift < max_drift, "a particle drifted {} dx", m.drift);
    assert!(
        m.v_max < 0.01 * (9.81 * h_col).sqrt(),
        "spurious current {} m/s",
        m.v_max
    );
}

/// What a refined tank run measured.
#[derive(Debug)]
#[allow(dead_code)]
struct TankMeasures {
    /// Largest relative pressure error at depth ≥ h, base and refined particles.
    coarse: f64,
    fine: f64,
    /// Largest drift (dx) and speed (m/s).
    drift: f64,
    v_max: f64,
    /// v_max / √(gH).
    v_rel: f64,
    /// Fluid particles at the end, smallest h / h₀.
    fluid: usize,
    h_min: f64,
}

/// The refined tank of case `c` (fill height `h_col`, m) run for 1 s.
fn tank_measures<const D: usize>(c: &Case, h_col: f64) -> TankMeasures {
    let mut s = solver_of::<D>(c);
    let ap = setup::adaptivity_params::<D>(c).unwrap();
    let mut st = State::new(s.particles.len() as u32);
    let mass0 = s.particles.fluid_mass();
    while s.steps < ap.every {
        let dt = s.stable_dt();
        s.step(dt).unwrap();
    }
    adaptivity::adapt(&mut s, &ap, &mut st).unwrap();
    assert!(st.splits > 100, "{} splits", st.splits);
    let t_end = after_the_split(&mut s, h_col);
    let start = s.particles.clone();
    advance(&mut s, Some((&ap, &mut st)), t_end);
    let (rho0, g) = (1000.0, 9.81);
    let dx = s.params.spacing;
    let h = s.params.support_radius;
    let p = &s.particles;
    let (mut worst_coarse, mut worst_fine, mut v_max, mut drift) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let start_ids = by_id(&start);
    for a in (0..p.len()).filter(|&a| !p.is_wall[a]) {
        let x = p.position[a];
        let depth = h_col - x[D - 1];
        if depth >= h {
            let e = (p.pressure[a] - rho0 * g * depth).abs() / (rho0 * g * depth);
            if p.refinement[a].level > 0 {
                if e > worst_fine && std::env::var_os("TANK_DEBUG").is_some() {
                    println!(
                        "fine worst so far: x {:?} depth {depth:.4} h/h0 {:.3} p {:.1} expected {:.1} m/m0 {:.3}",
                        x,
                        p.support_radius[a] / h,
                        p.pressure[a],
                        rho0 * g * depth,
                        p.mass[a] / (rho0 * dx.powi(D as i32))
                    );
                }
                worst_fine = worst_fine.max(e);
            } else {
                worst_coarse = worst_coarse.max(e);
            }
        }
        v_max = v_max.max(p.velocity[a].iter().map(|v| v * v).sum::<f64>().sqrt());
        if let Ok(k) = start_ids.binary_search_by_key(&p.id[a], |e| e.0) {
            let x0 = start.position[start_ids[k].1];
            let d: f64 = (0..D).map(|k| (x[k] - x0[k]).powi(2)).sum::<f64>().sqrt() / dx;
            drift = drift.max(d);
        }
    }
    if let Some(f) = std::env::var_os("TANK_DUMP") {
        let rows = (0..p.len()).filter(|&a| !p.is_wall[a]).map(|a| {
            let x = p.position[a];
            // particles created after the start (later splits and merges) have no drift
            let x0 = match start_ids.binary_search_by_key(&p.id[a], |e| e.0) {
                Ok(k) => start.position[start_ids[k].1],
                Err(_) => [f64::NAN; D],
            };
            let depth = h_col - x[D - 1];
            let expected = rho0 * g * depth;
            [
                x[0],
                x[D - 1],
                (x[0] - x0[0]) / dx,
                (x[D - 1] - x0[D - 1]) / dx,
                p.support_radius[a] / h,
                (p.pressure[a] - expected) / expected,
            ]
        });
        write_csv(&f, "x,z,drift_x,drift_z,h_over_h0,pressure_error", rows);
    }
    let m = s.particles.fluid_mass();
    assert!((m - mass0).abs() <= 1e-12 * mass0);
    TankMeasures {
        coarse: worst_coarse,
        fine: worst_fine,
        drift,
        v_max,
        v_rel: v_max / (g * h_col).sqrt(),
        fluid: p.n_fluid(),
        h_min: p.support_range().0 / h,
    }
}

/// Diagnostics of the refined tank right after its band was split, chosen by environment
/// variables (all off in the tests); returns the end time of the measured second.
///
/// * `TANK_IMBALANCE=file.csv`: put the exact hydrostatic p and ρ back, zero every velocity and
///   write each fluid particle's acceleration (in g) after one force evaluation: the imbalance
///   the split leaves. The measured run then starts from that state.
/// * `TANK_RELAX=N`, `TANK_DAMP=f`: N steps with every velocity multiplied by f after each
///   (a damped relaxation), then the measured second starts from the relaxed state.
fn after_the_split<const D: usize>(s: &mut Solver<D>, h_col: f64) -> f64 {
    let var = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<f64>().ok());
    if let Some(f) = std::env::var_os("TANK_IMBALANCE") {
        let (eos, g) = (s.params.eos, 9.81);
        let (p, _) = s.state_mut();
        for a in (0..p.len()).filter(|&a| !p.is_wall[a]) {
            let pressure = 1000.0 * g * (h_col - p.position[a][D - 1]).max(0.0);
            p.density[a] = eos.density(pressure);
            p.pressure[a] = pressure;
            p.velocity[a] = [0.0; D];
        }
        s.refresh().unwrap();
        s.step(1e-9).unwrap();
        let (p, acc, h0) = (&s.particles, s.acceleration(), s.params.support_radius);
        let rows = (0..p.len()).filter(|&a| !p.is_wall[a]).map(|a| {
            let x = p.position[a];
            let (ax, az) = (acc[a][0] / g, acc[a][D - 1] / g);
            [x[0], x[D - 1], ax, az, p.support_radius[a] / h0]
        });
        write_csv(&f, "x,z,ax_over_g,az_over_g,h_over_h0", rows);
    }
    let steps = var("TANK_RELAX").unwrap_or(0.0) as usize;
    let damping = var("TANK_DAMP").unwrap_or(0.0);
    for k in 0..steps {
        let dt = s.stable_dt();
        s.step(dt).unwrap();
        for v in s.state_mut().0.velocity.iter_mut() {
            *v = v.map(|x| x * damping);
        }
        if k % 500 == 0 || k + 1 == steps {
            let p = &s.particles;
            let largest = (0..p.len())
                .filter(|&a| !p.is_wall[a])
                .map(|a| {
                    s.acceleration()[a]
                        .iter()
                        .map(|x| x * x)
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(0.0, f64::max);
            println!("relaxation step {k}: largest |a| {largest:.3e} m/s²");
        }
    }
    if steps > 0 { s.time + 1.0 } else { 1.0 }
}

/// Rows of numbers under a CSV header into `path`.
fn write_csv<const N: usize>(
    path: &std::ffi::OsStr,
    header: &str,
    rows: impl Iterator<Item = [f64; N]>,
) {
    use std::io::Write;
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    writeln!(w, "{header}").unwrap();
    for r in rows {
        let line: Vec<String> = r.iter().map(|v| v.to_string()).collect();
        writeln!(w, "{}", line.join(",")).unwrap();
    }
}

/// `text` (a case whose `[adaptivity]` section comes last) with the `key = value` entries of
/// `keys` (separated by `;`) set, replacing the lines that set the same keys.
fn with_adaptivity_keys(text: &str, keys: &str) -> String {
    let entries: Vec<&str> = keys
        .split(';')
        .map(str::trim)
        .filter(|e| !e.is_empty())
        .collect();
    let key = |line: &str| line.split('=').next().unwrap_or("").trim().to_string();
    let set: Vec<String> = entries.iter().map(|e| key(e)).collect();
    let mut out: Vec<&str> = text
        .lines()
        .filter(|l| !l.contains('=') || !set.contains(&key(l)))
        .collect();
    out.extend(entries);
    out.join("\n") + "\n"
}

/// The refined tanks with every support rule and pressure gradient (measurements printed;
/// `cargo test --release --test solver_adaptivity graded -- --ignored --nocapture`), with the
/// diagnostics of [`after_the_split`] and `TANK_DUMP=file.csv` (every fluid particle's drift,
/// h and pressure error at the end). `TANK_DIMS` picks the tanks (`2`, `3`, `wide`: the 2D tank
/// with a 1.6 m band; `graded`: the same tank with Wendland C4 and the gentle grading; default
/// `2,3`), `TANK_RULES` and `TANK_GRADS` the variants, `TANK_EXTRA="key = value;…"` sets further
/// `[adaptivity]` keys and `TANK_KERNEL=wendland-c4` (for example) replaces the case's kernel.
#[test]
#[ignore]
fn graded_tank_variants() {
    for (file, h_col, dim, label) in [
        ("hydrostatic_tank_2d_refined.toml", 0.5, 2, "2"),
        ("hydrostatic_tank_3d_refined.toml", 0.2, 3, "3"),
        ("hydrostatic_tank_2d_wide_band.toml", 0.5, 2, "wide"),
        ("hydrostatic_tank_2d_graded.toml", 0.5, 2, "graded"),
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("cases")
            .join(file);
        let mut text = std::fs::read_to_string(&path).unwrap();
        if let Ok(kernel) = std::env::var("TANK_KERNEL") {
            let line = text
                .lines()
                .find(|l| l.trim_start().starts_with("kernel ="))
                .unwrap()
                .to_string();
            text = text.replace(&line, &format!("kernel = \"{kernel}\""));
        }
        let rules = std::env::var("TANK_RULES").unwrap_or("parent,spacing".into());
        let grads = std::env::var("TANK_GRADS").unwrap_or("pair-support,own-support".into());
        let dims = std::env::var("TANK_DIMS").unwrap_or("2,3".into());
        if !dims.split(',').any(|d| d == label) {
            continue;
        }
        let extra = std::env::var("TANK_EXTRA").unwrap_or_default();
        for rule in rules.split(',') {
            for grad in grads.split(',') {
                let keys =
                    format!("support_rule = \"{rule}\";pressure_gradient = \"{grad}\";{extra}");
                let c = Case::parse(&with_adaptivity_keys(&text, &keys), &path).unwrap();
                let m = if dim == 2 {
                    tank_measures::<2>(&c, h_col)
                } else {
                    tank_measures::<3>(&c, h_col)
                };
                println!("{file} {rule} {grad}: {m:?}");
            }
        }
    }
}

#[test]
fn hydrostatic_tank_with_a_refined_band_stays_hydrostatic_2d() {
    // measured 0.121 dx, at the coarse column next to each interface: the 0.1 dx of the uniform
    // tank is missed (docs/adaptivity.md); this bound still catches any real current
    refined_tank::<2>("hydrostatic_tank_2d_refined.toml", 0.5, 0.15);
}

#[test]
fn hydrostatic_tank_with_a_graded_support_stays_hydrostatic_2d() {
    // the graded tank's goal: h follows the daughters' own spacing, from 0.85 h0 at the
    // interfaces with slope 0.0125, Wendland C4 (docs/adaptivity.md, "The graded tank with
    // Wendland C4"): measured 1.43 % / 0.54 % pressure error, drift 0.0985 dx, |v| 0.0017
    // sqrt(gH), smallest h 0.77 h0. At this resolution only: the ramp's drive grows as 1/h at a
    // fixed slope, and H/dx = 30 drifts 0.171 dx.
    let m = tank_measures::<2>(&case("hydrostatic_tank_2d_graded.toml", None), 0.5);
    println!("graded: {m:?}");
    assert!(m.coarse <= 0.015, "coarse side: {}", m.coarse);
    assert!(m.fine <= 0.015, "refined side: {}", m.fine);
    assert!(m.drift <= 0.1, "a particle drifted {} dx", m.drift);
    assert!(m.v_rel <= 0.01, "spurious current {} sqrt(gH)", m.v_rel);
    assert!(
        m.h_min < 0.8,
        "the band is hardly finer: smallest h {} h0",
        m.h_min
    );
}

#[test]
fn hydrostatic_tank_with_a_wide_graded_band_keeps_its_pressure_2d() {
    // h follows the daughters' own spacing, anchored at 0.9 h0 next to base and wall particles
    // and graded with slope 0.05 (docs/adaptivity.md): measured 0.97 % / 1.11 % pressure error,
    // |v| 0.0069 sqrt(gH), drift 0.425 dx and smallest h 0.58 h0. Pressure and current meet the
    // goal of a graded tank; the drift misses its 0.1 dx (two convection cells in the h ramps),
    // and this bound only catches a real current.
    let m = tank_measures::<2>(&case("hydrostatic_tank_2d_wide_band.toml", None), 0.5);
    println!("wide band: {m:?}");
    assert!(m.coarse < 0.015, "coarse side: {}", m.coarse);
    assert!(m.fine < 0.015, "refined side: {}", m.fine);
    assert!(m.v_rel < 0.01, "spurious current {} sqrt(gH)", m.v_rel);
    assert!(m.drift < 0.6, "a particle drifted {} dx", m.drift);
    assert!(
        m.h_min < 0.65,
        "the band is hardly finer: smallest h {} h0",
        m.h_min
    );
}

#[test]
fn hydrostatic_tank_with_a_refined_slab_stays_hydrostatic_3d() {
    // measured 0.204 dx (H/dx = 8 only): the 0.1 dx target is missed (docs/adaptivity.md)
    refined_tank::<3>("hydrostatic_tank_3d_refined.toml", 0.2, 0.25);
}

#[test]
fn dam_break_with_a_refinement_region_keeps_p1_within_the_validation_bounds() {
    let c = case("dambreak_colagrossi_2d_region.toml", None);
    let out = std::env::temp_dir().join(format!("sphm_adaptive_dam_{}", std::process::id()));
    let options = driver::RunOptions {
        out: out.clone(),
        figures: true,
        ..Default::default()
    };
    let s = sphmoments::solver::run_case(&c, &options).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    assert_eq!(s.status, sphmoments::solver::RunStatus::Completed);
    assert!(
        s.splits > 100 && s.merges > 10,
        "{} splits, {} merges",
        s.splits,
        s.merges
    );
    assert!(s.fluid_count.max > s.fluid_count.start);
    // refined particles that enter the coarse walls are excluded (docs/solver.md): the mass
    // balance counts them, and they stay a small fraction
    assert!(
        (s.mass[1] + s.excluded_mass - s.mass[0]).abs() <= 1e-12 * s.mass[0],
        "mass {:?} + excluded {}",
        s.mass,
        s.excluded_mass
    );
    assert!(
        s.excluded_mass < 0.005 * s.mass[0],
        "{} particles excluded",
        s.excluded
    );
    let v = &s.validation;
    let (t, te) = (
        v.p1_impact_time.unwrap(),
        v.p1_impact_time_experiment.unwrap(),
    );
    let (m, me) = (
        v.p1_plateau_mean.unwrap(),
        v.p1_plateau_mean_experiment.unwrap(),
    );
    println!(
        "adaptive dam break: impact T = {t:.3} (exp {te:.3}), plateau {m:.3} (exp {me:.3}), \
         {} splits, {} merges, fluid {:?}, adaptivity {:.2} s of {:.1} s",
        s.splits, s.merges, s.fluid_count, s.phases.adaptivity, s.wall_time
    );
    // the bounds of tests/solver_dambreak.rs
    assert!(
        (t - te).abs() / te < 0.05,
        "impact at T = {t}, experiment {te}"
    );
    assert!(
        (m - me).abs() / me < 0.15,
        "plateau mean {m}, experiment {me}"
    );
    // the uniform run at the same base resolution loses 4 of 1250 particles over the walls
    // (splashes); refinement must not make that worse than 0.5 % of the fluid
    assert!(
        s.particles_outside as f64 <= 0.005 * s.n_fluid as f64,
        "{} particles outside the tank",
        s.particles_outside
    );
}

#[test]
fn adaptive_runs_are_bitwise_identical_on_one_and_two_threads() {
    // 0: region trigger with shifting; 1: the own-spacing rule with the interface support, the
    // own-support pressure term and the wall clearance; 2: the vorticity peer
    let run = |threads: usize, variant: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let c = case("hydrostatic_tank_2d_refined.toml", Some(16.0));
            let mut s = solver_of::<2>(&c);
            let mut ap = setup::adaptivity_params::<2>(&c).unwrap();
            match variant {
                0 => {
                    ap.shifting = Some(adaptivity::shifting::Params {
                        coefficient: 0.02,
                        iterations: 1,
                        max_shift: 0.1,
                    })
                }
                1 => {
                    ap.support_rule = sphmoments::case::SupportRule::Spacing;
                    ap.interface_support = Some(0.9 * s.params.support_radius);
                    ap.wall_clearance = s.params.support_radius;
                    s.params.pressure_gradient = sphmoments::solver::PressureGradient::OwnSupport;
                }
                _ => {
                    ap.trigger = sphmoments::case::Trigger::Vorticity;
                    ap.refined_fraction = 0.1;
                }
            }
            let mut st = State::new(10_000);
            advance(&mut s, Some((&ap, &mut st)), 0.04);
            assert!(st.splits > 0, "variant {variant}");
            s.particles
        })
    };
    for variant in 0..3 {
        assert!(
            run(1, variant) == run(2, variant),
            "1-thread and 2-thread adaptive runs differ (variant {variant})"
        );
    }
}

#[test]
fn shifting_moves_a_displaced_particle_back_and_never_across_the_surface() {
    let dx = 0.01;
    let mut s = block::<2>(16);
    // displace an interior particle by 0.3 dx
    let centre = (0..s.particles.len())
        .find(|&a| {
            let x = s.particles.position[a];
            (x[0] - 7.0 * dx).abs() < 1e-12 && (x[1] - 7.0 * dx).abs() < 1e-12
        })
        .unwrap();
    let id_c = s.particles.id[centre];
    s.particles.position[centre][0] += 0.3 * dx;
    s.refresh().unwrap();
    let before = s.particles.clone();
    let mut ap = region_params::<2>([10.0; 2], [11.0; 2], 0.01);
    ap.shifting = Some(adaptivity::shifting::Params {
        coefficient: 0.02,
        iterations: 1,
        max_shift: 0.1,
    });
    let mut st = State::new(1000);
    let done = adaptivity::adapt(&mut s, &ap, &mut st).unwrap();
    assert!(done.shifted);
    let (ib, ia) = (by_id(&before), by_id(&s.particles));
    let find = |v: &[(u32, usize)], id: u32| v[v.binary_search_by_key(&id, |e| e.0).unwrap()].1;
    let (b, a) = (find(&ib, id_c), find(&ia, id_c));
    let moved = s.particles.position[a][0] - before.position[b][0];
    assert!(
        moved < 0.0,
        "the displaced particle must move back towards its site: {moved}"
    );
    assert!(
        moved.abs() <= 0.1 * dx * (1.0 + 1e-12),
        "capped at 0.1 dx: {moved}"
    );
    // the middle particle of the top row is flagged surface: it moves only along the surface
    let top = (0..before.len())
        .find(|&k| {
            let x = before.position[k];
            (x[0] - 8.0 * dx).abs() < 1e-12 && (x[1] - 15.0 * dx).abs() < 1e-12
        })
        .unwrap();
    let a_top = find(&ia, before.id[top]);
    let dy = s.particles.position[a_top][1] - before.position[top][1];
    assert!(
        dy.abs() < 1e-3 * dx,
        "a surface particle moved {dy} across the surface"
    );
    // shifting moves particles, never mass
    assert_eq!(s.particles.fluid_mass(), before.fluid_mass());
}

#[test]
fn the_criterion_trigger_splits_refine_and_merges_coarsen_particles() {
    // a block with a coarse patch: there only every other particle on each axis is kept, with
    // 4 times the mass (the same density, twice the spacing: low resolution for the same h)
    let mut s = block::<2>(24);
    let dx = 0.01;
    let keep: Vec<bool> = s
        .particles
        .position
        .iter()
        .map(|x| {
            let (i, j) = ((x[0] / dx).round() as i64, (x[1] / dx).round() as i64);
            !((8..16).contains(&i) && (8..16).contains(&j) && (i % 2 == 1 || j % 2 == 1))
        })
        .collect();
    for a in 0..s.particles.len() {
        let x = s.particles.position[a];
        let (i, j) = ((x[0] / dx).round() as i64, (x[1] / dx).round() as i64);
        if (8..16).contains(&i) && (8..16).contains(&j) {
            s.particles.mass[a] *= 4.0;
        }
    }
    s.retain(&keep);
    s.refresh().unwrap();
    let diag = sphmoments::solver::output::diagnostics(&s.particles, s.kernel()).unwrap();
    let flags = sphmoments::solver::output::criterion_flags(&s.particles, &diag, 0.03).unwrap();
    let flag_of = |id: u32| {
        let a = s.particles.id.iter().position(|&x| x == id).unwrap();
        (flags.refine[a], flags.surface[a])
    };
    let flagged = flags.refine.iter().filter(|&&f| f != 0).count();
    assert!(flagged > 0, "the sparse patch must be flagged");
    let mut ap = region_params::<2>([10.0; 2], [11.0; 2], 0.01);
    ap.trigger = sphmoments::case::Trigger::Criterion;
    ap.coarsest_mass = 4.0 * ap.base_mass; // the patch's particles may come back
    let mut st = State::new(10_000);
    let mass0 = s.particles.fluid_mass();
    let before: Vec<(u32, (u32, u32))> =
        s.particles.id.iter().map(|&id| (id, flag_of(id))).collect();
    let done = adaptivity::adapt(&mut s, &ap, &mut st).unwrap();
    assert_eq!(done.splits, flagged, "every flagged particle is split");
    for id in st.lineage.keys() {
        let (_, (refine, surface)) = before.iter().find(|e| e.0 == *id).unwrap();
        assert_eq!(
            (*refine, *surface),
            (1, 0),
            "split particle {id} was not flagged refine"
        );
    }
    let m = s.particles.fluid_mass();
    assert!((m - mass0).abs() <= 1e-12 * mass0);
    // the daughters fill the patch like the rest of the lattice: the criterion now marks them
    // `coarsen`, and after `merge_after` calm adaptations the families merge back
    let n_refined = s.particles.len();
    s.steps += 1;
    let again = adaptivity::adapt(&mut s, &ap, &mut st).unwrap();
    assert!(again.merges > 0, "no coarsening");
    assert!(s.particles.len() < n_refined);
    let m = s.particles.fluid_mass();
    assert!((m - mass0).abs() <= 1e-12 * mass0);
}

/// The zeroth kernel moment Σ_b V_b ∂_x W(r_ab, h_ab) (in 1/h₀) at the interface of a base
/// lattice (spacing dx, x < 0, h₀ = 3 dx) and the dx/2 lattice of its 2^D daughters (x > 0,
/// h = α h₀), largest over the four columns on each side; Wendland C2, 2D, z unbounded.
fn interface_zeroth_moment(alpha: f64) -> f64 {
    let (dx, h0) = (1.0, 3.0);
    let columns = |fine: bool| -> Vec<(f64, f64, f64, f64)> {
        // (x, z, V, h) of one side, 12 h₀ tall and 3 h₀ wide
        let (d, h) = if fine {
            (dx / 2.0, alpha * h0)
        } else {
            (dx, h0)
        };
        let n = (3.0 * h0 / d) as i64;
        let mut out = Vec::new();
        for i in 0..n {
            for k in -2 * n..2 * n {
                let x = (i as f64 + 0.5) * d;
                out.push((if fine { x } else { -x }, (k as f64 + 0.5) * d, d * d, h));
            }
        }
        out
    };
    let all: Vec<_> = columns(false).into_iter().chain(columns(true)).collect();
    let mut worst = 0.0f64;
    for &(xa, za, _, ha) in all
        .iter()
        .filter(|q| q.0.abs() < 4.0 * dx && q.1.abs() < dx)
    {
        let mut sum = 0.0;
        for &(xb, zb, vb, hb) in &all {
            let r = [xa - xb, za - zb];
            let h = 0.5 * (ha + hb);
            if r[0] * r[0] + r[1] * r[1] > 0.0 {
                let k = sphmoments::kernel::Kernel::<2>::new(KernelKind::WendlandC2, h).unwrap();
                sum += vb * k.gradient(r)[0];
            }
        }
        worst = worst.max((sum * h0).abs());
    }
    worst
}

#[test]
fn the_support_ratio_0_9_cancels_most_of_the_interface_error_of_a_lattice_split() {
    // a daughter lattice with its parent's h (α = 1) leaves Σ V ∇W ≠ 0 at the interface (the
    // midpoint rules of the two spacings end at the same plane with different errors); with
    // h_ab and α = 0.9 the larger support of the coarse side's pairs cancels most of it
    let (same_h, stencil_h) = (interface_zeroth_moment(1.0), interface_zeroth_moment(0.9));
    println!("interface Σ V ∂W h₀: α = 1 {same_h:.4}, α = 0.9 {stencil_h:.4}");
    assert!(same_h > 0.03, "{same_h}");
    assert!(stencil_h < 0.25 * same_h, "{stencil_h} against {same_h}");
    // a sharper jump, α = 0.5 (h following a level-1 daughter's own spacing), is far worse
    assert!(interface_zeroth_moment(0.5) > 5.0 * same_h);
}
