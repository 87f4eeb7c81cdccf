//! Helpers shared by the I/O integration tests: running the real binary, Python availability,
//! small particle files.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Run `sphmoments` with `args`.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sphmoments"))
        .args(args)
        .output()
        .expect("the binary starts")
}

/// Run `sphmoments` and require success.
pub fn run_ok(args: &[&str]) -> Output {
    let out = run(args);
    assert!(
        out.status.success(),
        "sphmoments {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The Python interpreter that has the readers (vtk, numpy, pyvista): `$SPHMOMENTS_READERS_PYTHON`
/// (scripts/test-all.sh sets it to its venv's, target/readers-venv/bin/python), else `python3`.
pub fn readers_python() -> std::ffi::OsString {
    std::env::var_os("SPHMOMENTS_READERS_PYTHON")
        .filter(|p| !p.is_empty())
        .unwrap_or_else(|| "python3".into())
}

/// True when the readers' Python (`readers_python`) with vtk, numpy and pyvista is available.
/// Without them the caller skips, except under CI (env CI set), where this panics: the VTK checks
/// must run there.
pub fn python_ready() -> bool {
    let ok = Command::new(readers_python())
        .args(["-c", "import vtk, numpy, pyvista"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but {:?} with vtk, numpy and pyvista is missing (scripts/test-all.sh \
             installs them into target/readers-venv)",
            readers_python()
        );
        eprintln!(
            "note: {:?} with vtk/numpy/pyvista not found; skipping the VTK reader check",
            readers_python()
        );
    }
    ok
}

/// Run a script of tests/python with arguments and require exit code 0.
pub fn python(script: &str, args: &[&str]) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/python")
        .join(script);
    let out = Command::new(readers_python())
        .arg(script)
        .args(args)
        .output()
        .expect("the readers' Python starts");
    assert!(
        out.status.success(),
        "python {args:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A jittered `nx × ny` lattice of spacing `dx` (deterministic, no RNG crate needed).
pub fn lattice(nx: usize, ny: usize, dx: f64) -> Vec<[f64; 2]> {
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut u = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    (0..nx * ny)
        .map(|k| {
            let (i, j) = ((k % nx) as f64, (k / nx) as f64);
            [(i + 0.5 + 0.2 * u()) * dx, (j + 0.5 + 0.2 * u()) * dx]
        })
        .collect()
}

/// Write a 2D CSV with x, y, volume, a numeric extra column `p` and a text column `label`.
pub fn write_csv(path: &Path, pos: &[[f64; 2]], dx: f64) {
    let mut s = String::from("x,y,volume,p,label\n");
    for (k, p) in pos.iter().enumerate() {
        let vol = dx * dx * (1.0 + 0.01 * (k % 7) as f64);
        s.push_str(&format!(
            "{},{},{vol},{},w{}\n",
            p[0],
            p[1],
            1000.0 + k as f64,
            k % 3
        ));
    }
    std::fs::write(path, s).unwrap();
}

/// The first `n` columns of every line of a CSV file.
pub fn csv_prefix(path: &Path, n: usize) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').take(n).collect::<Vec<_>>().join(","))
        .collect()
}

/// Assert two line lists are equal, reporting only the first difference.
pub fn assert_same_lines(a: &[String], b: &[String]) {
    assert_eq!(a.len(), b.len(), "different number of lines");
    if let Some(i) = (0..a.len()).find(|&i| a[i] != b[i]) {
        panic!("line {} differs:\n  {}\n  {}", i + 1, a[i], b[i]);
    }
}
