//! `mpirun -n P sphmoments run`: for P = 2…4 the run's files are byte for byte those of the
//! single-process run (the same binary with SPHMOMENTS_NO_MPI set): probes.csv, every snapshot
//! and the checkpoint, and summary.json but for its wall times; in 2D and in 3D with disc sensors
//! sampled every step and gauges, with split-and-merge adaptivity and with graded support radii;
//! a checkpoint resumes on another number of ranks; a density stop and a refused case end as the
//! single-process run ends. Needs Open MPI's `mpirun`
//! (cargo feature `mpi`).
#![cfg(feature = "mpi")]

use std::path::Path;
use std::process::Output;
mod common;
use common::mpi::{BIN, ok, serial};

/// `sphmoments args` on `p` ranks.
fn mpirun(p: usize, args: &[&str], dir: &Path) -> Output {
    common::mpi::mpirun(p, Path::new(BIN), args, dir)
}

fn case(name: &str) -> String {
    format!("{}/cases/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Every file the runs in `a` and `b` both write is the same, byte for byte, but
/// summary.json, whose fields are the same but for the wall times.
fn same_files(a: &Path, b: &Path, what: &str) {
    same_files_but(a, b, what, &[]);
}

/// [`same_files`], summary.json's fields `skip` left out too (the figures of one invocation).
fn same_files_but(a: &Path, b: &Path, what: &str, skip: &[&str]) {
    let mut names: Vec<String> = std::fs::read_dir(a)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "summary.json")
        .collect();
    names.sort();
    assert!(
        names.iter().any(|n| n.starts_with("snapshot_")),
        "{what}: no snapshot"
    );
    assert!(
        names.iter().any(|n| n == "checkpoint.bin"),
        "{what}: no checkpoint"
    );
    for n in &names {
        let (x, y) = (std::fs::read(a.join(n)).unwrap(), std::fs::read(b.join(n)));
        assert!(y.as_ref().is_ok_and(|y| *y == x), "{what}: {n} differs");
    }
    let read = |d: &Path| -> serde_json::Value {
        let mut v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
        let m = v.as_object_mut().unwrap();
        for field in ["wall_time", "particle_steps_per_second", "phases"]
            .iter()
            .chain(skip)
        {
            m.remove(*field);
        }
        v
    };
    assert_eq!(read(a), read(b), "{what}: summary.json");
}

fn run_args<'a>(case: &'a str, out: &'a str, end: &'a str, res: &'a str) -> Vec<&'a str> {
    vec![
        "run",
        case,
        "--resolution",
        res,
        "--end-time",
        end,
        "--output-interval",
        "0.1",
        "--out",
        out,
        "--no-figures",
    ]
}

/// `case` run alone into `dir/s` and on each of `ranks` into `dir/pP` (to `end` s at H/dx
/// `res`): every rank count writes the serial run's files.
fn equals_the_serial_run(dir: &Path, case: &str, end: &str, res: &str, ranks: &[usize]) {
    ok(&serial(&run_args(case, "s", end, res), dir), "serial");
    for &p in ranks {
        let out = format!("p{p}");
        ok(&mpirun(p, &run_args(case, &out, end, res), dir), &out);
        same_files(&dir.join("s"), &dir.join(&out), &out);
    }
}

#[test]
fn run_2d_equals_the_serial_run_on_2_3_and_4_ranks() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("dambreak_colagrossi_2d.toml");
    equals_the_serial_run(dir.path(), &c, "0.3", "20", &[2, 3, 4]);
}

#[test]
fn run_3d_with_sampled_disc_sensors_and_gauges_equals_the_serial_run() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("spheric_test2.toml");
    equals_the_serial_run(dir.path(), &c, "0.2", "8", &[2, 3]);
}

