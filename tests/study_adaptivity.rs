//! `study adaptivity`: the cost matching (budget of the controls, H/dx of the equal-cost run)
//! against exact power laws, and the whole study end to end at a tiny size.

use sphmoments::study::adaptivity::measures::Measures;
use sphmoments::study::adaptivity::{self, Flow, Options, Role, budget, equal_cost_resolution};

#[test]
fn equal_cost_resolution_inverts_a_power_law() {
    // cost = c r^3 exactly: the resolution of a given cost is recovered
    let cost = |r: f64| 7.0 * r.powi(3);
    let uniform = [(25.0, cost(25.0)), (50.0, cost(50.0)), (100.0, cost(100.0))];
    assert_eq!(equal_cost_resolution(&uniform, cost(33.0)), 33.0);
    assert_eq!(equal_cost_resolution(&uniform, cost(71.0)), 71.0);
    // below the range: the lowest pair's law
    assert_eq!(equal_cost_resolution(&uniform, cost(20.0)), 20.0);
}

#[test]
fn budget_gives_the_refined_fraction_of_the_mean_count() {
    // N̄ = N₀ (1 + 15 f) with every refined particle at m₀/16
    let m = Measures {
        fluid_start: 1000.0,
        steps: 10.0,
        fluid_particle_steps: 10.0 * 1000.0 * (1.0 + 15.0 * 0.05),
        ..Default::default()
    };
    assert!((budget(&m, 1.0 / 16.0) - 0.05).abs() < 1e-12);
}

#[test]
fn the_study_runs_end_to_end_and_reuses_completed_runs() {
    let dir = tempfile::tempdir().unwrap();
    let options = Options {
        flow: Flow::Colagrossi,
        base_resolution: 8.0,
        end_time: Some(2.7),
        progress: false,
    };
    let section = adaptivity::run_and_report(dir.path(), &options).unwrap();
    for f in [
        "report.md",
        "adaptivity_pareto.png",
        "adaptivity_front.png",
        "adaptivity_p1.png",
        "adaptivity_levels.png",
    ] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    assert!(section.markdown.contains("uniform H/dx = 32 (reference)"));
    assert!(section.markdown.contains("closes the gap cheaply"));
    assert!(section.markdown.contains("beats the physical peer"));
    let study = adaptivity::run(dir.path(), &options).unwrap();
    assert_eq!(study.runs.len(), 9);
    let reference = study.reference();
    assert_eq!(reference.role, Role::Uniform(32.0));
    for run in &study.runs {
        let m = &run.measures;
        assert!(
            m.front.iter().all(|z| z.is_some_and(|z| z > 1.9)),
            "{}",
            run.name
        );
        assert!(m.particle_steps > 0.0 && m.steps > 0.0, "{}", run.name);
    }
    // the adaptive runs refine, the uniform ones do not
    let fluid_max = |role: Role| study.find(|r| r == role).unwrap().measures.fluid_max;
    assert!(fluid_max(Role::Adaptive) > fluid_max(Role::Uniform(8.0)));
    let peer = study
        .find(|r| matches!(r, Role::Vorticity(_)))
        .unwrap()
        .measures
        .fluid_max;
    assert!(
        peer > fluid_max(Role::Uniform(8.0)),
        "the vorticity peer refines"
    );
    assert_eq!(
        fluid_max(Role::Uniform(16.0)),
        4.0 * fluid_max(Role::Uniform(8.0))
    );
    // the second call found every run complete: nothing was rerun (same wall times)
    let first = std::fs::read_to_string(dir.path().join("uniform_8/summary.json")).unwrap();
    adaptivity::run(dir.path(), &options).unwrap();
    let second = std::fs::read_to_string(dir.path().join("uniform_8/summary.json")).unwrap();
    assert_eq!(first, second);
}
