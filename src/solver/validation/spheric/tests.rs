//! The measures on series whose answers are known by hand, and the measured data's landmarks.

use super::*;

/// (t_i, f(t_i)) at t_i = (i + ½)·dt, i < n.
fn sampled(n: usize, dt: f64, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let t = (i as f64 + 0.5) * dt;
            (t, f(t))
        })
        .collect()
}

#[test]
fn the_arrival_of_a_step_is_its_first_sample_above_the_threshold() {
    let step = sampled(100, 0.01, |t| if t > 0.4 { 2.0 } else { 0.0 });
    assert_eq!(arrival_time(&step, 1.0), Some(step[40].0));
    assert_eq!(arrival_time(&step, 2.0), None);
}

#[test]
fn the_window_means_of_a_ramp_are_the_window_centres() {
    let ramp = sampled(100, 0.01, |t| t);
    let means = window_means(&ramp, (0.0, 1.0), 0.25);
    assert_eq!(means.len(), 4);
    for (k, m) in means.iter().enumerate() {
        let centre = 0.125 + 0.25 * k as f64;
        assert!((m.unwrap() - centre).abs() < 1e-12, "window {k}: {m:?}");
    }
    // a window beyond the samples has no mean
    assert_eq!(window_means(&ramp, (0.0, 1.5), 0.25)[5], None);
}

#[test]
fn a_constant_offset_gives_exactly_that_offset_at_any_sampling_rate() {
    let exp = sampled(6000, 0.001, |t| (3.0 * t).sin());
    let sim = sampled(600, 0.01, |t| (3.0 * t).sin() + 0.3);
    let c = compare_windows(&sim, &exp, HEIGHT_SPAN, WINDOW).unwrap();
    assert_eq!(c.windows, 24);
    // window means of sin(3t) sampled at 1 kHz and 100 Hz agree to O(dt²)
    assert!((c.mean_abs_difference - 0.3).abs() < 1e-4, "{c:?}");
    let flat = sampled(6000, 0.001, |_| 1500.0);
    let high = sampled(600, 0.01, |_| 1700.0);
    let c = compare_windows(&high, &flat, PRESSURE_SPAN, WINDOW).unwrap();
    assert_eq!(c.windows, 22);
    assert!((c.mean_abs_difference - 200.0).abs() < 1e-9, "{c:?}");
    assert!((c.experiment_mean - 1500.0).abs() < 1e-9, "{c:?}");
    assert_eq!(compare_windows(&[], &flat, PRESSURE_SPAN, WINDOW), None);
}

#[test]
fn a_series_shorter_than_the_span_is_compared_over_its_windows_only() {
    let exp = sampled(6000, 0.001, |_| 0.0);
    let sim = sampled(100, 0.01, |_| 1.0); // to t = 1 s: 4 windows
    let c = compare_windows(&sim, &exp, HEIGHT_SPAN, WINDOW).unwrap();
    assert_eq!(c.windows, 4);
    assert_eq!(c.mean_abs_difference, 1.0);
}

#[test]
fn the_peak_of_a_spike_and_of_its_moving_average() {
    let spike = sampled(
        100,
        0.01,
        |t| if (t - 0.305).abs() < 1e-9 { 5.0 } else { 0.0 },
    );
    assert_eq!(peak(&spike), Some((spike[30].0, 5.0)));
    // |t_j − t_i| ≤ 0.0225 s holds 5 samples: the spike spreads to 1/5 of its height
    let smooth = moving_average(&spike, 0.045);
    let (t, v) = peak(&smooth).unwrap();
    assert!((v - 1.0).abs() < 1e-12, "{v}");
    assert!((t - spike[28].0).abs() < 1e-12, "{t}");
    assert_eq!(peak(&[]), None);
    let ramp = sampled(10, 0.1, |t| t);
    let avg = moving_average(&ramp, 0.25);
    // interior samples: the mean of three equally spaced values is the middle one
    assert!((avg[5].1 - ramp[5].1).abs() < 1e-12);
}

#[test]
fn the_parser_reads_columns_and_rejects_ragged_rows() {
    let c = Columns::parse("# source\nt,a,b\n0,1,2\n0.5,3,4\n").unwrap();
    assert_eq!(c.names, ["t", "a", "b"]);
    assert_eq!(c.series("b").unwrap(), vec![(0.0, 2.0), (0.5, 4.0)]);
    assert_eq!(c.series("c"), None);
    let err = Columns::parse("t,a\n0,1\n1\n").unwrap_err();
    assert!(err.to_string().contains("line 3"), "{err}");
    assert!(Columns::parse("# only\n").is_err());
    assert!(Columns::parse("t,a\n0,x\n").is_err());
}

