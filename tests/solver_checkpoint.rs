//! Checkpoints: a file written by an earlier build (tests/data/checkpoint_v3_adaptive_2d.bin,
//! the adaptive Colagrossi case at H/dx = 12 to t = 0.1 s, with splits, merges and lineage)
//! loads and saves back to the same bytes; every field of both kinds survives a round trip;
//! files that are cut, foreign, of another version or kind, or longer are refused with the
//! reason named.

use sphmoments::solver::checkpoint::{self, Checkpoint, Excluded, Totals};
use sphmoments::solver::levels::LevelStats;
use sphmoments::solver::levels::books::MassBooks;
use sphmoments::solver::levels::coupling::CouplingCounts;
use sphmoments::solver::levels::placement::ZoneRecord;
use sphmoments::solver::levels_checkpoint::{LevelState, LevelsCheckpoint, SavedPlacement};
use sphmoments::solver::particles::{Particles, Refinement};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/checkpoint_v3_adaptive_2d.bin")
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
    assert!(ck.particles.refinement.iter().any(|r| r.level > 0));
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("checkpoint.bin");
    ck.save(&copy).unwrap();
    assert_eq!(std::fs::read(&copy).unwrap(), std::fs::read(&path).unwrap());
    assert_eq!(Checkpoint::<2>::load(&copy).unwrap(), ck);
}

/// Three particles with a distinct value in every array.
fn particles<const D: usize>(shift: f64) -> Particles<D> {
    let n = 3;
    let f = |k: usize| shift + k as f64 * 0.25 - 0.3;
    Particles {
        position: (0..n)
            .map(|a| std::array::from_fn(|k| f(a * D + k)))
            .collect(),
        velocity: (0..n).map(|a| std::array::from_fn(|k| -f(a + k))).collect(),
        density: (0..n).map(|a| 1000.0 + f(a)).collect(),
        pressure: (0..n).map(|a| -f(a) * 1e3).collect(),
        mass: (0..n).map(|a| 0.5 + f(a)).collect(),
        is_wall: vec![false, true, false],
        id: vec![4, 0, u32::MAX - 1],
        support_radius: (0..n).map(|a| 0.01 * (1.0 + a as f64)).collect(),
        refinement: vec![
            Refinement {
                level: 2,
                family: 9,
                born: u64::MAX,
                calm: 3,
            },
            Refinement::default(),
            Refinement {
                level: 1,
                family: 0,
                born: 17,
                calm: u32::MAX,
            },
        ],
    }
}

fn excluded<const D: usize>() -> Vec<Excluded> {
    vec![Excluded {
        id: 7,
        time: 0.05,
        position: (0..D).map(|k| 1.0 - k as f64).collect(),
        velocity: (0..D).map(|k| 0.5 * k as f64).collect(),
        mass: 0.125,
    }]
}

/// Saved to a file and loaded back.
fn round_trip<T, E: std::fmt::Debug>(
    save: impl FnOnce(&Path) -> Result<(), E>,
    load: impl FnOnce(&Path) -> Result<T, E>,
) -> (T, Vec<u8>) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    save(&path).unwrap();
    (load(&path).unwrap(), std::fs::read(&path).unwrap())
}

