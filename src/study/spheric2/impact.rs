//! The study's tables of the impact on the box face (P1–P4: arrival, the first impact's peak,
//! its rise time, the impulse over 0.39–0.50 s) and of the two gauge readings (H2, H4: the
//! crossing height `h_` and the wire reading `hw_`), each run beside the experiment where the
//! data hold the quantity (P1, P3, H2, H4).

use super::series;
use crate::error::Error;
use crate::io::Table;
use crate::solver::validation::spheric::{
    HEIGHT_ARRIVAL, HEIGHT_SPAN, IMPACT_WINDOW, IMPULSE_SPAN, Impact, WINDOW, arrival_time,
    compare_windows, impact, kleefsman,
};
use std::fmt::Write as _;

/// The sensors on the box face towards the water, bottom to top.
pub const FACE_SENSORS: [&str; 4] = ["P1", "P2", "P3", "P4"];
/// The gauges the data hold.
pub const GAUGES: [&str; 2] = ["H2", "H4"];

/// `x` with `digits` decimals, or "–".
fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("–".into(), |v| format!("{v:.digits$}"))
}

/// One table row of an [`Impact`]: arrival (s), peak (kPa at s), rise (ms), impulse (Pa s).
fn cells(m: &Impact) -> String {
    format!(
        "{} | {} | {} | {}",
        opt(m.arrival, 3),
        m.peak
            .map_or("–".into(), |(t, p)| format!("{:.2} at {t:.3}", p / 1e3)),
        opt(m.rise_time.map(|r| 1e3 * r), 1),
        opt(m.impulse, 0)
    )
}

/// The impact table (Markdown) of the runs (resolution H/dx, probes.csv table) against the
/// experiment's P1 and P3.
pub fn impact_table(runs: &[(f64, Table)]) -> Result<String, Error> {
    let mut md = format!(
        "Impact on the box face (the first impact's peak: the maximum within {} ms of the arrival; rise: 10–90 % of that peak on its rising flank; impulse: ∫ p dt over {}–{} s):\n\n\
         | sensor | H/dx | arrives (s) | first peak (kPa at s) | rise (ms) | impulse (Pa s) |\n|---|---|---|---|---|---|\n",
        1e3 * IMPACT_WINDOW,
        IMPULSE_SPAN.0,
        IMPULSE_SPAN.1
    );
    for name in FACE_SENSORS {
        if let Ok(exp) = kleefsman(&format!("{name}_Pa")) {
            let _ = writeln!(md, "| {name} | experiment | {} |", cells(&impact(&exp)));
        }
        for (r, table) in runs {
            let sim = series(table, &format!("p_{name}"))?;
            let _ = writeln!(md, "| {name} | {r} | {} |", cells(&impact(&sim)));
        }
    }
    Ok(md)
}

/// The readings of one gauge against the experiment: H2's arrival (s) and the mean absolute
/// difference of the window means (m), for a probes.csv column.
fn gauge_measures(
    sim: &[(f64, f64)],
    exp: &[(f64, f64)],
    arrival: bool,
) -> (Option<f64>, Option<f64>) {
    let a = if arrival {
        arrival_time(sim, HEIGHT_ARRIVAL)
    } else {
        None
    };
    let w = compare_windows(sim, exp, HEIGHT_SPAN, WINDOW).map(|w| w.mean_abs_difference);
    (a, w)
}

/// The gauge table (Markdown): for H2 and H4 the crossing height `h_` and the wire reading
/// `hw_` of every run, H2's arrival and the window-mean difference, against the experiment.
pub fn gauge_table(runs: &[(f64, Table)]) -> Result<String, Error> {
    let mut md = String::from(
        "Water heights read two ways (`h_`: the highest z with φ ≥ ½; `hw_`: the wire, solid top + ∫ φ dz):\n\n\
         | gauge | H/dx | arrives, h_ (s) | arrives, hw_ (s) | window diff, h_ (m) | window diff, hw_ (m) |\n|---|---|---|---|---|---|\n",
    );
    for name in GAUGES {
        let exp = kleefsman(&format!("{name}_m")).map_err(|e| Error::InvalidInput(e.0))?;
        let arrival = name == "H2";
        let e = if arrival {
            arrival_time(&exp, HEIGHT_ARRIVAL)
        } else {
            None
        };
        let _ = writeln!(
            md,
            "| {name} | experiment | {} | {} | – | – |",
            opt(e, 3),
            opt(e, 3)
        );
        for (r, table) in runs {
            let (ah, wh) = gauge_measures(&series(table, &format!("h_{name}"))?, &exp, arrival);
            let (aw, ww) = gauge_measures(&series(table, &format!("hw_{name}"))?, &exp, arrival);
            let _ = writeln!(
                md,
                "| {name} | {r} | {} | {} | {} | {} |",
                opt(ah, 3),
                opt(aw, 3),
                opt(wh, 4),
                opt(ww, 4)
            );
        }
    }
    Ok(md)
}
