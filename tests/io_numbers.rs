//! The CSV number text: `io::numfmt::push_f64` writes exactly what `format!("{}", x)` writes, on
//! edge cases and many random bit patterns; the parallel CSV writer and reader give the same
//! bytes, values and error messages as a plain line-by-line implementation.

use sphmoments::io::csv::{ParticleFile, read_particles_in_blocks};
use sphmoments::io::numfmt::{push_f64, push_u64};
use sphmoments::io::{Column, ColumnView, Table, TableView};
use std::path::Path;

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

fn check(x: f64) {
    let mut out = Vec::new();
    push_f64(&mut out, x);
    assert_eq!(
        std::str::from_utf8(&out).unwrap(),
        format!("{x}"),
        "bits {:#018x}",
        x.to_bits()
    );
}

#[test]
fn float_text_equals_display_on_edge_cases() {
    let mut cases = vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.1,
        0.5,
        1e-16,
        1e16,
        1e15,
        1e17,
        1e21,
        1e22,
        1e23,
        1e-5,
        1e-7,
        123456789.0,
        1.7976931348623157e308,
        -1.7976931348623157e308,
        f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        f64::from_bits(0x000f_ffff_ffff_ffff), // the largest subnormal
        f64::EPSILON,
        f64::NAN,
        -f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        9007199254740992.0,
        9007199254740993.0,
        0.30000000000000004,
        1e300,
        1e-300,
        -1e300,
        -1e-300,
        4.35,
        0.000001,
        0.0001,
    ];
    for e in -325..=308 {
        let p = 10f64.powi(e);
        cases.extend([
            p,
            -p,
            p * 1.5,
            p * 9.999999999999999,
            p * 1.2345678901234567,
        ]);
        cases.extend([
            f64::from_bits(p.to_bits() + 1),
            f64::from_bits(p.to_bits() - 1),
        ]);
    }
    for k in 0..2000u64 {
        cases.extend([
            k as f64,
            -(k as f64),
            k as f64 / 1000.0,
            (1u64 << 53) as f64 - k as f64,
        ]);
    }
    for e in 0..64 {
        let p = 2f64.powi(e);
        cases.extend([p, 1.0 / p, p - 1.0, p + 1.0]);
    }
    for bits in 0..5000u64 {
        cases.extend([
            f64::from_bits(bits),
            f64::from_bits(0x000f_ffff_ffff_ffff - bits),
        ]);
        cases.extend([f64::from_bits(0x7fef_ffff_ffff_ffff - bits)]);
    }
    for x in cases {
        check(x);
    }
}

