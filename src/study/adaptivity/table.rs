//! The study's table and its verdict on the two goals (docs/adaptivity.md).

use super::measures::{FRONT_TIMES, Measures, experiment_p1, relative_error};
use super::{Flow, Role, Run, Study};
use crate::report::Section;
use std::fmt::Write as _;

/// Label of a run in tables and legends.
pub fn label(run: &Run, base: f64) -> String {
    let name = role_label(run, base);
    match &run.failure {
        Some((t, _)) => format!("{name} (stopped at T = {t:.2})"),
        None => name,
    }
}

fn role_label(run: &Run, base: f64) -> String {
    match run.role {
        Role::Uniform(r) if r == 4.0 * base => format!("uniform H/dx = {r} (reference)"),
        Role::Uniform(r) => format!("uniform H/dx = {r}"),
        Role::Adaptive => format!("criterion-driven, {base} → {}", 4.0 * base),
        Role::AdaptiveSurface => format!("criterion ∨ surface, {base} → {}", 4.0 * base),
        Role::EqualCost(r) => format!("uniform H/dx = {r} (equal cost)"),
        Role::Band(f) => format!("control: surface band, f = {:.3}", f),
        Role::Random(f) => format!("control: random, f = {:.3}", f),
        Role::Vorticity(f) => format!("peer: vorticity, f = {:.3}", f),
    }
}

/// The gated measures of a run: fronts at [`FRONT_TIMES`] and the first impact (or, without
/// a probe, the Koshizuka–Oka fronts), as (name, value).
pub fn gated(m: &Measures) -> Vec<(String, Option<f64>)> {
    let mut v: Vec<(String, Option<f64>)> = FRONT_TIMES
        .iter()
        .zip(&m.front)
        .map(|(t, z)| (format!("front T = {t}"), *z))
        .collect();
    if m.front_ko.is_empty() {
        v.push(("P1 impact T".into(), m.impact));
    } else {
        for (t, z, _) in &m.front_ko {
            v.push((format!("front T = {t}"), *z));
        }
    }
    v
}

fn pct(x: Option<f64>) -> String {
    x.map_or("–".into(), |x| format!("{:.2} %", 100.0 * x))
}

/// Errors of each gated measure against the reference.
pub fn errors(run: &Run, reference: &Run) -> Vec<Option<f64>> {
    gated(&run.measures)
        .iter()
        .zip(gated(&reference.measures))
        .map(|((_, x), (_, r))| relative_error(*x, r))
        .collect()
}

/// Mean of the gated errors (what the Pareto figure plots).
pub fn mean_error(run: &Run, reference: &Run) -> Option<f64> {
    let e: Vec<f64> = errors(run, reference).into_iter().flatten().collect();
    (!e.is_empty()).then(|| e.iter().sum::<f64>() / e.len() as f64)
}

/// The report section: cost and error table, the other measures, the verdict.
pub fn section(study: &Study) -> Section {
    let reference = study.reference();
    let names: Vec<String> = gated(&reference.measures)
        .into_iter()
        .map(|g| g.0)
        .collect();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "Reference: {} (the mass of the finest adaptive particles). Errors are |run − reference| / |reference|.\n",
        label(reference, study.base)
    );
    let _ = write!(
        md,
        "| run | particle-steps | of reference | wall time (s) | max fluid |"
    );
    for n in &names {
        let _ = write!(md, " {n} |");
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "|{}", "---|".repeat(5 + names.len()));
    for run in &study.runs {
        let m = &run.measures;
        let _ = write!(
            md,
            "| {} | {:.3e} | {:.1} % | {:.1} | {} |",
            label(run, study.base),
            m.particle_steps,
            100.0 * m.particle_steps / reference.measures.particle_steps,
            m.wall_time,
            m.fluid_max
        );
        for e in errors(run, reference) {
            let _ = write!(md, " {} |", pct(e));
        }
        let _ = writeln!(md);
    }
    if study.flow == Flow::Koshizuka {
        let _ = writeln!(
            md,
            "\nAgainst the experiment (Koshizuka & Oka 1996), |Z − Z_exp| / Z_exp at its times T ≥ 1:\n"
        );
        let times: Vec<f64> = reference.measures.front_ko.iter().map(|p| p.0).collect();
        let _ = write!(md, "| run |");
        for t in &times {
            let _ = write!(md, " T = {t} |");
        }
        let _ = writeln!(md, "\n|---|{}", "---|".repeat(times.len()));
        for run in &study.runs {
            let _ = write!(md, "| {} |", label(run, study.base));
            for (_, z, z_exp) in &run.measures.front_ko {
                let _ = write!(md, " {} |", pct(relative_error(*z, Some(*z_exp))));
            }
            let _ = writeln!(md);
        }
    }
    if study.flow == Flow::Colagrossi {
        let (impact_exp, plateau_exp) = experiment_p1();
        let _ = writeln!(
            md,
            "\nReported, not gated (acoustic noise makes them non-monotone in resolution); the experiment (Buchner 2002) has impact T = {} and plateau mean {}:\n",
            impact_exp.map_or("–".into(), |x| format!("{x:.3}")),
            plateau_exp.map_or("–".into(), |x| format!("{x:.3}"))
        );
        let _ = writeln!(
            md,
            "| run | impact T | plateau mean P | impulse ∫P dT | error plateau / impulse | E(end)/E(0) − 1 |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|");
        for run in &study.runs {
            let m = &run.measures;
            let f = |x: Option<f64>| x.map_or("–".into(), |x| format!("{x:.4}"));
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} / {} | {} |",
                label(run, study.base),
                f(m.impact),
                f(m.plateau),
                f(m.impulse),
                pct(relative_error(m.plateau, reference.measures.plateau)),
                pct(relative_error(m.impulse, reference.measures.impulse)),
                pct(m.energy_change)
            );
        }
    }
    md.push_str(&placements(study));
    for run in study.runs.iter().filter(|r| r.failure.is_some()) {
        if let Some((t, m)) = &run.failure {
            let _ = writeln!(md, "\n{} stopped at T = {t:.3}: {m}", run.name);
        }
    }
    md.push_str(&verdict(study));
    Section::with_markdown("Criterion-driven refinement of the bursting dam", md)
}