#[test]
fn a_checkpoint_resumes_on_another_number_of_ranks_and_without_mpi() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("dambreak_colagrossi_2d.toml");
    ok(
        &serial(&run_args(&c, "s", "0.3", "20"), dir.path()),
        "serial",
    );
    ok(
        &mpirun(2, &run_args(&c, "r", "0.2", "20"), dir.path()),
        "2 ranks to 0.2 s",
    );
    let resume = ["run", "--resume", "r", "--end-time", "0.3", "--no-figures"];
    ok(&mpirun(3, &resume, dir.path()), "3 ranks from 0.2 s");
    // the rebuilds and steps of the last invocation differ from a run from t = 0
    let this_run = ["neighbor_rebuilds", "steps_this_run"];
    let (s, r) = (dir.path().join("s"), dir.path().join("r"));
    same_files_but(&s, &r, "resumed on 3 ranks", &this_run);
    ok(
        &mpirun(2, &run_args(&c, "q", "0.2", "20"), dir.path()),
        "2 ranks to 0.2 s",
    );
    ok(
        &serial(
            &["run", "--resume", "q", "--end-time", "0.3", "--no-figures"],
            dir.path(),
        ),
        "serial from 0.2 s",
    );
    let q = dir.path().join("q");
    same_files_but(&s, &q, "resumed without MPI", &this_run);
}

#[test]
fn a_density_stop_ends_as_the_serial_run_ends() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(case("dambreak_colagrossi_2d.toml")).unwrap();
    let strict = format!("{text}\n[numerics]\nmax_density_deviation = 0.003\n");
    std::fs::write(dir.path().join("strict.toml"), strict).unwrap();
    let want = serial(&run_args("strict.toml", "s", "0.3", "20"), dir.path());
    assert_eq!(want.status.code(), Some(1), "the strict case stops");
    let last = |d: &str| std::fs::read(dir.path().join(d).join("snapshot_last_good.vtu")).unwrap();
    let line = |o: &Output| {
        String::from_utf8_lossy(&o.stderr)
            .lines()
            .filter(|l| l.starts_with("error"))
            .map(|l| l.replace("to p2/", "to s/"))
            .collect::<Vec<_>>()
    };
    let got = mpirun(2, &run_args("strict.toml", "p2", "0.3", "20"), dir.path());
    assert_eq!(got.status.code(), want.status.code());
    assert_eq!(line(&got), line(&want));
    assert_eq!(last("p2"), last("s"), "the last good state");
}

#[test]
fn split_and_merge_equals_the_serial_run_and_resumes_on_another_number_of_ranks() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("dambreak_colagrossi_2d_adaptive.toml");
    equals_the_serial_run(dir.path(), &c, "0.3", "20", &[2, 3]);
    let read = |d: &str| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(dir.path().join(d).join("summary.json")).unwrap())
            .unwrap()
    };
    let summary = read("s");
    // the run adapts: particles split and merged, and the count changed
    assert!(summary["splits"].as_u64().unwrap() > 50, "{summary}");
    assert!(summary["merges"].as_u64().unwrap() > 0, "{summary}");
    // the adaptivity's bookkeeping (next id, lineage) travels in rank 0's checkpoint
    ok(
        &mpirun(2, &run_args(&c, "r", "0.2", "20"), dir.path()),
        "2 ranks to 0.2 s",
    );
    let resume = ["run", "--resume", "r", "--end-time", "0.3", "--no-figures"];
    ok(&mpirun(3, &resume, dir.path()), "3 ranks from 0.2 s");
    // `fluid_mass` starts from this invocation's first state, whose masses (split daughters)
    // sum to other last bits than at t = 0; `mass` still compares the run's start and end
    let this_run = ["neighbor_rebuilds", "steps_this_run", "fluid_mass"];
    let (s, r) = (dir.path().join("s"), dir.path().join("r"));
    same_files_but(&s, &r, "resumed on 3 ranks", &this_run);
}

#[test]
fn graded_support_radii_equal_the_serial_run() {
    // h from each particle's own spacing: a mixed set, its range taken over all ranks
    let dir = tempfile::tempdir().unwrap();
    let c = case("hydrostatic_tank_2d_graded.toml");
    let args = |out: &'static str| {
        [
            "run",
            c.as_str(),
            "--end-time",
            "0.2",
            "--output-interval",
            "0.1",
            "--out",
            out,
            "--no-figures",
        ]
    };
    ok(&serial(&args("s"), dir.path()), "serial");
    ok(&mpirun(3, &args("p3"), dir.path()), "3 ranks");
    same_files(
        &dir.path().join("s"),
        &dir.path().join("p3"),
        "graded on 3 ranks",
    );
}

