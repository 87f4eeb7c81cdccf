//! Files written by sphmoments open in VTK's own reader (Python `vtk`), pyvista's PVD reader and
//! `numpy.load` with the same numbers as the CSV output; files written by other SPH codes
//! (legacy VTK in DualSPHysics style) are analysed like the equivalent CSV.

mod io_util;

use io_util::*;
use sphmoments::io::{self, VolumeSource, vtk_xml};
use sphmoments::kernel::{Kernel, KernelKind};
use sphmoments::moments;
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn vtu_pvd_npz_match_the_csv_in_vtk_pyvista_and_numpy() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let dx = 0.1;
    let pos = lattice(24, 17, dx);
    write_csv(&d.join("in.csv"), &pos, dx);
    let (csv, vtu_a, npz) = (d.join("m.csv"), d.join("m.vtu"), d.join("m.npz"));
    for out in [&csv, &vtu_a, &npz] {
        run_ok(&[
            "moments",
            "-i",
            s(&d.join("in.csv")),
            "--dim",
            "2",
            "--h",
            "0.3",
            "--cheap",
            "-o",
            s(out),
        ]);
    }
    // the same diagnostics through the library, written base64-inline, and a two-step series
    let file = io::read_particles::<2>(&d.join("in.csv"), &VolumeSource::default()).unwrap();
    let k = Kernel::<2>::new(KernelKind::WendlandC2, 0.3).unwrap();
    let diag = moments::compute(&file.positions, file.volumes.as_ref().unwrap(), &k, true).unwrap();
    let mut view = diag.table_view(&file.positions);
    view.extend_from(&file.extra);
    let vtu_b = d.join("m_b64.vtu");
    vtk_xml::write_vtu_view(&vtu_b, &file.positions, &view, vtk_xml::Encoding::Base64).unwrap();
    let pvd = d.join("series.pvd");
    vtk_xml::write_pvd(&pvd, &[(0.0, vtu_a.clone()), (0.5, vtu_b.clone())]).unwrap();

    // our own readers give the positions back exactly
    for f in [&vtu_a, &vtu_b] {
        let back = io::read_particles::<2>(f, &VolumeSource::default()).unwrap();
        assert_eq!(back.positions, file.positions);
        assert!(back.volumes.is_none(), "moments output has no volume array");
    }
    if python_ready() {
        python(
            "check_vtu.py",
            &[s(&csv), s(&vtu_a), s(&vtu_b), s(&pvd), s(&npz)],
        );
    }
}

#[test]
fn the_checker_detects_a_difference() {
    // the comparison can fail: a CSV without --cheap lacks det_err_con
    if !python_ready() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let pos = lattice(8, 8, 0.1);
    write_csv(&d.join("in.csv"), &pos, 0.1);
    run_ok(&[
        "moments",
        "-i",
        s(&d.join("in.csv")),
        "--dim",
        "2",
        "--h",
        "0.3",
        "-o",
        s(&d.join("m.csv")),
    ]);
    run_ok(&[
        "moments",
        "-i",
        s(&d.join("in.csv")),
        "--dim",
        "2",
        "--h",
        "0.3",
        "--cheap",
        "-o",
        s(&d.join("m.vtu")),
    ]);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/check_vtu.py");
    let out = std::process::Command::new(readers_python())
        .args([s(&script), s(&d.join("m.csv")), s(&d.join("m.vtu"))])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("det_err_con"));
}

#[test]
fn reading_a_written_vtu_reproduces_the_analysis() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let pos = lattice(15, 12, 0.1);
    let mut csv = String::from("x,y\n");
    for p in &pos {
        csv.push_str(&format!("{},{}\n", p[0], p[1]));
    }
    std::fs::write(d.join("in.csv"), csv).unwrap();
    let args = ["--dim", "2", "--h", "0.3", "--volume", "0.01"];
    let first = d.join("a.vtu");
    run_ok(
        &[
            &["moments", "-i", s(&d.join("in.csv")), "-o", s(&first)][..],
            &args,
        ]
        .concat(),
    );
    run_ok(
        &[
            &[
                "moments",
                "-i",
                s(&d.join("in.csv")),
                "-o",
                s(&d.join("a.csv")),
            ][..],
            &args,
        ]
        .concat(),
    );
    // analysing the .vtu again: same positions, so the same moments (the carried-through old
    // moments columns are dropped in favour of the new ones)
    run_ok(
        &[
            &["moments", "-i", s(&first), "-o", s(&d.join("b.csv"))][..],
            &args,
        ]
        .concat(),
    );
    assert_same_lines(
        &csv_prefix(&d.join("a.csv"), 16),
        &csv_prefix(&d.join("b.csv"), 16),
    );
}

