//! Refined particles with the resolution of their own spacing (`support_rule = "spacing"`):
//! after a split, h_a = κ (m_a/ρ_a)^{1/d} away from the transition (a daughter of a 2^D split has
//! half its parent's h), the field is graded (h_a ≥ h_b − s |r_ab| over neighbours), base
//! particles keep h₀ exactly; `wall_clearance` keeps refinement off the walls.

use sphmoments::case::Case;
use sphmoments::solver::adaptivity::{self, State};
use sphmoments::solver::{Solver, setup};
use std::path::Path;

/// A 2D tank at rest 2 m × 0.5 m (H/dx = 20, dx = 0.025 m, h₀ = 0.075 m) with a refined band
/// 1.2 m wide across the depth, adapted once after `every` steps; `extra` adds keys to
/// `[adaptivity]`.
fn refined(extra: &str) -> Solver<2> {
    let toml = format!(
        r#"version = 1
name = "support rule"
dimension = 2
[geometry]
tank = [2.0, 0.7]
column_min = [0.0, 0.0]
column_max = [2.0, 0.5]
walls = "no-slip"
[fluid]
rest_density = 1000.0
gravity = 9.81
speed_of_sound = 35.0
[discretization]
reference_length = 0.5
resolution = 20
kernel = "wendland-c2"
support_over_spacing = 3.0
[output]
end_time = 1.0
output_interval = 0.5
probe_interval = 0.01
moments = false
[scaling]
length = 0.5
time_factor = 1.0
[adaptivity]
version = 1
trigger = "region"
every = 5
region_min = [0.4, -1.0]
region_max = [1.6, 1.0]
finest_mass = 0.1
{extra}
"#
    );
    let case = Case::parse(&toml, Path::new("support_rule.toml")).unwrap();
    let mut s: Solver<2> = setup::solver(&case).unwrap();
    let ap = setup::adaptivity_params::<2>(&case).unwrap();
    let mut st = State::new(s.particles.len() as u32);
    while s.steps < ap.every {
        let dt = s.stable_dt();
        s.step(dt).unwrap();
    }
    adaptivity::adapt(&mut s, &ap, &mut st).unwrap();
    assert!(st.splits > 300, "{} splits", st.splits);
    s
}

#[test]
fn daughters_get_the_support_of_their_own_spacing_graded() {
    let slope = 0.2;
    let s = refined(r#"support_rule = "spacing""#);
    let p = &s.particles;
    let h0 = s.params.support_radius;
    let kappa = h0 / s.params.spacing;
    let fluid: Vec<usize> = (0..p.len()).filter(|&a| !p.is_wall[a]).collect();
    let base = 1000.0 * s.params.spacing.powi(2);
    let mut smallest = f64::INFINITY;
    for &a in &fluid {
        let h = p.support_radius[a];
        assert!(h <= h0, "h {h} above h0");
        if p.mass[a] >= base * (1.0 - 1e-9) {
            assert_eq!(h, h0, "a base particle keeps h0 exactly");
            continue;
        }
        // never below its own spacing's support …
        let own = kappa * (p.mass[a] / p.density[a]).sqrt();
        assert!(h >= own * (1.0 - 1e-12), "h {h} below {own}");
        smallest = smallest.min(h / own);
        // … and graded against every fluid neighbour within h0 (brute force)
        for &b in &fluid {
            let r = ((p.position[a][0] - p.position[b][0]).powi(2)
                + (p.position[a][1] - p.position[b][1]).powi(2))
            .sqrt();
            if b != a && r < 0.5 * (h + p.support_radius[b]) {
                let limit = p.support_radius[b] - slope * r;
                assert!(h >= limit - 1e-12, "h {h} < h_b − s r = {limit}");
            }
        }
    }
    // far from the transitions the daughters have their own spacing's h: half the parent's
    assert!(
        (smallest - 1.0).abs() < 1e-12,
        "smallest h / own {smallest}"
    );
    let h_min = p.support_range().0;
    assert!(
        (h_min / (0.5 * h0) - 1.0).abs() < 0.01,
        "smallest h {h_min} vs h0/2 = {}",
        0.5 * h0
    );
}

#[test]
fn the_parent_rule_keeps_alpha_times_the_parents_support() {
    let s = refined("");
    let p = &s.particles;
    let h0 = s.params.support_radius;
    let refined = (0..p.len()).filter(|&a| !p.is_wall[a] && p.refinement[a].level > 0);
    let hs: Vec<f64> = refined.map(|a| p.support_radius[a]).collect();
    assert!(!hs.is_empty());
    assert!(hs.iter().all(|&h| (h - 0.9 * h0).abs() < 1e-15));
}

#[test]
fn no_particle_is_refined_within_the_wall_clearance() {
    let (without, with) = (refined(""), refined("wall_clearance = 1.0"));
    let near_wall = |s: &Solver<2>| {
        let p = &s.particles;
        let h0 = s.params.support_radius;
        (0..p.len())
            .filter(|&a| {
                let x = p.position[a];
                !p.is_wall[a] && p.refinement[a].level > 0 && x[1].min(x[0]).min(2.0 - x[0]) < h0
            })
            .count()
    };
    assert!(near_wall(&without) > 20, "the band reaches the floor");
    assert_eq!(near_wall(&with), 0);
}

#[test]
fn the_interface_support_anchors_the_grading_next_to_base_and_wall_particles() {
    let slope = 0.2;
    let s = refined("support_rule = \"spacing\"\ninterface_support = 0.9");
    let p = &s.particles;
    let (h0, dx0) = (s.params.support_radius, s.params.spacing);
    let base = 1000.0 * dx0.powi(2);
    let fixed = |b: usize| p.is_wall[b] || p.mass[b] >= base * (1.0 - 1e-9);
    let dist = |a: usize, b: usize| {
        ((p.position[a][0] - p.position[b][0]).powi(2)
            + (p.position[a][1] - p.position[b][1]).powi(2))
        .sqrt()
    };
    let refined: Vec<usize> = (0..p.len()).filter(|&a| !fixed(a)).collect();
    let mut anchored = 0;
    for &a in &refined {
        let h = p.support_radius[a];
        // no refined particle above the anchor, none below its own spacing's support
        assert!(h <= 0.9 * h0, "h {h} above 0.9 h0");
        assert!(h >= 3.0 * (p.mass[a] / p.density[a]).sqrt() * (1.0 - 1e-12));
        let mut nearest_fixed = f64::INFINITY;
        for b in (0..p.len()).filter(|&b| b != a) {
            let r = dist(a, b);
            if r >= 0.5 * (h + p.support_radius[b]) {
                continue;
            }
            // graded (brute force): from the anchor at a base or wall neighbour, else from h_b
            let limit = if fixed(b) {
                nearest_fixed = nearest_fixed.min(r);
                0.9 * h0 - slope * (r - dx0).max(0.0)
            } else {
                p.support_radius[b] - slope * r
            };
            assert!(h >= limit - 1e-12, "h {h} < {limit}");
        }
        // within one base spacing of a base or wall particle: the anchor exactly
        if nearest_fixed <= dx0 {
            assert_eq!(h, 0.9 * h0);
            anchored += 1;
        }
    }
    assert!(
        anchored > 40,
        "{anchored} refined particles at the interfaces"
    );
    // inside the 1.2 m band the field still falls to the daughters' own h0/2
    let h_min = p.support_range().0;
    assert!(
        (h_min / (0.5 * h0) - 1.0).abs() < 0.01,
        "smallest h {h_min}"
    );
}
