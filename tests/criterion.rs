//! The adaptivity criterion on small instances of the evaluation's cases: the targets
//! (surface recall ≥ 0.98, interior FPR ≤ 1 % for at least one method), analytic values of the
//! pieces, and the API's error handling and determinism.

use sphmoments::criterion::{Params, SurfaceMethod, classify, marrone, paper};
use sphmoments::kernel::{Kernel, KernelKind};
use sphmoments::moments;
use sphmoments::study::criterion_evaluation::cases::{self, Arrangement, Shape};
use sphmoments::study::criterion_evaluation::{Config, Evaluated, Score};

fn small() -> Config {
    Config {
        size_2d: 24.0,
        size_3d: 14.0,
        ..Config::default()
    }
}

/// Lattice and jittered sets, every shape, h/dx ∈ {3, 4}: one method meets the target.
fn targets_met<const D: usize>(ratios: &[f64]) {
    let cfg = small();
    let lattices = [
        Arrangement::Cartesian,
        Arrangement::Hexagonal,
        Arrangement::Jitter10,
        Arrangement::Jitter25,
    ];
    for arrangement in lattices {
        for shape in Shape::ALL {
            for &ratio in ratios {
                let e = Evaluated::<D>::new(arrangement, shape, ratio, &cfg).unwrap();
                let ([p, m, _], _) = e.surface_scores(&Params::default()).unwrap();
                assert!(
                    p.n_positive > 0,
                    "{arrangement:?} {shape:?}: no surface particle"
                );
                assert!(
                    p.meets_target() || m.meets_target(),
                    "{D}D {arrangement:?} {shape:?} h/dx {ratio}: paper {p:?}, Marrone {m:?}"
                );
            }
        }
    }
}

#[test]
fn surface_targets_2d() {
    targets_met::<2>(&[3.0, 4.0]);
}

#[test]
fn surface_targets_3d() {
    targets_met::<3>(&[3.0]);
}

#[test]
fn both_methods_find_a_cartesian_block_exactly() {
    // h/dx = 2 too: on a flat-faced lattice both detectors mark exactly the outer layer
    let cfg = small();
    for ratio in [2.0, 3.0, 4.0] {
        let e = Evaluated::<2>::new(Arrangement::Cartesian, Shape::Block, ratio, &cfg).unwrap();
        let ([p, m, b], _) = e.surface_scores(&Params::default()).unwrap();
        for s in [p, m, b] {
            assert_eq!((s.recall, s.fpr), (1.0, 0.0), "h/dx {ratio}: {s:?}");
        }
    }
}

#[test]
fn thin_film_is_all_surface_for_the_paper_method() {
    // no particle has a full support: the reference falls back to the ideal value 1
    let cfg = small();
    let e = Evaluated::<2>::new(Arrangement::Cartesian, Shape::ThinFilm, 3.0, &cfg).unwrap();
    let c = classify(&e.case.positions, &e.diag, e.h, &Params::default()).unwrap();
    assert!(c.free_surface.iter().all(|&f| f));
    assert_eq!(c.stats.diagonal.count, 0);
    assert_eq!(c.stats.diagonal.median, 1.0);
}

#[test]
fn marrone_normal_points_out_of_a_block() {
    let pos = sphmoments::generators::cartesian::<2>(1.0, [20.0, 20.0]).unwrap();
    let k = Kernel::<2>::new(KernelKind::WendlandC2, 3.0).unwrap();
    let d = moments::compute(&pos, &vec![1.0; pos.len()], &k, false).unwrap();
    let idx = |x: f64, y: f64| pos.iter().position(|p| p[0] == x && p[1] == y).unwrap();
    // bottom edge, middle: n = (0, −1) by the mirror symmetry x → 20 − x (up to round-off)
    let n = marrone::normal::<2>(&d, idx(10.5, 0.5), 3.0).unwrap();
    assert!(n[0].abs() < 0.05 && (n[1] + 1.0).abs() < 1e-3, "{n:?}");
    // corner: along the diagonal by the symmetry x ↔ y
    let n = marrone::normal::<2>(&d, idx(0.5, 0.5), 3.0).unwrap();
    let s = -std::f64::consts::FRAC_1_SQRT_2;
    assert!((n[0] - s).abs() < 1e-9 && (n[1] - s).abs() < 1e-9, "{n:?}");
    // centre: symmetric neighbourhood, no normal
    assert!(marrone::normal::<2>(&d, idx(10.5, 10.5), 3.0).is_none());
}