#[test]
fn the_measured_series_show_the_documented_landmarks() {
    let data = Columns::parse(KLEEFSMAN).unwrap();
    assert_eq!(data.names, ["t_s", "H2_m", "H4_m", "P1_Pa", "P3_Pa"]);
    assert!(data.rows.len() > 7000);
    // H4 starts at the column height 0.55 m; H2 wets at about 0.36 s
    let h4 = kleefsman("H4_m").unwrap();
    assert!((h4[0].1 - 0.55).abs() < 0.01);
    let h2 = arrival_time(&kleefsman("H2_m").unwrap(), HEIGHT_ARRIVAL).unwrap();
    assert!((0.3..0.45).contains(&h2), "{h2}");
    // P1 rises at about 0.39 s to a peak of about 11 kPa
    let p1 = kleefsman("P1_Pa").unwrap();
    let t1 = arrival_time(&p1, PRESSURE_ARRIVAL).unwrap();
    assert!((0.35..0.45).contains(&t1), "{t1}");
    let (tp, vp) = peak(&p1).unwrap();
    assert!(
        (0.39..0.45).contains(&tp) && (8e3..15e3).contains(&vp),
        "{tp} {vp}"
    );
    assert!(kleefsman("H1_m").is_err());
}

/// A ramp 0 → P over [t0, t0 + T], then P: the rise 10–90 % is 0.8 T wherever the samples
/// fall (linear interpolation of a linear flank is exact), the impulse over the plateau P times
/// its length.
#[test]
fn the_rise_of_a_ramp_is_four_fifths_of_its_duration() {
    let (p, t0, dur) = (1.0e4, 0.4, 0.013);
    let ramp = |t: f64| p * ((t - t0) / dur).clamp(0.0, 1.0);
    for dt in [1e-3, 3.7e-4, 1e-4] {
        let s = sampled((0.6 / dt) as usize, dt, ramp);
        let top = s.iter().position(|q| q.1 == p).unwrap();
        let r = rise(&s, top).unwrap();
        assert!((r.t10 - (t0 + 0.1 * dur)).abs() < 1e-12, "{r:?}");
        assert!((r.time() - 0.8 * dur).abs() < 1e-12, "dt = {dt}: {r:?}");
        // from two samples past the corner, where the samples interpolate the plateau exactly
        let a = t0 + dur + 2.0 * dt;
        let i = impulse(&s, (a, 0.5)).unwrap();
        let exact = p * (0.5 - a);
        assert!(
            (i - exact).abs() < 1e-9 * exact,
            "dt = {dt}: {i} vs {exact}"
        );
    }
}

/// A triangle pulse of height P rising over [a, a + r] and falling over [a + r, a + r + f],
/// sampled with its corners on samples: arrival at the first sample above 500 Pa, peak P at
/// a + r, rise 0.8 r, impulse ½ P (r + f) (exact for the trapezoidal rule).
#[test]
fn a_triangle_pulse_has_its_known_peak_rise_and_impulse() {
    let (p, a, r, f) = (1.1e4, 0.40, 0.016, 0.05);
    let dt = 1e-3;
    let s: Vec<(f64, f64)> = (0..700)
        .map(|i| {
            let t = i as f64 * dt;
            let v = if t <= a || t >= a + r + f {
                0.0
            } else if t <= a + r {
                p * (t - a) / r
            } else {
                p * (a + r + f - t) / f
            };
            (t, v)
        })
        .collect();
    let m = impact(&s);
    let (tp, vp) = m.peak.unwrap();
    assert!(
        (tp - (a + r)).abs() < 1e-9 && (vp - p).abs() < 1e-6 * p,
        "{m:?}"
    );
    assert!((m.rise_time.unwrap() - 0.8 * r).abs() < 1e-9, "{m:?}");
    let first = s.iter().find(|q| q.1 > PRESSURE_ARRIVAL).unwrap().0;
    assert_eq!(m.arrival, Some(first));
    let exact = 0.5 * p * (r + f);
    assert!((m.impulse.unwrap() - exact).abs() < 1e-9 * exact, "{m:?}");
    // the pulse lies inside the impulse span: half of it when the span is cut at its peak
    let half = impulse(&s, (0.39, a + r)).unwrap();
    assert!((half - 0.5 * p * r).abs() < 1e-9 * p * r);
    // a series that does not cover the span has no impulse; a peak without a quiet sample
    // before it has no rise
    assert_eq!(impulse(&s[..450], IMPULSE_SPAN), None);
    assert_eq!(rise(&[(0.0, 5.0), (1.0, 6.0)], 1), None);
}

/// The measured P1: it rises at 0.393 s to 11.2 kPa at 0.415 s.
#[test]
fn the_measured_p1_impact() {
    let m = impact(&kleefsman("P1_Pa").unwrap());
    let (t, p) = m.peak.unwrap();
    assert!(
        (t - 0.415).abs() < 1e-3 && (p - 11239.4).abs() < 1.0,
        "{m:?}"
    );
    assert!((m.arrival.unwrap() - 0.393).abs() < 1e-3, "{m:?}");
    let rise = m.rise_time.unwrap();
    assert!(rise > 0.005 && rise < 0.02, "{m:?}");
    assert!(m.impulse.unwrap() > 0.0);
}
