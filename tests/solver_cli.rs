//! `sphmoments run` end to end: outputs, bitwise-identical resume, Ctrl-C checkpoint, and a
//! diverging run stopped with step, time and particle after writing the last good state; and
//! `sphmoments bench solver`'s table and its refusal of zero steps or repetitions.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sphmoments"))
}

fn case_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/hydrostatic_tank_2d.toml")
}

fn run(args: &[&str], out: &Path) -> Output {
    let o = bin()
        .arg("run")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "run {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn bytes(p: PathBuf) -> Vec<u8> {
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn resume_is_bitwise_identical_to_an_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let case = case_path();
    let c = case.to_str().unwrap();
    let common = [
        "--resolution",
        "10",
        "--output-interval",
        "0.05",
        "--no-figures",
    ];
    run(&[&[c, "--end-time", "0.2"], &common[..]].concat(), &a);
    run(&[&[c, "--end-time", "0.1"], &common[..]].concat(), &b);
    let o = bin()
        .args(["run", "--no-figures", "--end-time", "0.2", "--resume"])
        .arg(&b)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "checkpoint.bin",
        "snapshot_0004.vtu",
        "snapshot_0003.vtu",
        "probes.csv",
        "snapshots.pvd",
    ] {
        assert!(
            bytes(a.join(f)) == bytes(b.join(f)),
            "{f} differs between the resumed and the uninterrupted run"
        );
    }
    // resumed into another directory: the checkpoint and probes are copied there (through a
    // temporary file renamed into place), the original is left as it was
    let c_dir = dir.path().join("c");
    run(&[&[c, "--end-time", "0.1"], &common[..]].concat(), &c_dir);
    let before = bytes(c_dir.join("checkpoint.bin"));
    let d = dir.path().join("d");
    run(
        &[
            "--no-figures",
            "--end-time",
            "0.2",
            "--resume",
            c_dir.to_str().unwrap(),
        ],
        &d,
    );
    for f in ["checkpoint.bin", "snapshot_0004.vtu", "probes.csv"] {
        assert!(
            bytes(a.join(f)) == bytes(d.join(f)),
            "{f} differs between the run resumed elsewhere and the uninterrupted run"
        );
    }
    assert!(
        bytes(c_dir.join("checkpoint.bin")) == before,
        "the resumed directory changed"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    let vtu = String::from_utf8_lossy(&bytes(a.join("snapshot_0004.vtu"))).into_owned();
    for col in [
        "id",
        "vx",
        "vy",
        "pressure",
        "density",
        "wall",
        "n_h",
        "det_err",
        "lambda_min",
        "m00",
        "m22",
        "surface",
        "refine",
    ] {
        assert!(
            vtu.contains(&format!("Name=\"{col}\"")),
            "snapshot lacks array {col}"
        );
    }
    // one row per particle in ascending id, whatever order the solver held them in
    let table = sphmoments::io::read_table(&a.join("snapshot_0004.vtu")).unwrap();
    let ids: Vec<f64> = match table.get("id").unwrap() {
        sphmoments::io::Column::U32(v) => v.iter().map(|&i| f64::from(i)).collect(),
        sphmoments::io::Column::F64(v) => v.clone(),
        other => panic!("id column {other:?}"),
    };
    assert!(ids.len() > 100 && ids.windows(2).all(|w| w[0] < w[1]));
    let pvd = String::from_utf8(bytes(a.join("snapshots.pvd"))).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 5, "{pvd}");
    let summary: serde_json::Value =
        serde_json::from_slice(&bytes(a.join("summary.json"))).unwrap();
    assert_eq!(summary["status"], "completed");
    let mass = summary["fluid_mass"].as_array().unwrap();
    assert_eq!(mass[0], mass[1], "fluid mass must be conserved exactly");
}

