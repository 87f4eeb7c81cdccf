//! Randomized mutation test of every particle-file reader (stable-Rust companion of the
//! `cargo fuzz` targets in `fuzz/`): valid files are bit-flipped, truncated, spliced and given
//! odd bytes; every reader must return `Ok` or `Err`, never panic. Inputs that once crashed a
//! reader live in `tests/data/fuzz/` and are replayed by `regression_inputs_do_not_panic`.

use sphmoments::io::{VolumeSource, csv, vtk_legacy, vtk_xml};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

/// Feed `bytes` to every reader and the particle conversion in 2D and 3D.
fn all_readers(bytes: &[u8]) {
    let p = Path::new("input");
    let src = [
        VolumeSource::default(),
        VolumeSource {
            mass: Some("Mass".into()),
            density: Some("Rhop".into()),
            ..Default::default()
        },
    ];
    for set in [vtk_xml::parse(bytes, p), vtk_legacy::parse(bytes, p)]
        .into_iter()
        .flatten()
    {
        for s in &src {
            let _ = set.clone().into_particles::<2>(p, s);
            let _ = set.clone().into_particles::<3>(p, s);
        }
    }
    let _ = csv::read_particles_from::<2>(bytes, p);
    let _ = csv::read_particles_from::<3>(bytes, p);
}

/// Valid seed files of every supported kind.
fn seeds() -> Vec<Vec<u8>> {
    let pos: Vec<[f64; 2]> = (0..12)
        .map(|k| [(k % 4) as f64 * 0.1, (k / 4) as f64 * 0.1])
        .collect();
    let mut t = sphmoments::io::Table::default();
    t.push("volume", sphmoments::io::Column::F64(vec![0.01; 12]));
    t.push("n", sphmoments::io::Column::U32((0..12).collect()));
    let mut out = Vec::new();
    for enc in [vtk_xml::Encoding::Appended, vtk_xml::Encoding::Base64] {
        let mut b = Vec::new();
        vtk_xml::write_vtu_to(&mut b, &pos, &t.view(), enc).unwrap();
        out.push(b);
    }
    out.push(
        b"<VTKFile type=\"PolyData\" header_type=\"UInt32\" byte_order=\"BigEndian\"><PolyData><Piece NumberOfPoints=\"2\">\
<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0</DataArray></Points>\
<PointData><DataArray type=\"Float64\" Name=\"Mass\" format=\"ascii\">1 1</DataArray>\
<DataArray type=\"Float64\" Name=\"Rhop\" format=\"ascii\">2 2</DataArray></PointData></Piece></PolyData></VTKFile>"
            .to_vec(),
    );
    out.push(
        b"# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n0 0 0 1 0 0 0 1 0\n\
CELLS 3 6\n1 0 1 1 1 2\nCELL_TYPES 3\n1 1 1\nPOINT_DATA 3\nSCALARS Mass float 1\nLOOKUP_TABLE default\n1 1 1\n\
FIELD FieldData 2\nRhop 1 3 double\n2 2 2\nVel 3 3 float\n0 0 0 1 1 1 2 2 2\nVECTORS v double\n0 0 0 0 0 0 0 0 0\n"
            .to_vec(),
    );
    let mut bin =
        b"# vtk DataFile Version 5.1\nx\nBINARY\nDATASET POLYDATA\nPOINTS 2 float\n".to_vec();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0] {
        bin.extend_from_slice(&v.to_be_bytes());
    }
    bin.extend_from_slice(b"\nVERTICES 3 2\nOFFSETS vtktypeint64\n");
    for v in [0i64, 1, 2] {
        bin.extend_from_slice(&v.to_be_bytes());
    }
    bin.extend_from_slice(b"\nCONNECTIVITY vtktypeint64\n");
    for v in [0i64, 1] {
        bin.extend_from_slice(&v.to_be_bytes());
    }
    bin.extend_from_slice(b"\nPOINT_DATA 2\nSCALARS Mass double\nLOOKUP_TABLE default\n");
    for v in [1.0f64, 1.0] {
        bin.extend_from_slice(&v.to_be_bytes());
    }
    bin.extend_from_slice(b"\nSCALARS Rhop double\nLOOKUP_TABLE default\n");
    for v in [2.0f64, 2.0] {
        bin.extend_from_slice(&v.to_be_bytes());
    }
    bin.push(b'\n');
    out.push(bin);
    out.push(b"x,y,mass,density,tag\n0,0,1,2,a\n0.1,0,1,2,b\n# c\n\n0.2,0.1,1,2,c\n".to_vec());
    out
}

