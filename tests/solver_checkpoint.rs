//! Checkpoints: a file written by an earlier build (tests/data/checkpoint_v2_adaptive_2d.bin,
//! the adaptive Colagrossi case at H/dx = 12 to t = 0.1 s, with splits, merges and lineage)
//! loads and saves back to the same bytes; malformed files are refused with a message.

use sphmoments::solver::checkpoint::{self, Checkpoint};
use std::path::{Path, PathBuf};

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/checkpoint_v2_adaptive_2d.bin")
}

#[test]
fn an_earlier_checkpoint_loads_and_saves_to_the_same_bytes() {
    let path = fixture();
    assert_eq!(checkpoint::dimension(&path).unwrap(), 2);
    let ck = Checkpoint::<2>::load(&path).unwrap();
    assert!(ck.adaptivity.splits > 0 && ck.adaptivity.merges > 0);
    assert!(!ck.adaptivity.lineage.is_empty());
    assert!(!ck.probe_rows.is_empty() && !ck.snapshots.is_empty());
    assert_eq!(ck.particles.refinement.len(), ck.particles.len());
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("checkpoint.bin");
    ck.save(&copy).unwrap();
    assert_eq!(std::fs::read(&copy).unwrap(), std::fs::read(&path).unwrap());
    assert_eq!(Checkpoint::<2>::load(&copy).unwrap(), ck);
}

#[test]
fn excluded_particles_round_trip() {
    let mut ck = Checkpoint::<2>::load(&fixture()).unwrap();
    ck.totals.excluded.push(checkpoint::Excluded {
        id: 7,
        time: 0.05,
        position: vec![1.0, -0.01],
        velocity: vec![0.5, -2.0],
        mass: 0.125,
    });
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    ck.save(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let base = std::fs::read(fixture()).unwrap();
    // one more record in the trailer: id, [time, mass], position, velocity (counted lists)
    assert_eq!(bytes.len(), base.len() + 8 + 3 * 8 + 3 * 8 + 3 * 8);
    assert_eq!(Checkpoint::<2>::load(&path).unwrap(), ck);
}

fn load_bytes(bytes: &[u8]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    std::fs::write(&path, bytes).unwrap();
    Checkpoint::<2>::load(&path)
        .map(|_| "accepted".to_string())
        .unwrap_or_else(|e| e.to_string())
}

#[test]
fn malformed_checkpoints_are_refused_with_the_part_named() {
    let base = std::fs::read(fixture()).unwrap();
    // the file ends after the totals: every shorter cut either ends the file without the
    // trailer (accepted only where the cut is exactly there) or is refused
    let mut refused = 0;
    for cut in (0..base.len()).step_by(97).chain([base.len() - 1, 9, 16]) {
        let msg = load_bytes(&base[..cut]);
        if msg != "accepted" {
            assert!(msg.contains("not a valid checkpoint ("), "{msg}");
            refused += 1;
        }
    }
    assert!(refused > base.len() / 100);
    assert!(load_bytes(&base[..4]).contains("(magic)"));
    let mut trailing = base.clone();
    trailing.extend([0u8; 3]);
    assert!(load_bytes(&trailing).contains("(trailing bytes)"));
    // without the trailer (files from before the exclusions): accepted, nothing excluded
    let untrailed = &base[..base.len() - 8];
    assert_eq!(load_bytes(untrailed), "accepted");
    let mut cut = untrailed.to_vec();
    cut.extend([1u8, 0, 0]);
    assert!(load_bytes(&cut).contains("(excluded)"));
    let mut v1 = base.clone();
    v1[..8].copy_from_slice(b"SPHMCKP1");
    assert!(load_bytes(&v1).contains("earlier version"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    std::fs::write(&path, &base).unwrap();
    let three = Checkpoint::<3>::load(&path).unwrap_err().to_string();
    assert!(three.contains("(dimension)"), "{three}");
}