#[test]
fn resolution_levels_are_refused_on_more_than_one_rank() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("dambreak_colagrossi_2d_levels.toml");
    let o = mpirun(2, &run_args(&c, "p2", "0.01", "20"), dir.path());
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("levels") && err.contains("MPI"), "{err}");
    assert!(!dir.path().join("p2").join("summary.json").exists());
}

#[test]
fn a_bad_case_ends_as_the_serial_run_ends() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(case("dambreak_colagrossi_2d.toml")).unwrap();
    std::fs::write(
        dir.path().join("bad.toml"),
        text.replace("[fluid]", "[fluid]\nviscosity_typo = 1.0"),
    )
    .unwrap();
    let want = serial(&run_args("bad.toml", "s", "0.1", "20"), dir.path());
    assert_eq!(
        want.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&want.stderr)
    );
    let first_error = |o: &Output| {
        String::from_utf8_lossy(&o.stderr)
            .lines()
            .find(|l| l.starts_with("error"))
            .map(str::to_owned)
    };
    let got = mpirun(2, &run_args("bad.toml", "p2", "0.1", "20"), dir.path());
    assert_eq!(got.status.code(), Some(2));
    assert_eq!(first_error(&got), first_error(&want));
    assert!(!dir.path().join("p2").exists(), "nothing written");
}

#[test]
fn the_pieces_are_balanced_and_every_rank_reports() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("spheric_test2.toml");
    ok(
        &mpirun(3, &run_args(&c, "p3", "0.05", "8"), dir.path()),
        "3 ranks",
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("p3/mpi.json")).unwrap()).unwrap();
    assert_eq!(report["ranks"], 3);
    let imbalance = report["imbalance"].as_f64().unwrap();
    assert!(
        (0.0..=0.1).contains(&imbalance),
        "work imbalance {imbalance}"
    );
    let ranks = report["per_rank"].as_array().unwrap();
    let owned: u64 = ranks.iter().map(|r| r["owned"].as_u64().unwrap()).sum();
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("p3/summary.json")).unwrap())
            .unwrap();
    let all = summary["n_fluid"].as_u64().unwrap() + summary["n_wall"].as_u64().unwrap();
    assert_eq!(owned, all, "every particle owned once");
    assert!(ranks.iter().all(|r| r["ghosts"].as_u64().unwrap() > 0));
}

#[test]
fn rebalance_zero_cuts_at_every_rebuild_and_keeps_the_serial_files() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("dambreak_colagrossi_2d.toml");
    ok(
        &serial(&run_args(&c, "s", "0.1", "20"), dir.path()),
        "serial",
    );
    let mut args = run_args(&c, "p3", "0.1", "20");
    args.extend(["--rebalance", "0"]);
    ok(&mpirun(3, &args, dir.path()), "3 ranks, --rebalance 0");
    same_files(
        &dir.path().join("s"),
        &dir.path().join("p3"),
        "--rebalance 0",
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("p3/mpi.json")).unwrap()).unwrap();
    let (cuts, repartitions) = (&report["cuts"], &report["repartitions"]);
    assert!(cuts.as_u64().unwrap() > 1, "{report}");
    assert_eq!(cuts, repartitions, "a cut at every rebuild");
    let mut bad = run_args(&c, "bad", "0.1", "20");
    bad.push("--rebalance=-0.5");
    let o = mpirun(2, &bad, dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--rebalance"));
}

