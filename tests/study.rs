//! The study's numbers against mathematics: the Gaussian's exact ∇W = −(18/h²) r W, the bound of
//! ∇W ≈ −c r W per kernel, block symmetry, c(ζ) closed forms, lattice neighbour counts of the
//! sweeps, and the `study` command's output files.

use sphmoments::kernel::KernelKind;
use sphmoments::study::fit::{c_of_zeta, gradient_relation, line_fit};
use sphmoments::study::tables::{max_asymmetry, measured_delta};
use sphmoments::study::{Analysis, StudyOptions, analyse};
use std::sync::OnceLock;

fn analysis() -> &'static Analysis {
    static A: OnceLock<Analysis> = OnceLock::new();
    A.get_or_init(|| {
        analyse(&StudyOptions {
            progress: false,
            sweeps: true,
        })
        .unwrap()
    })
}

#[test]
fn gaussian_slope_is_18_with_unit_r2_on_every_arrangement() {
    let a = analysis();
    let mut checked = 0;
    for row in a.slopes.iter().filter(|r| r.kernel == KernelKind::Gaussian) {
        for (case, fit) in row
            .per_case
            .iter()
            .chain([&("all".to_string(), row.pooled)])
        {
            let s = fit.slope * row.h * row.h;
            assert!((s - 18.0).abs() < 18.0 * 1e-10, "{case} {}D: {s}", row.dim);
            assert!(1.0 - fit.r2 < 1e-10, "{case} {}D: R² = {}", row.dim, fit.r2);
            checked += 1;
        }
    }
    assert_eq!(checked, 2 * 8);
}

#[test]
fn every_particle_satisfies_the_gradient_relation_bound() {
    let a = analysis();
    for kind in KernelKind::ALL {
        let rel = gradient_relation(kind, 2);
        let measured = measured_delta(&a.runs, kind, &rel);
        assert!(
            measured <= rel.delta_star + 1e-12,
            "{}: measured {measured} > bound {}",
            kind.name(),
            rel.delta_star
        );
        if kind != KernelKind::Gaussian {
            // the bound is not vacuous: measured errors are a sizeable part of it
            assert!(measured > 0.05 * rel.delta_star, "{}", kind.name());
        }
    }
    assert!(gradient_relation(KernelKind::Gaussian, 3).delta_star < 1e-12);
}

#[test]
fn fitted_slopes_lie_in_the_range_of_c_zeta() {
    for row in &analysis().slopes {
        if row.kernel == KernelKind::Gaussian {
            continue;
        }
        let rel = gradient_relation(row.kernel, row.dim);
        // the weight r W of a pair vanishes at ζ → 1, so the slope lies between the smallest c
        // and c on the inner 90 % of the support
        let upper = (1..=900)
            .map(|i| c_of_zeta(row.kernel, i as f64 / 1000.0))
            .fold(0.0, f64::max);
        for (case, fit) in &row.per_case {
            let s = fit.slope * row.h * row.h;
            assert!(
                s >= rel.c_min && s <= upper,
                "{} {case}: {s} not in [{}, {upper}]",
                row.kernel.name(),
                rel.c_min
            );
            assert!(fit.r2 > 0.9, "{} {case}: R² {}", row.kernel.name(), fit.r2);
        }
    }
}

#[test]
fn c_of_zeta_matches_closed_forms() {
    // Wendland C2: c = 20 / ((1−ζ)(1+4ζ)), smallest at ζ = 3/8: 20 / 1.5625 = 12.8
    let wc2 = gradient_relation(KernelKind::WendlandC2, 2);
    assert!((wc2.c_min - 12.8).abs() < 1e-6);
    assert!((wc2.c_at_0 - 20.0).abs() < 1e-6);
    assert!((wc2.c_half - 20.0 / (0.5 * 3.0)).abs() < 1e-12);
    // Poly6: c = 6 / (1 − ζ²)
    assert!((c_of_zeta(KernelKind::Poly6, 0.5) - 8.0).abs() < 1e-12);
    // Gaussian: c ≡ 18 and c* = 18
    let g = gradient_relation(KernelKind::Gaussian, 2);
    assert!((g.c_star - 18.0).abs() < 1e-9 && (g.c_min - 18.0).abs() < 1e-9);
}