#[test]
fn every_field_of_a_uniform_checkpoint_round_trips() {
    let p = particles::<3>(0.0);
    let acceleration = vec![
        [1.0, 2.0, -9.81],
        [0.0; 3],
        [f64::MIN_POSITIVE, -0.0, 1e300],
    ];
    let adaptivity = sphmoments::solver::adaptivity::State {
        splits: 5,
        merges: 2,
        next_id: 12,
        lineage: [(10, 4), (11, u32::MAX)].into_iter().collect(),
    };
    let totals = Totals {
        particle_steps: 1 << 40,
        fluid_particle_steps: 99,
        fluid_start: 3,
        fluid_max: 4,
        mass_start: 1.5,
        momentum_start: vec![0.1, -0.2, 0.3],
        excluded: excluded::<3>(),
    };
    let ck = Checkpoint::<3> {
        case_toml: "name = \"t\"\n".into(),
        time: 0.125,
        steps: 40,
        next_output: 3,
        next_probe: 7,
        particles: Cow::Borrowed(&p),
        acceleration: Cow::Borrowed(&acceleration),
        probe_rows: Cow::Owned(vec![vec![0.0, 1.0], vec![], vec![2.5]]),
        snapshots: Cow::Owned(vec![(0.0, "snapshot_0000.vtu".into()), (0.1, "ü".into())]),
        adaptivity: Cow::Borrowed(&adaptivity),
        totals: Cow::Borrowed(&totals),
        acquisition: Cow::Owned(vec![1.5e-3, -2.0, 0.0]),
    };
    let (back, bytes) = round_trip(|p| ck.save(p), Checkpoint::<3>::load);
    assert_eq!(back, ck);
    assert_eq!(&bytes[..12], b"SPHMCKP3\x03\0\0\0");
}

#[test]
fn every_field_of_a_levels_checkpoint_round_trips() {
    let (p0, p1) = (particles::<2>(0.0), particles::<2>(1.0));
    let stats = LevelStats {
        particle_steps: 1,
        fluid_particle_steps: 2,
        active_particle_steps: 3,
        created: 4,
        removed: 5,
        excluded: 6,
    };
    fn level(p: &Particles<2>, time: f64, stats: LevelStats) -> LevelState<'_, 2> {
        LevelState {
            time,
            steps: 11,
            particles: Cow::Borrowed(p),
            acceleration: Cow::Owned(vec![[0.5, -1.0], [0.0, 2.0], [3.0, 4.0]]),
            next_id: 77,
            stats,
        }
    }
    let blocks: Vec<BTreeMap<[i64; 2], u32>> = vec![
        [([-3, 4], 0), ([2, 2], 5)].into_iter().collect(),
        Default::default(),
    ];
    let history = vec![ZoneRecord {
        time: 0.2,
        level: 1,
        flagged: 10,
        blocks: 2,
        boxes: 1,
        measure: 0.04,
    }];
    let ck = LevelsCheckpoint::<2> {
        case_toml: "name = \"levels\"\n".into(),
        levels: vec![level(&p0, 0.1, stats), level(&p1, 0.1 + 1e-15, stats)],
        books: MassBooks {
            initial: 1.0,
            created: 2.0,
            activated: 3.0,
            deactivated: 4.0,
            removed: 5.0,
            excluded: 6.0,
            removed_passive: 7.0,
            excluded_passive: 8.0,
        },
        coupling: CouplingCounts {
            corrected: 9,
            shepard: 10,
            no_support: 11,
        },
        placement: Some(SavedPlacement {
            next_update: 0.3,
            blocks: Cow::Borrowed(&blocks),
            history: Cow::Borrowed(&history),
        }),
        next_output: 2,
        next_probe: 5,
        probe_rows: Cow::Owned(vec![vec![1.0, 2.0]]),
        snapshots: Cow::Owned(vec![(0.05, "snapshot_0001.vtu".into())]),
        excluded: Cow::Owned(excluded::<2>()),
        mass_start: 0.75,
        momentum_start: vec![1e-3, -2e-3],
        fluid_start: 8,
        fluid_max: 9,
    };
    let (back, bytes) = round_trip(|p| ck.save(p), LevelsCheckpoint::<2>::load);
    assert_eq!(back, ck);
    assert_eq!(&bytes[..12], b"SPHMLVL3\x03\0\0\0");
    // fixed zones: no placement
    let fixed = LevelsCheckpoint {
        placement: None,
        ..ck.clone()
    };
    let (back, _) = round_trip(|p| fixed.save(p), LevelsCheckpoint::<2>::load);
    assert_eq!(back, fixed);
}