/// Where each refining run put its refined particles (level > 0) at the figure times.
fn placements(study: &Study) -> String {
    let Some(reach) = study
        .find(|r| r == Role::Adaptive)
        .map(|r| r.measures.support_radius)
    else {
        return String::new();
    };
    let mut md = format!(
        "\nWhere the refined particles are (fractions of the level > 0 fluid particles: within \
         h₀ = {reach:.4} m of a wall particle; else within h₀ of a free-surface particle; else \
         inside):\n\n| run | T | refined | near a wall | near the surface | inside |\n|---|---|---|---|---|---|\n"
    );
    for run in &study.runs {
        if matches!(run.role, Role::Uniform(_) | Role::EqualCost(_)) {
            continue;
        }
        for t in super::measures::snapshot_times(study.flow) {
            let Ok(Some((time, path))) = super::measures::snapshot_near(&run.dir, t) else {
                continue;
            };
            let Ok(Some((f, n))) = super::measures::placement(&path, reach) else {
                continue;
            };
            let _ = writeln!(
                md,
                "| {} | {time:.2} | {n} | {:.0} % | {:.0} % | {:.0} % |",
                label(run, study.base),
                100.0 * f[0],
                100.0 * f[1],
                100.0 * f[2]
            );
        }
    }
    md
}

/// The two goals, checked on the numbers, for each criterion-driven run.
pub fn verdict(study: &Study) -> String {
    let mut md = String::from(
        "\nGoals (error ratios adaptive / other, per gated measure in the table's order; the \
         equal-cost run and the controls have the budget of the criterion-driven run):\n\n",
    );
    for role in [Role::Adaptive, Role::AdaptiveSurface] {
        if let Some(run) = study.find(|r| r == role) {
            md.push_str(&goals(study, run));
        }
    }
    md
}

fn goals(study: &Study, adaptive: &Run) -> String {
    let reference = study.reference();
    let get = |f: &dyn Fn(Role) -> bool| study.find(f);
    let (Some(base), Some(equal), Some(band), Some(random)) = (
        get(&|r| r == Role::Uniform(study.base)),
        get(&|r| matches!(r, Role::EqualCost(_))),
        get(&|r| matches!(r, Role::Band(_))),
        get(&|r| matches!(r, Role::Random(_))),
    ) else {
        return String::new();
    };
    let peer = get(&|r| matches!(r, Role::Vorticity(_)));
    let e_a = errors(adaptive, reference);
    let ratio = |other: &Run| -> Vec<Option<f64>> {
        e_a.iter()
            .zip(errors(other, reference))
            .map(|(a, o)| match (a, o) {
                (Some(a), Some(o)) if o > 0.0 => Some(a / o),
                _ => None,
            })
            .collect()
    };
    let cost = adaptive.measures.particle_steps / reference.measures.particle_steps;
    let all_half = |r: &[Option<f64>]| r.iter().all(|x| x.is_some_and(|x| x <= 0.5));
    let below_one = |r: &[Option<f64>]| r.iter().all(|x| x.is_some_and(|x| x < 1.0));
    let fmt = |r: &[Option<f64>]| {
        r.iter()
            .map(|x| x.map_or("–".into(), |x| format!("{x:.2}")))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (r_base, r_eq, r_band, r_rand) = (ratio(base), ratio(equal), ratio(band), ratio(random));
    let yes = |b: bool| if b { "**met**" } else { "**missed**" };
    let mut md = format!("{}:\n\n", label(adaptive, study.base));
    let _ = writeln!(
        md,
        "* closes the gap cheaply (ratio to the base run ≤ 0.5 on each, cost ≤ 40 % of the reference): ratios {}; cost {:.1} % — {}",
        fmt(&r_base),
        100.0 * cost,
        yes(all_half(&r_base) && cost <= 0.4)
    );
    let _ = writeln!(
        md,
        "* beats uniform at equal cost (≤ 0.5 on each) and both controls (< 1 on each): equal cost {}; band {}; random {} — {}",
        fmt(&r_eq),
        fmt(&r_band),
        fmt(&r_rand),
        yes(all_half(&r_eq) && below_one(&r_band) && below_one(&r_rand))
    );
    if let Some(peer) = peer {
        let r_peer = ratio(peer);
        let _ = writeln!(
            md,
            "* beats the physical peer (vorticity, same budget; < 1 on each): {} — {}",
            fmt(&r_peer),
            yes(below_one(&r_peer))
        );
    }
    md.push('\n');
    md
}
