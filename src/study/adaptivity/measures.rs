//! What `study adaptivity` measures on each run (docs/adaptivity.md § Criterion-driven
//! refinement): the surge front Z(T) at fixed times, the first impact and the plateau of the
//! wall pressure P1, the mechanical energy, and the cost. Read from a run directory's
//! `probes.csv`, `summary.json` and snapshots.

use super::Flow;
use crate::case::Experiment;
use crate::error::Error;
use crate::solver::validation::{
    IMPACT_THRESHOLD, PLATEAU, buchner, experiment_data, first_above, interpolate, mean_over,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Times (in the case's T scaling) of the gated front measures: the front reaches the right
/// wall of the Colagrossi tank at T ≈ 2.5, so later fronts say nothing.
pub const FRONT_TIMES: [f64; 3] = [1.0, 1.5, 2.0];

/// The measures of one run (dimensionless, in the case's scalings); `None` where the run has
/// no such quantity (no probe, ended earlier).
#[derive(Clone, Debug, Default, Serialize)]
pub struct Measures {
    /// Z = x_front/L at [`FRONT_TIMES`].
    pub front: Vec<Option<f64>>,
    /// Z at the Koshizuka–Oka times T ≥ 1 (cases in their scaling, T = t√(2g/L)), with the
    /// experiment's Z beside it.
    pub front_ko: Vec<(f64, Option<f64>, f64)>,
    /// First T with P1 > [`IMPACT_THRESHOLD`].
    pub impact: Option<f64>,
    /// Mean of P1 over [`PLATEAU`].
    pub plateau: Option<f64>,
    /// ∫ P1 dT over [`PLATEAU`].
    pub impulse: Option<f64>,
    /// E(end)/E(0) − 1 of the fluid's mechanical energy Σ m (|v|²/2 + g y).
    pub energy_change: Option<f64>,
    /// Σ over steps of the particles (fluid and wall) in the step.
    pub particle_steps: f64,
    /// Σ over steps of the fluid particles.
    pub fluid_particle_steps: f64,
    /// Steps.
    pub steps: f64,
    /// Fluid particles at the start.
    pub fluid_start: f64,
    /// Largest fluid count.
    pub fluid_max: f64,
    /// Wall time of the run (s).
    pub wall_time: f64,
    /// Support radius h₀ of the run's base particles (m).
    pub support_radius: f64,
}

/// The probes.csv series `name` against T.
pub fn series(dir: &Path, name: &str) -> Result<Vec<(f64, f64)>, Error> {
    let path = dir.join("probes.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n);
    let (Some(t), Some(c)) = (col("T"), col(name)) else {
        return Ok(vec![]);
    };
    Ok(lines
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|s| s.parse().ok()).collect();
            Some((*v.get(t)?, *v.get(c)?))
        })
        .collect())
}

/// The cost figures of a run's `summary.json` (`None` where a key is missing or null).
#[derive(Debug, Default, Deserialize)]
#[serde(default)]
struct Cost {
    particle_steps: Option<f64>,
    fluid_particle_steps: Option<f64>,
    steps: Option<f64>,
    fluid_count: Count,
    wall_time: Option<f64>,
    support_radius: Option<f64>,
}

/// `fluid_count` of a summary.
#[derive(Debug, Default, Deserialize)]
#[serde(default)]
struct Count {
    start: Option<f64>,
    max: Option<f64>,
}

/// Measure a completed run in `dir`, the front against the case's `experiment` when it names
/// one.
pub fn measure(
    dir: &Path,
    gravity: f64,
    experiment: Option<Experiment>,
) -> Result<Measures, Error> {
    let front = series(dir, "front_scaled")?;
    let p1 = series(dir, "P_P1")?;
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let s: Cost = serde_json::from_str(&text).map_err(|e| Error::Parse {
        path: path.clone(),
        line: 0,
        column: String::new(),
        message: e.to_string(),
    })?;
    let mut m = Measures {
        front: FRONT_TIMES
            .iter()
            .map(|&t| interpolate(&front, t))
            .collect(),
        particle_steps: s.particle_steps.unwrap_or(f64::NAN),
        fluid_particle_steps: s.fluid_particle_steps.unwrap_or(f64::NAN),
        steps: s.steps.unwrap_or(f64::NAN),
        fluid_start: s.fluid_count.start.unwrap_or(f64::NAN),
        fluid_max: s.fluid_count.max.unwrap_or(f64::NAN),
        wall_time: s.wall_time.unwrap_or(f64::NAN),
        support_radius: s.support_radius.unwrap_or(f64::NAN),
        energy_change: energy_change(dir, gravity)?,
        ..Default::default()
    };
    if let Some(e @ Experiment::KoshizukaOka1996) = experiment {
        m.front_ko = experiment_data(e)
            .into_iter()
            .filter(|p| p.0 >= 1.0)
            .map(|(t, z)| (t, interpolate(&front, t), z))
            .collect();
    }
    if !p1.is_empty() {
        m.impact = first_above(&p1, IMPACT_THRESHOLD);
        m.plateau = mean_over(&p1, PLATEAU);
        m.impulse = m.plateau.map(|p| p * (PLATEAU.1 - PLATEAU.0));
    }
    Ok(m)
}

/// The experiment's values of the P1 measures (Buchner 2002).
pub fn experiment_p1() -> (Option<f64>, Option<f64>) {
    let exp = buchner();
    (
        first_above(&exp, IMPACT_THRESHOLD),
        mean_over(&exp, PLATEAU),
    )
}

