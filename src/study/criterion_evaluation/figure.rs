//! The paper's Fig. 6 idea on generated sets: particles coloured by flag.

use super::cases::{self, Arrangement, Shape};
use super::{Config, Evaluated};
use crate::criterion::{Classification, Params, SurfaceMethod, classify};
use crate::error::Error;
use crate::kernel::Kernel;
use crate::moments;
use crate::plot::{self, Chart, Series, Style};
use std::path::{Path, PathBuf};

/// Colour indices of the palette used for the flags.
const GREY: usize = 8;
const SURFACE: usize = 1;
const LOW_RES: usize = 0;
const NONUNIFORM: usize = 2;

fn chart(title: &str, pos: &[[f64; 2]], groups: &[(&str, usize, Vec<bool>)]) -> Chart {
    let mut c = Chart::new(title, "x / dx", "y / dx");
    c.equal_aspect = true;
    let mut rest = vec![true; pos.len()];
    for (_, _, g) in groups {
        for (r, &f) in rest.iter_mut().zip(g) {
            *r &= !f;
        }
    }
    let pick = |m: &[bool]| -> Vec<(f64, f64)> {
        pos.iter()
            .zip(m)
            .filter(|x| *x.1)
            .map(|(p, _)| (p[0], p[1]))
            .collect()
    };
    c.series.push(
        Series::points("unflagged", pick(&rest))
            .with_color(GREY)
            .with_style(Style::Points(2)),
    );
    for (label, color, g) in groups {
        c.series.push(
            Series::points(*label, pick(g))
                .with_color(*color)
                .with_style(Style::Points(3)),
        );
    }
    c
}

fn bulk_groups(c: &Classification) -> Vec<(&'static str, usize, Vec<bool>)> {
    vec![
        ("free surface", SURFACE, c.free_surface.clone()),
        ("low resolution", LOW_RES, c.low_resolution.clone()),
        ("non-uniform", NONUNIFORM, c.nonuniform.clone()),
    ]
}

/// Write `criterion_flags.png/svg` into `out_dir` and return the PNG path.
pub fn flags(out_dir: &Path, cfg: &Config, params: &Params) -> Result<PathBuf, Error> {
    let small = Config {
        size_2d: 30.0,
        ..cfg.clone()
    };
    let mut charts = Vec::new();
    for (arr, title) in [
        (Arrangement::Jitter25, "block with hole, jitter 0.25 dx"),
        (Arrangement::PoissonDisk, "block with hole, Poisson disk"),
    ] {
        let e = Evaluated::<2>::new(arr, Shape::BlockWithHole, 3.0, &small)?;
        let both = Params {
            surface_method: SurfaceMethod::Both,
            ..*params
        };
        let c = classify(&e.case.positions, &e.diag, e.h, &both)?;
        for (name, r) in [("paper", &c.paper), ("Marrone", &c.marrone)] {
            if let Some(r) = r {
                charts.push(chart(
                    &format!("{title}: surface ({name})"),
                    &e.case.positions,
                    &[("free surface", SURFACE, r.flag.clone())],
                ));
            }
        }
    }
    let t = cases::two_resolution::<2>(30.0, 0.1, cfg.seed)?;
    let h = 3.0 * t.case.dx;
    let kernel = Kernel::<2>::new(cfg.kernel, h)?;
    let diag = moments::compute(&t.case.positions, &t.case.volumes, &kernel, false)?;
    for method in [SurfaceMethod::Paper, SurfaceMethod::Marrone] {
        let p = Params {
            surface_method: method,
            ..*params
        };
        let c = classify(&t.case.positions, &diag, h, &p)?;
        charts.push(chart(
            &format!(
                "two resolutions (right half 2 dx), jitter 0.1: surface by {}",
                method.name()
            ),
            &t.case.positions,
            &bulk_groups(&c),
        ));
    }
    let stem = out_dir.join("criterion_flags");
    plot::save_grid(
        &charts,
        2,
        "Particles coloured by flag (Wendland C2, h/dx = 3)",
        &stem,
        (620, 560),
    )?;
    Ok(stem.with_extension("png"))
}
