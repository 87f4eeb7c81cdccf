//! `classify` and `moments` on a series (a .pvd, a directory or a glob pattern of snapshots):
//! each snapshot's output is the single-file command's byte for byte, series.csv counts what the
//! outputs hold, series.pvd keeps the input's times, and a bad snapshot stops the run with the
//! outputs done so far whole.

mod io_util;

use io_util::{run, run_ok};
use std::path::{Path, PathBuf};

/// The input times of the test series (not the index, so that a lost time shows).
const TIMES: [f64; 3] = [0.0, 0.125, 1.5];

/// Three jittered 2D lattices (different seeds) as .vtu in `dir/in`, with `dir/in/run.pvd`
/// listing them at [`TIMES`]; returns the snapshot paths.
fn snapshots(dir: &Path) -> Vec<PathBuf> {
    let input = dir.join("in");
    std::fs::create_dir_all(&input).unwrap();
    let files: Vec<PathBuf> = (0..3)
        .map(|k| input.join(format!("snap_{k}.vtu")))
        .collect();
    for (k, f) in files.iter().enumerate() {
        let seed = (k + 1).to_string();
        run_ok(&[
            "generate",
            "jittered",
            "--dim",
            "2",
            "--dx",
            "0.01",
            "--extent",
            "0.3,0.2",
            "--jitter",
            "0.3",
            "--seed",
            &seed,
            "-o",
            s(f),
        ]);
    }
    let mut pvd = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    for (t, k) in TIMES.iter().zip(0..) {
        pvd.push_str(&format!(
            "  <DataSet timestep=\"{t}\" part=\"0\" file=\"snap_{k}.vtu\"/>\n"
        ));
    }
    pvd.push_str("</Collection>\n</VTKFile>\n");
    std::fs::write(input.join("run.pvd"), pvd).unwrap();
    files
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const CLASSIFY: [&str; 5] = ["classify", "--dim", "2", "--h", "0.025"];

/// `classify` on `input` into `out` with `extra` flags.
fn classify(input: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = CLASSIFY.to_vec();
    args.extend(["-i", input, "-o", s(out)]);
    args.extend(extra);
    run(&args)
}

/// series.csv as a header and rows of numbers.
fn series_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

#[test]
fn each_output_is_the_single_file_commands_and_the_pvd_keeps_the_times() {
    let dir = tempfile::tempdir().unwrap();
    let files = snapshots(dir.path());
    let out = dir.path().join("out");
    let o = classify(s(&dir.path().join("in/run.pvd")), &out, &["--no-figures"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for (k, f) in files.iter().enumerate() {
        let single = dir.path().join(format!("single_{k}.vtu"));
        let o = classify(s(f), &single, &[]);
        assert!(o.status.success());
        let series = std::fs::read(out.join(format!("snap_{k}.vtu"))).unwrap();
        assert!(
            series == std::fs::read(&single).unwrap(),
            "snapshot {k} differs"
        );
    }
    let pvd = sphmoments::io::vtk_xml::read_pvd(&out.join("series.pvd")).unwrap();
    let times: Vec<f64> = pvd.iter().map(|e| e.0).collect();
    assert_eq!(times, TIMES);
    for (k, (_, file)) in pvd.iter().enumerate() {
        assert_eq!(file, &out.join(format!("snap_{k}.vtu")));
    }
    let (header, rows) = series_csv(&out.join("series.csv"));
    assert_eq!(header[0], "time");
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(t, TIMES);
    assert!(!out.join("series.png").exists(), "--no-figures draws none");
}

/// Column `name` of a CSV output as numbers.
fn csv_column(path: &Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let i = col(&header, name);
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn series_csv_counts_what_the_outputs_hold() {
    let dir = tempfile::tempdir().unwrap();
    snapshots(dir.path());
    let out = dir.path().join("out");
    let o = classify(
        s(&dir.path().join("in/run.pvd")),
        &out,
        &["--format", "csv"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("series.png").exists() && out.join("series.svg").exists());
    let (header, rows) = series_csv(&out.join("series.csv"));
    assert_eq!(rows.len(), 3);
    let flags = [
        "free_surface",
        "low_resolution",
        "nonuniform",
        "refine",
        "coarsen",
    ];
    let mut flagged = 0.0;
    for (k, row) in rows.iter().enumerate() {
        let output = out.join(format!("snap_{k}.csv"));
        let det_err = csv_column(&output, "det_err");
        let n = det_err.len() as f64;
        assert_eq!(row[col(&header, "particles")], n);
        for flag in flags {
            let count = csv_column(&output, flag)
                .iter()
                .filter(|&&v| v == 1.0)
                .count() as f64;
            assert_eq!(row[col(&header, flag)], count, "{flag} of snapshot {k}");
            assert_eq!(row[col(&header, &format!("{flag}_fraction"))], count / n);
            flagged += count;
        }
        // the median of an even count: the mean of the two middle values
        let mut sorted = det_err.clone();
        sorted.sort_by(f64::total_cmp);
        let m = sorted.len() / 2;
        let median = 0.5 * (sorted[m - 1] + sorted[m]);
        let q50 = row[col(&header, "det_err_q50")];
        assert!(
            (q50 - median).abs() <= 1e-12 * median.abs(),
            "{q50} vs {median}"
        );
        let q05 = row[col(&header, "lambda_min_q05")];
        let q95 = row[col(&header, "lambda_min_q95")];
        assert!(q05 < row[col(&header, "lambda_min_q50")] && q95 > q05);
    }
    assert!(flagged > 0.0, "the series flags some particles");
}

#[test]
fn a_directory_and_a_glob_give_what_the_pvd_gives() {
    let dir = tempfile::tempdir().unwrap();
    snapshots(dir.path());
    let input = dir.path().join("in");
    let glob = format!("{}/snap_*.vtu", s(&input));
    let runs = [
        ("pvd", input.join("run.pvd").to_str().unwrap().to_string()),
        ("dir", s(&input).to_string()),
        ("glob", glob),
    ];
    for (name, path) in &runs {
        let o = classify(path, &dir.path().join(name), &["--no-figures"]);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let (pvd_header, pvd_rows) = series_csv(&dir.path().join("pvd/series.csv"));
    for name in ["dir", "glob"] {
        let out = dir.path().join(name);
        for k in 0..3 {
            let f = format!("snap_{k}.vtu");
            let a = std::fs::read(dir.path().join("pvd").join(&f)).unwrap();
            assert!(a == std::fs::read(out.join(&f)).unwrap(), "{name}: {f}");
        }
        // the same rows, with the index for time
        let (header, rows) = series_csv(&out.join("series.csv"));
        assert_eq!(header, pvd_header);
        for (k, (row, pvd_row)) in rows.iter().zip(&pvd_rows).enumerate() {
            assert_eq!(row[0], k as f64);
            assert_eq!(row[1..], pvd_row[1..]);
        }
        let pvd = sphmoments::io::vtk_xml::read_pvd(&out.join("series.pvd")).unwrap();
        assert_eq!(pvd.iter().map(|e| e.0).collect::<Vec<_>>(), [0.0, 1.0, 2.0]);
    }
}

#[test]
fn a_corrupt_snapshot_stops_the_series_and_keeps_what_was_done() {
    let dir = tempfile::tempdir().unwrap();
    let files = snapshots(dir.path());
    // snapshot 2 of 3: a VTK XML file cut off in its data
    let bytes = std::fs::read(&files[1]).unwrap();
    std::fs::write(&files[1], &bytes[..bytes.len() / 2]).unwrap();
    let out = dir.path().join("out");
    let o = classify(s(&dir.path().join("in/run.pvd")), &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    let last = err.lines().last().unwrap();
    assert!(last.starts_with("error: snapshot 2 of 3"), "{err}");
    assert!(last.contains(s(&files[1])), "{err}");
    // snapshot 1 is whole and listed; nothing of snapshot 2 or 3, no temporary file
    let single = dir.path().join("single_0.vtu");
    assert!(classify(s(&files[0]), &single, &[]).status.success());
    assert!(std::fs::read(out.join("snap_0.vtu")).unwrap() == std::fs::read(&single).unwrap());
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["series.csv", "series.pvd", "snap_0.vtu"]);
    let (_, rows) = series_csv(&out.join("series.csv"));
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0][0], TIMES[0]);
    let pvd = sphmoments::io::vtk_xml::read_pvd(&out.join("series.pvd")).unwrap();
    assert_eq!(pvd, [(TIMES[0], out.join("snap_0.vtu"))]);
}

#[test]
fn a_boundary_series_is_matched_by_position() {
    let dir = tempfile::tempdir().unwrap();
    let files = snapshots(dir.path());
    // the wall of snapshot k: a row of particles below the set, at a height that depends on k
    let walls = dir.path().join("walls");
    std::fs::create_dir_all(&walls).unwrap();
    for k in 0..3 {
        let mut csv = String::from("x,y,volume\n");
        for i in 0..30 {
            csv.push_str(&format!(
                "{},{},0.0001\n",
                0.01 * i as f64,
                -0.01 * (k + 1) as f64
            ));
        }
        std::fs::write(walls.join(format!("wall_{k}.csv")), csv).unwrap();
    }
    let out = dir.path().join("out");
    let o = classify(s(&dir.path().join("in")), &out, &["--boundary", s(&walls)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut outputs = Vec::new();
    for (k, f) in files.iter().enumerate() {
        let single = dir.path().join(format!("single_{k}.vtu"));
        let wall = walls.join(format!("wall_{k}.csv"));
        assert!(
            classify(s(f), &single, &["--boundary", s(&wall)])
                .status
                .success()
        );
        let series = std::fs::read(out.join(format!("snap_{k}.vtu"))).unwrap();
        assert!(series == std::fs::read(&single).unwrap(), "snapshot {k}");
        outputs.push(series);
    }
    // and the wall mattered: without it snapshot 0 differs
    let bare = dir.path().join("bare.vtu");
    assert!(classify(s(&files[0]), &bare, &[]).status.success());
    assert!(std::fs::read(&bare).unwrap() != outputs[0]);
    // a boundary series of another length is refused before any work
    std::fs::remove_file(walls.join("wall_2.csv")).unwrap();
    let o = classify(
        s(&dir.path().join("in")),
        &dir.path().join("o2"),
        &["--boundary", s(&walls)],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("matched to the input by position"));
    assert!(!dir.path().join("o2").exists());
}

#[test]
fn moments_series_has_counts_and_quantiles_only() {
    let dir = tempfile::tempdir().unwrap();
    let files = snapshots(dir.path());
    let out = dir.path().join("out");
    let glob = format!("{}/snap_*.vtu", s(&dir.path().join("in")));
    let args = ["moments", "--dim", "2", "--h", "0.025", "--format", "npz"];
    let mut a = args.to_vec();
    a.extend(["-i", &glob, "-o", s(&out)]);
    run_ok(&a);
    let (header, rows) = series_csv(&out.join("series.csv"));
    assert_eq!(
        header,
        [
            "time",
            "particles",
            "det_err_q05",
            "det_err_q50",
            "det_err_q95",
            "lambda_min_q05",
            "lambda_min_q50",
            "lambda_min_q95"
        ]
    );
    assert_eq!(rows.len(), 3);
    let single = dir.path().join("single.npz");
    let mut a = args[..5].to_vec();
    a.extend(["-i", s(&files[2]), "-o", s(&single)]);
    run_ok(&a);
    assert!(std::fs::read(out.join("snap_2.npz")).unwrap() == std::fs::read(&single).unwrap());
}

#[test]
fn series_mistakes_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let files = snapshots(dir.path());
    let input = dir.path().join("in");
    // -o a file name for a series; --format for one file; a glob matching nothing
    let cases: [(&str, PathBuf, &[&str], &str); 4] = [
        (
            s(&input),
            dir.path().join("out.vtu"),
            &[],
            "names a directory",
        ),
        (
            s(&files[0]),
            dir.path().join("one.vtu"),
            &["--format", "csv"],
            "--format is for a series",
        ),
        (
            "/nonexistent/snap_*.vtu",
            dir.path().join("o"),
            &[],
            "no file matches",
        ),
        // writing the outputs over the inputs
        (s(&input), input.clone(), &[], "overwrite an input"),
    ];
    for (i, o, extra, needle) in cases {
        let r = classify(i, &o, extra);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{i}: {err}");
        assert!(err.contains(needle), "{i}: {err}");
    }
    // a directory of two snapshot formats names both
    std::fs::write(input.join("extra.csv"), "x,y\n0,0\n").unwrap();
    let r = classify(s(&input), &dir.path().join("o"), &[]);
    assert!(String::from_utf8_lossy(&r.stderr).contains(".csv, .vtu"));
}

#[test]
fn help_describes_series() {
    for command in ["classify", "moments"] {
        let o = run_ok(&[command, "--help"]);
        let help = String::from_utf8_lossy(&o.stdout);
        for needle in [
            "series",
            ".pvd",
            "glob",
            "--no-figures",
            "--format",
            "by position",
        ] {
            assert!(
                help.contains(needle),
                "{command} --help lacks {needle}:\n{help}"
            );
        }
    }
}
