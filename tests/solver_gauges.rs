//! Water-height gauges and wall-face pressure probes on tanks at rest (t = 0, hydrostatic set-up):
//! a gauge reads the fill height within dx/2 and a dry gauge 0, in 2D and 3D, through the
//! `h_NAME` columns of probes.csv, and the wire reading `hw_NAME` the fill height within 0.5 %;
//! a probe on a side wall at depth d reads ρ₀ g d, and so does a disc sensor centred there.

use sphmoments::case::Case;
use sphmoments::solver::{Solver, probes, setup};
use std::path::Path;

/// A shipped case at `resolution` with `extra` TOML appended (gauges, probes).
fn case(file: &str, resolution: f64, extra: &str) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(file);
    let text = std::fs::read_to_string(&path).unwrap() + extra;
    Case::parse(&text, &path)
        .unwrap()
        .with_overrides(Some(resolution), None, None)
        .unwrap()
}

/// The value of column `name` in the probes.csv row of `solver`.
fn column<const D: usize>(case: &Case, solver: &Solver<D>, name: &str) -> f64 {
    let header = probes::header(case);
    let k = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    probes::row(case, solver)[k]
}

/// Tolerance of the wire reading relative to the fill height: the lattice's partition-of-unity
/// deficit (the kernel sums of a lattice of Wendland C2 at h = 3 dx fall short of 1 by 0.2–0.3 %).
const WIRE: f64 = 0.005;

/// The column top of the set-up: column_max rounded to whole spacings (m).
fn fill_height(case: &Case) -> f64 {
    let top = *case.file.geometry.column_max.last().unwrap();
    (top / case.spacing()).round() * case.spacing()
}

#[test]
fn a_gauge_in_a_tank_at_rest_reads_the_fill_height_in_2d() {
    let c = case(
        "hydrostatic_tank_2d.toml",
        20.0,
        "[[gauge]]\nname = \"mid\"\nposition = [0.5]\n[[gauge]]\nname = \"H1\"\nposition = [0.3137]\n",
    );
    let s = setup::solver::<2>(&c).unwrap();
    let (dx, fill) = (c.spacing(), fill_height(&c));
    for name in ["h_mid", "h_H1"] {
        let h = column(&c, &s, name);
        assert!((h - fill).abs() <= 0.5 * dx, "{name} = {h}, fill {fill}");
    }
    for name in ["hw_mid", "hw_H1"] {
        let h = column(&c, &s, name);
        assert!((h - fill).abs() <= WIRE * fill, "{name} = {h}, fill {fill}");
    }
    // the gauges survive the case text that checkpoints and summaries store
    let again = Case::parse(&c.to_toml(), Path::new("stored.toml")).unwrap();
    assert_eq!(again.file.gauge, c.file.gauge);
}

#[test]
fn a_gauge_beside_a_column_is_dry_and_one_through_it_reads_its_height() {
    let c = case(
        "dambreak_colagrossi_2d.toml",
        10.0,
        "[[gauge]]\nname = \"wet\"\nposition = [0.6]\n[[gauge]]\nname = \"dry\"\nposition = [2.5]\n",
    );
    let s = setup::solver::<2>(&c).unwrap();
    let (dx, fill) = (c.spacing(), fill_height(&c));
    let wet = column(&c, &s, "h_wet");
    assert!((wet - fill).abs() <= 0.5 * dx, "wet = {wet}, fill {fill}");
    assert_eq!(column(&c, &s, "h_dry"), 0.0);
    assert_eq!(column(&c, &s, "hw_dry"), 0.0);
    let wire = column(&c, &s, "hw_wet");
    assert!(
        (wire - fill).abs() <= WIRE * fill,
        "wire {wire}, fill {fill}"
    );
}

#[test]
fn a_gauge_in_a_tank_at_rest_reads_the_fill_height_in_3d() {
    let c = case(
        "hydrostatic_tank_3d_refined.toml",
        8.0,
        "[[gauge]]\nname = \"centre\"\nposition = [0.2, 0.075]\n[[gauge]]\nname = \"off\"\nposition = [0.1, 0.07]\n",
    );
    let s = setup::solver::<3>(&c).unwrap();
    let (dx, fill) = (c.spacing(), fill_height(&c));
    for name in ["h_centre", "h_off"] {
        let h = column(&c, &s, name);
        assert!((h - fill).abs() <= 0.5 * dx, "{name} = {h}, fill {fill}");
    }
    for name in ["hw_centre", "hw_off"] {
        let h = column(&c, &s, name);
        assert!((h - fill).abs() <= WIRE * fill, "{name} = {h}, fill {fill}");
    }
}

#[test]
fn cases_without_gauges_have_no_gauge_columns() {
    let c = case("hydrostatic_tank_2d.toml", 20.0, "");
    assert!(c.file.gauge.is_empty());
    assert!(!probes::header(&c).iter().any(|h| h.starts_with("h_")));
    assert!(!c.to_toml().contains("gauge"));
}

