//! A particle set assembled for the moments: the particles of interest, boundary (wall)
//! particles and periodic images that complete their kernel supports, and the support radius,
//! one for all particles or one per particle.
//!
//! Only the particles of interest are output: boundary particles and images take part in the
//! sums of M_a but get no diagnostics of their own. The command line (`sphmoments moments`,
//! `classify`) and the Python package assemble their inputs here, so both give the same numbers.
//! The criterion's flags of such a set, `MomentsInput::classify`, belong to the layer above
//! (`criterion/input.rs`): this module imports no criterion.

use super::Diagnostics;
use crate::error::Error;
use crate::kernel::{Kernel, KernelKind};
use crate::neighbors::periodic::{self, PeriodicAxis};

/// Particles of interest plus the particles that complete their supports.
#[derive(Clone, Debug, PartialEq)]
pub struct MomentsInput<const D: usize> {
    /// Positions of the particles of interest (length), in output order.
    pub positions: Vec<[f64; D]>,
    /// Their volumes V = m/ρ (length^D).
    pub volumes: Vec<f64>,
    /// Positions of the boundary particles and periodic images (length), not output.
    pub boundary_positions: Vec<[f64; D]>,
    /// Their volumes (length^D).
    pub boundary_volumes: Vec<f64>,
    /// Kernel shape.
    pub kind: KernelKind,
    /// Support radius h (length) of every particle; with `support` the support factor or any
    /// positive placeholder (unused).
    pub h: f64,
    /// Support radius per particle (length): the particles of interest, then the boundary
    /// particles and images in the order of `boundary_positions`. Pairs use (h_a + h_b)/2.
    pub support: Option<Vec<f64>>,
}

impl<const D: usize> MomentsInput<D> {
    /// Particles with one support radius `h` (length). Errors on mismatched lengths or a bad h.
    pub fn new(
        positions: Vec<[f64; D]>,
        volumes: Vec<f64>,
        kind: KernelKind,
        h: f64,
    ) -> Result<Self, Error> {
        Kernel::<D>::new(kind, h)?;
        check_lengths(positions.len(), volumes.len(), "volumes")?;
        Ok(Self {
            positions,
            volumes,
            boundary_positions: Vec::new(),
            boundary_volumes: Vec::new(),
            kind,
            h,
            support: None,
        })
    }

    /// Particles with a support radius per particle (length), each positive and finite.
    pub fn with_support(
        positions: Vec<[f64; D]>,
        volumes: Vec<f64>,
        kind: KernelKind,
        support: Vec<f64>,
    ) -> Result<Self, Error> {
        check_lengths(positions.len(), volumes.len(), "volumes")?;
        check_lengths(positions.len(), support.len(), "support radii")?;
        check_support(&support)?;
        Ok(Self {
            positions,
            volumes,
            boundary_positions: Vec::new(),
            boundary_volumes: Vec::new(),
            kind,
            h: 1.0,
            support: Some(support),
        })
    }

    /// Append boundary particles (positions in length, volumes in length^D); `support` is their
    /// support radius per particle, required exactly when the set has one per particle.
    pub fn add_boundary(
        &mut self,
        positions: &[[f64; D]],
        volumes: &[f64],
        support: Option<&[f64]>,
    ) -> Result<(), Error> {
        check_lengths(positions.len(), volumes.len(), "boundary volumes")?;
        match (&mut self.support, support) {
            (Some(all), Some(h)) => {
                check_lengths(positions.len(), h.len(), "boundary support radii")?;
                check_support(h)?;
                all.extend_from_slice(h);
            }
            (None, None) => {}
            (Some(_), None) => {
                return Err(Error::InvalidInput(
                    "the particles have a support radius each, the boundary particles need one \
                     too"
                    .into(),
                ));
            }
            (None, Some(_)) => {
                return Err(Error::InvalidInput(
                    "the boundary particles have a support radius each but the particles one for \
                     all"
                    .into(),
                ));
            }
        }
        self.boundary_positions.extend_from_slice(positions);
        self.boundary_volumes.extend_from_slice(volumes);
        Ok(())
    }

    /// The largest support radius (length).
    pub fn reach(&self) -> f64 {
        match &self.support {
            Some(h) => h.iter().copied().fold(0.0, f64::max),
            None => self.h,
        }
    }

    /// Append the periodic images of every particle and boundary particle within [`reach`]
    /// of one end of a periodic axis, as boundary particles (see [`periodic::images`]).
    ///
    /// [`reach`]: MomentsInput::reach
    pub fn add_periodic_images(&mut self, axes: &[PeriodicAxis]) -> Result<(), Error> {
        if axes.is_empty() {
            return Ok(());
        }
        let pos: Vec<[f64; D]> = self
            .positions
            .iter()
            .chain(&self.boundary_positions)
            .copied()
            .collect();
        let n = self.positions.len();
        for (src, x) in periodic::images(&pos, axes, self.reach())? {
            let v = if src < n {
                self.volumes[src]
            } else {
                self.boundary_volumes[src - n]
            };
            self.boundary_positions.push(x);
            self.boundary_volumes.push(v);
            if let Some(h) = self.support.as_mut() {
                let hs = h[src];
                h.push(hs);
            }
        }
        Ok(())
    }

    /// The kernel with the set's support radius: h, or with a support radius per particle
    /// their median (over every particle, boundary and image), which the resolution check and
    /// the criterion's thresholds use.
    pub fn kernel(&self) -> Result<Kernel<D>, Error> {
        match &self.support {
            Some(h) => {
                let mut sorted = h.clone();
                sorted.sort_by(f64::total_cmp);
                let median = sorted.get(sorted.len() / 2).copied().unwrap_or(1.0);
                Kernel::new(self.kind, median)
            }
            None => Kernel::new(self.kind, self.h),
        }
    }

    /// Moments diagnostics of the particles of interest, the boundary particles and images
    /// completing the supports. `cheap` also computes det_err_con.
    pub fn diagnostics(&self, cheap: bool) -> Result<Diagnostics, Error> {
        let n = self.positions.len();
        if self.boundary_positions.is_empty() && self.support.is_none() {
            return super::compute(&self.positions, &self.volumes, &self.kernel()?, cheap);
        }
        let mut pos = self.positions.clone();
        pos.extend_from_slice(&self.boundary_positions);
        let mut vol = self.volumes.clone();
        vol.extend_from_slice(&self.boundary_volumes);
        let mut d = match &self.support {
            Some(h) => super::compute_variable(&pos, &vol, h, self.kind, cheap)?,
            None => super::compute(&pos, &vol, &self.kernel()?, cheap)?,
        };
        d.truncate(n);
        Ok(d)
    }
}

fn check_lengths(n: usize, m: usize, what: &str) -> Result<(), Error> {
    if n == m {
        return Ok(());
    }
    Err(Error::InvalidInput(format!("{m} {what} for {n} particles")))
}

fn check_support(h: &[f64]) -> Result<(), Error> {
    match h.iter().position(|h| !(h.is_finite() && *h > 0.0)) {
        Some(a) => Err(Error::InvalidInput(format!(
            "particle {a} has an invalid support radius {}",
            h[a]
        ))),
        None => Ok(()),
    }
}
