//! `cargo bench --bench checkpoint`: saving and loading the checkpoints of real runs, the
//! postcard format (version 3) side by side with the hand-written one it replaced (version
//! 2, `solver::checkpoint_v2`). The states are those of short runs made first (untimed): SPHERIC
//! Test 2 (3D) at H/dx = 12 to 0.2 s, the Colagrossi dam break (2D) at its H/dx = 50 to
//! 0.124 s, and its levels case (base H/dx = 25) to 0.124 s. Each repeat saves and loads every
//! state in both formats, one after the other, so that both see the same machine (a repeat
//! times as many calls as take about 5 ms, the same for both); the table gives the medians
//! over the repeats of the time of one call, and the file sizes.
//!
//! `CHECKPOINT_BENCH_REPEATS` (default 15) sets the repeats, `CHECKPOINT_BENCH_DIR` the
//! directory the files are written to (default: a temporary one; a tmpfs such as /dev/shm
//! leaves out the disk).

use sphmoments::case::Case;
use sphmoments::solver::checkpoint::{self, Checkpoint};
use sphmoments::solver::checkpoint_v2;
use sphmoments::solver::levels_checkpoint::LevelsCheckpoint;
use sphmoments::solver::{RunOptions, run_case};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Saves the state to a path (`true`) or loads it from there (`false`).
type SaveOrLoad = Box<dyn Fn(&Path, bool)>;

/// A state in both formats.
struct Bench {
    name: &'static str,
    particles: usize,
    v2: SaveOrLoad,
    v3: SaveOrLoad,
}

fn case(file: &str, resolution: Option<f64>, end: f64, interval: f64) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(file);
    Case::load(&path)
        .and_then(|c| c.with_overrides(resolution, Some(end), Some(interval)))
        .expect("the case")
}

/// Run `case` into `dir/name` and return its checkpoint's path.
fn run(case: &Case, dir: &Path, name: &str) -> PathBuf {
    let out = dir.join(name);
    let options = RunOptions {
        out: out.clone(),
        ..Default::default()
    };
    run_case(case, &options).expect("the run");
    checkpoint::path_in(&out)
}

fn uniform<const D: usize>(name: &'static str, case: &Case, dir: &Path) -> Bench {
    let ck = Checkpoint::<D>::load(&run(case, dir, name)).expect("a checkpoint");
    let old = checkpoint_v2::Checkpoint::<D> {
        case_toml: ck.case_toml.to_string(),
        time: ck.time,
        steps: ck.steps,
        next_output: ck.next_output,
        next_probe: ck.next_probe,
        particles: ck.particles.clone().into_owned(),
        acceleration: ck.acceleration.to_vec(),
        probe_rows: ck.probe_rows.to_vec(),
        snapshots: ck.snapshots.to_vec(),
        adaptivity: ck.adaptivity.clone().into_owned(),
        totals: ck.totals.clone().into_owned(),
    };
    Bench {
        name,
        particles: ck.particles.len(),
        v2: Box::new(move |path, save| {
            if save {
                old.save(path).expect("saved");
            } else {
                black_box(checkpoint_v2::Checkpoint::<D>::load(path).expect("loaded"));
            }
        }),
        v3: Box::new(move |path, save| {
            if save {
                ck.save(path).expect("saved");
            } else {
                black_box(Checkpoint::<D>::load(path).expect("loaded"));
            }
        }),
    }
}

fn levels(name: &'static str, case: &Case, dir: &Path) -> Bench {
    let ck = LevelsCheckpoint::<2>::load(&run(case, dir, name)).expect("a checkpoint");
    use checkpoint_v2::levels as v2;
    let old = v2::LevelsCheckpoint::<2> {
        case_toml: ck.case_toml.to_string(),
        levels: ck
            .levels
            .iter()
            .map(|l| v2::LevelState {
                time: l.time,
                steps: l.steps,
                particles: l.particles.clone().into_owned(),
                acceleration: l.acceleration.to_vec(),
                next_id: l.next_id,
                stats: l.stats,
            })
            .collect(),
        books: ck.books.clone(),
        coupling: ck.coupling,
        placement: ck.placement.as_ref().map(|p| v2::SavedPlacement {
            next_update: p.next_update,
            blocks: p.blocks.to_vec(),
            history: p.history.to_vec(),
        }),
        next_output: ck.next_output,
        next_probe: ck.next_probe,
        probe_rows: ck.probe_rows.to_vec(),
        snapshots: ck.snapshots.to_vec(),
        excluded: ck.excluded.to_vec(),
        mass_start: ck.mass_start,
        momentum_start: ck.momentum_start.clone(),
        fluid_start: ck.fluid_start,
        fluid_max: ck.fluid_max,
    };
    Bench {
        name,
        particles: ck.levels.iter().map(|l| l.particles.len()).sum(),
        v2: Box::new(move |path, save| {
            if save {
                old.save(path).expect("saved");
            } else {
                black_box(v2::LevelsCheckpoint::<2>::load(path).expect("loaded"));
            }
        }),
        v3: Box::new(move |path, save| {
            if save {
                ck.save(path).expect("saved");
            } else {
                black_box(LevelsCheckpoint::<2>::load(path).expect("loaded"));
            }
        }),
    }
}

