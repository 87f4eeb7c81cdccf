//! Resolution levels whose zones the flow places (`trigger = "criterion"`, `"criterion-or-surface"`,
//! `"vorticity"`): the zone of a tank at rest is its free-surface band and nothing deep; the zones
//! of a collapsing column move while the mass books close; the run is bitwise on one and two
//! threads and across a resume.

use sphmoments::case::Case;
use sphmoments::solver::levels::{Levels, build};
use sphmoments::solver::{RunOptions, RunStatus, driver, output, run_case};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `file` (in cases/) with its `[adaptivity]` section replaced by `adaptivity`, at H/dx
/// `resolution`, to `end` (s) with outputs every `interval` (s).
fn with_adaptivity(file: &str, adaptivity: &str, resolution: f64, end: f64, interval: f64) -> Case {
    let path = root().join("cases").join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let cut = text.find("[adaptivity]").unwrap();
    let text = format!("{}{adaptivity}", &text[..cut]);
    Case::parse(&text, &path)
        .unwrap()
        .with_overrides(Some(resolution), Some(end), Some(interval))
        .unwrap()
}

const PLACED: &str = r#"[adaptivity]
version = 1
method = "levels"
trigger = "TRIGGER"
every = 10
"#;

fn placed(trigger: &str) -> String {
    PLACED.replace("TRIGGER", trigger)
}

/// The 2D tank at rest (H = 0.5 m), H/dx = 10.
fn tank(trigger: &str, end: f64) -> Case {
    with_adaptivity(
        "hydrostatic_tank_2d_levels.toml",
        &placed(trigger),
        10.0,
        end,
        0.025,
    )
}

/// The Colagrossi column (H = 0.6 m) at H/dx = 10, up to two levels (vorticity zones where
/// |ω| h / √(gH) > 0.2: at this resolution the collapse stays below the default 0.5).
fn collapse(trigger: &str, end: f64) -> Case {
    let extra = if trigger == "vorticity" {
        "vorticity_threshold = 0.2\n"
    } else {
        ""
    };
    with_adaptivity(
        "dambreak_colagrossi_2d_levels.toml",
        &format!("{}max_level = 2\n{extra}", placed(trigger)),
        10.0,
        end,
        0.025,
    )
}

#[test]
fn the_zone_of_a_tank_at_rest_is_its_surface_band() {
    let c = tank("criterion-or-surface", 0.05);
    let mut lv = build::levels::<2>(&c).unwrap();
    // the placement at t = 0 made the zone from the base level's surface flags
    let base = &lv.levels[0].solver;
    let diag = output::diagnostics(&base.particles, base.kernel()).unwrap();
    let flags =
        output::criterion_flags(&base.particles, &diag, base.params.support_radius).unwrap();
    let p = &base.particles;
    let surface: Vec<[f64; 2]> = (0..p.len())
        .filter(|&a| flags.surface[a] != 0)
        .map(|a| p.position[a])
        .collect();
    assert!(surface.len() >= 10, "{} surface particles", surface.len());
    let zone = &lv.zones.zones[0];
    for x in &surface {
        assert!(
            zone.contains(x),
            "surface particle at {x:?} outside the zone"
        );
    }
    // every block lies within h + u_max Δt (u = 0 at rest) of a flagged particle: with the
    // block's diagonal and the minimum box size, no deeper than this below the surface
    let (h, dx) = (base.params.support_radius, base.params.spacing);
    let placer = lv.placer.as_ref().unwrap();
    let lowest_flag = surface.iter().map(|x| x[1]).fold(f64::INFINITY, f64::min);
    let reach = h + placer.spec.block * 2f64.sqrt() + placer.spec.min_box;
    for b in &zone.boxes {
        assert!(b.min[1] >= lowest_flag - reach - 1e-12, "{b:?}");
    }
    // the deep bulk is not refined
    assert!(!zone.contains(&[0.5, 0.5 * (lowest_flag - reach)]));
    assert!(
        lowest_flag > 0.5 - 3.0 * dx,
        "lowest surface flag at {lowest_flag}"
    );
    // the zone holds at rest, and the books close
    let before = lv.zones.clone();
    let t_end = 0.05;
    while lv.time() < t_end {
        let dt = lv.stable_dt();
        assert!(lv.step(dt).unwrap().is_empty());
    }
    assert!(lv.placer.as_ref().unwrap().history.len() >= 4);
    assert_eq!(lv.zones, before, "a tank at rest moves its zone");
    assert!(lv.n_active(1) > 0);
    let m = lv.active_mass();
    assert!(lv.books.residual(m) <= 1e-12, "{:e}", lv.books.residual(m));
}

#[test]
fn the_paper_criterion_leaves_a_tank_at_rest_almost_unrefined() {
    // `criterion`: the refine flag (low resolution, non-uniform), never the surface itself; a
    // lattice at rest has neither but at its corners
    let lv = build::levels::<2>(&tank("criterion", 0.01)).unwrap();
    let (n0, n1) = (lv.n_active(0), lv.n_active(1));
    assert!(n1 * 10 < n0, "{n1} of {n0} on level 1");
}

