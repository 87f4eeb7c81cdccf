//! `sphmoments study adaptivity`: does criterion-driven refinement pay? The bursting dam at a
//! base resolution with the moments criterion splitting particles down to m₀/16
//! (`cases/dambreak_colagrossi_2d_adaptive.toml`), against uniform runs at the base, twice and
//! four times its resolution (the last is the reference, the resolution of the finest
//! particles), a uniform run of equal cost, and two controls at the adaptive run's budget
//! (the band nearest to the free surface, a random set; [`crate::solver::adaptivity::controls`]).
//!
//! Every run writes into its own directory under the output directory together with the case it
//! ran (`study_case.toml`); a directory whose case is unchanged and whose run completed is
//! reused, so an interrupted study continues where it stopped. The measures and the cost
//! ([`measures`]) go into a table, the figures ([`figures`]) and a report section.

pub mod figures;
pub mod measures;
mod table;

use crate::case::{AdaptivitySpec, Case, Trigger};
use crate::error::Error;
use crate::report::Section;
use crate::solver::summary::Outcome;
use crate::solver::{RunOptions, RunStatus, run_case};
use measures::Measures;
use std::path::{Path, PathBuf};

/// The adaptive Colagrossi case, compiled in.
pub const COLAGROSSI_ADAPTIVE: &str =
    include_str!("../../../cases/dambreak_colagrossi_2d_adaptive.toml");
/// The adaptive Koshizuka–Oka case, compiled in.
pub const KOSHIZUKA_ADAPTIVE: &str =
    include_str!("../../../cases/dambreak_koshizuka_2d_adaptive.toml");

/// Which bursting dam.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Colagrossi & Landrini (2003), the paper's Sec. III-D: fronts and the pressure at P1.
    Colagrossi,
    /// Koshizuka & Oka (1996): fronts against the experiment.
    Koshizuka,
}

/// Options of the study.
#[derive(Clone, Debug)]
pub struct Options {
    /// The flow.
    pub flow: Flow,
    /// Base resolution H/dx (the case's 25 by default; 10 with `--quick`).
    pub base_resolution: f64,
    /// End time in the case's T scaling (Colagrossi: 6, as the experiment's record, past the
    /// plateau 3.2 ≤ T ≤ 5.3). None: the case's own end time.
    pub end_time: Option<f64>,
    /// Progress bars of the runs.
    pub progress: bool,
}

impl Options {
    /// Full size (base H/dx = 25, reference 100) or `quick` (base 10, reference 40).
    pub fn new(flow: Flow, quick: bool) -> Self {
        Self {
            flow,
            base_resolution: if quick { 10.0 } else { 25.0 },
            end_time: (flow == Flow::Colagrossi).then_some(6.0),
            progress: true,
        }
    }
}

/// What a run is, in the comparison.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Role {
    /// Uniform at H/dx (the base, 2× and 4× base; 4× is the reference).
    Uniform(f64),
    /// Criterion-driven.
    Adaptive,
    /// Criterion-driven, free-surface particles refined too (`criterion-or-surface`).
    AdaptiveSurface,
    /// Uniform with the adaptive run's particle-steps.
    EqualCost(f64),
    /// Band control with the refined mass fraction.
    Band(f64),
    /// Random control with the refined mass fraction.
    Random(f64),
    /// The physical peer: the refined mass fraction with the largest vorticity.
    Vorticity(f64),
}

/// One finished run.
#[derive(Clone, Debug)]
pub struct Run {
    /// Directory name.
    pub name: String,
    /// Its part in the comparison.
    pub role: Role,
    /// Output directory.
    pub dir: PathBuf,
    /// What was measured.
    pub measures: Measures,
    /// Where and why the run stopped early (a failed step), with the last good T.
    pub failure: Option<(f64, String)>,
}

/// The study's runs, reference first.
#[derive(Clone, Debug)]
pub struct Study {
    /// The flow.
    pub flow: Flow,
    /// Base resolution H/dx.
    pub base: f64,
    /// Runs: uniform base, 2× and 4× (reference), adaptive, adaptive with the surface, equal
    /// cost, band, random.
    pub runs: Vec<Run>,
}

