//! Bad input through the real binary: a one-line error, exit code 2, no panic, and no output
//! file (nor temporary file) left behind.

mod io_util;

use io_util::*;
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Run `moments` on `input` writing `output`; require exit 2, one error line, no panic, and an
/// unchanged output directory. Returns the error line.
fn fails(input: &Path, output: &Path, extra: &[&str]) -> String {
    let dir = output.parent().filter(|d| d.is_dir());
    let before: Vec<_> = dir.map(list).unwrap_or_default();
    let args = [
        &[
            "moments",
            "-i",
            s(input),
            "--dim",
            "2",
            "--h",
            "0.3",
            "--volume",
            "0.01",
            "-o",
            s(output),
        ][..],
        extra,
    ]
    .concat();
    let out = run(&args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one line expected: {err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    if let Some(d) = dir {
        assert_eq!(list(d), before, "files changed in the output directory");
    }
    lines[0].to_string()
}

fn list(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A valid appended-raw .vtu written by the binary, its bytes, and the directory.
fn valid_vtu() -> (tempfile::TempDir, Vec<u8>) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut csv = String::from("x,y\n");
    for p in lattice(10, 10, 0.1) {
        csv.push_str(&format!("{},{}\n", p[0], p[1]));
    }
    std::fs::write(d.join("in.csv"), csv).unwrap();
    run_ok(&[
        "moments",
        "-i",
        s(&d.join("in.csv")),
        "--dim",
        "2",
        "--h",
        "0.3",
        "--volume",
        "0.01",
        "-o",
        s(&d.join("v.vtu")),
    ]);
    let bytes = std::fs::read(d.join("v.vtu")).unwrap();
    (dir, bytes)
}

#[test]
fn truncated_vtu_at_many_places() {
    let (dir, bytes) = valid_vtu();
    let d = dir.path();
    let out = d.join("out").join("r.csv");
    std::fs::create_dir(d.join("out")).unwrap();
    for frac in [0.0, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.999] {
        let cut = (bytes.len() as f64 * frac) as usize;
        std::fs::write(d.join("t.vtu"), &bytes[..cut]).unwrap();
        let e = fails(&d.join("t.vtu"), &out, &[]);
        assert!(e.contains("t.vtu"), "the message names the file: {e}");
    }
}

#[test]
fn corrupt_vtu_and_wrong_array_lengths() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("r.csv");
    let doc = |points: &str, extra: &str| {
        format!(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n<UnstructuredGrid><Piece NumberOfPoints=\"3\" NumberOfCells=\"0\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">{points}</DataArray></Points>\n<PointData>{extra}</PointData></Piece></UnstructuredGrid></VTKFile>\n"
        )
    };
    let good = "0 0 0 0.1 0 0 0.2 0 0";
    let cases = [
        (doc("0 0 0 0.1 0 0", ""), "Points has 6 values"),
        (doc("0 0 0 0.1 zero 0 0.2 0 0", ""), "is not a number"),
        (
            doc(
                good,
                "<DataArray type=\"Float64\" Name=\"volume\" format=\"ascii\">0.01 0.01</DataArray>",
            ),
            "`volume` has 2 values",
        ),
        (
            doc(
                good,
                "<DataArray type=\"Float64\" Name=\"volume\" format=\"ascii\">0.01 -1 0.01</DataArray>",
            ),
            "must be positive",
        ),
        (
            doc(
                good,
                "<DataArray type=\"Float64\" Name=\"q\" format=\"binary\">AAAA!!!</DataArray>",
            ),
            "corrupt binary",
        ),
        (
            doc(
                good,
                "<DataArray type=\"Float64\" Name=\"q\" format=\"appended\" offset=\"0\"></DataArray>",
            ),
            "no AppendedData",
        ),
        (
            doc(good, "").replace("<VTKFile", "<VTKFile compressor=\"vtkZLibDataCompressor\""),
            "compressed",
        ),
        (
            doc(good, "").replace("UnstructuredGrid\" version", "ImageData\" version"),
            "ImageData",
        ),
        ("hello".to_string(), "not a VTK XML file"),
        (
            doc(good, "").replace("NumberOfPoints=\"3\"", "NumberOfPoints=\"x\""),
            "NumberOfPoints",
        ),
    ];
    for (text, expect) in cases {
        std::fs::write(d.join("c.vtu"), text).unwrap();
        let e = fails(&d.join("c.vtu"), &out, &[]);
        assert!(e.contains(expect), "expected `{expect}` in: {e}");
    }
    // unknown arrays are fine: carried through
    std::fs::write(d.join("ok.vtu"), doc(good, "<DataArray type=\"Int32\" Name=\"whatever\" format=\"ascii\">1 2 3</DataArray><DataArray type=\"String\" Name=\"s\" format=\"ascii\">1</DataArray>")).unwrap();
    run_ok(&[
        "moments",
        "-i",
        s(&d.join("ok.vtu")),
        "--dim",
        "2",
        "--h",
        "0.3",
        "--volume",
        "0.01",
        "-o",
        s(&out),
    ]);
    assert!(
        std::fs::read_to_string(&out)
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .ends_with(",whatever")
    );
}

#[test]
fn corrupt_legacy_vtk() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("r.csv");
    let head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n";
    let cases = [
        (
            format!("{head}POINTS 3 float\n0 0 0 1 0 0\n"),
            "end of file",
        ),
        (
            format!("{head}POINTS 3 float\n0 0 0 1 0 0 2 0 0\nPOINT_DATA 2\n"),
            "POINT_DATA 2 but the file has 3 points",
        ),
        (
            format!(
                "{head}POINTS 2 float\n0 0 0 1 0 0\nPOINT_DATA 2\nSCALARS m float\nLOOKUP_TABLE default\n1\n"
            ),
            "end of file",
        ),
        (
            format!("{head}POINTS 2 quaternion\n"),
            "unsupported data type",
        ),
        (format!("{head}POINTS 99999999999 float\n"), "truncated"),
        (
            format!("{head}POINTS 1 float\n0 0 0\nFOO 3\n"),
            "unknown section `FOO`",
        ),
        (
            "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\n".into(),
            "not supported",
        ),
        (
            "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET POLYDATA\nPOINTS 4 double\n\x01\x02"
                .into(),
            "truncated binary",
        ),
        ("no vtk".into(), "not a legacy VTK file"),
        (
            format!("{head}POINTS 2 float\n0 0 0 1 1 1\n"),
            "not in the x-y or x-z plane",
        ),
    ];
    for (text, expect) in cases {
        std::fs::write(d.join("c.vtk"), text).unwrap();
        let e = fails(&d.join("c.vtk"), &out, &[]);
        assert!(e.contains(expect), "expected `{expect}` in: {e}");
    }
}

