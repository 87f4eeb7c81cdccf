//! `sphmoments reproduce`: everything the project reproduces, into one directory, as
//! `report.md` and a self-contained `report.html`.
//!
//! The report is a list of [`Step`]s, each a function that writes its files into the output
//! directory and returns one [`Section`]. Adding a part of the project to the report is one
//! line in [`steps`].

use super::kernels::kernel_table;
use crate::generators::{cartesian, jitter};
use crate::io::{self, vtk_xml};
use crate::kernel::{Kernel, KernelKind};
use crate::moments;
use crate::plot::{Chart, Series};
use crate::report::{self, Section};
use anyhow::Context;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `sphmoments reproduce`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory (created if missing): report.md, report.html, figures and data files.
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

/// One part of the report: a title (shown in the progress) and the function that computes it,
/// writes its files into the output directory and returns its section.
pub struct Step {
    /// Shown while the step runs.
    pub title: &'static str,
    /// Computes the section; the argument is the output directory.
    pub run: fn(&Path) -> anyhow::Result<Section>,
}

/// The report, in order. Each further part of the project adds one line here.
fn steps() -> Vec<Step> {
    vec![
        Step {
            title: "Kernels",
            run: kernels_section,
        },
        Step {
            title: "Moments of built-in grids",
            run: grids_section,
        },
        Step {
            title: "Study: the moments matrix on generated sets (Figs. 1-4)",
            run: |out| {
                Ok(crate::study::run_into(
                    out,
                    "study",
                    &crate::study::StudyOptions::default(),
                )?)
            },
        },
        Step {
            title: "Adaptivity criterion: evaluation on generated sets",
            run: |out| Ok(crate::study::criterion_evaluation::run(out)?),
        },
        Step {
            title: "Bursting dam (Colagrossi & Landrini 2003) with the criterion at run time",
            run: |out| {
                Ok(crate::solver::reproduce_section(
                    &out.join("dambreak"),
                    DAMBREAK_RESOLUTION,
                )?)
            },
        },
        Step {
            title: "Dam-break surge front against Koshizuka & Oka (1996)",
            run: |out| {
                Ok(crate::solver::reproduce_case_section(
                    crate::case::KOSHIZUKA,
                    Path::new("cases/dambreak_koshizuka_2d.toml"),
                    &out.join("koshizuka"),
                    KOSHIZUKA_RESOLUTION,
                )?)
            },
        },
        Step {
            title: "Criterion-driven refinement of the bursting dam (reduced size: H/dx = 10 to 40)",
            run: |out| {
                use crate::study::adaptivity::{Flow, Options, run_and_report};
                let dir = out.join("adaptivity");
                let mut section = run_and_report(&dir, &Options::new(Flow::Colagrossi, true))?;
                for (path, _) in &mut section.figures {
                    *path = Path::new("adaptivity").join(&*path);
                }
                section.title = format!("{} (reduced size)", section.title);
                Ok(section)
            },
        },
    ]
}

/// H/dx of the dam break in the report: finishes in a few minutes on two cores.
const DAMBREAK_RESOLUTION: f64 = 40.0;

/// H/dx of the Koshizuka & Oka front in the report (the case's own default).
const KOSHIZUKA_RESOLUTION: f64 = 50.0;

pub fn run(args: Args) -> anyhow::Result<()> {
    let start = Instant::now();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let steps = steps();
    let mut sections = Vec::with_capacity(steps.len());
    for (k, step) in steps.iter().enumerate() {
        let t = Instant::now();
        eprintln!("[{}/{}] {} …", k + 1, steps.len(), step.title);
        let mut section =
            (step.run)(&args.out).with_context(|| format!("step `{}`", step.title))?;
        // figure paths relative to the report directory, however the step named them
        for (path, _) in &mut section.figures {
            if let Ok(rel) = path.strip_prefix(&args.out) {
                *path = rel.to_path_buf();
            }
        }
        eprintln!(
            "[{}/{}] {} done in {:.1} s",
            k + 1,
            steps.len(),
            step.title,
            t.elapsed().as_secs_f64()
        );
        sections.push(section);
    }
    let mut timing = Section::new("Run");
    let _ = writeln!(
        timing.markdown,
        "Total time of `sphmoments reproduce`: {:.1} s.",
        start.elapsed().as_secs_f64()
    );
    sections.push(timing);
    let (md, html) = report::write(&args.out, "sphmoments reproduce", &sections)?;
    println!("{}: all files of this run", args.out.display());
    for entry in list_files(&args.out)? {
        println!("  {}", entry.display());
    }
    println!("report: {} and {}", md.display(), html.display());
    println!("total time: {:.1} s", start.elapsed().as_secs_f64());
    Ok(())
}

