//! `mpirun -n P sphmoments moments|classify`: for P = 1…4 the output files are byte for byte
//! those of the single-process run (the same binary with SPHMOMENTS_NO_MPI set), in 2D and 3D,
//! flags included; `.pvtu` in and out; errors as in the serial run. Needs Open MPI's `mpirun`
//! (cargo feature `mpi`); run as root or not.
#![cfg(feature = "mpi")]

use std::path::Path;
use std::process::Command;
mod common;
use common::mpi::{BIN, mpirun, ok, serial};

fn generate(dir: &Path, args: &[&str]) {
    ok(&serial(&[&["generate"], args].concat(), dir), "generate");
}

/// A file's bytes (`.npz` entries carry a fixed time, so those compare byte for byte too).
fn bytes(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The command `args` writing `-o out.EXT` gives the serial file's bytes for P = 1…4.
fn same_for_all_ranks(dir: &Path, args: &[&str], ext: &str) {
    let reference = format!("serial.{ext}");
    let o = serial(&[args, &["-o", &reference]].concat(), dir);
    ok(&o, "serial run");
    let want = bytes(&dir.join(&reference));
    for p in 1..=4 {
        let out = format!("p{p}.{ext}");
        let o = mpirun(p, Path::new(BIN), &[args, &["-o", &out]].concat(), dir);
        ok(&o, &format!("{args:?} on {p} ranks"));
        assert!(
            bytes(&dir.join(&out)) == want,
            "{args:?} -o .{ext}: {p} ranks differ from the serial run"
        );
        assert_eq!(
            String::from_utf8_lossy(&o.stderr)
                .lines()
                .filter(|l| l.contains("particles ->"))
                .count(),
            1,
            "rank 0 alone reports"
        );
    }
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn moments_2d_equal_the_serial_run_bit_for_bit() {
    let d = tmp();
    let dir = d.path();
    generate(
        dir,
        &[
            "jittered",
            "--dim",
            "2",
            "--dx",
            "0.01",
            "--extent",
            "1,0.8",
            "--seed",
            "3",
            "--free-surface",
            "ball:0.5,0.4:0.35",
            "-o",
            "in.csv",
        ],
    );
    let args = [
        "moments", "-i", "in.csv", "--dim", "2", "--h", "0.031", "--cheap",
    ];
    same_for_all_ranks(dir, &args, "csv");
    same_for_all_ranks(dir, &args, "vtu");
}

#[test]
fn classify_2d_flags_equal_the_serial_run_bit_for_bit() {
    let d = tmp();
    let dir = d.path();
    generate(
        dir,
        &[
            "poisson",
            "--dim",
            "2",
            "--dx",
            "0.01",
            "--extent",
            "1,1",
            "--seed",
            "5",
            "--free-surface",
            "hole:0.5,0.5:0.2",
            "--remove-fraction",
            "0.05",
            "-o",
            "in.csv",
        ],
    );
    let out = serial(
        &[
            "classify", "-i", "in.csv", "--dim", "2", "--h", "0.03", "-o", "c.csv",
        ],
        dir,
    );
    ok(&out, "classify");
    let text = String::from_utf8_lossy(&out.stderr);
    assert!(
        !text.contains("free_surface: 0 "),
        "the set has a surface: {text}"
    );
    for method in ["paper", "marrone", "both"] {
        let args = [
            "classify",
            "-i",
            "in.csv",
            "--dim",
            "2",
            "--h",
            "0.03",
            "--surface-method",
            method,
        ];
        same_for_all_ranks(dir, &args, "csv");
    }
    let args = ["classify", "-i", "in.csv", "--dim", "2", "--h", "0.03"];
    same_for_all_ranks(dir, &args, "npz");
}

#[test]
fn classify_3d_with_a_wall_file_equals_the_serial_run_bit_for_bit() {
    let d = tmp();
    let dir = d.path();
    generate(
        dir,
        &[
            "jittered",
            "--dim",
            "3",
            "--dx",
            "0.05",
            "--extent",
            "1,1,1",
            "--seed",
            "4",
            "--free-surface",
            "plane:0,0,0.7:0,0,1",
            "-o",
            "in.csv",
        ],
    );
    // a wall of three layers below z = 0
    let mut wall = String::from("x,y,z,volume\n");
    for k in 1..=3 {
        for j in 0..20 {
            for i in 0..20 {
                let (x, y, z) = (
                    0.025 + 0.05 * i as f64,
                    0.025 + 0.05 * j as f64,
                    -0.05 * k as f64,
                );
                wall.push_str(&format!("{x},{y},{z},0.000125\n"));
            }
        }
    }
    std::fs::write(dir.join("wall.csv"), wall).unwrap();
    let args = [
        "classify",
        "-i",
        "in.csv",
        "--dim",
        "3",
        "--h",
        "0.13",
        "--boundary",
        "wall.csv",
        "--surface-method",
        "both",
    ];
    same_for_all_ranks(dir, &args, "csv");
    same_for_all_ranks(dir, &args, "vtu");
    let args = [
        "moments",
        "-i",
        "in.csv",
        "--dim",
        "3",
        "--h",
        "0.13",
        "--boundary",
        "wall.csv",
    ];
    same_for_all_ranks(dir, &args, "csv");
}

/// The rows of a `.pvtu` written by P ranks, read back by the serial reader, are the serial
/// output's; reading those pieces on P ranks gives the serial result too.
#[test]
fn pvtu_pieces_out_and_in() {
    let d = tmp();
    let dir = d.path();
    generate(
        dir,
        &[
            "jittered",
            "--dim",
            "2",
            "--dx",
            "0.02",
            "--extent",
            "1,1",
            "--seed",
            "8",
            "--free-surface",
            "plane:0,0.6:0,1",
            "-o",
            "in.csv",
        ],
    );
    let args = ["moments", "-i", "in.csv", "--dim", "2", "--h", "0.06"];
    ok(
        &serial(&[&args[..], &["-o", "serial.csv"]].concat(), dir),
        "serial",
    );
    for p in [1, 3] {
        let o = mpirun(
            p,
            Path::new(BIN),
            &[&args[..], &["-o", "out.pvtu"]].concat(),
            dir,
        );
        ok(&o, "pvtu output");
        let index = std::fs::read_to_string(dir.join("out.pvtu")).unwrap();
        assert_eq!(index.matches("<Piece Source=").count(), p, "{index}");
        for k in 0..p {
            assert!(dir.join(format!("out_{k}.vtu")).exists());
        }
        // the pieces in order are the serial rows: classify them serially and on 2 ranks
        let again = [
            "classify", "-i", "out.pvtu", "--dim", "2", "--h", "0.06", "--volume", "0.0004",
        ];
        same_for_all_ranks(dir, &again, "csv");
        let a = serial(&[&again[..], &["-o", "from_pieces.csv"]].concat(), dir);
        ok(&a, "serial pvtu read");
        let rows = std::fs::read_to_string(dir.join("from_pieces.csv")).unwrap();
        let serial_rows = std::fs::read_to_string(dir.join("serial.csv")).unwrap();
        let ids = |t: &str| -> Vec<String> {
            t.lines()
                .skip(1)
                .map(|l| l.split(',').take(3).collect::<Vec<_>>().join(","))
                .collect()
        };
        assert_eq!(
            ids(&rows),
            ids(&serial_rows),
            "{p} pieces: id, x, y in serial order"
        );
    }
}

#[test]
fn a_bad_line_is_reported_as_the_serial_run_reports_it() {
    let d = tmp();
    let dir = d.path();
    let mut text = String::from("# comment\nx,y,volume\n");
    for i in 0..3000 {
        if i == 2222 {
            text.push_str("0.5,oops,0.0001\n");
        } else {
            text.push_str(&format!(
                "{},{},0.0001\n",
                (i % 50) as f64 * 0.01,
                (i / 50) as f64 * 0.01
            ));
        }
    }
    std::fs::write(dir.join("bad.csv"), text).unwrap();
    let args = [
        "moments", "-i", "bad.csv", "--dim", "2", "--h", "0.03", "-o", "x.csv",
    ];
    let want = serial(&args, dir);
    assert_eq!(want.status.code(), Some(2));
    let want_err = String::from_utf8_lossy(&want.stderr).into_owned();
    assert!(want_err.contains(":2225"), "{want_err}");
    for p in [2, 4] {
        let o = mpirun(p, Path::new(BIN), &args, dir);
        assert_eq!(o.status.code(), Some(2), "{p} ranks");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.matches(want_err.trim()).count(), 1, "{p} ranks: {err}");
    }
}

#[test]
fn flags_without_a_distributed_path_run_serially_on_one_rank_and_stop_on_more() {
    let d = tmp();
    let dir = d.path();
    generate(
        dir,
        &[
            "cartesian",
            "--dim",
            "2",
            "--dx",
            "0.05",
            "--extent",
            "1,1",
            "-o",
            "in.csv",
        ],
    );
    let args = [
        "moments",
        "-i",
        "in.csv",
        "--dim",
        "2",
        "--h",
        "0.15",
        "--periodic",
        "x",
        "--domain",
        "0,1",
    ];
    ok(
        &serial(&[&args[..], &["-o", "s.csv"]].concat(), dir),
        "serial periodic",
    );
    ok(
        &mpirun(
            1,
            Path::new(BIN),
            &[&args[..], &["-o", "p1.csv"]].concat(),
            dir,
        ),
        "1 rank",
    );
    assert_eq!(bytes(&dir.join("s.csv")), bytes(&dir.join("p1.csv")));
    let o = mpirun(
        2,
        Path::new(BIN),
        &[&args[..], &["-o", "p2.csv"]].concat(),
        dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--periodic is not supported"));
}

/// ParaView opens the `.pvtu` of 3 ranks as one data set with every point (skipped, with a
/// note, where `pvpython` is not installed; CI installs it).
#[test]
fn paraview_opens_the_pvtu_with_every_point() {
    if Command::new("pvpython").arg("--version").output().is_err() {
        eprintln!("note: pvpython not installed, the ParaView check is skipped");
        return;
    }
    let d = tmp();
    let dir = d.path();
    generate(
        dir,
        &[
            "jittered", "--dim", "3", "--dx", "0.1", "--extent", "1,1,1", "-o", "in.csv",
        ],
    );
    let args = [
        "moments", "-i", "in.csv", "--dim", "3", "--h", "0.25", "-o", "out.pvtu",
    ];
    ok(&mpirun(3, Path::new(BIN), &args, dir), "pvtu output");
    let script = "import sys\nfrom paraview.simple import OpenDataFile\n\
        from paraview import servermanager as sm\n\
        r = OpenDataFile(sys.argv[1]); r.UpdatePipeline(); d = sm.Fetch(r)\n\
        print('points', d.GetNumberOfPoints(), 'det_err', d.GetPointData().GetArray('det_err') is not None)\n";
    std::fs::write(dir.join("open.py"), script).unwrap();
    let o = Command::new("pvpython")
        .args(["open.py", "out.pvtu"])
        .current_dir(dir)
        .env("QT_QPA_PLATFORM", "offscreen")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("points 1000 det_err True"),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Fewer rows than ranks: some ranks read, own and write nothing, the output is the serial one.
#[test]
fn more_ranks_than_particles() {
    let d = tmp();
    let dir = d.path();
    std::fs::write(
        dir.join("in.csv"),
        "x,y,volume,tag\n0,0,0.01,a\n0.1,0,0.01,b\n0,0.1,0.01,c\n",
    )
    .unwrap();
    let args = ["classify", "-i", "in.csv", "--dim", "2", "--h", "0.3"];
    same_for_all_ranks(dir, &args, "csv");
    same_for_all_ranks(dir, &args, "vtu");
}

/// Rows of the main input that are walls (`--boundary-where`), with a wall file too: the walls
/// complete the supports on every rank as in the serial run; an unknown array is the serial error.
#[test]
fn boundary_rows_of_the_main_input_equal_the_serial_run() {
    let d = tmp();
    let dir = d.path();
    let mut text = String::from("x,y,volume,type\n");
    for j in 0..60 {
        for i in 0..60 {
            let (x, y) = (0.01 + 0.02 * i as f64, 0.01 + 0.02 * j as f64 - 0.06);
            let wall = u8::from(y < 0.0);
            text.push_str(&format!("{x},{y},0.0004,{wall}\n"));
        }
    }
    std::fs::write(dir.join("in.csv"), text).unwrap();
    let args = [
        "classify",
        "-i",
        "in.csv",
        "--dim",
        "2",
        "--h",
        "0.05",
        "--boundary-where",
        "type=1",
    ];
    same_for_all_ranks(dir, &args, "csv");
    let bad = [
        "classify",
        "-i",
        "in.csv",
        "--dim",
        "2",
        "--h",
        "0.05",
        "--boundary-where",
        "kind=1",
        "-o",
        "x.csv",
    ];
    let want = serial(&bad, dir);
    assert_eq!(want.status.code(), Some(2));
    let o = mpirun(3, Path::new(BIN), &bad, dir);
    assert_eq!(o.status.code(), Some(2));
    let want_err = String::from_utf8_lossy(&want.stderr).into_owned();
    assert_eq!(
        String::from_utf8_lossy(&o.stderr)
            .matches(want_err.trim())
            .count(),
        1
    );
}