/// Step `lv` to `t_end` (s), checking the books at every step; returns the zone measures of
/// level 1 at its placements.
fn run_checking_books(lv: &mut Levels<2>, t_end: f64) -> Vec<f64> {
    while lv.time() < t_end {
        let dt = lv.stable_dt();
        lv.step(dt).unwrap();
        let m = lv.active_mass();
        assert!(
            lv.books.residual(m) <= 1e-12,
            "t = {}: books off by {:e}",
            lv.time(),
            lv.books.residual(m)
        );
    }
    let placer = lv.placer.as_ref().unwrap();
    placer
        .history
        .iter()
        .filter(|r| r.level == 1)
        .map(|r| r.measure)
        .collect()
}

#[test]
fn placed_zones_move_with_a_collapsing_column_and_the_books_close() {
    for trigger in ["criterion-or-surface", "vorticity"] {
        let mut lv = build::levels::<2>(&collapse(trigger, 0.3)).unwrap();
        let measures = run_checking_books(&mut lv, 0.3);
        assert!(
            measures.len() >= 20,
            "{trigger}: {} placements",
            measures.len()
        );
        let changes = measures.windows(2).filter(|w| w[0] != w[1]).count();
        assert!(
            changes >= 3,
            "{trigger}: the zone moved {changes} times: {measures:?}"
        );
        assert!(
            measures.iter().any(|&m| m > 0.0),
            "{trigger}: never refined"
        );
        // level 2 nests in level 1: every block of level 2 has its centre in level 1's zone
        let placer = lv.placer.as_ref().unwrap();
        let b = placer.spec.block;
        for c in placer.blocks[1].keys() {
            let centre = [(c[0] as f64 + 0.5) * b, (c[1] as f64 + 0.5) * b];
            assert!(lv.zones.inside(1, &centre), "{trigger}: block {c:?}");
        }
        let stats: Vec<_> = lv.levels.iter().map(|l| l.stats).collect();
        // families come and go
        assert!(stats[1].created > 0, "{trigger}: {stats:?}");
        assert!(
            stats[1..].iter().any(|s| s.removed > 0),
            "{trigger}: {stats:?}"
        );
    }
}

#[test]
fn placed_zones_agree_bit_for_bit_on_one_and_two_threads() {
    let c = collapse("criterion-or-surface", 0.1);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut lv = build::levels::<2>(&c).unwrap();
            while lv.time() < 0.1 {
                let dt = lv.stable_dt();
                lv.step(dt).unwrap();
            }
            let zones = lv.zones.clone();
            let particles: Vec<_> = lv.levels.into_iter().map(|l| l.solver.particles).collect();
            (zones, particles)
        })
    };
    let (one, two) = (run(1), run(2));
    assert!(one.0 == two.0, "zones differ");
    assert!(one.1 == two.1, "particles differ");
}

fn options(out: &Path) -> RunOptions {
    RunOptions {
        out: out.to_path_buf(),
        ..Default::default()
    }
}

#[test]
fn a_resumed_run_with_placed_zones_is_bitwise_the_uninterrupted_run() {
    let end = 0.1;
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("straight"), dir.path().join("resumed"));
    let s = run_case(&collapse("criterion-or-surface", end), &options(&a)).unwrap();
    assert_eq!(s.status, RunStatus::Completed);
    run_case(&collapse("criterion-or-surface", 0.5 * end), &options(&b)).unwrap();
    let r = driver::resume(&b, Some(end), &options(&b)).unwrap();
    assert_eq!((r.steps, r.time), (s.steps, s.time));
    let (ls, lr) = (s.levels.unwrap(), r.levels.unwrap());
    assert_eq!(ls.books, lr.books);
    assert_eq!(ls.placements, lr.placements);
    assert!(ls.placements >= 8, "{} placements", ls.placements);
    for name in [
        "probes.csv",
        "zones.csv",
        "snapshot_0004.vtu",
        "checkpoint.bin",
    ] {
        let (x, y) = (std::fs::read(a.join(name)), std::fs::read(b.join(name)));
        assert!(
            x.is_ok() && x.as_ref().ok() == y.as_ref().ok(),
            "{name} differs between the uninterrupted and the resumed run"
        );
    }
    let zones = std::fs::read_to_string(a.join("zones.csv")).unwrap();
    assert!(zones.starts_with("time,level,flagged,blocks,boxes,measure\n"));
    assert_eq!(zones.lines().count() as u64, 1 + 2 * ls.placements);
}

#[test]
fn a_fixed_zone_checkpoint_does_not_resume_a_placed_case() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fixed");
    let fixed = Case::load(&root().join("cases/hydrostatic_tank_2d_levels.toml"))
        .unwrap()
        .with_overrides(Some(10.0), Some(0.025), Some(0.025))
        .unwrap();
    run_case(&fixed, &options(&out)).unwrap();
    let resume = RunOptions {
        resume: true,
        ..options(&out)
    };
    let err = run_case(&tank("criterion-or-surface", 0.05), &resume)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        err.contains("the checkpoint has fixed zones, the case places them"),
        "{err}"
    );
}
