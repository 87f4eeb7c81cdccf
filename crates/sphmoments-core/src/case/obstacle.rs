//! `[[obstacle]]`: solid boxes inside the tank, each given by its lower and upper corner (m),
//! filled with wall particles of the case's wall condition (docs/solver.md, Obstacles).
//!
//! ```toml
//! [[obstacle]]
//! min = [0.6635, 0.2985, 0.0]    # m
//! max = [0.8245, 0.7015, 0.161]  # m
//! ```

use super::GeometrySpec;
use serde::{Deserialize, Serialize};

/// `[[obstacle]]`: a solid box (m).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Lower corner (m), one value per axis.
    pub min: Vec<f64>,
    /// Upper corner (m), one value per axis.
    pub max: Vec<f64>,
}

/// Every obstacle: `d` finite values per corner, inside the tank, at least one spacing `dx`
/// (m) thick on every axis, and not overlapping the fluid column or another obstacle.
pub(super) fn validate(
    obstacles: &[ObstacleSpec],
    g: &GeometrySpec,
    d: usize,
    dx: f64,
) -> Result<(), String> {
    for (i, o) in obstacles.iter().enumerate() {
        for (key, v) in [("min", &o.min), ("max", &o.max)] {
            if v.len() != d || v.iter().any(|x| !x.is_finite()) {
                return Err(format!("`obstacle[{i}].{key}` needs {d} finite values"));
            }
        }
        for k in 0..d {
            if !(0.0 <= o.min[k] && o.min[k] < o.max[k] && o.max[k] <= g.tank[k]) {
                return Err(format!(
                    "`obstacle[{i}]` must lie inside the tank: 0 ≤ min < max ≤ `geometry.tank` on axis {k}, got min {:?}, max {:?}",
                    o.min, o.max
                ));
            }
            if o.max[k] - o.min[k] < dx {
                return Err(format!(
                    "`obstacle[{i}]` is thinner than one particle spacing on axis {k}: {} m < dx = {dx} m",
                    o.max[k] - o.min[k]
                ));
            }
        }
        if overlap(&o.min, &o.max, &g.column_min, &g.column_max) {
            return Err(format!(
                "`obstacle[{i}]` overlaps the fluid column (`geometry.column_min`/`column_max`)"
            ));
        }
        if let Some(j) =
            (0..i).find(|&j| overlap(&o.min, &o.max, &obstacles[j].min, &obstacles[j].max))
        {
            return Err(format!("`obstacle[{i}]` overlaps `obstacle[{j}]`"));
        }
    }
    Ok(())
}

/// True when the boxes [a0, a1] and [b0, b1] share a volume (touching faces do not count).
fn overlap(a0: &[f64], a1: &[f64], b0: &[f64], b1: &[f64]) -> bool {
    (0..a0.len()).all(|k| a0[k] < b1[k] && b0[k] < a1[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tank() -> GeometrySpec {
        GeometrySpec {
            tank: vec![3.0, 1.0],
            column_min: vec![2.0, 0.0],
            column_max: vec![3.0, 0.5],
            walls: super::super::WallCondition::FreeSlip,
        }
    }

    fn check(min: [f64; 2], max: [f64; 2]) -> Result<(), String> {
        let o = ObstacleSpec {
            min: min.to_vec(),
            max: max.to_vec(),
        };
        validate(&[o], &tank(), 2, 0.05)
    }

    #[test]
    fn boxes_are_checked_against_the_tank_the_column_and_the_spacing() {
        assert!(check([0.5, 0.0], [0.7, 0.2]).is_ok());
        // touching the column is fine, overlapping it is not
        assert!(check([1.8, 0.0], [2.0, 0.2]).is_ok());
        let e = check([1.8, 0.0], [2.1, 0.2]).unwrap_err();
        assert!(e.contains("overlaps the fluid column"), "{e}");
        let e = check([0.5, 0.0], [3.2, 0.2]).unwrap_err();
        assert!(
            e.contains("inside the tank") && e.contains("obstacle[0]"),
            "{e}"
        );
        let e = check([0.5, 0.0], [0.52, 0.2]).unwrap_err();
        assert!(
            e.contains("thinner than one particle spacing on axis 0"),
            "{e}"
        );
        let e = check([0.7, 0.0], [0.5, 0.2]).unwrap_err();
        assert!(e.contains("inside the tank"), "{e}");
        let two = [
            ObstacleSpec {
                min: vec![0.5, 0.0],
                max: vec![0.7, 0.2],
            },
            ObstacleSpec {
                min: vec![0.6, 0.1],
                max: vec![0.9, 0.3],
            },
        ];
        let e = validate(&two, &tank(), 2, 0.05).unwrap_err();
        assert!(e.contains("`obstacle[1]` overlaps `obstacle[0]`"), "{e}");
        let bad = ObstacleSpec {
            min: vec![0.5],
            max: vec![0.7, 0.2],
        };
        let e = validate(&[bad], &tank(), 2, 0.05).unwrap_err();
        assert!(e.contains("`obstacle[0].min` needs 2 finite values"), "{e}");
    }
}
