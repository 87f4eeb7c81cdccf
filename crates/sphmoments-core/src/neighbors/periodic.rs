//! Periodic images: the particles within a reach of one end of a periodic axis, copied by the
//! period to the other end, so that a plain neighbour search sees a periodic domain.

use crate::error::Error;

/// One periodic axis: index (0 = x) and the domain [min, max] (length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicAxis {
    /// Axis index.
    pub axis: usize,
    /// Lower end of the domain (length).
    pub min: f64,
    /// Upper end of the domain (length).
    pub max: f64,
}

/// The index of an axis named `x`, `y` or (in 3D) `z`.
pub fn axis_index<const D: usize>(name: &str) -> Result<usize, Error> {
    match name.trim() {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" if D == 3 => Ok(2),
        other => Err(Error::InvalidInput(format!(
            "`{other}` is not an axis of {D}D data (x, y{})",
            if D == 3 { ", z" } else { "" }
        ))),
    }
}

/// The images of `positions` (length) within `reach` (length, the largest support radius)
/// outside the domain of every axis, axes in turn (so corners and edges get their images too).
/// Returns (index of the original particle, image position). Errors when a particle lies outside
/// a domain, an axis is not below `D`, or a period is shorter than 2·reach.
pub fn images<const D: usize>(
    positions: &[[f64; D]],
    axes: &[PeriodicAxis],
    reach: f64,
) -> Result<Vec<(usize, [f64; D])>, Error> {
    let mut all: Vec<(usize, [f64; D])> = positions.iter().copied().enumerate().collect();
    for ax in axes {
        let k = ax.axis;
        if k >= D || !(ax.min.is_finite() && ax.max.is_finite() && ax.min < ax.max) {
            return Err(Error::InvalidInput(format!(
                "periodic axis {k} with domain [{}, {}] is not valid in {D}D",
                ax.min, ax.max
            )));
        }
        let l = ax.max - ax.min;
        if 2.0 * reach > l {
            return Err(Error::InvalidInput(format!(
                "the periodic length {l} of axis {k} is shorter than 2h = {}",
                2.0 * reach
            )));
        }
        if let Some(a) = positions
            .iter()
            .position(|x| x[k] < ax.min || x[k] > ax.max)
        {
            return Err(Error::InvalidInput(format!(
                "particle {a} lies outside the periodic domain [{}, {}] of axis {k}: {}",
                ax.min, ax.max, positions[a][k]
            )));
        }
        let n = all.len();
        for i in 0..n {
            let (src, x) = all[i];
            for shift in [l, -l] {
                let y = x[k] + shift;
                if y > ax.min - reach && y < ax.max + reach {
                    let mut z = x;
                    z[k] = y;
                    all.push((src, z));
                }
            }
        }
    }
    Ok(all.split_off(positions.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_corner_particle_gets_three_images() {
        let pos = [[0.1, 0.1], [0.5, 0.5]];
        let axes = [
            PeriodicAxis {
                axis: 0,
                min: 0.0,
                max: 1.0,
            },
            PeriodicAxis {
                axis: 1,
                min: 0.0,
                max: 1.0,
            },
        ];
        let im = images(&pos, &axes, 0.2).unwrap();
        assert_eq!(im.len(), 3);
        assert!(im.iter().all(|(s, _)| *s == 0));
        assert!(im.contains(&(0, [1.1, 0.1])) && im.contains(&(0, [0.1, 1.1])));
        assert!(
            im.iter()
                .any(|(_, x)| (x[0] - 1.1).abs() < 1e-15 && (x[1] - 1.1).abs() < 1e-15)
        );
        assert!(images(&pos, &axes[..1], 0.6).is_err());
        assert!(images(&[[1.5, 0.0]], &axes[..1], 0.1).is_err());
    }
}
