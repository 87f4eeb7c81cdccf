//! Particle arrangements and modifiers: each checked against its defining property by brute
//! force (minimum distances, counts, shapes, boundary distances), and the `generate` command.

use sphmoments::generators::{
    LatticeKind, ParticleSet, Shape, jittered, lattice, poisson_disk, two_resolution,
};

fn dist<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    (0..D).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

/// Smallest pairwise distance, O(N²).
fn min_pair_distance<const D: usize>(p: &[[f64; D]]) -> f64 {
    let mut m = f64::INFINITY;
    for i in 0..p.len() {
        for j in 0..i {
            m = m.min(dist(&p[i], &p[j]));
        }
    }
    m
}

fn inside_box<const D: usize>(p: &[f64; D], lo: &[f64; D], hi: &[f64; D]) -> bool {
    (0..D).all(|k| p[k] >= lo[k] && p[k] < hi[k])
}

#[test]
fn poisson_disk_respects_min_distance_and_covers_the_box_2d() {
    let (lo, hi, r) = ([0.0, 0.0], [1.0, 0.7], 0.03);
    let set = poisson_disk::<2>(lo, hi, r, 11).unwrap();
    assert!(set.len() > 100);
    assert!(min_pair_distance(&set.positions) >= r);
    assert!(set.positions.iter().all(|p| inside_box(p, &lo, &hi)));
    // Bridson's sets are maximal in practice: every probe point is within 2r of a sample
    for i in 0..50 {
        for j in 0..35 {
            let q = [(i as f64 + 0.5) / 50.0, 0.7 * (j as f64 + 0.5) / 35.0];
            let near = set.positions.iter().any(|p| dist(p, &q) < 2.0 * r);
            assert!(near, "void at {q:?}");
        }
    }
    // volumes tile the box
    let total: f64 = set.volumes.iter().sum();
    assert!((total - 0.7).abs() < 1e-12);
}

#[test]
fn poisson_disk_respects_min_distance_3d_and_is_seeded() {
    let (lo, hi, r) = ([0.0; 3], [0.4, 0.3, 0.3], 0.04);
    let a = poisson_disk::<3>(lo, hi, r, 5).unwrap();
    assert!(min_pair_distance(&a.positions) >= r);
    assert!(a.positions.iter().all(|p| inside_box(p, &lo, &hi)));
    let b = poisson_disk::<3>(lo, hi, r, 5).unwrap();
    assert_eq!(a, b);
    let c = poisson_disk::<3>(lo, hi, r, 6).unwrap();
    assert_ne!(a.positions, c.positions);
}

#[test]
fn cartesian_count_spacing_and_boundary_distance() {
    let set = lattice::<3>(LatticeKind::Cartesian, 0.1, [0.0; 3], [1.0, 0.5, 0.3]).unwrap();
    assert_eq!(set.len(), 10 * 5 * 3);
    assert!((min_pair_distance(&set.positions) - 0.1).abs() < 1e-12);
    let d = set.boundary_distance.as_ref().unwrap();
    for (p, &d) in set.positions.iter().zip(d) {
        let exact = (0..3)
            .map(|k| p[k].min([1.0, 0.5, 0.3][k] - p[k]))
            .fold(f64::INFINITY, f64::min);
        assert!((d - exact).abs() < 1e-12);
    }
    // the outer layer is dx/2 from the wall
    let min = d.iter().copied().fold(f64::INFINITY, f64::min);
    assert!((min - 0.05).abs() < 1e-12);
}

/// Neighbours of particle `a` at distance < `r`.
fn count_within<const D: usize>(p: &[[f64; D]], a: usize, r: f64) -> usize {
    (0..p.len())
        .filter(|&b| b != a && dist(&p[a], &p[b]) < r)
        .count()
}

/// The particle closest to the centre of the box.
fn central<const D: usize>(p: &[[f64; D]], c: [f64; D]) -> usize {
    (0..p.len())
        .min_by(|&a, &b| dist(&p[a], &c).total_cmp(&dist(&p[b], &c)))
        .unwrap()
}