#[test]
fn isolated_particles_are_surface() {
    let pos = vec![[0.0, 0.0], [10.0, 0.0]];
    let k = Kernel::<2>::new(KernelKind::WendlandC2, 1.0).unwrap();
    let d = moments::compute(&pos, &[1.0, 1.0], &k, false).unwrap();
    for method in [
        SurfaceMethod::Paper,
        SurfaceMethod::Marrone,
        SurfaceMethod::Both,
    ] {
        let p = Params {
            surface_method: method,
            ..Params::default()
        };
        let c = classify(&pos, &d, 1.0, &p).unwrap();
        assert_eq!(c.free_surface, vec![true, true], "{method:?}");
        assert_eq!(c.refine, vec![false, false]);
    }
}

#[test]
fn cut_imbalance_matches_the_half_ball() {
    // plane through the centre: 2D centroid 4h/(3π) of the half disk → e = 2/π;
    // 3D centroid 3h/8 of the half ball → e = (3/8)(4/3) = 1/2
    assert!((paper::cut_imbalance(0.5, 2) - 2.0 / std::f64::consts::PI).abs() < 1e-9);
    assert!((paper::cut_imbalance(0.5, 3) - 0.5).abs() < 1e-9);
    assert_eq!(paper::cut_imbalance(0.0, 2), 0.0);
    assert!(paper::cut_imbalance(0.1, 2) < paper::cut_imbalance(0.3, 2));
}

#[test]
fn perfect_lattices_have_nothing_to_refine() {
    let cfg = small();
    for shape in [Shape::Block, Shape::Ball, Shape::BlockWithHole] {
        for arrangement in [Arrangement::Cartesian, Arrangement::Hexagonal] {
            let e = Evaluated::<2>::new(arrangement, shape, 3.0, &cfg).unwrap();
            let c = classify(&e.case.positions, &e.diag, e.h, &Params::default()).unwrap();
            let refine = c.refine.iter().filter(|&&r| r).count();
            assert_eq!(refine, 0, "{arrangement:?} {shape:?}: {refine} refined");
        }
    }
}

#[test]
fn coarse_half_is_low_resolution() {
    for jitter in [0.0, 0.1] {
        let t = cases::two_resolution::<2>(32.0, jitter, 3).unwrap();
        let h = 4.0;
        let k = Kernel::<2>::new(KernelKind::WendlandC2, h).unwrap();
        let d = moments::compute(&t.case.positions, &t.case.volumes, &k, false).unwrap();
        let c = classify(&t.case.positions, &d, h, &Params::default()).unwrap();
        let s = Score::of(&c.low_resolution, |a| {
            (t.case.depth[a] > h && t.interface_distance[a] > h).then_some(t.coarse[a])
        });
        assert!(s.n_positive > 10 && s.n_negative > 10);
        assert!(s.meets_target(), "jitter {jitter}: {s:?}");
        // refine follows low resolution on the coarse half
        assert!(
            c.refine
                .iter()
                .zip(&c.low_resolution)
                .all(|(r, l)| !l || *r)
        );
    }
}

#[test]
fn jittered_patch_is_nonuniform_and_the_lattice_is_not() {
    let size = 32.0;
    let mut pos = sphmoments::generators::cartesian::<2>(1.0, [size, size]).unwrap();
    let inside = |p: &[f64; 2]| ((p[0] - 16.0).powi(2) + (p[1] - 16.0).powi(2)).sqrt();
    let ids: Vec<usize> = (0..pos.len()).filter(|&a| inside(&pos[a]) < 8.0).collect();
    let mut moved: Vec<[f64; 2]> = ids.iter().map(|&a| pos[a]).collect();
    sphmoments::generators::jitter(&mut moved, 0.25, 5);
    for (&a, p) in ids.iter().zip(moved) {
        pos[a] = p;
    }
    let h = 3.0;
    let k = Kernel::<2>::new(KernelKind::WendlandC2, h).unwrap();
    let d = moments::compute(&pos, &vec![1.0; pos.len()], &k, false).unwrap();
    let c = classify(&pos, &d, h, &Params::default()).unwrap();
    let s = Score::of(&c.nonuniform, |a| {
        let depth = pos[a]
            .iter()
            .map(|x| x.min(size - x))
            .fold(f64::INFINITY, f64::min);
        let r = inside(&pos[a]);
        if depth <= h || (r > 8.0 - h && r < 8.0 + h) {
            None
        } else {
            Some(r < 8.0)
        }
    });
    assert!(s.recall > 0.3 && s.fpr <= 0.01, "{s:?}");
}

