//! `sphmoments classify` through the real binary.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sphmoments"))
}

/// A 20×20 Cartesian block, spacing 1, with a carried-through `tag` column.
fn block(dir: &std::path::Path) -> std::path::PathBuf {
    let mut s = String::from("x,y,tag\n");
    for j in 0..20 {
        for i in 0..20 {
            s.push_str(&format!(
                "{},{},{}\n",
                i as f64 + 0.5,
                j as f64 + 0.5,
                i + 20 * j
            ));
        }
    }
    let p = dir.join("block.csv");
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn classify_writes_flags_scores_and_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let input = block(dir.path());
    let out = dir.path().join("out.csv");
    let o = bin()
        .args(["classify", "-i"])
        .arg(&input)
        .args(["--dim", "2", "--h", "3", "--volume", "1", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let expected = "id,x,y,n_h,sum_r,det_err,lambda_min,m00,m01,m02,m10,m11,m12,m20,m21,m22,\
                    free_surface,low_resolution,nonuniform,refine,coarsen,surface_score,\
                    low_resolution_score,nonuniform_score,tag";
    assert_eq!(header.join(","), expected);
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 400);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // exactly the outer ring of the block is surface: 4·20 − 4 = 76 particles
    let surface: Vec<usize> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r[col("free_surface")] == "1")
        .map(|(a, _)| a)
        .collect();
    assert_eq!(surface.len(), 76);
    assert!(surface.iter().all(|&a| {
        let (i, j) = (a % 20, a / 20);
        i == 0 || j == 0 || i == 19 || j == 19
    }));
    assert!(rows.iter().all(|r| r[col("refine")] == "0"));
    // coarsen: every particle with a full support (farther than h = 3 from the edges), no
    // surface particle
    let coarsen: Vec<usize> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r[col("coarsen")] == "1")
        .map(|(a, _)| a)
        .collect();
    for a in 0..400 {
        let (i, j) = (a % 20, a / 20);
        if (3..17).contains(&i) && (3..17).contains(&j) {
            assert!(coarsen.contains(&a), "interior particle {a} not coarsen");
        }
    }
    assert!(coarsen.iter().all(|a| !surface.contains(a)));
    assert_eq!(rows[7][col("tag")], "7");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("free_surface: 76 of 400 (19.00 %)"),
        "{stderr}"
    );
    let coarsen_line = format!("coarsen: {} of 400", coarsen.len());
    for flag in [
        "low_resolution: 0 of 400",
        "nonuniform: 0 of 400",
        "refine: 0 of 400",
        coarsen_line.as_str(),
    ] {
        assert!(stderr.contains(flag), "{stderr}");
    }
}

