//! `sphmoments reproduce`: everything the project reproduces, into one directory.

use super::kernels::kernel_table;
use crate::generators::{cartesian, jitter};
use crate::io::csv;
use crate::kernel::{Kernel, KernelKind};
use crate::moments;
use anyhow::Context;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `sphmoments reproduce`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let start = Instant::now();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let mut report = String::from("# sphmoments reproduce\n\n## Kernels\n\n");
    for d in 1..=3 {
        let table = kernel_table(d);
        let path = args.out.join(format!("kernels_{d}d.txt"));
        write_text(&path, &table)?;
        let _ = writeln!(report, "```\n{table}\n```\n");
    }
    report.push_str("## Moments of built-in grids (Wendland C2, h = 3 dx)\n\n");
    report.push_str("| grid | particles | median det_err | max det_err | min lambda_min | file |\n|---|---|---|---|---|---|\n");
    for (name, jit) in [("cartesian_2d", 0.0), ("jittered_2d", 0.25)] {
        let dx = 0.02;
        let mut pos = cartesian::<2>(dx, [1.0, 1.0])?;
        jitter(&mut pos, jit * dx, 7);
        grid_row::<2>(&args.out, name, &pos, dx, &mut report)?;
    }
    let dx = 0.05;
    let pos = cartesian::<3>(dx, [1.0, 1.0, 1.0])?;
    grid_row::<3>(&args.out, "cartesian_3d", &pos, dx, &mut report)?;
    let _ = writeln!(
        report,
        "\nTotal time: {:.1} s",
        start.elapsed().as_secs_f64()
    );
    let path = args.out.join("report.md");
    write_text(&path, &report)?;
    println!(
        "wrote {} ({:.1} s)",
        path.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn grid_row<const D: usize>(
    out: &Path,
    name: &str,
    pos: &[[f64; D]],
    dx: f64,
    report: &mut String,
) -> anyhow::Result<()> {
    let kernel = Kernel::<D>::new(KernelKind::WendlandC2, 3.0 * dx)?;
    let vol = vec![dx.powi(D as i32); pos.len()];
    let d = moments::compute(pos, &vol, &kernel, true)?;
    let file = format!("moments_{name}.csv");
    csv::write_table(&out.join(&file), &d.to_table(pos))?;
    let mut e = d.det_err.clone();
    e.sort_by(f64::total_cmp);
    let lmin = d.lambda_min.iter().copied().fold(f64::INFINITY, f64::min);
    let _ = writeln!(
        report,
        "| {name} | {} | {:.3e} | {:.3e} | {:.3} | {file} |",
        d.len(),
        e[e.len() / 2],
        e[e.len() - 1],
        lmin
    );
    Ok(())
}

fn write_text(path: &Path, text: &str) -> anyhow::Result<()> {
    crate::io::atomic_write(path, |w| std::io::Write::write_all(w, text.as_bytes()))?;
    Ok(())
}