#[test]
fn classification_is_independent_of_thread_count() {
    let cfg = small();
    let e = Evaluated::<3>::new(Arrangement::Jitter25, Shape::Ball, 3.0, &cfg).unwrap();
    let p = Params {
        surface_method: SurfaceMethod::Both,
        ..Params::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| classify(&e.case.positions, &e.diag, e.h, &p).unwrap())
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let pos = vec![[0.0, 0.0], [0.5, 0.0]];
    let k = Kernel::<2>::new(KernelKind::WendlandC2, 1.0).unwrap();
    let d = moments::compute(&pos, &[1.0, 1.0], &k, false).unwrap();
    assert!(classify(&pos[..1], &d, 1.0, &Params::default()).is_err());
    assert!(classify(&pos, &d, -1.0, &Params::default()).is_err());
    let bad = Params {
        marrone_lambda_isolated: 0.9,
        marrone_lambda_candidate: 0.5,
        ..Params::default()
    };
    assert!(classify(&pos, &d, 1.0, &bad).is_err());
    let bad = Params {
        surface_drop: f64::NAN,
        ..Params::default()
    };
    assert!(classify(&pos, &d, 1.0, &bad).is_err());
    for margin in [-0.1, 1.5, f64::NAN] {
        let bad = Params {
            coarsen_margin: margin,
            ..Params::default()
        };
        assert!(classify(&pos, &d, 1.0, &bad).is_err(), "margin {margin}");
    }
}

#[test]
fn generated_sets_have_the_stated_spacing() {
    // one particle per dx^d: count in a block ≈ its volume
    for arrangement in [Arrangement::Hexagonal, Arrangement::PoissonDisk] {
        let c = cases::generate::<2>(arrangement, Shape::Block, 30.0, 1).unwrap();
        let n = c.positions.len() as f64 * c.dx * c.dx;
        assert!((n / 900.0 - 1.0).abs() < 0.08, "{arrangement:?}: {n}");
        let c = cases::generate::<3>(arrangement, Shape::Block, 12.0, 1).unwrap();
        let n = c.positions.len() as f64 * c.dx.powi(3);
        assert!((n / 1728.0 - 1.0).abs() < 0.15, "{arrangement:?}: {n}");
    }
    // Poisson-disk: no two points closer than the minimum distance 0.85
    let p = sphmoments::generators::poisson_disk::<2>([0.0; 2], [20.0, 20.0], 0.85, 9)
        .unwrap()
        .positions;
    let nl = sphmoments::neighbors::brute_force(&p, 0.85);
    assert_eq!(nl.n_pairs(), 0);
    // nearly maximal: almost no point of the box is farther than r from every sample
    let probes: Vec<[f64; 2]> = (0..100 * 100)
        .map(|k| [(k % 100) as f64 * 0.2 + 0.1, (k / 100) as f64 * 0.2 + 0.1])
        .collect();
    let uncovered = probes
        .iter()
        .filter(|q| {
            p.iter()
                .all(|s| (s[0] - q[0]).powi(2) + (s[1] - q[1]).powi(2) >= 0.85 * 0.85)
        })
        .count();
    assert!(uncovered < 100, "{uncovered} of 10000 probes uncovered");
}

#[test]
fn both_methods_find_a_cartesian_cube_exactly_and_normals_point_out() {
    let cfg = small();
    for ratio in [2.0, 3.0] {
        let e = Evaluated::<3>::new(Arrangement::Cartesian, Shape::Block, ratio, &cfg).unwrap();
        let ([p, m, _], _) = e.surface_scores(&Params::default()).unwrap();
        for s in [p, m] {
            assert_eq!((s.recall, s.fpr), (1.0, 0.0), "h/dx {ratio}: {s:?}");
        }
    }
    // the normal of the centre of the bottom face is −z (mirror symmetry in x and y)
    let pos = sphmoments::generators::cartesian::<3>(1.0, [9.0, 9.0, 9.0]).unwrap();
    let k = Kernel::<3>::new(KernelKind::WendlandC2, 3.0).unwrap();
    let d = moments::compute(&pos, &vec![1.0; pos.len()], &k, false).unwrap();
    let a = pos.iter().position(|p| *p == [4.5, 4.5, 0.5]).unwrap();
    let n = marrone::normal::<3>(&d, a, 3.0).unwrap();
    assert!(
        n[0].abs() < 1e-6 && n[1].abs() < 1e-6 && (n[2] + 1.0).abs() < 1e-9,
        "{n:?}"
    );
}