/// Shepard mean of ρ₀ g (H − z_b) over the fluid particles within h of `x`: the reading a
/// probe at `x` must give when every fluid particle carries its hydrostatic pressure.
fn expected_reading<const D: usize>(s: &Solver<D>, x: [f64; D], fill: f64, rho_g: f64) -> f64 {
    let (p, k) = (&s.particles, s.kernel());
    let (mut num, mut den) = (0.0, 0.0);
    for b in (0..p.len()).filter(|&b| !p.is_wall[b]) {
        let r: f64 = (0..D)
            .map(|d| (x[d] - p.position[b][d]).powi(2))
            .sum::<f64>()
            .sqrt();
        if r < k.support_radius() {
            let w = k.value(r) * p.mass[b] / p.density[b];
            num += w * rho_g * (fill - p.position[b][D - 1]);
            den += w;
        }
    }
    num / den
}

/// A probe on the left wall face (x = 0) at depth 0.2 m sees only the fluid half of its
/// support. At z = 0.3 m the particle rows lie symmetric about the probe (it is midway between
/// two rows, and its support reaches neither the surface nor the floor), so the kernel-weighted
/// mean depth is d and the reading is ρ₀ g d up to rounding: the tolerance 10⁻³ ρ₀ g dx is
/// 0.1 % of one row's pressure step. At z = 0.29 m the rows are not symmetric: the mean depth
/// differs from d by less than dx/2, and the reading equals the Shepard mean of the particles'
/// hydrostatic pressures.
#[test]
fn a_probe_on_a_wall_face_reads_the_hydrostatic_pressure_of_its_depth() {
    let c = case(
        "hydrostatic_tank_2d.toml",
        20.0,
        "[[probe]]\nname = \"wall\"\nposition = [0.0, 0.3]\n[[probe]]\nname = \"off\"\nposition = [-0.1, 0.29]\n",
    );
    let s = setup::solver::<2>(&c).unwrap();
    let (dx, fill) = (c.spacing(), fill_height(&c));
    let rho_g = c.file.fluid.rest_density * c.file.fluid.gravity;
    let wall = column(&c, &s, "p_wall");
    let exact = rho_g * (fill - 0.3);
    assert!(
        (wall - exact).abs() < 1e-3 * rho_g * dx,
        "{wall} vs {exact}"
    );
    // clamped onto the face x = 0
    let off = column(&c, &s, "p_off");
    assert!(
        (off - rho_g * (fill - 0.29)).abs() < 0.5 * rho_g * dx,
        "{off}"
    );
    let expected = expected_reading(&s, [0.0, 0.29], fill, rho_g);
    assert!(
        (off - expected).abs() < 1e-9 * expected,
        "{off} vs {expected}"
    );
}

/// The same on a side wall face (y = 0) of the 3D tank, at depth 0.1 m (z = 0.1, midway
/// between two rows).
#[test]
fn a_probe_on_a_3d_wall_face_reads_the_hydrostatic_pressure_of_its_depth() {
    let c = case(
        "hydrostatic_tank_3d_refined.toml",
        8.0,
        "[[probe]]\nname = \"side\"\nposition = [0.2, 0.0, 0.1]\n",
    );
    let s = setup::solver::<3>(&c).unwrap();
    let (dx, fill) = (c.spacing(), fill_height(&c));
    let rho_g = c.file.fluid.rest_density * c.file.fluid.gravity;
    let side = column(&c, &s, "p_side");
    let exact = rho_g * (fill - 0.1);
    assert!(
        (side - exact).abs() < 1e-3 * rho_g * dx,
        "{side} vs {exact}"
    );
}

/// A disc sensor on a side wall of a tank at rest, centred at depth d: the disc average of the
/// linear hydrostatic field is its centre value, ρ₀ g d, and the Shepard readings at the disc's
/// points follow the field within the particle rows' asymmetry, so the reading is within 1 %
/// of ρ₀ g d (2D: a segment of 0.2 m on the wall x = 0 at z = 0.25 m; 3D: a disc of 0.1 m on
/// the wall y = 0 at z = 0.1 m).
#[test]
fn a_disc_sensor_on_a_side_wall_reads_the_hydrostatic_pressure_of_its_centre() {
    let c = case(
        "hydrostatic_tank_2d.toml",
        20.0,
        "[[probe]]\nname = \"disc\"\nposition = [0.0, 0.25]\ndiameter = 0.2\n",
    );
    let s = setup::solver::<2>(&c).unwrap();
    let rho_g = c.file.fluid.rest_density * c.file.fluid.gravity;
    let exact = rho_g * (fill_height(&c) - 0.25);
    let disc = column(&c, &s, "p_disc");
    assert!((disc - exact).abs() < 0.01 * exact, "{disc} vs {exact}");
    let c = case(
        "hydrostatic_tank_3d_refined.toml",
        8.0,
        "[[probe]]\nname = \"disc\"\nposition = [0.2, 0.0, 0.1]\ndiameter = 0.1\n",
    );
    let s = setup::solver::<3>(&c).unwrap();
    let exact = rho_g * (fill_height(&c) - 0.1);
    let disc = column(&c, &s, "p_disc");
    assert!((disc - exact).abs() < 0.01 * exact, "{disc} vs {exact}");
    // the keys survive the case text that checkpoints and summaries store
    let again = Case::parse(&c.to_toml(), Path::new("stored.toml")).unwrap();
    assert_eq!(again.file.probe, c.file.probe);
}
