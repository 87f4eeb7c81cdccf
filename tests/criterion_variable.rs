//! The criterion on sets of mixed resolution (`criterion::classify_variable`): a lattice block
//! whose middle is refined exactly as the solver's lattice stencil does it (each particle of
//! spacing dx replaced by four of spacing dx/2 at (±dx/4, ±dx/4), support 0.9 h, a quarter of
//! the volume). The refined block is a perfect arrangement on both sides of the interface.

use sphmoments::criterion::{self, Params};
use sphmoments::kernel::KernelKind;
use sphmoments::moments;

struct Set {
    positions: Vec<[f64; 2]>,
    volumes: Vec<f64>,
    support: Vec<f64>,
    fine: Vec<bool>,
}

/// nx × ny lattice of spacing dx, h = 3 dx; columns i0..i1 of rows j0..j1 refined.
fn block(nx: usize, ny: usize, (i0, i1): (usize, usize), (j0, j1): (usize, usize)) -> Set {
    let (dx, h) = (0.01, 0.03);
    let mut s = Set {
        positions: vec![],
        volumes: vec![],
        support: vec![],
        fine: vec![],
    };
    for j in 0..ny {
        for i in 0..nx {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            if (i0..i1).contains(&i) && (j0..j1).contains(&j) {
                for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                    s.positions
                        .push([x[0] + sx * dx / 4.0, x[1] + sy * dx / 4.0]);
                    s.volumes.push(dx * dx / 4.0);
                    s.support.push(0.9 * h);
                    s.fine.push(true);
                }
            } else {
                s.positions.push(x);
                s.volumes.push(dx * dx);
                s.support.push(h);
                s.fine.push(false);
            }
        }
    }
    s
}

fn interior(x: &[f64; 2], lx: f64, ly: f64, margin: f64) -> bool {
    x[0] > margin && x[0] < lx - margin && x[1] > margin && x[1] < ly - margin
}

#[test]
fn a_refined_patch_in_a_lattice_is_not_flagged_with_per_particle_scales() {
    let s = block(40, 40, (14, 26), (14, 26));
    let diag = moments::compute_variable(
        &s.positions,
        &s.volumes,
        &s.support,
        KernelKind::WendlandC2,
        false,
    )
    .unwrap();
    assert!(diag.mean_offset.is_some());
    let p = Params::default();
    let var =
        criterion::classify_variable(&s.positions, &diag, &s.support, &s.volumes, &p).unwrap();
    // one h for all (the base h, the single-h criterion): the interface is taken for a flaw
    let one = criterion::classify(&s.positions, &diag, 0.03, &p).unwrap();
    let (lx, ly) = (0.4, 0.4);
    let inner: Vec<usize> = (0..s.positions.len())
        .filter(|&a| interior(&s.positions[a], lx, ly, 0.035))
        .collect();
    let refined_var = inner.iter().filter(|&&a| var.refine[a]).count();
    let refined_one = inner.iter().filter(|&&a| one.refine[a]).count();
    let surface_var = inner.iter().filter(|&&a| var.free_surface[a]).count();
    eprintln!(
        "interior {}: refine {refined_var} (per-particle scales) vs {refined_one} (one h), surface {surface_var}",
        inner.len()
    );
    assert_eq!(surface_var, 0, "no interior particle is surface");
    assert_eq!(
        refined_var, 0,
        "nothing inside a perfect two-level lattice is refined"
    );
    assert!(
        refined_one > 0,
        "the single-h criterion flags the interface (this test's reason to exist)"
    );
    // well inside each resolution, every particle is coarsen
    let deep_fine = (0..s.positions.len())
        .filter(|&a| s.fine[a] && interior(&s.positions[a], 0.26, 0.26, 0.14 + 0.035))
        .filter(|&a| s.positions[a][0] > 0.175 && s.positions[a][1] > 0.175);
    for a in deep_fine {
        assert!(
            var.coarsen[a],
            "fine particle {a} deep in the patch is coarsen"
        );
    }
    // the block's edges stay surface with per-particle scales
    let edge = (0..s.positions.len())
        .filter(|&a| !interior(&s.positions[a], lx, ly, 0.01))
        .collect::<Vec<_>>();
    assert!(edge.iter().all(|&a| var.free_surface[a]));
}