#[test]
fn directories_unwritable_outputs_and_unknown_formats() {
    let (dir, _) = valid_vtu();
    let d = dir.path();
    let input = d.join("v.vtu");
    // a directory instead of a file, as input and as output
    std::fs::create_dir(d.join("sub.csv")).unwrap();
    assert!(fails(&d.join("sub.csv"), &d.join("r.csv"), &[]).contains("directory"));
    std::fs::create_dir(d.join("sub.vtk")).unwrap();
    assert!(fails(&d.join("sub.vtk"), &d.join("r.csv"), &[]).contains("directory"));
    assert!(fails(&input, &d.join("sub.csv"), &[]).contains("directory"));
    // output into a missing directory, and below a regular file
    fails(&input, &d.join("missing").join("r.vtu"), &[]);
    fails(&input, &d.join("in.csv").join("r.npz"), &[]);
    // missing input, unknown extensions
    assert!(fails(&d.join("nope.vtu"), &d.join("r.csv"), &[]).contains("nope.vtu"));
    assert!(fails(&input, &d.join("r.xlsx"), &[]).contains("unsupported output format"));
    std::fs::write(d.join("p.dat"), "1 2\n").unwrap();
    assert!(fails(&d.join("p.dat"), &d.join("r.csv"), &[]).contains("unknown input format"));
    // PySPH's own dumps: the two routes that read them are named
    for name in ["run_00026.hdf5", "run_00026.npz"] {
        std::fs::write(d.join(name), b"not read").unwrap();
        let e = fails(&d.join(name), &d.join("r.csv"), &[]);
        assert!(e.contains("sphmoments.read_pysph"), "{e}");
    }
    assert!(!fails(&d.join("p.dat"), &d.join("r.csv"), &[]).contains("read_pysph"));
    // bad --smoothing-length / --support-factor
    let e = run(&[
        "moments",
        "-i",
        s(&input),
        "--dim",
        "2",
        "--smoothing-length",
        "0.1",
        "--support-factor",
        "-2",
        "--volume",
        "0.01",
        "-o",
        s(&d.join("r.csv")),
    ]);
    assert_eq!(e.status.code(), Some(2));
    let e = run(&[
        "moments",
        "-i",
        s(&input),
        "--dim",
        "2",
        "--smoothing-length",
        "0.1",
        "--volume",
        "0.01",
        "-o",
        s(&d.join("r.csv")),
    ]);
    assert_eq!(
        e.status.code(),
        Some(2),
        "--smoothing-length needs --support-factor"
    );
    assert!(!d.join("r.csv").exists());
}

#[test]
fn a_missing_file_is_named_with_its_reason_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let vtu = dir.path().join("good.csv");
    write_csv(&vtu, &lattice(5, 5, 0.1), 0.1);
    let missing = |name: &str| dir.path().join(name);
    // the input in each format, a boundary file, a case file
    let runs: Vec<(Vec<String>, std::path::PathBuf)> = ["a.csv", "a.vtu", "a.vtk"]
        .iter()
        .map(|n| (vec![], missing(n)))
        .chain([(vec!["--boundary".to_string()], missing("wall.csv"))])
        .collect();
    for (extra, path) in &runs {
        let (input, extra): (&Path, Vec<&str>) = if extra.is_empty() {
            (path, vec![])
        } else {
            (&vtu, vec!["--boundary", s(path)])
        };
        let line = fails(input, &out, &extra);
        assert!(line.contains(s(path)), "{line}");
        assert_eq!(
            line.matches("No such file or directory").count(),
            1,
            "{line}"
        );
    }
    let case = missing("case.toml");
    let o = run(&["run", s(&case)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(s(&case)), "{err}");
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
}