/// The time of one call of `f`, over `calls` calls.
fn timed(calls: u32, f: impl Fn()) -> Duration {
    let t = Instant::now();
    for _ in 0..calls {
        f();
    }
    t.elapsed() / calls
}

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

fn main() {
    // `cargo bench` passes `--bench`; a filter or `--list` from other tools is ignored
    let repeats: usize = std::env::var("CHECKPOINT_BENCH_REPEATS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    let tmp = tempfile::tempdir().expect("a temporary directory");
    let runs = tmp.path().join("runs");
    let dir = match std::env::var_os("CHECKPOINT_BENCH_DIR") {
        Some(d) if !d.is_empty() => {
            PathBuf::from(d).join(format!("checkpoint-bench-{}", std::process::id()))
        }
        _ => tmp.path().join("files"),
    };
    std::fs::create_dir_all(&dir).expect("the files' directory");
    let benches = [
        uniform::<3>(
            "spheric_test2 H/dx=12",
            &case("spheric_test2.toml", Some(12.0), 0.2, 0.1),
            &runs,
        ),
        uniform::<2>(
            "colagrossi_2d H/dx=50",
            &case("dambreak_colagrossi_2d.toml", None, 0.124, 0.0618279),
            &runs,
        ),
        levels(
            "colagrossi_2d_levels H/dx=25",
            &case("dambreak_colagrossi_2d_levels.toml", None, 0.124, 0.0618279),
            &runs,
        ),
    ];
    println!("{repeats} repeats, files in {}", dir.display());
    println!(
        "{:<30} {:>9} {:>11} {:>11} {:>6} {:>10} {:>10} {:>6} {:>10} {:>10} {:>6}",
        "state",
        "particles",
        "size v2 B",
        "size v3 B",
        "v3/v2",
        "save v2 ms",
        "save v3 ms",
        "v3/v2",
        "load v2 ms",
        "load v3 ms",
        "v3/v2"
    );
    for b in &benches {
        let (p2, p3) = (dir.join("v2.bin"), dir.join("v3.bin"));
        // a sample is as many calls as take about 5 ms (the same count for both formats)
        let calls = |f: &dyn Fn()| {
            let once = timed(1, f).max(timed(1, f));
            (5e-3 / once.as_secs_f64().max(1e-7)).clamp(1.0, 1000.0) as u32
        };
        let save = calls(&|| (b.v2)(&p2, true)).min(calls(&|| (b.v3)(&p3, true)));
        let load = calls(&|| (b.v2)(&p2, false)).min(calls(&|| (b.v3)(&p3, false)));
        let mut t = [(); 4].map(|()| Vec::with_capacity(repeats));
        for _ in 0..repeats {
            t[0].push(timed(save, || (b.v2)(&p2, true)));
            t[1].push(timed(save, || (b.v3)(&p3, true)));
            t[2].push(timed(load, || (b.v2)(&p2, false)));
            t[3].push(timed(load, || (b.v3)(&p3, false)));
        }
        let size = |p: &Path| std::fs::metadata(p).expect("a file").len();
        let (s2, s3) = (size(&p2), size(&p3));
        let [save2, save3, load2, load3] = t.map(median);
        println!(
            "{:<30} {:>9} {:>11} {:>11} {:>6.3} {:>10.3} {:>10.3} {:>6.2} {:>10.3} {:>10.3} {:>6.2}",
            b.name,
            b.particles,
            s2,
            s3,
            s3 as f64 / s2 as f64,
            save2,
            save3,
            save3 / save2,
            load2,
            load3,
            load3 / load2
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