#[test]
fn a_coarse_patch_among_refined_particles_is_low_resolution() {
    // everything refined but a 16 × 16 square of base particles that keep the fine particles'
    // support radius: h/dx = 2.7 there against 5.4 around, a quarter of the neighbours
    let mut s = block(40, 40, (0, 40), (0, 40));
    let dx = 0.01;
    let mut keep: Vec<bool> = vec![true; s.positions.len()];
    let mut add = vec![];
    for (a, x) in s.positions.iter().enumerate() {
        let (i, j) = ((x[0] / dx) as usize, (x[1] / dx) as usize);
        if (12..28).contains(&i) && (12..28).contains(&j) {
            keep[a] = false;
            if (x[0] / dx).fract() < 0.5 && (x[1] / dx).fract() < 0.5 {
                add.push([(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx]);
            }
        }
    }
    let mut k = keep.iter();
    let mut t = Set {
        positions: vec![],
        volumes: vec![],
        support: vec![],
        fine: vec![],
    };
    for a in 0..s.positions.len() {
        if *k.next().unwrap() {
            t.positions.push(s.positions[a]);
            t.volumes.push(s.volumes[a]);
            t.support.push(s.support[a]);
            t.fine.push(true);
        }
    }
    for x in add {
        t.positions.push(x);
        t.volumes.push(dx * dx);
        t.support.push(0.027); // h/dx = 2.7 against 5.4 around it
        t.fine.push(false);
    }
    s = t;
    let diag = moments::compute_variable(
        &s.positions,
        &s.volumes,
        &s.support,
        KernelKind::WendlandC2,
        false,
    )
    .unwrap();
    let c = criterion::classify_variable(
        &s.positions,
        &diag,
        &s.support,
        &s.volumes,
        &Params::default(),
    )
    .unwrap();
    let coarse: Vec<usize> = (0..s.positions.len()).filter(|&a| !s.fine[a]).collect();
    assert_eq!(coarse.len(), 256);
    // those whose support lies inside the patch (more than h = 2.7 dx from its edge)
    let deep: Vec<usize> = coarse
        .iter()
        .copied()
        .filter(|&a| (0..2).all(|k| (s.positions[a][k] - 0.2).abs() < 0.08 - 0.027))
        .collect();
    assert_eq!(deep.len(), 100);
    assert!(deep.iter().all(|&a| c.low_resolution[a] && c.refine[a]));
    let far_fine = (0..s.positions.len())
        .filter(|&a| s.fine[a] && interior(&s.positions[a], 0.4, 0.4, 0.035))
        .filter(|&a| {
            let x = s.positions[a];
            (x[0] - 0.2).abs() > 0.11 || (x[1] - 0.2).abs() > 0.11
        });
    for a in far_fine {
        assert!(
            !c.refine[a],
            "fine particle {a} far from the patch is not refined"
        );
    }
}

#[test]
fn equal_scales_give_the_single_h_classification_bit_for_bit() {
    let s = block(30, 20, (0, 0), (0, 0));
    let kernel = sphmoments::kernel::Kernel::new(KernelKind::WendlandC2, 0.03).unwrap();
    let diag = moments::compute(&s.positions, &s.volumes, &kernel, false).unwrap();
    let p = Params::default();
    let a = criterion::classify(&s.positions, &diag, 0.03, &p).unwrap();
    let b = criterion::classify_variable(&s.positions, &diag, &s.support, &s.volumes, &p).unwrap();
    assert_eq!(a, b);
}

#[test]
fn bad_scales_are_errors() {
    let s = block(10, 10, (2, 5), (2, 5));
    let diag = moments::compute_variable(
        &s.positions,
        &s.volumes,
        &s.support,
        KernelKind::WendlandC2,
        false,
    )
    .unwrap();
    let p = Params::default();
    let short = &s.support[1..];
    assert!(criterion::classify_variable(&s.positions, &diag, short, &s.volumes, &p).is_err());
    let mut neg = s.volumes.clone();
    neg[3] = -1.0;
    assert!(criterion::classify_variable(&s.positions, &diag, &s.support, &neg, &p).is_err());
    let marrone = Params {
        surface_method: criterion::SurfaceMethod::Marrone,
        ..p
    };
    let e = criterion::classify_variable(&s.positions, &diag, &s.support, &s.volumes, &marrone)
        .unwrap_err();
    assert!(e.to_string().contains("one support radius"), "{e}");
}

#[test]
fn classify_with_per_particle_smoothing_lengths_does_not_flag_the_interface() {
    let s = block(40, 40, (14, 26), (14, 26));
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("two_level.csv");
    let mut text = String::from("x,y,volume,hs\n");
    for a in 0..s.positions.len() {
        let [x, y] = s.positions[a];
        text.push_str(&format!(
            "{x},{y},{},{}\n",
            s.volumes[a],
            s.support[a] / 2.0
        ));
    }
    std::fs::write(&input, text).unwrap();
    let out = dir.path().join("flags.csv");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sphmoments"))
        .args(["classify", "--dim", "2", "--smoothing-length-from", "hs"])
        .args(["--support-factor", "2", "-i"])
        .arg(&input)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(&out).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (x, y, refine) = (col("x"), col("y"), col("refine"));
    let mut interior = 0;
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
        if interior_point(v[x], v[y]) {
            interior += 1;
            assert_eq!(
                v[refine], 0.0,
                "interior particle at ({}, {}) refined",
                v[x], v[y]
            );
        }
    }
    assert!(interior > 1000);
}

fn interior_point(x: f64, y: f64) -> bool {
    interior(&[x, y], 0.4, 0.4, 0.035)
}