impl Study {
    /// The reference run (uniform at 4× base).
    pub fn reference(&self) -> &Run {
        self.find(|r| r == Role::Uniform(4.0 * self.base))
            .expect("the reference is always run")
    }

    /// The first run whose role matches.
    pub fn find(&self, f: impl Fn(Role) -> bool) -> Option<&Run> {
        self.runs.iter().find(|r| f(r.role))
    }
}

fn base_case(flow: Flow) -> Result<Case, Error> {
    let (text, path) = match flow {
        Flow::Colagrossi => (
            COLAGROSSI_ADAPTIVE,
            "cases/dambreak_colagrossi_2d_adaptive.toml",
        ),
        Flow::Koshizuka => (
            KOSHIZUKA_ADAPTIVE,
            "cases/dambreak_koshizuka_2d_adaptive.toml",
        ),
    };
    Case::parse(text, Path::new(path))
}

/// The case of one run: the adaptive case at `resolution`, to the study's end time, with
/// `adaptivity` (None: uniform).
fn variant(
    base: &Case,
    options: &Options,
    resolution: f64,
    adaptivity: Option<AdaptivitySpec>,
) -> Result<Case, Error> {
    let f = &base.file;
    let end = options
        .end_time
        .map(|t| t / (f.scaling.time_factor * f.fluid.gravity / f.scaling.length).sqrt());
    let mut case = base.clone().with_overrides(Some(resolution), end, None)?;
    if adaptivity.is_none() {
        // the uniform runs are the plain case
        case.file.name = case.file.name.trim_end_matches("_adaptive").to_string();
    }
    case.file.adaptivity = adaptivity;
    Ok(case)
}

/// Run `case` into `out/name`, or reuse a finished run of the same case there. A run whose step
/// fails (the solver's density check) is kept as it is, measured up to its last good state and
/// marked: the study goes on with the others.
fn run_one(
    out: &Path,
    name: &str,
    role: Role,
    case: &Case,
    options: &Options,
) -> Result<Run, Error> {
    let dir = out.join(name);
    let key = dir.join("study_case.toml");
    let text = case.to_toml();
    // a summary that cannot be read counts as no finished run: the case runs again
    let finished = || {
        Outcome::read(&dir)
            .ok()
            .flatten()
            .is_some_and(|o| o.status.is_finished())
    };
    let done = std::fs::read_to_string(&key).is_ok_and(|k| k == text) && finished();
    if done {
        eprintln!("{name}: reusing the finished run in {}", dir.display());
    } else {
        eprintln!("{name}: running …");
        let _ = std::fs::remove_file(&key);
        let _ = std::fs::remove_file(dir.join("summary.json"));
        let result = run_case(
            case,
            &RunOptions {
                out: dir.clone(),
                progress: options.progress,
                figures: false,
                ..Default::default()
            },
        );
        match result {
            Ok(s) if s.status == RunStatus::Completed => {}
            Ok(s) => {
                return Err(Error::Simulation(format!(
                    "{name} stopped at t = {} s ({})",
                    s.time, s.status
                )));
            }
            Err(Error::Simulation(m)) if finished() => {
                eprintln!("{name}: {m}");
            }
            Err(e) => return Err(e),
        }
        crate::io::atomic_write(&key, |w| std::io::Write::write_all(w, text.as_bytes()))?;
    }
    let mut measures = measures::measure(&dir, case.file.fluid.gravity, case.file.experiment)?;
    let failure = Outcome::read(&dir)?.and_then(|o| {
        let f = &case.file;
        let scale = (f.scaling.time_factor * f.fluid.gravity / f.scaling.length).sqrt();
        Some((o.time * scale, o.failure?))
    });
    if failure.is_some() {
        // the last snapshot is not at the end time: no energy balance
        measures.energy_change = None;
    }
    Ok(Run {
        name: name.to_string(),
        role,
        dir,
        measures,
        failure,
    })
}

/// Refined mass fraction f that gives the controls the adaptive run's mean fluid count, with
/// every refined particle at the finest level: N̄/N₀ = 1 + (n − 1) f, n = m₀/m_finest.
pub fn budget(adaptive: &Measures, finest_mass: f64) -> f64 {
    let mean = adaptive.fluid_particle_steps / adaptive.steps.max(1.0);
    let ratio = mean / adaptive.fluid_start.max(1.0);
    ((ratio - 1.0) / (1.0 / finest_mass - 1.0)).clamp(1e-3, 1.0)
}

