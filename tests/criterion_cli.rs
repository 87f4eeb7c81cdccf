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