#[test]
fn float_text_equals_display_on_random_bit_patterns() {
    // SPHMOMENTS_FMT_ROUNDS=N checks N random bit patterns instead of 2·10⁶
    let rounds = std::env::var("SPHMOMENTS_FMT_ROUNDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2_000_000u64);
    let mut rng = Rng(0x5eed);
    for _ in 0..rounds {
        check(f64::from_bits(rng.next()));
    }
    // values of the size particle files hold: short decimals and products of them
    for _ in 0..1_000_000 {
        let digits = rng.next() % 1_000_000_000;
        let scale = 10f64.powi((rng.next() % 40) as i32 - 20);
        check(digits as f64 * scale);
        check(f64::from_bits(rng.next() >> 12) * 1e-3); // small and subnormal
    }
}

#[test]
fn integer_text_equals_display() {
    let mut rng = Rng(7);
    let mut cases: Vec<u64> = (0..10_000).collect();
    cases.extend([u64::MAX, u32::MAX as u64, 1 << 63]);
    cases.extend((0..100_000).map(|_| rng.next() >> (rng.next() % 64)));
    for x in cases {
        let mut out = Vec::new();
        push_u64(&mut out, x);
        assert_eq!(std::str::from_utf8(&out).unwrap(), x.to_string());
    }
}

/// The line-by-line CSV reader the block reader replaces, kept as the reference.
mod reference {
    use sphmoments::Error;
    use sphmoments::io::csv::ParticleFile;
    use sphmoments::io::{Column, Table};
    use std::io::BufRead;
    use std::path::Path;

    const AXES: [&str; 3] = ["x", "y", "z"];

    fn parse_err(path: &Path, line: usize, column: &str, message: impl Into<String>) -> Error {
        Error::Parse {
            path: path.to_path_buf(),
            line,
            column: column.to_string(),
            message: message.into(),
        }
    }

    /// Read a particle CSV from any reader; `path` is only used in messages.
    pub fn read_particles_lines<const D: usize>(
        reader: impl BufRead,
        path: &Path,
    ) -> Result<ParticleFile<D>, Error> {
        let mut lines = reader.lines().enumerate().map(|(i, l)| (i + 1, l));
        let (header_line, header) = loop {
            match lines.next() {
                None => {
                    return Err(parse_err(
                        path,
                        0,
                        "",
                        "the file is empty (expected a header line)",
                    ));
                }
                Some((n, l)) => {
                    let l = l.map_err(|e| parse_err(path, n, "", e.to_string()))?;
                    let t = l.trim();
                    if !t.is_empty() && !t.starts_with('#') {
                        break (n, t.to_string());
                    }
                }
            }
        };
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        for (i, name) in names.iter().enumerate() {
            if name.is_empty() {
                return Err(parse_err(
                    path,
                    header_line,
                    "",
                    format!("header field {} is empty", i + 1),
                ));
            }
            if names[..i].contains(name) {
                return Err(parse_err(path, header_line, name, "duplicate column"));
            }
        }
        let find = |n: &str| names.iter().position(|s| s == n);
        let mut axis_cols = [0usize; D];
        for k in 0..D {
            axis_cols[k] = find(AXES[k]).ok_or_else(|| {
                parse_err(
                    path,
                    header_line,
                    AXES[k],
                    format!(
                        "missing column (a {D}D file needs columns {})",
                        AXES[..D].join(",")
                    ),
                )
            })?;
        }
        if D == 2 && find("z").is_some() {
            return Err(parse_err(
                path,
                header_line,
                "z",
                "the file has a z column but the dimension is 2 (use --dim 3)",
            ));
        }
        let vol_col = find("volume");
        let mass_col = find("mass");
        let dens_col = find("density");
        if vol_col.is_none() && (mass_col.is_some() != dens_col.is_some()) {
            let missing = if mass_col.is_none() {
                "mass"
            } else {
                "density"
            };
            return Err(parse_err(
                path,
                header_line,
                missing,
                "volumes need both mass and density (or a volume column)",
            ));
        }
        let mut numeric: Vec<usize> = axis_cols.to_vec();
        numeric.extend(vol_col.or(mass_col));
        if vol_col.is_none() {
            numeric.extend(dens_col);
        }
        let extra_cols: Vec<usize> = (0..names.len()).filter(|i| !numeric.contains(i)).collect();

        let mut positions = Vec::new();
        let mut volumes = Vec::new();
        let mut extra: Vec<Vec<String>> = vec![Vec::new(); extra_cols.len()];
        for (n, line) in lines {
            let line = line.map_err(|e| parse_err(path, n, "", e.to_string()))?;
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = t.split(',').map(str::trim).collect();
            if fields.len() != names.len() {
                return Err(parse_err(
                    path,
                    n,
                    "",
                    format!("{} fields, the header has {}", fields.len(), names.len()),
                ));
            }
            let num = |c: usize| -> Result<f64, Error> {
                let v: f64 = fields[c].parse().map_err(|_| {
                    parse_err(
                        path,
                        n,
                        &names[c],
                        format!("`{}` is not a number", fields[c]),
                    )
                })?;
                if !v.is_finite() {
                    return Err(parse_err(
                        path,
                        n,
                        &names[c],
                        format!("`{}` is not a finite number", fields[c]),
                    ));
                }
                Ok(v)
            };
            let mut p = [0.0; D];
            for k in 0..D {
                p[k] = num(axis_cols[k])?;
            }
            positions.push(p);
            if let Some(c) = vol_col {
                let v = num(c)?;
                if v <= 0.0 {
                    return Err(parse_err(
                        path,
                        n,
                        "volume",
                        format!("volume must be positive, got {v}"),
                    ));
                }
                volumes.push(v);
            } else if let (Some(mc), Some(dc)) = (mass_col, dens_col) {
                let (m, rho) = (num(mc)?, num(dc)?);
                if m <= 0.0 {
                    return Err(parse_err(
                        path,
                        n,
                        "mass",
                        format!("mass must be positive, got {m}"),
                    ));
                }
                if rho <= 0.0 {
                    return Err(parse_err(
                        path,
                        n,
                        "density",
                        format!("density must be positive, got {rho}"),
                    ));
                }
                volumes.push(m / rho);
            }
            for (e, &c) in extra.iter_mut().zip(&extra_cols) {
                e.push(fields[c].to_string());
            }
        }
        if positions.is_empty() {
            return Err(parse_err(
                path,
                header_line,
                "",
                "the file has a header but no particles",
            ));
        }
        let mut table = Table::default();
        for (col, &c) in extra.into_iter().zip(&extra_cols) {
            table.push(names[c].clone(), Column::Text(col));
        }
        let has_vol = vol_col.is_some() || (mass_col.is_some() && dens_col.is_some());
        Ok(ParticleFile {
            positions,
            volumes: has_vol.then_some(volumes),
            extra: table,
        })
    }
}

/// The block reader and the reference on `bytes`: equal particles, or equal error text.
fn same_read(bytes: &[u8], blocks: &[usize]) {
    let p = Path::new("in.csv");
    let text = |r: &Result<ParticleFile<2>, sphmoments::Error>| match r {
        Ok(f) => format!("{f:?}"),
        Err(e) => format!("error: {e}"),
    };
    let want2 = reference::read_particles_lines::<2>(bytes, p);
    let want3 = reference::read_particles_lines::<3>(bytes, p);
    for &b in blocks {
        let got2 = read_particles_in_blocks::<2>(bytes, p, b);
        assert_eq!(
            text(&got2),
            text(&want2),
            "block {b}, input {:?}",
            String::from_utf8_lossy(bytes)
        );
        let got3 = read_particles_in_blocks::<3>(bytes, p, b);
        assert_eq!(format!("{got3:?}"), format!("{want3:?}"), "block {b}");
    }
}

#[test]
fn block_reader_equals_line_reader_on_valid_files() {
    let mut rng = Rng(11);
    for rows in [1usize, 2, 7, 50, 300] {
        let mut s = String::from("# comment\n\nx, y ,z,volume,name\n");
        for i in 0..rows {
            let v = |r: &mut Rng| f64::from_bits(r.next() >> 2) % 10.0;
            let (x, y, z) = (v(&mut rng), v(&mut rng), v(&mut rng));
            match i % 5 {
                0 => s.push_str(&format!("{x:e}, {y} ,{z},{},p{i}\r\n", 0.5 + x)),
                1 => s.push_str(&format!("\n#skip\n{x},{y:.3},{z},1e-3,\"q\"\n")),
                _ => s.push_str(&format!("{x},{y},{z:.17},{},{i}\n", 1.0 + y)),
            }
        }
        same_read(s.as_bytes(), &[1, 3, 16, 64, 1 << 20]);
        let t = s.replace(",z,", ",mass,").replace(",volume,", ",density,");
        same_read(t.as_bytes(), &[1, 5, 1 << 20]);
        same_read(s.trim_end().as_bytes(), &[2, 7, 1 << 20]); // no final newline
    }
}

#[test]
fn block_reader_equals_line_reader_on_bad_files() {
    let base =
        "x,y,volume,tag\n0.1,0.2,0.01,a\n0.3,0.4,0.01,b\n# c\n0.5,0.6,0.01,c\n0.7,0.8,0.01,d\n";
    let mut rng = Rng(3);
    let odd: &[&[u8]] = &[
        b",", b"\n", b"nan", b"inf", b"-", b"e", b"\xff", b"\xc3", b" ", b"0", b"-1", b"#", b"\r",
        b"z", b"1e999", b"volume", b"\t",
    ];
    for case in 0..4000 {
        let mut b = base.as_bytes().to_vec();
        for _ in 0..1 + case % 3 {
            let at = (rng.next() as usize) % (b.len() + 1);
            match rng.next() % 4 {
                0 => {
                    b.truncate(at);
                }
                1 => {
                    if at < b.len() {
                        b.remove(at);
                    }
                }
                _ => {
                    let ins = odd[(rng.next() as usize) % odd.len()];
                    b.splice(at..at, ins.iter().copied());
                }
            }
        }
        same_read(&b, &[1, 4, 9, 1 << 20]);
    }
    for bad in [
        "",
        "\n\n",
        "# only\n",
        "x,y\n",
        "x,x\n1,2\n",
        "x,,y\n",
        "y\n1\n",
        "x,y,z\n1,2,3\n",
        "x,y,mass\n1,2,3\n",
        "x,y,density\n1,2,3\n",
        "x,y,volume\n1,2,0\n",
        "x,y\n1,2,3\n",
    ] {
        same_read(bad.as_bytes(), &[1, 1 << 20]);
    }
}

/// The CSV writer row by row with `write!`, as the reference.
fn csv_reference(t: &TableView) -> Vec<u8> {
    use std::io::Write;
    let mut out = Vec::new();
    writeln!(out, "{}", t.names.join(",")).unwrap();
    for i in 0..t.n_rows() {
        for (k, c) in t.columns.iter().enumerate() {
            if k > 0 {
                out.push(b',');
            }
            match c {
                ColumnView::U32(v) => write!(out, "{}", v[i]).unwrap(),
                ColumnView::Index(_) => write!(out, "{i}").unwrap(),
                ColumnView::Text(v) => out.extend_from_slice(v[i].as_bytes()),
                _ => write!(out, "{}", c.f64_at(i)).unwrap(),
            }
        }
        out.push(b'\n');
    }
    out
}

#[test]
fn parallel_csv_writer_equals_row_by_row_writer() {
    let mut rng = Rng(5);
    for n in [0usize, 1, 2, 1023, 1024, 1025, 5000, 20_000] {
        let f: Vec<f64> = (0..n)
            .map(|i| match i % 4 {
                0 => f64::from_bits(rng.next()),
                1 => (rng.next() % 1000) as f64 / 8.0,
                _ => (rng.next() >> 11) as f64 * 1e-17,
            })
            .collect();
        let pos: Vec<[f64; 2]> = (0..n)
            .map(|i| [i as f64 * 0.01, -(i as f64) / 3.0])
            .collect();
        let u: Vec<u32> = (0..n).map(|_| rng.next() as u32).collect();
        let s: Vec<String> = (0..n).map(|i| format!("t{i}")).collect();
        let mut t = TableView::default();
        t.push("id", ColumnView::Index(n));
        t.push("x", sphmoments::io::view::component(&pos, 0));
        t.push("y", sphmoments::io::view::component(&pos, 1));
        t.push("f", ColumnView::F64(&f));
        t.push("u", ColumnView::U32(&u));
        t.push("s", ColumnView::Text(&s));
        let mut got = Vec::new();
        sphmoments::io::view::write_csv_to(&mut got, &t).unwrap();
        assert!(got == csv_reference(&t), "{n} rows");
        let mut table = Table::default();
        table.push("f", Column::F64(f.clone()));
        table.push("u", Column::U32(u.clone()));
        let mut got = Vec::new();
        sphmoments::io::csv::write_table_to(&mut got, &table).unwrap();
        assert!(got == csv_reference(&table.view()), "{n} rows, table");
    }
}
