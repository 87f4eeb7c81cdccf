//! The criterion's flags of a [`MomentsInput`]: the particles of interest classified with the
//! support radius that fits the set (one h, or one per particle). Defined here rather than
//! beside `MomentsInput` so that the moments layer imports nothing from the criterion above it.

use super::{Classification, Params, SurfaceMethod, classify, classify_variable};
use crate::error::Error;
use crate::moments::{Diagnostics, MomentsInput};

impl<const D: usize> MomentsInput<D> {
    /// The criterion's flags of the particles of interest from their `diag` (from
    /// [`MomentsInput::diagnostics`]): with per-particle support radii and the paper's surface
    /// detector, [`classify_variable`] (each particle's h_a and V_a, so that an edge between two
    /// resolutions is not flagged; equal radii give `classify` with that h); otherwise
    /// [`classify`] with [`MomentsInput::kernel`]'s h (Marrone's scan region takes one h: the
    /// median of per-particle radii).
    pub fn classify(&self, diag: &Diagnostics, params: &Params) -> Result<Classification, Error> {
        let n = self.positions.len();
        match &self.support {
            Some(h) if params.surface_method == SurfaceMethod::Paper => {
                classify_variable(&self.positions, diag, &h[..n], &self.volumes, params)
            }
            _ => classify(
                &self.positions,
                diag,
                self.kernel()?.support_radius(),
                params,
            ),
        }
    }
}
