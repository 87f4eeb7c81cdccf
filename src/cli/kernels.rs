//! `sphmoments kernels`: the kernel table and curves.

use crate::io::{Column, Table, csv};
use crate::kernel::{Kernel, KernelKind};
use std::path::PathBuf;

/// Arguments of `sphmoments kernels`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Spatial dimension (1, 2 or 3) of the normalisation α_d and moment μ̂₂.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(1..=3))]
    dim: u8,
    /// Also write W and dW/dr for h = 1 at 201 points ζ ∈ [0, 1] to this CSV file
    /// (columns zeta, <kernel>_w, <kernel>_dwdr).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let d = args.dim as usize;
    println!("{}", kernel_table(d));
    if let Some(path) = args.csv {
        let table = match d {
            1 => curves::<1>(),
            2 => curves::<2>(),
            _ => curves::<3>(),
        };
        csv::write_table(&path, &table)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The table printed by `sphmoments kernels --dim d`, as text.
pub fn kernel_table(d: usize) -> String {
    let mut s = format!(
        "{:<16} {:>20} {:>20} {:>20}\n",
        "kernel",
        format!("alpha_{d}"),
        "mu2_hat",
        "c_K"
    );
    for k in KernelKind::ALL {
        s.push_str(&format!(
            "{:<16} {:>20} {:>20} {:>20}\n",
            k.name(),
            significant(k.alpha(d)),
            significant(k.mu2(d)),
            significant(k.c_k(d))
        ));
    }
    s.pop();
    s
}

/// `x` rounded to 12 significant digits, written in its shortest form (c_K = 14.4, not
/// 14.399999999999993; `--csv` keeps full precision).
fn significant(x: f64) -> String {
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    format!("{rounded}")
}

fn curves<const D: usize>() -> Table {
    let zeta: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
    let mut t = Table::default();
    t.push("zeta", Column::F64(zeta.clone()));
    for kind in KernelKind::ALL {
        let k = Kernel::<D>::new(kind, 1.0).expect("h = 1 is valid");
        t.push(
            format!("{}_w", kind.name()),
            Column::F64(zeta.iter().map(|&z| k.value(z)).collect()),
        );
        t.push(
            format!("{}_dwdr", kind.name()),
            Column::F64(zeta.iter().map(|&z| k.dwdr(z)).collect()),
        );
    }
    t
}
