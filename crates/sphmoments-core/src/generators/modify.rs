//! Modifications of a particle set, as the paper applies them (Sec. II-B): particles removed,
//! added with a minimum distance, rearranged inside a sub-box, and the set cut to a shape.
//! All are seeded and composable; volumes of existing particles never change.

use super::poisson::{DartGrid, random_in_box};
use super::{ParticleSet, Shape, fraction, positive};
use crate::error::Error;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Dart-throwing attempts per particle to place before giving up.
const ATTEMPTS_PER_PARTICLE: usize = 2000;

impl<const D: usize> ParticleSet<D> {
    /// Delete round(f·N) particles chosen uniformly at random (0 ≤ f < 1), keeping the order of
    /// the others. Holes left inside are not part of the free boundary: boundary distances stay.
    pub fn remove_fraction(&mut self, f: f64, seed: u64) -> Result<(), Error> {
        fraction("removed fraction", f)?;
        let n = self.len();
        let k = (f * n as f64).round() as usize;
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut idx: Vec<usize> = (0..n).collect();
        // partial Fisher–Yates: the first k entries are a uniform random k-subset
        for i in 0..k {
            let j = rng.random_range(i..n);
            idx.swap(i, j);
        }
        let mut removed = vec![false; n];
        for &i in &idx[..k] {
            removed[i] = true;
        }
        self.retain_indices(|i| !removed[i]);
        Ok(())
    }

    /// Insert round(f·N) particles (0 ≤ f < 1) at uniformly random positions inside the region,
    /// each at least `min_dist` (length) from every other particle, by dart throwing. New
    /// particles get the mean volume and spacing of the set and are appended at the end.
    /// Fails when the room runs out (try a smaller `min_dist` or fraction).
    pub fn add_fraction(&mut self, f: f64, min_dist: f64, seed: u64) -> Result<(), Error> {
        fraction("added fraction", f)?;
        positive("minimum distance", min_dist)?;
        let k = (f * self.len() as f64).round() as usize;
        if k == 0 {
            return Ok(());
        }
        let (lo, hi) = self.sampling_box();
        let mut grid = DartGrid::new(lo, hi, min_dist)?;
        for p in &self.positions {
            grid.insert(*p);
        }
        let region = self.region.clone();
        let inside = |x: &[f64; D]| region.as_ref().is_none_or(|r| r.signed_distance(x) > 0.0);
        let mut rng = Pcg64::seed_from_u64(seed);
        let new = throw_darts(&mut grid, &mut rng, k, &lo, &hi, inside, "added")?;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let (vol, dx) = (mean(&self.volumes), mean(&self.spacing));
        self.volumes.extend(std::iter::repeat_n(vol, new.len()));
        self.spacing.extend(std::iter::repeat_n(dx, new.len()));
        self.positions.extend(new);
        self.refresh_boundary_distance();
        Ok(())
    }

    /// Rearrange the particles inside the sub-box lo..hi: each is moved to a uniformly random
    /// position of the sub-box (intersected with the region) at least `min_dist` (length) from
    /// every other particle. The count, order and volumes are unchanged.
    pub fn perturb_region(
        &mut self,
        lo: [f64; D],
        hi: [f64; D],
        min_dist: f64,
        seed: u64,
    ) -> Result<(), Error> {
        Shape::Block { lo, hi }.validate()?;
        positive("minimum distance", min_dist)?;
        let sub = Shape::Block { lo, hi };
        let moved: Vec<usize> = (0..self.len())
            .filter(|&i| sub.contains(&self.positions[i]))
            .collect();
        let (blo, bhi) = self.sampling_box();
        let mut grid = DartGrid::new(blo, bhi, min_dist)?;
        for p in &self.positions {
            if !sub.contains(p) {
                grid.insert(*p);
            }
        }
        let region = self.region.clone();
        let inside = |x: &[f64; D]| region.as_ref().is_none_or(|r| r.signed_distance(x) > 0.0);
        let mut rng = Pcg64::seed_from_u64(seed);
        let new = throw_darts(&mut grid, &mut rng, moved.len(), &lo, &hi, inside, "moved")?;
        for (i, p) in moved.into_iter().zip(new) {
            self.positions[i] = p;
        }
        self.refresh_boundary_distance();
        Ok(())
    }

    /// Keep only the particles strictly inside `shape` (a free surface: the kernels of particles
    /// near the cut are truncated). The shape joins the region, so boundary distances account for
    /// the new surface. Fails when no particle remains.
    pub fn keep(&mut self, shape: Shape<D>) -> Result<(), Error> {
        shape.validate()?;
        let inside: Vec<bool> = self.positions.iter().map(|p| shape.contains(p)).collect();
        if !inside.iter().any(|&b| b) {
            return Err(Error::InvalidInput(
                "the shape keeps no particle of the set".to_string(),
            ));
        }
        self.retain_indices(|i| inside[i]);
        if let Some(region) = &mut self.region {
            region.shapes.push(shape);
        }
        self.refresh_boundary_distance();
        Ok(())
    }

    /// The box darts are thrown in: the region's generation box, else the positions' bounds.
    fn sampling_box(&self) -> ([f64; D], [f64; D]) {
        if let Some(b) = self.region.as_ref().and_then(|r| r.bounding_box()) {
            return b;
        }
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in &self.positions {
            for k in 0..D {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if self.is_empty() {
            return ([0.0; D], [1.0; D]);
        }
        (lo, hi)
    }
}

/// Place `k` points uniformly in lo..hi where `inside` holds and the grid is free.
fn throw_darts<const D: usize>(
    grid: &mut DartGrid<D>,
    rng: &mut Pcg64,
    k: usize,
    lo: &[f64; D],
    hi: &[f64; D],
    inside: impl Fn(&[f64; D]) -> bool,
    what: &str,
) -> Result<Vec<[f64; D]>, Error> {
    let mut out = Vec::with_capacity(k);
    let mut attempts = 0usize;
    while out.len() < k {
        if attempts >= ATTEMPTS_PER_PARTICLE * k {
            return Err(Error::InvalidInput(format!(
                "only {} of {k} {what} particles fit at the requested minimum distance",
                out.len()
            )));
        }
        attempts += 1;
        let x = random_in_box(rng, lo, hi);
        if inside(&x) && grid.is_free(&x) {
            grid.insert(x);
            out.push(x);
        }
    }
    Ok(out)
}