#[test]
fn both_methods_add_their_own_columns() {
    let dir = tempfile::tempdir().unwrap();
    let input = block(dir.path());
    let out = dir.path().join("both.csv");
    let o = bin()
        .args(["classify", "--surface-method", "both", "-i"])
        .arg(&input)
        .args(["--dim", "2", "--h", "3", "--volume", "1", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.contains(
        "free_surface_paper,free_surface_marrone,surface_score_paper,surface_score_marrone"
    ));
}

#[test]
fn bad_usage_exits_with_2() {
    let dir = tempfile::tempdir().unwrap();
    let input = block(dir.path());
    let out = dir.path().join("x.csv");
    let run = |extra: &[&str]| {
        bin()
            .args(["classify", "-i"])
            .arg(&input)
            .args(["--dim", "2", "--h", "3", "--volume", "1", "-o"])
            .arg(&out)
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run(&["--surface-method", "nearest"]);
    assert_eq!(o.status.code(), Some(2));
    let o = run(&["--coarsen-margin", "1.5"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = run(&["--lambda-candidate", "0.1"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = bin()
        .args([
            "classify",
            "-i",
            "/nonexistent.csv",
            "--dim",
            "2",
            "--h",
            "3",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
}

/// Rows (x, y, free_surface) of a classify output CSV.
fn surface_rows(path: &std::path::Path) -> Vec<(f64, f64, u32)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (x, y, s) = (col("x"), col("y"), col("free_surface"));
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (
                c[x].parse().unwrap(),
                c[y].parse().unwrap(),
                c[s].parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn boundary_particles_complete_the_support_at_a_wall() {
    // a 30 × 10 block (spacing 1) resting on three layers of wall particles
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (mut fluid, mut wall, mut both) = (
        String::from("x,y\n"),
        String::from("x,y\n"),
        String::from("x,y,type\n"),
    );
    for j in 0..10 {
        for i in 0..30 {
            let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
            fluid.push_str(&format!("{x},{y}\n"));
            both.push_str(&format!("{x},{y},0\n"));
        }
    }
    for k in 0..3 {
        for i in -4..34 {
            let (x, y) = (i as f64 + 0.5, -(k as f64) - 0.5);
            wall.push_str(&format!("{x},{y}\n"));
            both.push_str(&format!("{x},{y},1\n"));
        }
    }
    let (f, w, b) = (d.join("fluid.csv"), d.join("wall.csv"), d.join("both.csv"));
    std::fs::write(&f, fluid).unwrap();
    std::fs::write(&w, wall).unwrap();
    std::fs::write(&b, both).unwrap();
    let classify = |input: &std::path::Path, extra: &[&str], out: &str| {
        let out = d.join(out);
        let o = bin()
            .args(["classify", "-i"])
            .arg(input)
            .args(["--dim", "2", "--h", "3.1", "--volume", "1", "-o"])
            .arg(&out)
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    // bottom row away from the open sides (more than h from x = 0 and x = 30)
    let bottom = |rows: &[(f64, f64, u32)]| -> (usize, usize) {
        let row: Vec<_> = rows
            .iter()
            .filter(|r| r.1 == 0.5 && r.0 > 4.0 && r.0 < 26.0)
            .collect();
        (row.iter().filter(|r| r.2 == 1).count(), row.len())
    };
    let alone = surface_rows(&classify(&f, &[], "alone.csv"));
    let (flagged, n) = bottom(&alone);
    assert_eq!(alone.len(), 300);
    assert!(
        flagged * 2 > n,
        "without the wall the bottom row is surface: {flagged} of {n}"
    );
    let with_wall = classify(&f, &["--boundary", w.to_str().unwrap()], "wall.out.csv");
    let rows = surface_rows(&with_wall);
    assert_eq!(rows.len(), 300, "only the main input's rows are output");
    assert_eq!(
        bottom(&rows).0,
        0,
        "with the wall no bottom-row particle is surface"
    );
    // the top row stays surface
    assert!(
        rows.iter()
            .filter(|r| r.1 == 9.5 && r.0 > 4.0 && r.0 < 26.0)
            .all(|r| r.2 == 1)
    );
    // one file with a type array gives the same result; the type column is carried through
    let tagged = classify(&b, &["--boundary-where", "type=1"], "tagged.csv");
    let (t1, t2) = (
        std::fs::read_to_string(&with_wall).unwrap(),
        std::fs::read_to_string(&tagged).unwrap(),
    );
    // the carried-through `type` column is the last one of the tagged output
    let without_last = |t: &str| -> Vec<String> {
        t.lines()
            .map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a).to_string())
            .collect()
    };
    assert!(t2.lines().next().unwrap().ends_with(",type"));
    assert_eq!(
        t1.lines().map(str::to_string).collect::<Vec<_>>(),
        without_last(&t2)
    );
    // a missing array is a usage error naming it
    let o = bin()
        .args(["classify", "-i"])
        .arg(&b)
        .args([
            "--dim",
            "2",
            "--h",
            "3.1",
            "--volume",
            "1",
            "--boundary-where",
            "kind=1",
            "-o",
        ])
        .arg(d.join("x.csv"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`kind`"));
}

#[test]
fn a_periodic_lattice_has_no_boundary_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let input = block(dir.path()); // 20 × 20, spacing 1, in [0, 20]²
    let out = dir.path().join("p.csv");
    let o = bin()
        .args(["classify", "-i"])
        .arg(&input)
        .args(["--dim", "2", "--h", "3.1", "--volume", "1"])
        .args([
            "--periodic",
            "x,y",
            "--domain",
            "0,20",
            "--domain",
            "0,20",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 400);
    // every particle sees the same neighbourhood: identical n_h and M, no flag
    let first = &rows[0];
    for r in &rows {
        assert_eq!(r[col("n_h")], first[col("n_h")]);
        for name in ["m00", "m11", "m22", "m12"] {
            let (a, b): (f64, f64) = (
                r[col(name)].parse().unwrap(),
                first[col(name)].parse().unwrap(),
            );
            assert!((a - b).abs() < 1e-12, "{name}: {a} vs {b}");
        }
        assert_eq!(r[col("free_surface")], "0");
    }
    // n_h = #{(i, j) ≠ 0 : i² + j² < 3.1²} = 28 (i² + j² ≤ 9), the same for every particle
    assert_eq!(first[col("n_h")], "28");
    // a particle outside the domain, or a missing --domain, is a usage error
    for extra in [
        &["--periodic", "x", "--domain", "1,20"][..],
        &["--periodic", "x"][..],
    ] {
        let o = bin()
            .args(["classify", "-i"])
            .arg(&input)
            .args(["--dim", "2", "--h", "3.1", "--volume", "1", "-o"])
            .arg(dir.path().join("x.csv"))
            .args(extra)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
    }
}