#[test]
fn ctrl_c_writes_a_checkpoint_and_exits_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let child = bin()
        .arg("run")
        .arg(case_path())
        .args([
            "--resolution",
            "20",
            "--end-time",
            "50",
            "--no-figures",
            "--out",
        ])
        .arg(&out)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(2500));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    assert!(
        o.status.success(),
        "interrupted run must exit cleanly, got {:?}",
        o.status
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&bytes(out.join("summary.json"))).unwrap();
    assert_eq!(summary["status"], "interrupted");
    let t = summary["time"].as_f64().unwrap();
    assert!(t > 0.0 && t < 50.0);
    let end = format!("{}", t + 0.01);
    let o = bin()
        .args(["run", "--no-figures", "--end-time", &end, "--resume"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_slice(&bytes(out.join("summary.json"))).unwrap();
    assert_eq!(summary["status"], "completed");
    assert!((summary["time"].as_f64().unwrap() - (t + 0.01)).abs() < 1e-12);
}

#[test]
fn diverging_run_stops_naming_step_time_and_particle() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(case_path())
        .unwrap()
        .replace("[output]", "[numerics]\ncfl = 8.0\n\n[output]");
    let case = dir.path().join("unstable.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.path().join("run");
    let o = bin()
        .arg("run")
        .arg(&case)
        .args(["--resolution", "10", "--no-figures", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    for word in ["step ", "t = ", "particle ", "last good state"] {
        assert!(stderr.contains(word), "message lacks `{word}`: {stderr}");
    }
    assert!(out.join("snapshot_last_good.vtu").exists());
    assert!(out.join("snapshot_0000.vtu").exists());
    // the summary describes the last good state and says why the run stopped
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert!(summary["failure"].as_str().unwrap().contains("particle "));
    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let last_t: f64 = probes
        .lines()
        .last()
        .and_then(|l| l.split(',').next())
        .and_then(|t| t.parse().ok())
        .unwrap();
    assert!(last_t <= summary["time"].as_f64().unwrap());
}

#[test]
fn adaptive_resume_is_bitwise_identical_with_changing_particle_counts() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let case =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/dambreak_colagrossi_2d_region.toml");
    let c = case.to_str().unwrap();
    let common = [
        "--resolution",
        "10",
        "--output-interval",
        "0.15",
        "--no-figures",
    ];
    // splits start at t ≈ 0.4 s, merges after the impact (t > 1.5 s), splashes over the right
    // wall are excluded (from t ≈ 1.4 s): resume before all of it
    run(&[&[c, "--end-time", "1.8"], &common[..]].concat(), &a);
    run(&[&[c, "--end-time", "0.9"], &common[..]].concat(), &b);
    let o = bin()
        .args(["run", "--no-figures", "--end-time", "1.8", "--resume"])
        .arg(&b)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["checkpoint.bin", "snapshot_0010.vtu", "probes.csv"] {
        assert!(
            bytes(a.join(f)) == bytes(b.join(f)),
            "{f} differs between the resumed and the uninterrupted adaptive run"
        );
    }
    let sa: serde_json::Value = serde_json::from_slice(&bytes(a.join("summary.json"))).unwrap();
    let sb: serde_json::Value = serde_json::from_slice(&bytes(b.join("summary.json"))).unwrap();
    for key in [
        "splits",
        "merges",
        "fluid_count",
        "particle_steps",
        "mass",
        "momentum",
        "excluded",
        "excluded_mass",
        "excluded_particles",
    ] {
        assert_eq!(sa[key], sb[key], "summary {key}");
    }
    assert!(sa["splits"].as_u64().unwrap() > 0 && sa["merges"].as_u64().unwrap() > 0);
    assert!(sa["excluded"].as_u64().unwrap() > 0);
    let vtu = String::from_utf8_lossy(&bytes(a.join("snapshot_0010.vtu"))).into_owned();
    for col in ["mass", "support_radius", "level"] {
        assert!(
            vtu.contains(&format!("Name=\"{col}\"")),
            "snapshot lacks {col}"
        );
    }
}

/// `SPHMOMENTS_BUSY_WAIT=0` (workers sleep between the parallel loops) changes the scheduling
/// only: two threads without it and one thread write the same files, byte for byte, as the
/// default run on two threads.
#[test]
fn busy_wait_off_gives_the_same_bits() {
    let dir = tempfile::tempdir().unwrap();
    let case = case_path();
    let args = [
        "run",
        case.to_str().unwrap(),
        "--resolution",
        "10",
        "--end-time",
        "0.1",
        "--output-interval",
        "0.05",
        "--no-figures",
        "--out",
    ];
    let mut outs = Vec::new();
    for (name, threads, busy) in [
        ("default", "2", None),
        ("off", "2", Some("0")),
        ("one", "1", Some("off")),
    ] {
        let out = dir.path().join(name);
        let mut cmd = bin();
        cmd.args(args).arg(&out).env("RAYON_NUM_THREADS", threads);
        match busy {
            Some(v) => cmd.env("SPHMOMENTS_BUSY_WAIT", v),
            None => cmd.env_remove("SPHMOMENTS_BUSY_WAIT"),
        };
        let o = cmd.output().unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        outs.push(out);
    }
    for f in ["snapshot_0002.vtu", "probes.csv", "checkpoint.bin"] {
        let reference = bytes(outs[0].join(f));
        for out in &outs[1..] {
            assert!(
                reference == bytes(out.join(f)),
                "{f} differs in {}",
                out.display()
            );
        }
    }
}

/// SPHERIC Test 2 (3D, the box, gauges and face sensors) through the impact on the box, on one
/// and two threads: the same probes (heights and pressures), snapshot and checkpoint, byte for
/// byte.
#[test]
fn spheric_test2_is_bitwise_the_same_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/spheric_test2.toml");
    let mut outs = Vec::new();
    for threads in ["2", "1"] {
        let out = dir.path().join(threads);
        let o = bin()
            .args(["run", case.to_str().unwrap(), "--resolution", "8"])
            .args([
                "--end-time",
                "0.5",
                "--output-interval",
                "0.25",
                "--no-figures",
            ])
            .arg("--out")
            .arg(&out)
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outs.push(out);
    }
    // the front has reached the box: P1 has risen
    let probes = String::from_utf8(bytes(outs[0].join("probes.csv"))).unwrap();
    let mut rows = probes.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let p1 = header.iter().position(|&c| c == "p_P1").unwrap();
    let peak = rows
        .map(|l| l.split(',').nth(p1).unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(
        peak > 500.0,
        "P1 peak {peak} Pa: the flow has not reached the box"
    );
    for f in ["probes.csv", "snapshot_0002.vtu", "checkpoint.bin"] {
        assert!(
            bytes(outs[0].join(f)) == bytes(outs[1].join(f)),
            "{f} differs between 2 and 1 threads"
        );
    }
}

#[test]
fn bench_solver_prints_one_row_per_resolution_and_rejects_zero_counts() {
    let o = bin()
        .args(["bench", "solver", "--resolution", "12,16"])
        .args(["--steps", "4", "--repeat", "2"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    for resolution in ["12", "16"] {
        let row: Vec<&str> = text
            .lines()
            .find(|l| l.starts_with(&format!("| {resolution} | ")))
            .unwrap_or_else(|| panic!("no row for H/dx = {resolution} in\n{text}"))
            .split('|')
            .map(str::trim)
            .collect();
        // | H/dx | particles | steps | particle-steps/s | ... | step / traversal baseline |
        let particles: f64 = row[2].parse().unwrap();
        assert_eq!(row[3], "4", "timed steps");
        let rate: f64 = row[4].parse().unwrap();
        assert!(rate.is_finite() && rate > 0.0, "particle-steps/s {rate}");
        assert!(particles > 0.0);
        let over_baseline: f64 = row[row.len() - 2].parse().unwrap();
        assert!(over_baseline.is_finite() && over_baseline > 0.0);
    }
    for bad in [["--steps", "0"], ["--repeat", "0"]] {
        let o = bin()
            .args(["bench", "solver", "--resolution", "12"])
            .args(bad)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{bad:?} must be refused");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("0 is not in 1.."), "{bad:?}: {err}");
    }
    let e = sphmoments::solver::bench::solver_benchmark(12.0, 4, 0).unwrap_err();
    assert!(e.to_string().contains("at least one"), "{e}");
}

/// A build without MPI started by an MPI launcher as one of several ranks stops with exit code 2
/// instead of running the whole job once per rank into the same files.
#[cfg(not(feature = "mpi"))]
#[test]
fn a_build_without_mpi_refuses_to_run_as_one_of_several_ranks() {
    let dir = tempfile::tempdir().unwrap();
    for (var, args) in [
        (
            "OMPI_COMM_WORLD_SIZE",
            vec!["run".to_owned(), case_path().to_str().unwrap().to_owned()],
        ),
        (
            "PMI_SIZE",
            vec![
                "moments".into(),
                "-i".into(),
                "x.csv".into(),
                "--dim".into(),
                "2".into(),
                "--h".into(),
                "0.1".into(),
                "-o".into(),
                "y.csv".into(),
            ],
        ),
    ] {
        let o = bin()
            .args(&args)
            .current_dir(dir.path())
            .env(var, "2")
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{var}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("--features mpi"), "{var}: {err}");
        assert!(!dir.path().join("out").exists(), "{var}: nothing is run");
    }
}