/// H/dx of the uniform run whose particle-steps match `target`, from the power law through
/// the two uniform runs that bracket it (rounded to a whole H/dx).
pub fn equal_cost_resolution(uniform: &[(f64, f64)], target: f64) -> f64 {
    let mut pts = uniform.to_vec();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let pair = pts
        .windows(2)
        .find(|w| target <= w[1].1)
        .unwrap_or(&pts[pts.len() - 2..]);
    let (r0, c0, r1, c1) = (pair[0].0, pair[0].1, pair[1].0, pair[1].1);
    let slope = (c1 / c0).ln() / (r1 / r0).ln();
    (r0 * (target / c0).powf(1.0 / slope)).round().max(1.0)
}

/// Run (or reuse) every run of the study into `out` and measure them.
pub fn run(out: &Path, options: &Options) -> Result<Study, Error> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let base = base_case(options.flow)?;
    let spec = base
        .file
        .adaptivity
        .clone()
        .ok_or_else(|| Error::InvalidInput("the adaptive case has no [adaptivity]".into()))?;
    let r = options.base_resolution;
    let mut runs = Vec::new();
    for k in [1.0, 2.0, 4.0] {
        let case = variant(&base, options, k * r, None)?;
        let name = format!("uniform_{}", k * r);
        runs.push(run_one(out, &name, Role::Uniform(k * r), &case, options)?);
    }
    let case = variant(&base, options, r, Some(spec.clone()))?;
    let adaptive = run_one(out, "adaptive", Role::Adaptive, &case, options)?;
    let f = budget(&adaptive.measures, spec.finest_mass);
    let costs: Vec<(f64, f64)> = runs
        .iter()
        .map(|run| match run.role {
            Role::Uniform(res) => (res, run.measures.particle_steps),
            _ => unreachable!(),
        })
        .collect();
    // a run that stopped early is charged for the whole time at its mean rate
    let mut cost = adaptive.measures.particle_steps;
    if let (Some((t_stop, _)), Some(t_end)) = (&adaptive.failure, options.end_time)
        && *t_stop > 0.0
    {
        cost *= t_end / t_stop;
    }
    let r_eq = equal_cost_resolution(&costs, cost);
    runs.push(adaptive);
    let surface = AdaptivitySpec {
        trigger: Trigger::CriterionOrSurface,
        ..spec.clone()
    };
    let case = variant(&base, options, r, Some(surface))?;
    runs.push(run_one(
        out,
        "adaptive_surface",
        Role::AdaptiveSurface,
        &case,
        options,
    )?);
    let case = variant(&base, options, r_eq, None)?;
    let name = format!("equal_cost_{r_eq}");
    runs.push(run_one(out, &name, Role::EqualCost(r_eq), &case, options)?);
    for (trigger, name, role) in [
        (Trigger::SurfaceBand, "control_band", Role::Band(f)),
        (Trigger::Random, "control_random", Role::Random(f)),
        (Trigger::Vorticity, "peer_vorticity", Role::Vorticity(f)),
    ] {
        let control = AdaptivitySpec {
            trigger,
            refined_fraction: Some(f),
            ..spec.clone()
        };
        let case = variant(&base, options, r, Some(control))?;
        runs.push(run_one(out, name, role, &case, options)?);
    }
    Ok(Study {
        flow: options.flow,
        base: r,
        runs,
    })
}

/// Run the study, draw its figures and write `report.md`/`report.html` into `out`; returns
/// the report section.
pub fn run_and_report(out: &Path, options: &Options) -> Result<Section, Error> {
    let study = run(out, options)?;
    let mut section = table::section(&study);
    section.figures = figures::write_all(&study, out)?;
    for (path, _) in &mut section.figures {
        if let Ok(rel) = path.strip_prefix(out) {
            *path = rel.to_path_buf();
        }
    }
    crate::report::write(
        out,
        "sphmoments study adaptivity",
        std::slice::from_ref(&section),
    )?;
    Ok(section)
}
