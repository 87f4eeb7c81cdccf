//! Tests of the checkpoint file (`super`): the header, each [`Fault`], the writer's errors.

use super::*;

/// A `kind` file of this build holding `state` of dimension 2.
fn file<T: Serialize>(kind: Kind, state: &T) -> Vec<u8> {
    let mut b = kind.magic().to_vec();
    b.extend(VERSION.to_le_bytes());
    b.extend(postcard::to_stdvec(&(2u8, state)).unwrap());
    b
}

fn decoded(bytes: &[u8], kind: Kind) -> Result<(String, Vec<u64>), Fault> {
    decode(bytes, kind, 2, |_: &(String, Vec<u64>)| Ok(()))
}

#[test]
fn a_state_is_read_back_with_its_head() {
    let state = ("case".to_string(), vec![1u64, 300, u64::MAX]);
    for kind in [Kind::Uniform, Kind::Levels] {
        let b = file(kind, &state);
        assert_eq!(decoded(&b, kind).unwrap(), state);
        let (dimension, case) = head::<String>(&b, kind).unwrap();
        assert_eq!((dimension, case.as_str()), (2, "case"));
        assert_eq!(kind_of(&b), Some(kind));
    }
}

#[test]
fn every_refusal_is_its_fault() {
    let state = ("case".to_string(), vec![1u64, 2, 3]);
    let b = file(Kind::Uniform, &state);
    for cut in 0..b.len() {
        assert!(
            matches!(decoded(&b[..cut], Kind::Uniform), Err(Fault::Truncated)),
            "cut at {cut}"
        );
    }
    assert!(matches!(
        decoded(&file(Kind::Levels, &state), Kind::Uniform),
        Err(Fault::OtherKind(Kind::Levels))
    ));
    assert!(matches!(
        decoded(&b, Kind::Levels),
        Err(Fault::OtherKind(Kind::Uniform))
    ));
    assert!(matches!(
        decoded(b"PK\x03\x04 a zip file", Kind::Uniform),
        Err(Fault::Foreign)
    ));
    let mut v = b.clone();
    v[8..12].copy_from_slice(&7u32.to_le_bytes());
    assert!(matches!(
        decoded(&v, Kind::Uniform),
        Err(Fault::Version { found: 7 })
    ));
    v[..8].copy_from_slice(b"SPHMCKP2");
    assert!(matches!(
        decoded(&v, Kind::Uniform),
        Err(Fault::Version { found: 2 })
    ));
    let mut long = b.clone();
    long.extend([0, 0]);
    assert!(matches!(
        decoded(&long, Kind::Uniform),
        Err(Fault::Trailing(2))
    ));
    assert!(matches!(
        decode(&b, Kind::Uniform, 3, |_: &(String, Vec<u64>)| Ok(())),
        Err(Fault::Dimension {
            found: 2,
            expected: 3
        })
    ));
    // a count varint that never ends
    let mut bad = b[..13].to_vec();
    bad.extend([0xff; 12]);
    assert!(matches!(
        decoded(&bad, Kind::Uniform),
        Err(Fault::Corrupt(postcard::Error::DeserializeBadVarint))
    ));
    // the caller's check
    assert!(matches!(
        decode(&b, Kind::Uniform, 2, |s: &(String, Vec<u64>)| check(
            s.1.len() == 4,
            "lists"
        )),
        Err(Fault::Inconsistent("lists"))
    ));
}

#[test]
fn a_fault_names_the_loader_and_the_reason() {
    let path = Path::new("out/checkpoint.bin");
    let e = Fault::Version { found: 2 }
        .at(path, Kind::Levels)
        .to_string();
    assert_eq!(
        e,
        "out/checkpoint.bin: not a valid levels checkpoint (format version 2, written by an \
         earlier version of sphmoments; this build reads version 3 only: rerun the case)"
    );
    let e = Fault::OtherKind(Kind::Levels)
        .at(path, Kind::Uniform)
        .to_string();
    assert!(e.contains("not a valid checkpoint (a checkpoint of a run with resolution levels"));
}

/// A writer that fails after `left` bytes.
struct Full {
    left: usize,
}

impl Write for Full {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        if self.left == 0 {
            return Err(std::io::Error::new(
                std::io::ErrorKind::StorageFull,
                "no space left",
            ));
        }
        let n = b.len().min(self.left);
        self.left -= n;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn a_failed_write_keeps_its_io_error() {
    let mut full = Full { left: 10 };
    let mut out = KeepingErrors {
        w: &mut full,
        error: None,
    };
    let state = ("case".to_string(), vec![0u64; 100]);
    assert!(postcard::to_io(&state, &mut out).is_err());
    let e = out.error.expect("the writer's error");
    assert_eq!(e.kind(), std::io::ErrorKind::StorageFull);
    // a file that cannot be created is an I/O error
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no such directory").join("checkpoint.bin");
    assert!(matches!(
        write(&missing, Kind::Uniform, 2, &state),
        Err(Error::Io { .. })
    ));
}
