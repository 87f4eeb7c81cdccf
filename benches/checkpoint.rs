//! `cargo bench --bench checkpoint`: saving and loading the checkpoints of real runs (format
//! version 3, docs/solver.md § Checkpoints). The states are those of short runs made first
//! (untimed): SPHERIC Test 2 (3D) at H/dx = 12 to 0.2 s, the Colagrossi dam break (2D) at its
//! H/dx = 50 to 0.124 s, and its levels case (base H/dx = 25) to 0.124 s. Each repeat saves
//! and then loads every state (a repeat times as many calls as take about 5 ms); the table
//! gives the medians over the repeats of the time of one call, and the file sizes.
//!
//! `CHECKPOINT_BENCH_REPEATS` (default 15) sets the repeats, `CHECKPOINT_BENCH_DIR` the
//! directory the files are written to (default: a temporary one; a tmpfs such as /dev/shm
//! leaves out the disk).

use sphmoments::case::Case;
use sphmoments::solver::checkpoint::{self, Checkpoint};
use sphmoments::solver::levels_checkpoint::LevelsCheckpoint;
use sphmoments::solver::{RunOptions, run_case};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Saves the state to a path (`true`) or loads it from there (`false`).
type SaveOrLoad = Box<dyn Fn(&Path, bool)>;

/// A state to save and load.
struct Bench {
    name: &'static str,
    particles: usize,
    run: SaveOrLoad,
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
    Bench {
        name,
        particles: ck.particles.len(),
        run: Box::new(move |path, save| {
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
    Bench {
        name,
        particles: ck.levels.iter().map(|l| l.particles.len()).sum(),
        run: Box::new(move |path, save| {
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
        "{:<30} {:>9} {:>11} {:>10} {:>10}",
        "state", "particles", "size B", "save ms", "load ms"
    );
    for b in &benches {
        let path = dir.join("checkpoint.bin");
        let calls = |save: bool| {
            let once = timed(1, || (b.run)(&path, save));
            (5e-3 / once.as_secs_f64().max(1e-7)).clamp(1.0, 1000.0) as u32
        };
        let (save_calls, load_calls) = (calls(true), calls(false));
        let (mut save, mut load) = (Vec::new(), Vec::new());
        for _ in 0..repeats {
            save.push(timed(save_calls, || (b.run)(&path, true)));
            load.push(timed(load_calls, || (b.run)(&path, false)));
        }
        let size = std::fs::metadata(&path).expect("a file").len();
        println!(
            "{:<30} {:>9} {:>11} {:>10.3} {:>10.3}",
            b.name,
            b.particles,
            size,
            median(save),
            median(load)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