#[test]
fn paper_flag_is_its_score_above_the_drop() {
    let cfg = small();
    let e = Evaluated::<2>::new(Arrangement::Jitter25, Shape::Ball, 3.0, &cfg).unwrap();
    let c = classify(&e.case.positions, &e.diag, e.h, &Params::default()).unwrap();
    for (f, s) in c.free_surface.iter().zip(&c.surface_score) {
        assert_eq!(*f, *s > 0.2, "score {s}");
    }
    // the reference is the bulk median of D, close to the continuum value 1
    assert!(
        (c.stats.diagonal.median - 1.0).abs() < 0.1,
        "{:?}",
        c.stats.diagonal
    );
}

/// Every particle that is free surface, low resolution, non-uniform or refined is not coarsen.
fn coarsen_excludes_the_other_flags(c: &sphmoments::criterion::Classification, what: &str) {
    for a in 0..c.coarsen.len() {
        if c.coarsen[a] {
            assert!(
                !(c.free_surface[a] || c.low_resolution[a] || c.nonuniform[a] || c.refine[a]),
                "{what}: particle {a} is coarsen and flagged"
            );
        }
    }
}

#[test]
fn perfect_lattices_coarsen_the_interior_and_never_the_surface() {
    let cfg = small();
    let sets_2d = [Shape::Block, Shape::Ball, Shape::BlockWithHole]
        .into_iter()
        .flat_map(|s| [(Arrangement::Cartesian, s), (Arrangement::Hexagonal, s)]);
    for (arrangement, shape) in sets_2d {
        for ratio in [2.0, 3.0, 4.0] {
            let e = Evaluated::<2>::new(arrangement, shape, ratio, &cfg).unwrap();
            let c = classify(&e.case.positions, &e.diag, e.h, &Params::default()).unwrap();
            let what = format!("{arrangement:?} {shape:?} h/dx {ratio}");
            check_lattice_coarsen(&c, &e.case.depth, e.h, shape == Shape::Block, &what);
        }
    }
    let e = Evaluated::<3>::new(Arrangement::Cartesian, Shape::Block, 3.0, &cfg).unwrap();
    let c = classify(&e.case.positions, &e.diag, e.h, &Params::default()).unwrap();
    check_lattice_coarsen(&c, &e.case.depth, e.h, true, "3D cartesian block");
}

fn check_lattice_coarsen(
    c: &sphmoments::criterion::Classification,
    depth: &[f64],
    h: f64,
    flat: bool,
    what: &str,
) {
    let interior: Vec<usize> = (0..depth.len()).filter(|&a| depth[a] > h).collect();
    assert!(!interior.is_empty(), "{what}: no interior");
    for &a in &interior {
        assert!(c.coarsen[a], "{what}: interior particle {a} not coarsen");
    }
    for a in 0..depth.len() {
        assert!(
            !(c.free_surface[a] && c.coarsen[a]),
            "{what}: surface {a} coarsen"
        );
        // a flat-faced block: the outermost layer is exactly the surface
        if flat && depth[a] < 1.0 {
            assert!(!c.coarsen[a], "{what}: outer layer {a} coarsen");
        }
    }
    coarsen_excludes_the_other_flags(c, what);
}