/// A DualSPHysics-style legacy file by hand: float32 points in the x-z plane, `Mass`, `Rhop`
/// (float32), `Idp` (uint32), `Vel` (3 × float32), version 3.0, VERTICES.
fn dualsphysics_like(binary: bool, pos: &[[f64; 2]], dx: f64) -> (Vec<u8>, String) {
    let n = pos.len();
    let mut f = format!(
        "# vtk DataFile Version 3.0\nDualSPHysics-like output\n{}\nDATASET POLYDATA\nPOINTS {n} float\n",
        if binary { "BINARY" } else { "ASCII" }
    )
    .into_bytes();
    let put_f32 = |f: &mut Vec<u8>, v: f32| {
        if binary {
            f.extend_from_slice(&v.to_be_bytes());
        } else {
            f.extend_from_slice(format!("{} ", v as f64).as_bytes());
        }
    };
    let mut reference = String::from("x,y,volume\n");
    let mass = (1000.0 * dx * dx) as f32;
    for (k, p) in pos.iter().enumerate() {
        let (x, z) = (p[0] as f32, p[1] as f32);
        put_f32(&mut f, x);
        put_f32(&mut f, 0.0);
        put_f32(&mut f, z);
        let rho = 1000.0f32 + (k % 5) as f32;
        reference.push_str(&format!(
            "{},{},{}\n",
            x as f64,
            z as f64,
            mass as f64 / rho as f64
        ));
    }
    f.extend_from_slice(format!("\nVERTICES {n} {}\n", 2 * n).as_bytes());
    for k in 0..n as i32 {
        for v in [1, k] {
            if binary {
                f.extend_from_slice(&v.to_be_bytes());
            } else {
                f.extend_from_slice(format!("{v} ").as_bytes());
            }
        }
    }
    f.extend_from_slice(
        format!("\nPOINT_DATA {n}\nSCALARS Idp unsigned_int\nLOOKUP_TABLE default\n").as_bytes(),
    );
    for k in 0..n as u32 {
        if binary {
            f.extend_from_slice(&k.to_be_bytes());
        } else {
            f.extend_from_slice(format!("{k} ").as_bytes());
        }
    }
    f.extend_from_slice(b"\nVECTORS Vel float\n");
    for k in 0..3 * n {
        put_f32(&mut f, 0.25 * k as f32);
    }
    for (name, value) in [("Mass", None), ("Rhop", Some(()))] {
        f.extend_from_slice(format!("\nSCALARS {name} float 1\nLOOKUP_TABLE default\n").as_bytes());
        for k in 0..n {
            put_f32(
                &mut f,
                if value.is_some() {
                    1000.0 + (k % 5) as f32
                } else {
                    mass
                },
            );
        }
    }
    f.push(b'\n');
    (f, reference)
}

#[test]
fn dualsphysics_style_legacy_vtk_is_analysed_like_the_equivalent_csv() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let dx = 0.01;
    let pos = lattice(20, 15, dx);
    for binary in [false, true] {
        let (vtk, reference) = dualsphysics_like(binary, &pos, dx);
        std::fs::write(d.join("p.vtk"), vtk).unwrap();
        std::fs::write(d.join("ref.csv"), reference).unwrap();
        let base = [
            "--dim",
            "2",
            "--kernel",
            "cubic-spline",
            "--smoothing-length",
            "0.013",
            "--support-factor",
            "2",
        ];
        run_ok(
            &[
                &[
                    "moments",
                    "-i",
                    s(&d.join("p.vtk")),
                    "-o",
                    s(&d.join("a.csv")),
                ][..],
                &base,
            ]
            .concat(),
        );
        run_ok(
            &[
                &[
                    "moments",
                    "-i",
                    s(&d.join("ref.csv")),
                    "-o",
                    s(&d.join("b.csv")),
                ][..],
                &base,
            ]
            .concat(),
        );
        assert_same_lines(
            &csv_prefix(&d.join("a.csv"), 16),
            &csv_prefix(&d.join("b.csv"), 16),
        );
        // classify reads the same file the same way: identical flags, and the block's outer
        // layer (66 of the 20 × 15 particles) is free surface
        for (input, out) in [("p.vtk", "fa.csv"), ("ref.csv", "fb.csv")] {
            run_ok(
                &[
                    &["classify", "-i", s(&d.join(input)), "-o", s(&d.join(out))][..],
                    &base,
                ]
                .concat(),
            );
        }
        let flags = |f: &str| -> Vec<String> {
            let text = std::fs::read_to_string(d.join(f)).unwrap();
            let mut lines = text.lines();
            let names: Vec<&str> = lines.next().unwrap().split(',').collect();
            let cols: Vec<usize> = ["free_surface", "low_resolution", "nonuniform", "refine"]
                .iter()
                .map(|n| names.iter().position(|m| m == n).expect("flag column"))
                .collect();
            lines
                .map(|l| {
                    let v: Vec<&str> = l.split(',').collect();
                    cols.iter().map(|&c| v[c]).collect::<Vec<_>>().join(",")
                })
                .collect()
        };
        let (fa, fb) = (flags("fa.csv"), flags("fb.csv"));
        assert_eq!(fa, fb);
        let surface = fa.iter().filter(|r| r.starts_with('1')).count();
        assert!(surface >= 66, "outer layer flagged: {surface}");
        // carried through: Idp and the three Vel components; Mass and Rhop became the volume
        let header = std::fs::read_to_string(d.join("a.csv")).unwrap();
        assert!(
            header
                .lines()
                .next()
                .unwrap()
                .ends_with("m22,Idp,Vel_0,Vel_1,Vel_2")
        );
        // --h 0.026 is the same support radius as 2 × 0.013
        run_ok(&[
            "moments",
            "-i",
            s(&d.join("p.vtk")),
            "--dim",
            "2",
            "--kernel",
            "cubic-spline",
            "--h",
            "0.026",
            "-o",
            s(&d.join("c.csv")),
        ]);
        assert_same_lines(
            &csv_prefix(&d.join("a.csv"), 16),
            &csv_prefix(&d.join("c.csv"), 16),
        );
    }
}