fn load_bytes(bytes: &[u8]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    std::fs::write(&path, bytes).unwrap();
    let load = Checkpoint::<2>::load(&path).map(|_| "accepted".to_string());
    let message = load.unwrap_or_else(|e| e.to_string());
    // the header reader refuses what the loader refuses (bar the parts after the dimension)
    if let Err(e) = checkpoint::dimension(&path) {
        assert!(message != "accepted", "{e}");
    }
    message
}

#[test]
fn a_cut_checkpoint_is_refused_as_truncated_at_every_cut() {
    let base = std::fs::read(fixture()).unwrap();
    let cuts = (0..base.len()).step_by(97).chain([
        1,
        7,
        8,
        9,
        11,
        12,
        13,
        14,
        base.len() / 2,
        base.len() - 1,
    ]);
    for cut in cuts {
        let msg = load_bytes(&base[..cut]);
        assert!(
            msg.contains("not a valid checkpoint (truncated: the file ends early"),
            "cut at {cut}: {msg}"
        );
    }
}

#[test]
fn foreign_files_other_versions_and_trailing_bytes_are_refused_with_the_reason() {
    let base = std::fs::read(fixture()).unwrap();
    for foreign in [
        &b"<?xml version=\"1.0\"?><VTKFile>"[..],
        b"SPHMOMENTS",
        b"SPHMCKPX0000",
    ] {
        let msg = load_bytes(foreign);
        assert!(
            msg.contains("(magic: not a sphmoments checkpoint)"),
            "{msg}"
        );
    }
    // the hand-written layouts of versions 1 and 2, named by their magic
    for (magic, version) in [(b"SPHMCKP1", 1), (b"SPHMCKP2", 2)] {
        let mut old = base.clone();
        old[..8].copy_from_slice(magic);
        let msg = load_bytes(&old);
        assert!(
            msg.contains(&format!(
                "(format version {version}, written by an earlier version of sphmoments; \
                 this build reads version 3 only: rerun the case)"
            )),
            "{msg}"
        );
    }
    let mut later = base.clone();
    later[8..12].copy_from_slice(&4u32.to_le_bytes());
    let msg = load_bytes(&later);
    assert!(
        msg.contains("(format version 4, written by a later version of sphmoments"),
        "{msg}"
    );
    let mut trailing = base.clone();
    trailing.extend([0u8; 3]);
    let msg = load_bytes(&trailing);
    assert!(
        msg.contains("(trailing bytes: 3 after the end of the state)"),
        "{msg}"
    );
    let mut flat = base.clone();
    flat[12] = 1;
    let msg = load_bytes(&flat);
    assert!(msg.contains("(dimension: inconsistent)"), "{msg}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    std::fs::write(&path, &base).unwrap();
    let three = Checkpoint::<3>::load(&path).unwrap_err().to_string();
    assert!(
        three.contains("(dimension: the file holds a 2D state, not 3D)"),
        "{three}"
    );
}

#[test]
fn an_inconsistent_checkpoint_is_refused_naming_the_part() {
    let ck = Checkpoint::<2>::load(&fixture()).unwrap();
    let mut short = ck.particles.clone().into_owned();
    short.support_radius.pop();
    let cut = Checkpoint {
        particles: Cow::Owned(short),
        ..ck.clone()
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    cut.save(&path).unwrap();
    let msg = Checkpoint::<2>::load(&path).unwrap_err().to_string();
    assert!(msg.contains("(array lengths: inconsistent)"), "{msg}");
    let mut bad = ck.totals.clone().into_owned();
    bad.excluded = excluded::<3>();
    let moved = Checkpoint {
        totals: Cow::Owned(bad),
        ..ck
    };
    moved.save(&path).unwrap();
    let msg = Checkpoint::<2>::load(&path).unwrap_err().to_string();
    assert!(msg.contains("(excluded: inconsistent)"), "{msg}");
}