/// Mechanical energy Σ m (|v|²/2 + g y) of the fluid in one snapshot (per unit depth in 2D).
pub fn energy(path: &Path, gravity: f64) -> Result<f64, Error> {
    let set = crate::io::vtk_xml::read(path)?;
    let get = |name: &str| set.arrays.iter().find(|a| a.name == name);
    let (Some(wall), Some(mass)) = (get("wall"), get("mass")) else {
        return Err(Error::InvalidInput(format!(
            "{}: no `wall`/`mass` arrays",
            path.display()
        )));
    };
    let vel: Vec<&crate::io::points::Array> =
        ["vx", "vy", "vz"].iter().filter_map(|n| get(n)).collect();
    let vertical = vel.len() - 1;
    let mut e = 0.0;
    for a in 0..set.points.len() {
        if wall.values[a] != 0.0 {
            continue;
        }
        let v2: f64 = vel.iter().map(|c| c.values[a] * c.values[a]).sum();
        e += mass.values[a] * (0.5 * v2 + gravity * set.points[a][vertical]);
    }
    Ok(e)
}

/// Relative change of the mechanical energy between the first and the last snapshot.
fn energy_change(dir: &Path, gravity: f64) -> Result<Option<f64>, Error> {
    let mut snaps: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("snapshot_0") && n.ends_with(".vtu"))
        })
        .collect();
    snaps.sort();
    let (Some(first), Some(last)) = (snaps.first(), snaps.last()) else {
        return Ok(None);
    };
    let (e0, e1) = (energy(first, gravity)?, energy(last, gravity)?);
    Ok(Some(e1 / e0 - 1.0))
}

/// |x − reference| / |reference|.
pub fn relative_error(x: Option<f64>, reference: Option<f64>) -> Option<f64> {
    match (x, reference) {
        (Some(x), Some(r)) if r != 0.0 => Some((x - r).abs() / r.abs()),
        _ => None,
    }
}

/// Where a run's refined fluid particles (level > 0) are in one snapshot, as fractions of them:
/// within `reach` (m) of a wall particle, else within `reach` of a particle the criterion flags
/// as free surface (the snapshot's `surface` column), else inside the fluid; with their number.
/// `None` without refined particles or without the columns.
pub fn placement(snapshot: &Path, reach: f64) -> Result<Option<([f64; 3], usize)>, Error> {
    let set = crate::io::vtk_xml::read(snapshot)?;
    let get = |name: &str| set.arrays.iter().find(|a| a.name == name);
    let (Some(wall), Some(level), Some(surface)) = (get("wall"), get("level"), get("surface"))
    else {
        return Ok(None);
    };
    let pts = |f: &dyn Fn(usize) -> bool| -> Vec<[f64; 3]> {
        (0..set.points.len())
            .filter(|&a| f(a))
            .map(|a| set.points[a])
            .collect()
    };
    let walls = pts(&|a| wall.values[a] != 0.0);
    let surf = pts(&|a| wall.values[a] == 0.0 && surface.values[a] != 0.0);
    let refined = pts(&|a| wall.values[a] == 0.0 && level.values[a] > 0.0);
    if refined.is_empty() {
        return Ok(None);
    }
    let near = |x: &[f64; 3], set: &[[f64; 3]]| {
        set.iter()
            .any(|y| (0..3).map(|k| (x[k] - y[k]).powi(2)).sum::<f64>() < reach * reach)
    };
    let mut counts = [0.0; 3];
    for x in &refined {
        let k = if near(x, &walls) {
            0
        } else if near(x, &surf) {
            1
        } else {
            2
        };
        counts[k] += 1.0;
    }
    let n = refined.len() as f64;
    Ok(Some((counts.map(|c| c / n), refined.len())))
}

/// Snapshot times (case T scaling) of the level figures.
pub fn snapshot_times(flow: Flow) -> [f64; 2] {
    match flow {
        Flow::Colagrossi => [2.0, 6.0],
        Flow::Koshizuka => [1.5, 3.0],
    }
}

/// The snapshot of `dir` nearest to T = `t`: (its T, its path); None without snapshots.
pub fn snapshot_near(dir: &Path, t: f64) -> Result<Option<(f64, PathBuf)>, Error> {
    let pvd = dir.join("snapshots.pvd");
    let Ok(text) = std::fs::read_to_string(&pvd) else {
        return Ok(None);
    };
    let entries: Vec<(f64, String)> = text
        .lines()
        .filter_map(|l| {
            let attr = |name: &str| {
                let start = l.find(&format!("{name}=\""))? + name.len() + 2;
                let end = start + l[start..].find('"')?;
                Some(l[start..end].to_string())
            };
            Some((attr("timestep")?.parse().ok()?, attr("file")?))
        })
        .collect();
    // T of the case: the probes give T against t
    let tt = series(dir, "t")?;
    let Some(&(t_last_scaled, t_last)) = tt.last() else {
        return Ok(None);
    };
    let factor = if t_last > 0.0 {
        t_last_scaled / t_last
    } else {
        1.0
    };
    Ok(entries
        .iter()
        .min_by(|a, b| {
            (a.0 * factor - t)
                .abs()
                .total_cmp(&(b.0 * factor - t).abs())
        })
        .map(|(time, file)| (time * factor, dir.join(file))))
}