#[test]
fn legacy_vtk_written_by_vtk_itself_is_read_like_vtk_reads_it() {
    if !python_ready() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for mode in ["ascii", "binary"] {
        let vtk = d.join(format!("{mode}.vtk"));
        python("make_legacy.py", &[s(&vtk), mode, "18", "11", "0.02", "3"]);
        let base = ["--dim", "2", "--h", "0.06"];
        run_ok(
            &[
                &["moments", "-i", s(&vtk), "-o", s(&d.join("a.csv"))][..],
                &base,
            ]
            .concat(),
        );
        let reference = format!("{}.csv", s(&vtk));
        run_ok(
            &[
                &["moments", "-i", &reference, "-o", s(&d.join("b.csv"))][..],
                &base,
            ]
            .concat(),
        );
        assert_same_lines(
            &csv_prefix(&d.join("a.csv"), 16),
            &csv_prefix(&d.join("b.csv"), 16),
        );
        let header = std::fs::read_to_string(d.join("a.csv")).unwrap();
        assert!(
            header
                .lines()
                .next()
                .unwrap()
                .ends_with("Idp,Vel_0,Vel_1,Vel_2,Type"),
            "{mode}"
        );
    }
}

#[test]
fn named_arrays_select_volume_mass_and_density() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let dx = 0.01;
    let pos = lattice(10, 10, dx);
    let (vtk, _) = dualsphysics_like(false, &pos, dx);
    // rename the arrays so they are not recognised
    let text = String::from_utf8(vtk)
        .unwrap()
        .replace("Mass", "M_custom")
        .replace("Rhop", "R_custom");
    std::fs::write(d.join("p.vtk"), text).unwrap();
    let input = d.join("p.vtk");
    let base = [
        "moments",
        "-i",
        s(&input),
        "--dim",
        "2",
        "--h",
        "0.03",
        "-o",
    ];
    let out = run(&[&base[..], &[s(&d.join("x.csv"))]].concat());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--mass-from"));
    run_ok(
        &[
            &base[..],
            &[
                s(&d.join("x.csv")),
                "--mass-from",
                "M_custom",
                "--density-from",
                "R_custom",
            ],
        ]
        .concat(),
    );
    // the volume m/ρ is what --volume-from gives with a precomputed array
    let out = run(&[&base[..], &[s(&d.join("y.csv")), "--volume-from", "nope"]].concat());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no point-data array `nope`"));
}

#[test]
fn csv_columns_named_like_other_codes_give_the_volume() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let pos = lattice(9, 7, 0.1);
    let (mut a, mut b, mut c) = (
        String::from("x,y,volume\n"),
        String::from("x,y,Mass,Rhop\n"),
        String::from("x,y,mymass,myrho\n"),
    );
    for (k, p) in pos.iter().enumerate() {
        let (m, rho) = (10.0 + k as f64, 1000.0 + (k % 3) as f64);
        a.push_str(&format!("{},{},{}\n", p[0], p[1], m / rho));
        b.push_str(&format!("{},{},{m},{rho}\n", p[0], p[1]));
        c.push_str(&format!("{},{},{m},{rho}\n", p[0], p[1]));
    }
    for (name, text) in [("a.csv", a), ("b.csv", b), ("c.csv", c)] {
        std::fs::write(d.join(name), text).unwrap();
    }
    let go = |input: &str, output: &str, extra: &[&str]| {
        let (i, o) = (d.join(input), d.join(output));
        let args = [
            &[
                "moments",
                "-i",
                s(&i),
                "--dim",
                "2",
                "--h",
                "0.3",
                "-o",
                s(&o),
            ][..],
            extra,
        ]
        .concat();
        run_ok(&args);
        csv_prefix(&d.join(output), 16)
    };
    let reference = go("a.csv", "ra.csv", &[]);
    assert_same_lines(&reference, &go("b.csv", "rb.csv", &[]));
    assert_same_lines(
        &reference,
        &go(
            "c.csv",
            "rc.csv",
            &["--mass-from", "mymass", "--density-from", "myrho"],
        ),
    );
    // without the names the last file has no volumes
    let out = run(&[
        "moments",
        "-i",
        s(&d.join("c.csv")),
        "--dim",
        "2",
        "--h",
        "0.3",
        "-o",
        s(&d.join("rd.csv")),
    ]);
    assert_eq!(out.status.code(), Some(2));
}
