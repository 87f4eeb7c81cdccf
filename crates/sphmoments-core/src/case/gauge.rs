//! `[[gauge]]`: water-height gauges, vertical lines at a horizontal position.

use serde::{Deserialize, Serialize};

/// `[[gauge]]`: a water-height gauge (column `h_NAME` in probes.csv, see
/// the solver's `gauge` module for the definition of the height).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugeSpec {
    /// Name: letters, digits or _, unique among the gauges.
    pub name: String,
    /// Horizontal position (m): `[x]` in 2D, `[x, y]` in 3D, inside the tank.
    pub position: Vec<f64>,
}

/// D − 1 finite coordinates inside the tank's horizontal extent, unique names of letters,
/// digits or _.
pub(super) fn validate(gauges: &[GaugeSpec], tank: &[f64], d: usize) -> Result<(), String> {
    for (i, g) in gauges.iter().enumerate() {
        if g.position.len() + 1 != d || g.position.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "`gauge[{i}].position` needs {} finite value(s) (the horizontal coordinates, dimension = {d}), got {:?}",
                d - 1,
                g.position
            ));
        }
        if let Some(k) = (0..d - 1).find(|&k| !(0.0..=tank[k]).contains(&g.position[k])) {
            return Err(format!(
                "`gauge[{i}].position` must lie inside the tank: 0 ≤ {} ≤ {} on axis {k}",
                g.position[k], tank[k]
            ));
        }
        if g.name.is_empty()
            || !g
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(format!(
                "`gauge[{i}].name` must be letters, digits or _, got \"{}\"",
                g.name
            ));
        }
        if gauges[..i].iter().any(|o| o.name == g.name) {
            return Err(format!(
                "`gauge[{i}].name` = \"{}\" is used by an earlier gauge (names must be unique)",
                g.name
            ));
        }
    }
    Ok(())
}