/// The rows of a snapshot (`.vtu`, or `.pvtu` with its pieces), ordered by id: per column its
/// name and values (integers as floats).
fn rows_by_id(path: &Path) -> Vec<(String, Vec<f64>)> {
    use sphmoments::io::{Column, Table, pvtu, read_table};
    let mut t = Table::default();
    if pvtu::is_pvtu(path) {
        for piece in pvtu::pieces(path).unwrap() {
            let more = read_table(&piece).unwrap();
            if t.columns.is_empty() {
                t = more;
            } else {
                pvtu::append_rows(&mut t, more).unwrap();
            }
        }
    } else {
        t = read_table(path).unwrap();
    }
    let values = |c: &Column| -> Vec<f64> {
        match c {
            Column::F64(v) => v.clone(),
            Column::U32(v) => v.iter().map(|&x| f64::from(x)).collect(),
            other => panic!("unexpected column {other:?}"),
        }
    };
    let id = values(t.get("id").unwrap());
    let mut order: Vec<usize> = (0..id.len()).collect();
    order.sort_by(|&a, &b| id[a].total_cmp(&id[b]));
    (t.names.iter().zip(&t.columns))
        .map(|(n, c)| {
            let v = values(c);
            (n.clone(), order.iter().map(|&a| v[a]).collect())
        })
        .collect()
}

#[test]
fn pieces_hold_the_serial_snapshots_rows() {
    let dir = tempfile::tempdir().unwrap();
    for (c, res, p) in [
        ("dambreak_colagrossi_2d.toml", "20", 3),
        ("spheric_test2.toml", "8", 2),
    ] {
        let c = case(c);
        ok(
            &serial(&run_args(&c, "s", "0.2", res), dir.path()),
            "serial",
        );
        let mut args = run_args(&c, "p", "0.2", res);
        args.push("--pieces");
        ok(&mpirun(p, &args, dir.path()), "pieces");
        for k in 0..3 {
            let want = rows_by_id(&dir.path().join(format!("s/snapshot_{k:04}.vtu")));
            let index = dir.path().join(format!("p/snapshot_{k:04}.pvtu"));
            assert!(index.exists(), "{}", index.display());
            let got = rows_by_id(&index);
            assert_eq!(got.len(), want.len(), "columns");
            for ((gn, gv), (wn, wv)) in got.iter().zip(&want) {
                assert_eq!(gn, wn);
                assert_eq!(gv.len(), wv.len(), "{c}: {gn} rows");
                for (g, w) in gv.iter().zip(wv) {
                    assert!(
                        g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                        "{c}: snapshot {k}, {gn}: {g} against {w}"
                    );
                }
            }
        }
        let pvd = std::fs::read_to_string(dir.path().join("p/snapshots.pvd")).unwrap();
        assert!(pvd.contains("snapshot_0002.pvtu"), "{pvd}");
        // the checkpoint lists the snapshots by name (.pvtu here), so only the probes compare
        let probes = |d: &str| std::fs::read(dir.path().join(d).join("probes.csv")).unwrap();
        assert_eq!(probes("p"), probes("s"), "probes.csv");
        std::fs::remove_dir_all(dir.path().join("s")).unwrap();
        std::fs::remove_dir_all(dir.path().join("p")).unwrap();
    }
    let o = serial(
        &[
            "run",
            &case("dambreak_colagrossi_2d.toml"),
            "--pieces",
            "--out",
            "x",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2), "--pieces without ranks");
}

#[test]
fn particles_excluded_on_their_owners_are_recorded_as_the_serial_run_records_them() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("spheric_test2.toml");
    let args = |out: &'static str| {
        let mut a = run_args(&c, out, "1.1", "8");
        a[7] = "0.55";
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let s_args = args("s");
    let s_args: Vec<&str> = s_args.iter().map(String::as_str).collect();
    ok(&serial(&s_args, dir.path()), "serial");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("s/summary.json")).unwrap()).unwrap();
    assert!(
        summary["excluded"].as_u64().unwrap() >= 1,
        "the serial run excludes particles"
    );
    let p_args = args("p2");
    let p_args: Vec<&str> = p_args.iter().map(String::as_str).collect();
    ok(&mpirun(2, &p_args, dir.path()), "2 ranks");
    same_files(
        &dir.path().join("s"),
        &dir.path().join("p2"),
        "with exclusions",
    );
}
