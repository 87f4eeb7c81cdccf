//! `sphmoments moments` and `sphmoments kernels` through the real binary: good input gives the
//! docs/conventions.md § 6 columns; every kind of bad input gives a one-line error naming file, line and
//! column, exit code 2, no panic and no output file.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sphmoments"))
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Run `moments` and expect failure with exit code 2 and a message containing `needles`.
fn expect_bad(dir: &Path, input: &Path, extra: &[&str], needles: &[&str]) {
    let out = dir.join("out.csv");
    let _ = std::fs::remove_file(&out);
    let mut cmd = bin();
    cmd.args(["moments", "-i"])
        .arg(input)
        .args(["--dim", "2", "-o"])
        .arg(&out)
        .args(extra);
    if !extra.contains(&"--h") {
        cmd.args(["--h", "0.3"]);
    }
    let res = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(
        stderr.trim().lines().count(),
        1,
        "one-line error expected: {stderr}"
    );
    for n in needles {
        assert!(stderr.contains(n), "`{n}` missing in: {stderr}");
    }
    assert!(!out.exists(), "no output on error");
}

#[test]
fn bad_input_is_reported_with_location() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let cases: &[(&str, &str, &[&str], &[&str])] = &[
        (
            "missing.csv",
            "x,volume\n0,1\n",
            &[],
            &["missing.csv:1", "column `y`", "missing column"],
        ),
        (
            "dup.csv",
            "x,y,x\n0,0,0\n",
            &[],
            &["dup.csv:1", "column `x`", "duplicate"],
        ),
        (
            "nonnum.csv",
            "x,y,volume\n0,0,1\n0,abc,1\n",
            &[],
            &["nonnum.csv:3", "column `y`", "not a number"],
        ),
        (
            "nan.csv",
            "x,y,volume\n0,0,1\nNaN,0,1\n",
            &[],
            &["nan.csv:3", "column `x`", "finite"],
        ),
        (
            "inf.csv",
            "x,y,volume\n0,0,1\n0,0,inf\n",
            &[],
            &["inf.csv:3", "column `volume`", "finite"],
        ),
        ("empty.csv", "", &[], &["empty.csv", "empty"]),
        (
            "header_only.csv",
            "x,y,volume\n",
            &[],
            &["header_only.csv", "no particles"],
        ),
        (
            "dim.csv",
            "x,y,z,volume\n0,0,0,1\n",
            &[],
            &["dim.csv:1", "column `z`", "--dim 3"],
        ),
        (
            "fields.csv",
            "x,y,volume\n0,0\n",
            &[],
            &["fields.csv:2", "2 fields"],
        ),
        (
            "negvol.csv",
            "x,y,volume\n0,0,-1\n",
            &[],
            &["negvol.csv:2", "column `volume`", "positive"],
        ),
        (
            "mass_only.csv",
            "x,y,mass\n0,0,1\n",
            &[],
            &["mass_only.csv:1", "column `density`"],
        ),
        ("novol.csv", "x,y\n0,0\n", &[], &["novol.csv", "--volume"]),
    ];
    for (name, text, extra, needles) in cases {
        let p = write(d, name, text);
        expect_bad(d, &p, extra, needles);
    }
    let good = write(d, "good.csv", "x,y,volume\n0,0,1\n");
    expect_bad(d, &good, &["--h", "0"], &["--h"]);
    expect_bad(d, &good, &["--h", "-1"], &["--h"]);
    let good2 = write(d, "good2.csv", "x,y\n0,0\n");
    expect_bad(d, &good2, &["--volume", "0"], &["--volume"]);
    // a 2D file read as 3D
    let out = d.join("o3.csv");
    let res = bin()
        .args(["moments", "-i"])
        .arg(&good)
        .args(["--dim", "3", "--h", "1", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(res.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&res.stderr).contains("column `z`"));
    // missing file, a directory as input, unknown kernel, bad dimension
    expect_bad(d, &d.join("nope.csv"), &[], &["nope.csv"]);
    expect_bad(d, d, &[], &["directory"]);
    let res = bin()
        .args(["moments", "-i"])
        .arg(&good)
        .args(["--dim", "2", "--h", "1", "--kernel", "foo", "-o", "x.csv"])
        .output()
        .unwrap();
    assert_eq!(res.status.code(), Some(2));
    let res = bin()
        .args(["moments", "-i"])
        .arg(&good)
        .args(["--dim", "4", "--h", "1", "-o", "x.csv"])
        .output()
        .unwrap();
    assert_eq!(res.status.code(), Some(2));
}