#[test]
fn line_fit_recovers_an_exact_line() {
    let pts: Vec<(f64, f64)> = (0..20).map(|i| (i as f64, 1.0 + 2.5 * i as f64)).collect();
    let f = line_fit(&pts);
    assert!((f.slope - 2.5).abs() < 1e-12 && (f.intercept - 1.0).abs() < 1e-12);
    assert!((f.r2 - 1.0).abs() < 1e-12);
    // a perpendicular cloud has no linear relation
    let cross = [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0)];
    assert!(line_fit(&cross).r2.abs() < 1e-12);
}

#[test]
fn lower_right_block_is_symmetric_to_rounding() {
    let a = analysis();
    assert!(max_asymmetry(&a.runs, 2) < 1e-14);
    assert!(max_asymmetry(&a.runs, 3) < 1e-14);
}

#[test]
fn sweeps_match_lattice_counts_and_removal_statistics() {
    let a = analysis();
    let res = a
        .sweeps
        .iter()
        .find(|s| s.stem == "sweep_h_over_dx")
        .unwrap();
    for (v, m) in res.values.iter().zip(&res.means) {
        // interior of a square lattice: N_h = #{(i, j) ≠ 0 : i² + j² < (h/dx)²}, ‖Σr‖ = 0
        let r = v.ceil() as i64;
        let exact = (-r..=r)
            .flat_map(|i| (-r..=r).map(move |j| (i, j)))
            .filter(|&(i, j)| (i, j) != (0, 0) && ((i * i + j * j) as f64) < v * v)
            .count() as f64;
        assert_eq!(m[0].2, exact, "h/dx = {v}");
        assert!(m[0].1 < 1e-12);
    }
    let rem = a.sweeps.iter().find(|s| s.stem == "sweep_removed").unwrap();
    let full = rem.means[0][0].2;
    for (f, m) in rem.values.iter().zip(&rem.means) {
        // each neighbour survives with probability ≈ 1 − f
        let expected = full * (1.0 - f);
        assert!(
            (m[0].2 - expected).abs() < 0.02 * full,
            "f = {f}: {}",
            m[0].2
        );
    }
}

#[test]
fn study_command_writes_every_figure_and_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sphmoments"))
        .args(["study", "--no-sweeps", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    for stem in [
        "fig1_entries_vs_sum_r",
        "fig1_entries_vs_n_h",
        "fig2_classes",
        "fig3_gradient_vs_position",
        "fig4_kernels",
    ] {
        assert!(
            report.contains(&format!("({stem}.png)")),
            "{stem} not in report"
        );
        let img = image::open(dir.path().join(format!("{stem}.png")))
            .unwrap()
            .to_rgb8();
        // the title band holds rendered text
        let dark = (0..img.width())
            .flat_map(|x| (0..30).map(move |y| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y)[0] < 100)
            .count();
        assert!(dark > 100, "{stem}: no title text");
        let svg = std::fs::read_to_string(dir.path().join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("Fig. "), "{stem}.svg has no title");
    }
    assert!(report.contains("| 2 | gaussian | 18.0200 | 18.0000 |"));
}

#[test]
fn run_into_gives_paths_relative_to_the_report_directory() {
    let dir = tempfile::tempdir().unwrap();
    let options = StudyOptions {
        progress: false,
        sweeps: false,
    };
    let section = sphmoments::study::run_into(dir.path(), "study", &options).unwrap();
    assert_eq!(section.figures.len(), 5);
    for (path, caption) in &section.figures {
        assert!(path.starts_with("study"), "{}", path.display());
        assert!(dir.path().join(path).is_file(), "{}", path.display());
        assert!(!caption.is_empty());
    }
}
