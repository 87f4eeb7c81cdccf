//! The moments with a support radius per particle: variable resolution, or another code's
//! per-particle smoothing lengths.

use super::{Diagnostics, compute_impl};
use crate::error::Error;
use crate::kernel::Kernel;
use crate::neighbors::CellList;

/// Diagnostics with a support radius per particle (variable resolution, or another code's
/// per-particle smoothing lengths): pair terms use the symmetric h_ab = (h_a + h_b)/2, so a
/// pair counts when |r_ab| < h_ab; the self term is V_a W(0, h_a) and the cheap matrix uses
/// c = c_K/h_a². With every h_a equal this is [`super::compute`] bit for bit.
///
/// `support` (length), one per particle, positive and finite.
pub fn compute_variable<const D: usize>(
    positions: &[[f64; D]],
    volumes: &[f64],
    support: &[f64],
    kind: crate::kernel::KernelKind,
    cheap: bool,
) -> Result<Diagnostics, Error> {
    compute_variable_impl(positions, volumes, support, kind, cheap, None, None)
}

/// [`compute_variable`] for the particles `rows` only (input indices; the output holds them
/// in that order), summed over all particles: each row's values are those of
/// [`compute_variable`] bit for bit (the solver's outputs compute the fluid rows, with the walls
/// completing their supports).
pub fn compute_variable_rows<const D: usize>(
    positions: &[[f64; D]],
    volumes: &[f64],
    support: &[f64],
    kind: crate::kernel::KernelKind,
    cheap: bool,
    rows: &[usize],
) -> Result<Diagnostics, Error> {
    compute_variable_impl(positions, volumes, support, kind, cheap, Some(rows), None)
}

/// [`compute_variable_rows`] on the cell grid `grid` of a larger set that these particles are
/// part of (for the search radius max h_a of the larger set): a distributed run's rank, whose
/// `rows` have all their neighbours among `positions`. With the particles in the larger set's
/// order, each row's sums are the larger set's bit for bit.
pub fn compute_variable_rows_on_grid<const D: usize>(
    positions: &[[f64; D]],
    volumes: &[f64],
    support: &[f64],
    kind: crate::kernel::KernelKind,
    cheap: bool,
    rows: &[usize],
    grid: crate::neighbors::grid::GridShape<D>,
) -> Result<Diagnostics, Error> {
    compute_variable_impl(
        positions,
        volumes,
        support,
        kind,
        cheap,
        Some(rows),
        Some(grid),
    )
}

fn compute_variable_impl<const D: usize>(
    positions: &[[f64; D]],
    volumes: &[f64],
    support: &[f64],
    kind: crate::kernel::KernelKind,
    cheap: bool,
    rows: Option<&[usize]>,
    grid: Option<crate::neighbors::grid::GridShape<D>>,
) -> Result<Diagnostics, Error> {
    if let Some(&a) = rows.and_then(|r| r.iter().find(|&&a| a >= positions.len())) {
        return Err(Error::InvalidInput(format!(
            "row {a} outside a set of {} particles",
            positions.len()
        )));
    }
    if support.len() != positions.len() {
        return Err(Error::InvalidInput(format!(
            "{} support radii for {} particles",
            support.len(),
            positions.len()
        )));
    }
    if let Some(a) = support.iter().position(|h| !(h.is_finite() && *h > 0.0)) {
        return Err(Error::InvalidInput(format!(
            "particle {a} has an invalid support radius {}",
            support[a]
        )));
    }
    let h_max = support.iter().copied().fold(0.0, f64::max);
    let kernel = Kernel::new(kind, if support.is_empty() { 1.0 } else { h_max })?;
    let cells = match grid {
        None => CellList::new(positions, kernel.support_radius())?,
        Some(grid) => {
            let index: Vec<u32> = (0..positions.len() as u32).collect();
            CellList::on_grid(positions, kernel.support_radius(), &index, grid)?
        }
    };
    let uniform = support.iter().all(|&h| h == h_max);
    let picked: Vec<u32>;
    let targets = match rows {
        None => cells.rank(),
        Some(r) => {
            picked = r.iter().map(|&a| cells.rank()[a]).collect();
            &picked
        }
    };
    let mut out = Diagnostics::default();
    compute_impl(
        &cells,
        targets,
        volumes,
        (!uniform).then_some(support),
        &kernel,
        cheap,
        &mut out,
    )?;
    Ok(out)
}