#[test]
fn good_input_gives_design_columns() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    // 3 particles with mass/density, one carried-through column
    let input = write(
        d,
        "p.csv",
        "# comment\nx,y,mass,density,tag\n0,0,2,1000,a\n0.1,0,2,1000,b\n5,5,2,1000,c\n",
    );
    let out = d.join("m.csv");
    let res = bin()
        .args(["moments", "-i"])
        .arg(&input)
        .args(["--dim", "2", "--h", "0.3", "--cheap", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        res.status.success(),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "id,x,y,n_h,sum_r,det_err,lambda_min,m00,m01,m02,m10,m11,m12,m20,m21,m22,det_err_con,tag"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[0][0], "0");
    assert_eq!(rows[0][3], "1"); // one neighbour
    assert_eq!(rows[2][3], "0"); // isolated
    assert_eq!(rows[2][5], "1"); // det_err of an isolated particle
    assert_eq!(rows[1][17], "b");
    // shortest round-trip floats: parse back exactly what the library computes
    let sum_r: f64 = rows[0][4].parse().unwrap();
    assert_eq!(sum_r, 0.1);
}

#[test]
fn kernels_table_and_curves() {
    let res = bin().args(["kernels", "--dim", "2"]).output().unwrap();
    assert!(res.status.success());
    let text = String::from_utf8_lossy(&res.stdout);
    assert_eq!(text.lines().count(), 8);
    let c2 = text.lines().find(|l| l.starts_with("wendland-c2")).unwrap();
    let vals: Vec<f64> = c2
        .split_whitespace()
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect();
    // 12 significant digits in the table (full precision in --csv)
    assert!((vals[0] - 7.0 / std::f64::consts::PI).abs() < 5e-12 * vals[0]);
    assert!((vals[2] - 14.4).abs() < 1e-12);
    let t = tempfile::tempdir().unwrap();
    let csv = t.path().join("k.csv");
    let res = bin()
        .args(["kernels", "--dim", "3", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(res.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("zeta,wendland-c2_w,wendland-c2_dwdr,"));
    assert_eq!(text.lines().count(), 202);
    let last: Vec<&str> = text.lines().last().unwrap().split(',').collect();
    assert_eq!(last[0], "1");
    assert!(last[1..].iter().all(|v| *v == "0"), "W = 0 at ζ = 1");
    let res = bin().args(["kernels", "--dim", "4"]).output().unwrap();
    assert_eq!(res.status.code(), Some(2));
}

#[test]
fn a_support_radius_in_the_wrong_unit_is_caught_before_the_work() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let mut csv = String::from("x,y,volume\n");
    for k in 0..400 {
        csv.push_str(&format!(
            "{},{},0.0001\n",
            (k % 20) as f64 * 0.01,
            (k / 20) as f64 * 0.01
        ));
    }
    let input = write(d, "lattice.csv", &csv);
    // h = 30 with spacing 0.01: 3000 spacings, about 2.8e7 neighbours per particle
    expect_bad(
        d,
        &input,
        &["--h", "30"],
        &["3000 spacings per support", "mm", "--force"],
    );
    let out = d.join("forced.csv");
    let run = |h: &str, extra: &[&str]| {
        bin()
            .args(["moments", "-i"])
            .arg(&input)
            .args(["--dim", "2", "--h", h, "-o"])
            .arg(&out)
            .args(extra)
            .output()
            .unwrap()
    };
    let forced = run("30", &["--force"]);
    assert!(
        forced.status.success(),
        "{}",
        String::from_utf8_lossy(&forced.stderr)
    );
    // 1.2 spacings per support: about 3.5 neighbours, a warning but a result
    let sparse = run("0.012", &[]);
    let stderr = String::from_utf8_lossy(&sparse.stderr);
    assert!(sparse.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning") && stderr.contains("neighbours per particle"),
        "{stderr}"
    );
    // the usual h = 3 dx says nothing
    let usual = run("0.03", &[]);
    assert!(!String::from_utf8_lossy(&usual.stderr).contains("warning"));
}

#[test]
fn a_smoothing_length_per_particle_uses_the_pair_mean() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let hs = |x: f64| if x < 5.0 { 1.55 } else { 1.05 };
    let mut pts = Vec::new();
    let (mut uniform, mut mixed) = (String::from("x,y,h\n"), String::from("x,y,h\n"));
    for k in 0..100 {
        let (x, y) = ((k % 10) as f64, (k / 10) as f64);
        pts.push((x, y));
        uniform.push_str(&format!("{x},{y},1.55\n"));
        mixed.push_str(&format!("{x},{y},{}\n", hs(x)));
    }
    let (u, m) = (write(d, "u.csv", &uniform), write(d, "m.csv", &mixed));
    let run = |input: &Path, args: &[&str], out: &str| {
        let out = d.join(out);
        let o = bin()
            .args(["moments", "-i"])
            .arg(input)
            .args(["--dim", "2", "--volume", "1", "-o"])
            .arg(&out)
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    // every h_s equal: the same numbers as --h 3.1
    let from = run(
        &u,
        &["--smoothing-length-from", "h", "--support-factor", "2"],
        "a.csv",
    );
    let plain = run(&u, &["--h", "3.1"], "b.csv");
    assert_eq!(from, plain);
    // mixed: n_h counts the b with |r_ab| < (h_a + h_b)/2, h = 2 h_s
    let text = run(
        &m,
        &["--smoothing-length-from", "h", "--support-factor", "2"],
        "c.csv",
    );
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "n_h").unwrap();
    for (a, line) in lines.enumerate() {
        let n_h: u32 = line.split(',').nth(col).unwrap().parse().unwrap();
        let (xa, ya) = pts[a];
        let expected = pts
            .iter()
            .enumerate()
            .filter(|&(b, &(xb, yb))| {
                let h_ab = hs(xa) + hs(xb); // (2 h_s,a + 2 h_s,b)/2
                b != a && (xa - xb).powi(2) + (ya - yb).powi(2) < h_ab * h_ab
            })
            .count() as u32;
        assert_eq!(n_h, expected, "particle {a}");
    }
    // a missing or bad array is a usage error
    let o = bin()
        .args(["moments", "-i"])
        .arg(&m)
        .args([
            "--dim",
            "2",
            "--volume",
            "1",
            "--smoothing-length-from",
            "hsml",
        ])
        .args(["--support-factor", "2", "-o"])
        .arg(d.join("x.csv"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`hsml`"));
}

#[test]
fn kernels_prints_twelve_significant_digits() {
    let o = bin().args(["kernels", "--dim", "2"]).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    let row = text.lines().find(|l| l.starts_with("wendland-c2")).unwrap();
    assert!(row.trim_end().ends_with(" 14.4"), "{row}");
    let poly = text.lines().find(|l| l.starts_with("poly6")).unwrap();
    assert!(poly.trim_end().ends_with(" 10"), "{poly}");
    assert!(!text.contains("99999"), "{text}");
}

#[test]
fn an_npz_input_gives_the_bytes_of_the_same_particles_in_csv() {
    // the same jittered lattice (one seed) written as CSV and as NPZ by `generate`, read back by
    // `moments` and `classify`: the NPZ reader must hand over the same positions and volumes
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for ext in ["csv", "npz"] {
        let status = bin()
            .args([
                "generate", "jittered", "--dim", "2", "--dx", "0.1", "--jitter", "0.2",
            ])
            .args(["--extent", "2,1", "--output"])
            .arg(d.join(format!("g.{ext}")))
            .status()
            .unwrap();
        assert!(status.success());
        for cmd in ["moments", "classify"] {
            let status = bin()
                .args([cmd, "-i"])
                .arg(d.join(format!("g.{ext}")))
                .args(["--dim", "2", "--h", "0.3", "-o"])
                .arg(d.join(format!("{cmd}_{ext}.csv")))
                .status()
                .unwrap();
            assert!(status.success(), "{cmd} on g.{ext}");
        }
    }
    for cmd in ["moments", "classify"] {
        let a = std::fs::read(d.join(format!("{cmd}_csv.csv"))).unwrap();
        let b = std::fs::read(d.join(format!("{cmd}_npz.csv"))).unwrap();
        assert!(a.len() > 1000 && a == b, "{cmd}: the NPZ route differs");
    }
    // an NPZ without positions names the file and the PySPH route
    expect_bad(
        d,
        &d.join("g.npz").with_file_name("nope.npz"),
        &[],
        &["No such file"],
    );
    std::fs::write(d.join("bad.npz"), b"PK not an archive").unwrap();
    expect_bad(d, &d.join("bad.npz"), &[], &["bad.npz", "read_pysph"]);
}