/// xorshift64*: deterministic, no dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const ODD: &[&[u8]] = &[
    b"<",
    b">",
    b"\"",
    b"=",
    b"_",
    b" ",
    b"\n",
    b"0",
    b"-1",
    b"nan",
    b"inf",
    b"\xff",
    b"\0",
    b"99999999999999999999",
    b"18446744073709551615",
    b"4294967295",
    b"</VTKFile>",
    b"<AppendedData encoding=\"raw\">_",
    b"format=\"appended\" offset=\"99\"",
    b"POINT_DATA 2\n",
    b"SCALARS a double 9\n",
    b"FIELD f 1\na 1 99999999 double\n",
    b"=====",
];

fn mutate(seed: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = b.len().max(1);
        match rng.below(6) {
            0 => {
                let i = rng.below(len);
                if let Some(x) = b.get_mut(i) {
                    *x ^= 1 << rng.below(8);
                }
            }
            1 => b.truncate(rng.below(len)),
            2 => {
                let i = rng.below(len).min(b.len());
                let odd = ODD[rng.below(ODD.len())];
                b.splice(i..i, odd.iter().copied());
            }
            3 => {
                let i = rng.below(len).min(b.len());
                let j = (i + rng.below(64)).min(b.len());
                b.drain(i..j);
            }
            4 => {
                let i = rng.below(len).min(b.len());
                let j = (i + rng.below(64)).min(b.len());
                let chunk = b[i..j].to_vec();
                b.splice(j..j, chunk);
            }
            _ => {
                let i = rng.below(len);
                if let Some(x) = b.get_mut(i) {
                    *x = ODD[rng.below(ODD.len())][0];
                }
            }
        }
    }
    b
}

#[test]
fn mutated_files_never_panic_a_reader() {
    let seeds = seeds();
    for s in &seeds {
        all_readers(s); // the seeds themselves parse without panicking
    }
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut crashes = Vec::new();
    // SPHMOMENTS_FUZZ_ROUNDS raises the count for a longer run; the default keeps the suite fast
    let rounds: usize = std::env::var("SPHMOMENTS_FUZZ_ROUNDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4000);
    for round in 0..rounds {
        let seed = &seeds[round % seeds.len()];
        let input = mutate(seed, &mut rng);
        if catch_unwind(AssertUnwindSafe(|| all_readers(&input))).is_err() {
            crashes.push(input);
        }
    }
    if let Some(first) = crashes.first() {
        let path = std::env::temp_dir().join("sphmoments-reader-crash.bin");
        std::fs::write(&path, first).unwrap();
        panic!(
            "{} of {rounds} mutated inputs panicked a reader; first saved to {} (add it to tests/data/fuzz/)",
            crashes.len(),
            path.display()
        );
    }
}

#[test]
fn regression_inputs_do_not_panic() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        assert!(
            catch_unwind(AssertUnwindSafe(|| all_readers(&bytes))).is_ok(),
            "{} panics a reader",
            path.display()
        );
        n += 1;
    }
    assert!(n > 0, "no regression inputs in {}", dir.display());
}

#[test]
fn mutated_files_on_disk_never_panic_the_streaming_vtu_reader() {
    // `vtk_xml::read` streams raw appended data from the file instead of parsing it in memory
    let dir = tempfile::tempdir().unwrap();
    let seed = &seeds()[0];
    let mut rng = Rng(0x51_7cc1_b727_220a);
    let path = dir.path().join("m.vtu");
    for _ in 0..600 {
        let input = mutate(seed, &mut rng);
        std::fs::write(&path, &input).unwrap();
        let r = catch_unwind(AssertUnwindSafe(|| {
            if let Ok(set) = vtk_xml::read(&path) {
                let _ = set.into_particles::<2>(&path, &VolumeSource::default());
            }
        }));
        assert!(r.is_ok(), "panic on {:?}", String::from_utf8_lossy(&input));
    }
}