#[test]
fn hexagonal_lattice_has_six_nearest_neighbours_at_dx() {
    let dx = 0.05;
    let set = lattice::<2>(LatticeKind::Hexagonal, dx, [0.0; 2], [1.0; 2]).unwrap();
    let p = &set.positions;
    assert!((min_pair_distance(p) - dx).abs() < 1e-12);
    let a = central(p, [0.5, 0.5]);
    assert_eq!(count_within(p, a, dx * 1.0001), 6);
    // second shell at √3·dx: 6 more
    assert_eq!(count_within(p, a, dx * 3f64.sqrt() * 1.0001), 12);
    // the Voronoi cell dx²√3/2 tiles the box up to one row/column
    let total: f64 = set.volumes.iter().sum();
    assert!((total - 1.0).abs() < 2.0 * dx, "{total}");
    assert!(lattice::<3>(LatticeKind::Hexagonal, dx, [0.0; 3], [1.0; 3]).is_err());
}

#[test]
fn fcc_lattice_has_twelve_nearest_neighbours_at_dx() {
    let dx = 0.1;
    let set = lattice::<3>(LatticeKind::Fcc, dx, [0.0; 3], [1.0; 3]).unwrap();
    let p = &set.positions;
    assert!((min_pair_distance(p) - dx).abs() < 1e-12);
    let a = central(p, [0.5; 3]);
    assert_eq!(count_within(p, a, dx * 1.0001), 12);
    // second shell at √2·dx (the cube side a): 6 more
    assert_eq!(count_within(p, a, dx * 2f64.sqrt() * 1.0001), 18);
    let total: f64 = set.volumes.iter().sum();
    assert!((total - 1.0).abs() < 0.2, "{total}");
    assert!(lattice::<2>(LatticeKind::Fcc, dx, [0.0; 2], [1.0; 2]).is_err());
}

#[test]
fn jitter_moves_each_coordinate_by_at_most_the_amplitude() {
    let dx = 0.1;
    let base = lattice::<2>(LatticeKind::Cartesian, dx, [0.0; 2], [1.0; 2]).unwrap();
    let set = jittered::<2>(LatticeKind::Cartesian, dx, [0.0; 2], [1.0; 2], 0.3, 4).unwrap();
    let mut max: f64 = 0.0;
    for (a, b) in base.positions.iter().zip(&set.positions) {
        for k in 0..2 {
            max = max.max((a[k] - b[k]).abs());
        }
    }
    assert!(max <= 0.3 * dx && max > 0.25 * dx, "{max}");
    assert!(jittered::<2>(LatticeKind::Cartesian, dx, [0.0; 2], [1.0; 2], 1.5, 4).is_err());
}

fn square(dx: f64) -> ParticleSet<2> {
    lattice::<2>(LatticeKind::Cartesian, dx, [0.0; 2], [1.0; 2]).unwrap()
}

#[test]
fn remove_fraction_deletes_the_right_count_and_keeps_a_subset() {
    let base = square(0.05);
    let mut set = base.clone();
    set.remove_fraction(0.1, 3).unwrap();
    assert_eq!(set.len(), 400 - 40);
    // the survivors are original particles, in their original order
    let mut j = 0;
    for p in &set.positions {
        while base.positions[j] != *p {
            j += 1;
        }
    }
    assert!(set.remove_fraction(1.0, 3).is_err());
}

#[test]
fn add_fraction_keeps_the_minimum_distance() {
    let mut set = square(0.05);
    set.add_fraction(0.05, 0.02, 8).unwrap();
    assert_eq!(set.len(), 420);
    let added = &set.positions[400..];
    for (i, a) in added.iter().enumerate() {
        assert!(inside_box(a, &[0.0; 2], &[1.0; 2]));
        for (j, b) in set.positions.iter().enumerate() {
            if j != 400 + i {
                assert!(dist(a, b) >= 0.02);
            }
        }
    }
    // no room: the lattice's largest gap is dx/√2
    assert!(square(0.05).add_fraction(0.05, 0.04, 8).is_err());
}