#[test]
fn flagged_particles_are_never_coarsen() {
    let methods = [
        SurfaceMethod::Paper,
        SurfaceMethod::Marrone,
        SurfaceMethod::Both,
    ];
    // two resolutions: the coarse half is low resolution, the fine half coarsen
    for jitter in [0.0, 0.1] {
        let t = cases::two_resolution::<2>(32.0, jitter, 3).unwrap();
        let h = 4.0;
        let k = Kernel::<2>::new(KernelKind::WendlandC2, h).unwrap();
        let d = moments::compute(&t.case.positions, &t.case.volumes, &k, false).unwrap();
        for method in methods {
            let p = Params {
                surface_method: method,
                ..Params::default()
            };
            let c = classify(&t.case.positions, &d, h, &p).unwrap();
            let what = format!("two resolutions, jitter {jitter}, {method:?}");
            assert!(c.low_resolution.iter().any(|&l| l), "{what}");
            assert!(c.coarsen.iter().any(|&x| x), "{what}: nothing coarsen");
            coarsen_excludes_the_other_flags(&c, &what);
        }
    }
    // jittered and Poisson-disk sets, 2D and 3D
    let cfg = small();
    for arrangement in [
        Arrangement::Jitter10,
        Arrangement::Jitter25,
        Arrangement::PoissonDisk,
    ] {
        for method in methods {
            let p = Params {
                surface_method: method,
                ..Params::default()
            };
            let e = Evaluated::<2>::new(arrangement, Shape::Ball, 3.0, &cfg).unwrap();
            let c = classify(&e.case.positions, &e.diag, e.h, &p).unwrap();
            coarsen_excludes_the_other_flags(&c, &format!("2D {arrangement:?} {method:?}"));
            let e = Evaluated::<3>::new(arrangement, Shape::Block, 3.0, &cfg).unwrap();
            let c = classify(&e.case.positions, &e.diag, e.h, &p).unwrap();
            coarsen_excludes_the_other_flags(&c, &format!("3D {arrangement:?} {method:?}"));
        }
    }
}

#[test]
fn coarsen_is_a_strict_subset_of_neither_refined_nor_surface() {
    // a Cartesian block with a mildly jittered (0.1 dx) central ball: the ball's particles
    // spread over the band between the margin and the non-uniformity threshold
    let size = 32.0;
    let mut pos = sphmoments::generators::cartesian::<2>(1.0, [size, size]).unwrap();
    let r = |p: &[f64; 2]| ((p[0] - 16.0).powi(2) + (p[1] - 16.0).powi(2)).sqrt();
    let ids: Vec<usize> = (0..pos.len()).filter(|&a| r(&pos[a]) < 8.0).collect();
    let mut moved: Vec<[f64; 2]> = ids.iter().map(|&a| pos[a]).collect();
    sphmoments::generators::jitter(&mut moved, 0.1, 7);
    for (&a, p) in ids.iter().zip(moved) {
        pos[a] = p;
    }
    let h = 3.0;
    let k = Kernel::<2>::new(KernelKind::WendlandC2, h).unwrap();
    let d = moments::compute(&pos, &vec![1.0; pos.len()], &k, false).unwrap();
    let params = Params::default();
    let c = classify(&pos, &d, h, &params).unwrap();
    coarsen_excludes_the_other_flags(&c, "jittered ball");
    let calm: Vec<bool> = (0..pos.len())
        .map(|a| !c.refine[a] && !c.free_surface[a])
        .collect();
    // the rule, particle by particle, from the statistics classify reports
    let x = paper::excess_imbalance(&d, h, c.stats.n_h.median);
    let s = c.stats.imbalance;
    let x_cut = params
        .nonuniform_floor
        .max(s.median + params.nonuniform_sigmas * s.spread);
    let m = params.coarsen_margin;
    for a in 0..pos.len() {
        let inside = c.low_resolution_score[a] < m * params.resolution_drop
            && x[a] - s.median < m * (x_cut - s.median);
        assert_eq!(c.coarsen[a], calm[a] && inside, "particle {a}");
    }
    // strict: deep inside the jittered ball some calm particles are not coarsen …
    let deep_in_ball = |a: usize| r(&pos[a]) < 8.0 - h;
    let dead_band = (0..pos.len())
        .filter(|&a| deep_in_ball(a) && calm[a] && !c.coarsen[a])
        .count();
    let coarse_in_ball = (0..pos.len())
        .filter(|&a| deep_in_ball(a) && c.coarsen[a])
        .count();
    assert!(
        dead_band > 0 && coarse_in_ball > 0,
        "dead band {dead_band}, coarsen {coarse_in_ball}"
    );
    // … and with the full margin every calm particle is coarsen
    let full = Params {
        coarsen_margin: 1.0,
        ..params
    };
    let c1 = classify(&pos, &d, h, &full).unwrap();
    assert_eq!(c1.coarsen, calm);
    assert_eq!(c1.refine, c.refine);
}
