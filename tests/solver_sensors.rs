//! Sensors with a sample rate: each probes.csv row holds the time mean of the step readings
//! since the previous row (a reading p_n at the end of each step n, weighted by its Δt_n),
//! computed here by stepping the solver as the driver does; and a run resumed from a checkpoint
//! taken inside a sample interval writes the same probes.csv as an uninterrupted run.

use sphmoments::case::Case;
use sphmoments::solver::{RunOptions, probes, run_case, sensors, setup};
use std::path::Path;

const PROBE_INTERVAL: f64 = 0.01;
const OUTPUT_INTERVAL: f64 = 0.025;

/// The Colagrossi dam break at H/dx = 10 with a floor probe under the collapsing column, read
/// at the row's time, as the mean over each sample interval (rate 1/probe_interval) and as a
/// 0.1 m disc's mean over it.
fn case(end_time: f64) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/dambreak_colagrossi_2d.toml");
    let text = std::fs::read_to_string(&path).unwrap().replace(
        "probe_interval = 0.001",
        &format!("probe_interval = {PROBE_INTERVAL}"),
    ) + &format!(
        "[[probe]]\nname = \"floor\"\nposition = [0.6, 0.0]\n\
             [[probe]]\nname = \"floor_mean\"\nposition = [0.6, 0.0]\nsample_rate = {r}\n\
             [[probe]]\nname = \"disc_mean\"\nposition = [0.6, 0.0]\ndiameter = 0.1\nsample_rate = {r}\n",
        r = 1.0 / PROBE_INTERVAL
    );
    Case::parse(&text, &path)
        .unwrap()
        .with_overrides(Some(10.0), Some(end_time), Some(OUTPUT_INTERVAL))
        .unwrap()
}

/// The probes.csv rows of `dir` (after the comment and the header), and the header.
fn rows(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(dir.join("probes.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The index of probe `name` in the case.
fn index(c: &Case, name: &str) -> usize {
    c.file.probe.iter().position(|p| p.name == name).unwrap()
}

#[test]
fn a_sensor_with_a_rate_reads_the_time_mean_of_its_sample_interval() {
    let end = 0.1;
    let c = case(end);
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out: dir.path().to_path_buf(),
        ..Default::default()
    };
    run_case(&c, &options).unwrap();
    let (header, got) = rows(dir.path());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (inst, mean, disc) = (col("p_floor"), col("p_floor_mean"), col("p_disc_mean"));

    // the driver's loop: a row when due, a refresh after each output, steps landing on outputs
    let mut s = setup::solver::<2>(&c).unwrap();
    let tank = setup::geometry::<2>(&c).tank_size();
    let dx = c.spacing();
    let (mut next_probe, mut next_output) = (0u64, 0u64);
    let mut sums = [(0.0, 0.0); 2];
    let mut expected: Vec<(f64, f64, f64)> = Vec::new();
    loop {
        let t = s.time;
        if t >= next_probe as f64 * PROBE_INTERVAL - 1e-9 * PROBE_INTERVAL {
            let row = probes::row(&c, &s);
            let m = |(sum, span): (f64, f64), now: f64| if span > 0.0 { sum / span } else { now };
            expected.push((row[inst], m(sums[0], row[inst]), m(sums[1], row[disc])));
            sums = [(0.0, 0.0); 2];
            next_probe = (t / PROBE_INTERVAL + 1e-9).floor() as u64 + 1;
        }
        if t >= next_output as f64 * OUTPUT_INTERVAL - 1e-9 * OUTPUT_INTERVAL {
            next_output += 1;
            s.refresh().unwrap();
        }
        if t >= end * (1.0 - 1e-12) {
            break;
        }
        let target = (next_output as f64 * OUTPUT_INTERVAL).min(end);
        let mut dt = s.stable_dt();
        let land = t + dt >= target - 1e-9 * dt;
        if land {
            dt = target - t;
        }
        s.step(dt).unwrap();
        if land {
            s.time = target;
        }
        let dt = s.time - t;
        for (k, i) in [(0, index(&c, "floor_mean")), (1, index(&c, "disc_mean"))] {
            let p = sensors::read(&c, i, &tank, &s.particles, s.kernel(), dx);
            sums[k].0 += p * dt;
            sums[k].1 += dt;
        }
    }
    assert_eq!(got.len(), expected.len());
    let mut differs: f64 = 0.0;
    for (row, (p, m, d)) in got.iter().zip(&expected) {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(close(row[inst], *p), "t = {}: {} vs {p}", row[0], row[inst]);
        assert!(close(row[mean], *m), "t = {}: {} vs {m}", row[0], row[mean]);
        assert!(close(row[disc], *d), "t = {}: {} vs {d}", row[0], row[disc]);
        differs = differs.max((m - p).abs());
    }
    // the mean is not the reading at the row's time (the column is collapsing onto the floor)
    assert!(
        differs > 10.0,
        "the interval means equal the readings ({differs} Pa)"
    );
    // the first row, with no step before it, holds the reading at t = 0
    assert_eq!(got[0][mean], got[0][inst]);
}

#[test]
fn a_resumed_run_continues_the_sample_interval() {
    let straight = tempfile::tempdir().unwrap();
    run_case(
        &case(0.1),
        &RunOptions {
            out: straight.path().to_path_buf(),
            ..Default::default()
        },
    )
    .unwrap();
    // stopped at the output t = 0.025 s, inside the interval (0.02, 0.03] s, then resumed
    let resumed = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out: resumed.path().to_path_buf(),
        ..Default::default()
    };
    run_case(&case(0.025), &options).unwrap();
    run_case(
        &case(0.1),
        &RunOptions {
            resume: true,
            ..options
        },
    )
    .unwrap();
    let read = |d: &Path| std::fs::read_to_string(d.join("probes.csv")).unwrap();
    assert_eq!(read(straight.path()), read(resumed.path()));
}