#[test]
fn perturb_region_moves_only_the_sub_box() {
    let base = square(0.05);
    let mut set = base.clone();
    let (lo, hi) = ([0.3, 0.3], [0.7, 0.6]);
    set.perturb_region(lo, hi, 0.02, 9).unwrap();
    assert_eq!(set.len(), base.len());
    let mut moved = 0;
    for (i, (a, b)) in base.positions.iter().zip(&set.positions).enumerate() {
        if inside_box(a, &lo, &hi) {
            assert!(inside_box(b, &lo, &hi));
            moved += (a != b) as usize;
            for (j, c) in set.positions.iter().enumerate() {
                assert!(j == i || dist(b, c) >= 0.02);
            }
        } else {
            assert_eq!(a, b);
        }
    }
    assert_eq!(moved, 8 * 6);
}

/// Brute-force distance from x to a boundary given as a dense sample of boundary points.
fn sampled_distance(x: &[f64; 2], boundary: &[[f64; 2]]) -> f64 {
    boundary
        .iter()
        .map(|b| dist(x, b))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn block_with_hole_is_the_shape_and_distances_match_brute_force() {
    let dx = 0.02;
    let mut set = square(dx);
    let (c, r) = ([0.4, 0.55], 0.2);
    set.keep(Shape::BlockWithHole {
        lo: [0.0; 2],
        hi: [1.0; 2],
        centre: c,
        radius: r,
    })
    .unwrap();
    let brute: usize = square(dx)
        .positions
        .iter()
        .filter(|p| dist(p, &c) > r)
        .count();
    assert_eq!(set.len(), brute);
    assert!(set.positions.iter().all(|p| dist(p, &c) > r));
    // boundary = box edges and the circle, sampled every 1e-4
    let n = 10_000;
    let mut boundary = Vec::new();
    for i in 0..=n {
        let t = i as f64 / n as f64;
        boundary.extend([[t, 0.0], [t, 1.0], [0.0, t], [1.0, t]]);
        let phi = 2.0 * std::f64::consts::PI * t;
        boundary.push([c[0] + r * phi.cos(), c[1] + r * phi.sin()]);
    }
    let d = set.boundary_distance.as_ref().unwrap();
    for i in (0..set.len()).step_by(37) {
        let exact = sampled_distance(&set.positions[i], &boundary);
        assert!((d[i] - exact).abs() < 1e-4, "{} vs {exact}", d[i]);
    }
}

#[test]
fn ball_and_plane_cuts_keep_exactly_the_inside() {
    let dx = 0.1;
    let base = lattice::<3>(LatticeKind::Cartesian, dx, [0.0; 3], [1.0; 3]).unwrap();
    let mut ball = base.clone();
    let (c, r) = ([0.5, 0.5, 0.5], 0.35);
    ball.keep(Shape::Ball {
        centre: c,
        radius: r,
    })
    .unwrap();
    let brute = base.positions.iter().filter(|p| dist(p, &c) < r).count();
    assert_eq!(ball.len(), brute);
    for (p, &d) in ball
        .positions
        .iter()
        .zip(ball.boundary_distance.as_ref().unwrap())
    {
        assert!((d - (r - dist(p, &c))).abs() < 1e-12);
    }
    let mut cut = base.clone();
    cut.keep(Shape::HalfSpace {
        point: [0.0, 0.0, 0.62],
        normal: [0.0, 0.0, 2.0],
    })
    .unwrap();
    assert_eq!(cut.len(), 10 * 10 * 6);
    for (p, &d) in cut
        .positions
        .iter()
        .zip(cut.boundary_distance.as_ref().unwrap())
    {
        let exact = (0..3)
            .map(|k| p[k].min(1.0 - p[k]))
            .fold(0.62 - p[2], f64::min);
        assert!((d - exact).abs() < 1e-12);
    }
    assert!(
        base.clone()
            .keep(Shape::Ball {
                centre: [5.0; 3],
                radius: 0.1
            })
            .is_err()
    );
}

#[test]
fn film_has_the_requested_number_of_layers() {
    let dx = 0.05;
    let mut set = square(dx);
    set.keep(Shape::film([0.0; 2], [1.0; 2], 1, 3, dx)).unwrap();
    let mut ys: Vec<f64> = set.positions.iter().map(|p| p[1]).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    assert_eq!(ys.len(), 3);
    assert_eq!(set.len(), 3 * 20);
    // the layers sit half a spacing inside the film's faces: the outer two at dx/2, the middle
    // one at 3dx/2 (in x the outer columns are dx/2 from the box, too)
    let d = set.boundary_distance.unwrap();
    for (p, &d) in set.positions.iter().zip(&d) {
        let to_faces = (p[1] - ys[0]).abs().min((p[1] - ys[2]).abs()) + 0.5 * dx;
        let exact = to_faces.min(p[0]).min(1.0 - p[0]);
        assert!((d - exact).abs() < 1e-12, "{d} vs {exact}");
    }
    let mut hex = lattice::<2>(LatticeKind::Hexagonal, dx, [0.0; 2], [1.0; 2]).unwrap();
    hex.keep(Shape::film(
        [0.0; 2],
        [1.0; 2],
        1,
        4,
        dx * 3f64.sqrt() / 2.0,
    ))
    .unwrap();
    let mut ys: Vec<f64> = hex.positions.iter().map(|p| p[1]).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    assert_eq!(ys.len(), 4);
}

#[test]
fn two_resolution_halves_have_their_spacings() {
    let (dx, dx2) = (0.05, 0.1);
    let set = two_resolution::<2>(LatticeKind::Cartesian, dx, dx2, [0.0; 2], [1.0; 2]).unwrap();
    assert_eq!(set.len(), 10 * 20 + 5 * 10);
    for (p, &s) in set.positions.iter().zip(&set.spacing) {
        assert_eq!(s, if p[0] < 0.5 { dx } else { dx2 });
    }
    let total: f64 = set.volumes.iter().sum();
    assert!((total - 1.0).abs() < 1e-12);
}

#[test]
fn invalid_parameters_are_errors() {
    assert!(lattice::<2>(LatticeKind::Cartesian, 0.0, [0.0; 2], [1.0; 2]).is_err());
    assert!(lattice::<2>(LatticeKind::Cartesian, 0.1, [0.0; 2], [-1.0, 1.0]).is_err());
    assert!(lattice::<2>(LatticeKind::Cartesian, 2.0, [0.0; 2], [1.0; 2]).is_err());
    assert!(lattice::<3>(LatticeKind::Cartesian, 1e-5, [0.0; 3], [1.0; 3]).is_err());
    assert!(poisson_disk::<2>([0.0; 2], [1.0; 2], f64::NAN, 1).is_err());
}

mod cli {
    use std::process::Command;

    fn generate(args: &[&str]) -> std::process::Output {
        Command::new(env!("CARGO_BIN_EXE_sphmoments"))
            .arg("generate")
            .args(args)
            .output()
            .unwrap()
    }

    #[test]
    fn same_seed_gives_the_same_bytes_and_another_seed_does_not() {
        let dir = tempfile::tempdir().unwrap();
        let f = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
        let common = [
            "poisson",
            "--dim",
            "2",
            "--dx",
            "0.05",
            "--extent",
            "1,0.5",
            "--free-surface",
            "hole:0.5,0.25:0.1",
            "--remove-fraction",
            "0.1",
            "--add-fraction",
            "0.02",
            "--add-min-dist",
            "0.01",
        ];
        for (name, seed) in [("a.csv", "3"), ("b.csv", "3"), ("c.csv", "4")] {
            let out = generate(&[&common[..], &["--seed", seed, "-o", &f(name)]].concat());
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let read = |n: &str| std::fs::read(f(n)).unwrap();
        assert_eq!(read("a.csv"), read("b.csv"));
        assert_ne!(read("a.csv"), read("c.csv"));
        // the file reads back as particles with volumes, none inside the hole
        let p =
            sphmoments::io::csv::read_particles::<2>(std::path::Path::new(&f("a.csv"))).unwrap();
        assert!(p.volumes.is_some());
        assert!(
            p.positions
                .iter()
                .all(|x| (x[0] - 0.5).hypot(x[1] - 0.25) > 0.1)
        );
    }

    #[test]
    fn lattice_file_has_the_lattice_count() {
        let dir = tempfile::tempdir().unwrap();
        let out_file = dir.path().join("c.csv");
        let o = out_file.to_str().unwrap();
        let out = generate(&[
            "cartesian",
            "--dim",
            "3",
            "--dx",
            "0.1",
            "--extent",
            "1,0.5,0.3",
            "-o",
            o,
        ]);
        assert!(out.status.success());
        let text = std::fs::read_to_string(&out_file).unwrap();
        assert_eq!(
            text.lines().next().unwrap(),
            "x,y,z,volume,spacing,boundary_distance"
        );
        assert_eq!(text.lines().count(), 1 + 150);
    }

    #[test]
    fn vtu_output_is_written_by_extension() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("c.vtu");
        let o = f.to_str().unwrap();
        let out = generate(&[
            "hexagonal",
            "--dim",
            "2",
            "--dx",
            "0.1",
            "--extent",
            "1,1",
            "-o",
            o,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&std::fs::read(&f).unwrap()).to_string();
        assert!(text.contains("UnstructuredGrid") && text.contains("boundary_distance"));
    }

    #[test]
    fn bad_input_exits_with_2_and_one_line() {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("x.csv");
        let c = csv.to_str().unwrap();
        let vtu = dir.path().join("x.xyz");
        let cases: Vec<Vec<&str>> = vec![
            vec![
                "fcc", "--dim", "2", "--dx", "0.1", "--extent", "1,1", "-o", c,
            ],
            vec![
                "cartesian",
                "--dim",
                "3",
                "--dx",
                "0.1",
                "--extent",
                "1,1",
                "-o",
                c,
            ],
            vec![
                "cartesian",
                "--dim",
                "2",
                "--dx",
                "-1",
                "--extent",
                "1,1",
                "-o",
                c,
            ],
            vec![
                "cartesian",
                "--dim",
                "2",
                "--dx",
                "0.1",
                "--extent",
                "1,1",
                "--free-surface",
                "cone:1:2",
                "-o",
                c,
            ],
            vec![
                "cartesian",
                "--dim",
                "2",
                "--dx",
                "0.1",
                "--extent",
                "1,1",
                "--remove-fraction",
                "1.5",
                "-o",
                c,
            ],
            vec![
                "cartesian",
                "--dim",
                "2",
                "--dx",
                "0.1",
                "--extent",
                "1,1",
                "-o",
                vtu.to_str().unwrap(),
            ],
        ];
        for args in cases {
            let out = generate(&args);
            assert_eq!(out.status.code(), Some(2), "{args:?}");
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(err.trim_end().lines().count(), 1, "{err}");
            assert!(err.starts_with("error: "), "{err}");
        }
        assert!(!csv.exists() && !vtu.exists());
    }
}

#[test]
fn spec_applies_modifiers_in_order_and_films_follow_the_lattice_layers() {
    use sphmoments::generators::{Arrangement, FreeSurface, Spec};
    let dx = 0.1;
    let mut spec = Spec::new(Arrangement::Lattice(LatticeKind::Fcc), dx, vec![1.0; 3], 1);
    spec.free_surface
        .push(FreeSurface::Film { axis: 2, layers: 3 });
    let set = spec.build::<3>().unwrap();
    let mut zs: Vec<f64> = set.positions.iter().map(|p| p[2]).collect();
    zs.sort_by(f64::total_cmp);
    zs.dedup();
    assert_eq!(zs.len(), 3);
    // two resolutions, jittered by a fraction of each particle's own spacing
    let mut spec = Spec::new(
        Arrangement::Jittered { fraction: 0.2 },
        0.05,
        vec![1.0; 2],
        2,
    );
    spec.two_resolution = Some(0.1);
    spec.remove_fraction = 0.1;
    let set = spec.build::<2>().unwrap();
    let base = two_resolution::<2>(LatticeKind::Cartesian, 0.05, 0.1, [0.0; 2], [1.0; 2]).unwrap();
    assert_eq!(
        set.len(),
        base.len() - (0.1 * base.len() as f64).round() as usize
    );
    assert_eq!(spec.build::<2>().unwrap(), set);
    // a dimension mismatch is an error, not a panic
    assert!(spec.build::<3>().is_err());
}
