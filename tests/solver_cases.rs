//! Case files: every shipped case parses; every fixture in tests/cases_bad/ is rejected with the
//! message given on its `#^` line, by the library and by the CLI (exit code 2).

use sphmoments::case::Case;
use std::path::{Path, PathBuf};
use std::process::Command;

fn files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn shipped_cases_parse() {
    let cases = files("cases");
    assert!(cases.len() >= 4);
    for path in cases {
        let case = Case::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(case.file.version, 1);
        assert!(case.spacing() > 0.0);
    }
}

#[test]
fn bad_cases_are_rejected_with_the_expected_message() {
    let bad = files("tests/cases_bad");
    assert!(bad.len() >= 8);
    for gauge in [
        "gauge_outside",
        "gauge_wrong_length",
        "gauge_duplicate_name",
        "probe_diameter_negative",
        "probe_disc_off_face",
        "probe_disc_beyond_edge",
        "probe_disc_on_edge",
        "probe_sample_rate_zero",
        "probe_sample_rate_mismatch",
    ] {
        assert!(bad.iter().any(|p| p.ends_with(format!("{gauge}.toml"))));
    }
    for path in bad {
        let text = std::fs::read_to_string(&path).unwrap();
        let expected = text
            .lines()
            .find_map(|l| l.strip_prefix("#^ "))
            .unwrap_or_else(|| panic!("{} has no #^ line", path.display()));
        let err = Case::load(&path)
            .expect_err(&format!("{} was accepted", path.display()))
            .to_string();
        assert!(
            err.contains(expected),
            "{}: got `{err}`, expected it to contain `{expected}`",
            path.display()
        );
        assert!(
            err.contains(path.file_name().unwrap().to_str().unwrap()),
            "error must name the file: {err}"
        );
    }
}

#[test]
fn cli_rejects_a_bad_case_with_exit_code_2() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases_bad/unknown_key.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sphmoments"))
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("unknown field `viscosity`"), "{stderr}");
}

#[test]
fn a_case_names_its_experiment_and_an_absent_key_stays_absent() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let ko = Case::load(&dir.join("dambreak_koshizuka_2d.toml")).unwrap();
    assert_eq!(
        ko.file.experiment,
        Some(sphmoments::case::Experiment::KoshizukaOka1996)
    );
    assert!(ko.to_toml().contains("experiment = \"koshizuka-oka-1996\""));
    let again = Case::parse(&ko.to_toml(), Path::new("stored.toml")).unwrap();
    assert_eq!(again.file, ko.file);
    for name in [
        "dambreak_colagrossi_2d.toml",
        "dambreak_colagrossi_2d_adaptive.toml",
        "dambreak_3d.toml",
    ] {
        let c = Case::load(&dir.join(name)).unwrap();
        assert_eq!(c.file.experiment, None, "{name}");
        assert!(!c.to_toml().contains("experiment"), "{name}");
    }
}
