//! The paper's three influences made quantitative (Sec. II-A): how det_err, ‖Σr_ab‖ and N_h of
//! interior particles (complete support, boundary distance > h) change with the resolution h/dx,
//! the jitter amplitude and the removed fraction, for every kernel (2D, unit box, dx = 0.02 m).

use super::cases::{CaseRun, H_OVER_DX, run_case};
use super::figures::Figure;
use crate::error::Error;
use crate::generators::{Arrangement, LatticeKind, Spec};
use crate::kernel::KernelKind;
use crate::plot::{Chart, LegendPosition, Series, save_grid};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One sweep: parameter name (with unit) and its values.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// File stem.
    pub stem: &'static str,
    /// What is varied, in words.
    pub name: &'static str,
    /// Parameter label with unit.
    pub label: &'static str,
    /// Parameter values.
    pub values: Vec<f64>,
    /// Means of interior particles per value and kernel: (det_err, ‖Σr‖/h, N_h).
    pub means: Vec<Vec<(f64, f64, f64)>>,
}

const DX: f64 = 0.02;

/// Interior means (det_err, ‖Σr‖/h, N_h).
type Means = (f64, f64, f64);

/// A plotted quantity: panel title, y label, and how to read it from the means.
type Quantity = (&'static str, &'static str, fn(&Means) -> f64);

/// Number of (value, kernel) computations of all sweeps (for the progress bar).
pub fn work() -> usize {
    3 * 9
}

/// Run the three sweeps, calling `tick` after each parameter value.
pub fn run_sweeps(mut tick: impl FnMut()) -> Result<Vec<Sweep>, Error> {
    let lattice = Spec::new(
        Arrangement::Lattice(LatticeKind::Cartesian),
        DX,
        vec![1.0; 2],
        5,
    );
    // (h/dx)² never an integer: no lattice shell at r = h (see `cases`)
    let h_over_dx: Vec<f64> = (0..9).map(|i| 1.55 + 0.5 * i as f64).collect();
    let jitter: Vec<f64> = (0..9).map(|i| 0.05 * i as f64).collect();
    let removed: Vec<f64> = (0..9).map(|i| 0.05 * i as f64).collect();
    let mut sweeps = Vec::new();
    let mut one = |stem, name, label, values: Vec<f64>, make: &dyn Fn(f64) -> (Spec, f64)| {
        let mut means = Vec::new();
        for &v in &values {
            let (spec, h) = make(v);
            let runs = run_case::<2>(stem, &spec, h, &KernelKind::ALL)?;
            means.push(runs.iter().map(interior_means).collect());
            tick();
        }
        sweeps.push(Sweep {
            stem,
            name,
            label,
            values,
            means,
        });
        Ok::<(), Error>(())
    };
    one(
        "sweep_h_over_dx",
        "resolution",
        "h / dx (1)",
        h_over_dx,
        &|v| (lattice.clone(), v * DX),
    )?;
    one(
        "sweep_jitter",
        "jitter amplitude",
        "jitter amplitude / dx (1)",
        jitter,
        &|v| {
            let mut s = lattice.clone();
            s.arrangement = Arrangement::Jittered { fraction: v };
            (s, H_OVER_DX * DX)
        },
    )?;
    one(
        "sweep_removed",
        "removed fraction",
        "removed fraction (1)",
        removed,
        &|v| {
            let mut s = lattice.clone();
            s.remove_fraction = v;
            (s, H_OVER_DX * DX)
        },
    )?;
    Ok(sweeps)
}

/// Means over interior particles of (det_err, ‖Σr‖/h, N_h).
fn interior_means(r: &CaseRun) -> (f64, f64, f64) {
    let idx: Vec<usize> = r.interior().collect();
    let n = idx.len().max(1) as f64;
    let mean = |f: &dyn Fn(usize) -> f64| idx.iter().map(|&a| f(a)).sum::<f64>() / n;
    (
        mean(&|a| r.diag.det_err[a]),
        mean(&|a| r.diag.sum_r[a] / r.h),
        mean(&|a| r.diag.n_h[a] as f64),
    )
}

/// One figure per sweep: log₁₀ mean det_err, mean ‖Σr‖/h and mean N_h, a line per kernel.
pub fn sweep_figure(s: &Sweep, out: &Path) -> Result<Figure, Error> {
    let quantities: [Quantity; 3] = [
        ("mean det_err", "log₁₀ mean det_err (1)", |m| {
            m.0.max(1e-16).log10()
        }),
        ("mean ‖Σ r_ab‖ / h", "mean ‖Σ r_ab‖ / h (1)", |m| m.1),
        ("mean N_h", "mean N_h (1)", |m| m.2),
    ];
    // colours without the pale yellow, one per kernel
    let colors = [0, 1, 2, 3, 4, 5, 7];
    let mut charts = Vec::new();
    for (title, y, f) in quantities {
        let mut c = Chart::new(format!("{title} (interior)"), s.label, y);
        let per_kernel = title == "mean det_err";
        // det_err falls with h/dx and grows with disorder: keep the legend off the curves
        c.legend_position = match (per_kernel, s.stem == "sweep_h_over_dx") {
            (true, true) => LegendPosition::UpperRight,
            (true, false) => LegendPosition::LowerRight,
            _ => LegendPosition::UpperLeft,
        };
        for (k, kind) in KernelKind::ALL.iter().enumerate() {
            // N_h and ‖Σr‖ do not depend on the kernel (same support h): draw them once
            if !per_kernel && k > 0 {
                break;
            }
            let pts: Vec<(f64, f64)> = s
                .values
                .iter()
                .zip(&s.means)
                .map(|(&v, m)| (v, f(&m[k])))
                .collect();
            let label = if per_kernel {
                kind.name().to_string()
            } else {
                "all kernels (same support h)".to_string()
            };
            if !per_kernel {
                let top = pts.iter().map(|p| p.1).fold(0.0, f64::max);
                c.y_range = Some((0.0, (1.1 * top).max(0.1)));
            }
            c.series
                .push(Series::line(label, pts).with_color(colors[k]));
        }
        charts.push(c);
    }
    let title = format!(
        "Sweep of the {}: 2D Cartesian lattice, interior particles",
        s.name
    );
    save_grid(&charts, 3, &title, &out.join(s.stem), (760, 560))?;
    Ok((
        PathBuf::from(format!("{}.png", s.stem)),
        format!(
            "det_err, ‖Σr_ab‖/h and N_h (means over particles with complete support) against {} \
             for every kernel.",
            s.label
        ),
    ))
}

/// Markdown table of mean det_err per parameter value and kernel.
pub fn sweep_table(s: &Sweep) -> String {
    let mut t = format!("| {} |", s.label);
    let mut sep = String::from("|---|");
    for k in KernelKind::ALL {
        let _ = write!(t, " {} |", k.name());
        sep.push_str("---|");
    }
    t.push_str(" mean ‖Σr‖/h | mean N_h |\n");
    sep.push_str("---|---|\n");
    t.push_str(&sep);
    for (v, m) in s.values.iter().zip(&s.means) {
        let _ = write!(t, "| {v:.2} |");
        for x in m {
            let _ = write!(t, " {:.2e} |", x.0);
        }
        let _ = writeln!(t, " {:.4} | {:.2} |", m[0].1, m[0].2);
    }
    t
}