fn list_files(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("listing {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    Ok(files)
}

fn kernels_section(out: &Path) -> anyhow::Result<Section> {
    let mut s = Section::new("Kernels");
    s.markdown.push_str(
        "Normalisation α_d, dimensionless second moment μ̂₂ = (1/h²)∫r²W dV and consistency \
         constant c_K = d/μ̂₂ of every kernel (support radius h).\n\n",
    );
    for d in 1..=3 {
        let table = kernel_table(d);
        write_text(&out.join(format!("kernels_{d}d.txt")), &table)?;
        let _ = writeln!(
            s.markdown,
            "{d}D (`kernels_{d}d.txt`):\n\n```\n{table}\n```\n"
        );
    }
    Ok(s)
}

/// The grids of the section: name, dimension, spacing, jitter amplitude (fraction of dx).
const GRIDS: [(&str, usize, f64, f64); 3] = [
    ("cartesian_2d", 2, 0.02, 0.0),
    ("jittered_2d", 2, 0.02, 0.25),
    ("cartesian_3d", 3, 0.05, 0.0),
];

fn grids_section(out: &Path) -> anyhow::Result<Section> {
    let mut s = Section::new("Moments of built-in grids (Wendland C2, h = 3 dx)");
    s.markdown.push_str(
        "Unit square (2D) and unit cube (3D) filled with particles at cell centres, volume dx^d; \
         the boundary particles miss part of their support, so det_err grows there.\n\n\
         | grid | particles | median det_err | max det_err | min lambda_min | files |\n\
         |---|---|---|---|---|---|\n",
    );
    let mut chart = Chart::new(
        "Sorted det_err of the built-in grids",
        "fraction of particles",
        "det_err = |det M − 1|",
    );
    for (name, dim, dx, jit) in GRIDS {
        let det_err = if dim == 2 {
            let mut pos = cartesian::<2>(dx, [1.0, 1.0])?;
            jitter(&mut pos, jit * dx, 7);
            grid_row::<2>(out, name, &pos, dx, &mut s.markdown)?
        } else {
            let pos = cartesian::<3>(dx, [1.0, 1.0, 1.0])?;
            grid_row::<3>(out, name, &pos, dx, &mut s.markdown)?
        };
        let n = det_err.len().max(1) as f64;
        let pts = det_err
            .iter()
            .enumerate()
            .map(|(i, &e)| (i as f64 / n, e))
            .collect();
        chart.series.push(Series::line(name, pts));
    }
    chart.save(&out.join("grids_det_err"))?;
    s.markdown.push_str(
        "\nThe `.vtu` files open in ParaView (point data: every column of the `.csv`).\n",
    );
    Ok(s.figure(
        "grids_det_err.png",
        "det_err of every particle, sorted, per grid",
    ))
}

/// Compute the grid's moments, write CSV and VTU, add a table row; returns sorted det_err.
fn grid_row<const D: usize>(
    out: &Path,
    name: &str,
    pos: &[[f64; D]],
    dx: f64,
    markdown: &mut String,
) -> anyhow::Result<Vec<f64>> {
    let kernel = Kernel::<D>::new(KernelKind::WendlandC2, 3.0 * dx)?;
    let vol = vec![dx.powi(D as i32); pos.len()];
    let d = moments::compute(pos, &vol, &kernel, true)?;
    let (csv, vtu_file) = (format!("moments_{name}.csv"), format!("moments_{name}.vtu"));
    let view = d.table_view(pos);
    io::write_view(&out.join(&csv), pos, &view)?;
    vtk_xml::write_vtu_view(
        &out.join(&vtu_file),
        pos,
        &view,
        vtk_xml::Encoding::Appended,
    )?;
    let mut e = d.det_err.clone();
    e.sort_by(f64::total_cmp);
    let lmin = d.lambda_min.iter().copied().fold(f64::INFINITY, f64::min);
    let _ = writeln!(
        markdown,
        "| {name} | {} | {:.3e} | {:.3e} | {:.3} | `{csv}`, `{vtu_file}` |",
        d.len(),
        e[e.len() / 2],
        e[e.len() - 1],
        lmin
    );
    Ok(e)
}

fn write_text(path: &Path, text: &str) -> anyhow::Result<()> {
    crate::io::atomic_write(path, |w| std::io::Write::write_all(w, text.as_bytes()))?;
    Ok(())
}
