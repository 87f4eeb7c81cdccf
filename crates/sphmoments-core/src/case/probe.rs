//! `[[probe]]`: pressure sensors, a point or a disc on a wall face, read instantaneously or as
//! the mean over each sample interval (docs/solver.md, "Gauges and pressure sensors").
//!
//! ```toml
//! [[probe]]
//! name = "P1"
//! position = [0.8245, 0.5, 0.021]   # m; a point probe is clamped into the discretised tank
//! diameter = 0.04                   # m, optional: the area-mean over a disc on the face
//! sample_rate = 1000.0              # Hz, optional: the mean over each 1/sample_rate
//! ```
//!
//! A probe with a `diameter` must lie on one wall face ([`face_at`]): the tank's floor or one
//! of its side walls, or an exposed face of an obstacle. The disc (in 2D a segment of length
//! `diameter`) lies in that face, inside its edges and not under an obstacle standing on it.
//! A probe with a `sample_rate` f is read on the rows of probes.csv, which come every
//! `output.probe_interval`, so f must be 1/`probe_interval`.

use super::{GeometrySpec, ObstacleSpec};
use serde::{Deserialize, Serialize};

/// How far (m) a position may lie from a face's plane or beyond its edges and still count as
/// on it: 1 µm, far below any particle spacing and far above the rounding of decimal inputs.
pub const ON_FACE: f64 = 1e-6;

/// Largest relative difference between `sample_rate` and 1/`output.probe_interval`.
const RATE_MATCH: f64 = 1e-6;

/// `[[probe]]`: a pressure sensor (columns `p_NAME` in Pa and `P_NAME` scaled in probes.csv).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    /// Name (column `p_NAME` in probes.csv): letters, digits or _.
    pub name: String,
    /// Position (m): a point probe's point (clamped into the discretised tank), a disc's centre.
    pub position: Vec<f64>,
    /// Sensor diameter (m): the reading is the area-mean of the fluid pressure over a disc of
    /// this diameter in the wall face the position lies on (a segment in 2D). Absent: a point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter: Option<f64>,
    /// Acquisition rate f (Hz): the reading at each row is the time mean of the step values
    /// since the previous row; must equal 1/`output.probe_interval`. Absent: the value at the
    /// row's time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_rate: Option<f64>,
}

/// Whose face a [`Face`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceOwner {
    /// The tank (the floor or a side wall).
    Tank,
    /// The obstacle of this index in `[[obstacle]]`.
    Obstacle(usize),
}

/// A plane wall face: the points x with x_axis = plane and lo ≤ x ≤ hi on the other axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// The axis normal to the face.
    pub axis: usize,
    /// The sign of the unit normal pointing into the fluid (+1 or −1 along `axis`).
    pub normal: f64,
    /// The face's coordinate on `axis` (m).
    pub plane: f64,
    /// Lower corner of the face's extent (m; the entry on `axis` is `plane`).
    pub lo: Vec<f64>,
    /// Upper corner of the face's extent (m; the entry on `axis` is `plane`).
    pub hi: Vec<f64>,
    /// The tank or an obstacle.
    pub owner: FaceOwner,
}

/// Every wall face the fluid can touch, in a tank `tank` (m, open at the top) with the boxes
/// `obstacles` (m): the floor, the two faces of each horizontal axis, then each box's faces
/// except those lying on a tank face's plane or beyond it (a box on the floor has no bottom
/// face, one against a side wall no face there).
pub fn faces(tank: &[f64], obstacles: &[ObstacleSpec]) -> Vec<Face> {
    let d = tank.len();
    let tank_face = |axis: usize, normal: f64, plane: f64| {
        let mut lo = vec![0.0; d];
        let mut hi = tank.to_vec();
        (lo[axis], hi[axis]) = (plane, plane);
        Face {
            axis,
            normal,
            plane,
            lo,
            hi,
            owner: FaceOwner::Tank,
        }
    };
    let mut out = vec![tank_face(d - 1, 1.0, 0.0)];
    for k in 0..d - 1 {
        out.push(tank_face(k, 1.0, 0.0));
        out.push(tank_face(k, -1.0, tank[k]));
    }
    for (i, o) in obstacles.iter().enumerate() {
        for k in 0..d {
            for (normal, plane) in [(-1.0, o.min[k]), (1.0, o.max[k])] {
                let on_tank = plane <= ON_FACE || (k + 1 < d && plane >= tank[k] - ON_FACE);
                if on_tank {
                    continue;
                }
                let (mut lo, mut hi) = (o.min.clone(), o.max.clone());
                (lo[k], hi[k]) = (plane, plane);
                out.push(Face {
                    axis: k,
                    normal,
                    plane,
                    lo,
                    hi,
                    owner: FaceOwner::Obstacle(i),
                });
            }
        }
    }
    out
}

/// The faces (of [`faces`]) that `x` (m) lies on, within [`ON_FACE`]: one for a point inside a
/// face, two or more on an edge, none off the walls.
pub fn faces_at(x: &[f64], tank: &[f64], obstacles: &[ObstacleSpec]) -> Vec<Face> {
    faces(tank, obstacles)
        .into_iter()
        .filter(|f| {
            (x[f.axis] - f.plane).abs() <= ON_FACE
                && (0..x.len())
                    .all(|j| j == f.axis || (f.lo[j] - ON_FACE..=f.hi[j] + ON_FACE).contains(&x[j]))
        })
        .collect()
}

/// The one face `x` (m) lies on; the message says why there is none (off the walls, or on an
/// edge between faces).
pub fn face_at(x: &[f64], tank: &[f64], obstacles: &[ObstacleSpec]) -> Result<Face, String> {
    let mut on = faces_at(x, tank, obstacles);
    match on.len() {
        1 => Ok(on.remove(0)),
        0 => Err(format!(
            "lies on no wall face (the tank's floor and side walls, the obstacles' faces; within {ON_FACE} m), got {x:?}"
        )),
        n => Err(format!(
            "lies on an edge between {n} wall faces, got {x:?}: a disc sensor needs one face"
        )),
    }
}

/// Every probe: D finite coordinates and a name of letters, digits or _; a `diameter` positive,
/// its disc on one face, inside the face's edges and not covered by an obstacle; a
/// `sample_rate` positive and equal to 1/`probe_interval` (s), and not with resolution levels
/// (`levels`: the case's `method = "levels"`).
pub(super) fn validate(
    probes: &[ProbeSpec],
    geometry: &GeometrySpec,
    obstacles: &[ObstacleSpec],
    probe_interval: f64,
    levels: bool,
) -> Result<(), String> {
    let d = geometry.tank.len();
    for (i, p) in probes.iter().enumerate() {
        if p.position.len() != d || p.position.iter().any(|x| !x.is_finite()) {
            return Err(format!("`probe[{i}].position` needs {d} finite values"));
        }
        if p.name.is_empty()
            || !p
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(format!(
                "`probe[{i}].name` must be letters, digits or _, got \"{}\"",
                p.name
            ));
        }
        if let Some(dia) = p.diameter {
            disc(i, &p.position, dia, geometry, obstacles)?;
        }
        if let Some(f) = p.sample_rate {
            if !(f.is_finite() && f > 0.0) {
                return Err(format!(
                    "`probe[{i}].sample_rate` must be positive and finite (Hz), got {f}"
                ));
            }
            let rate = 1.0 / probe_interval;
            if ((f - rate) / rate).abs() > RATE_MATCH {
                return Err(format!(
                    "`probe[{i}].sample_rate` = {f} Hz must equal 1/`output.probe_interval` = {rate} Hz (a sensor with a rate is read on the rows of probes.csv)"
                ));
            }
            if levels {
                return Err(format!(
                    "`probe[{i}].sample_rate` is not supported with `method = \"levels\"` (read the sensor at the row's time: leave the key out)"
                ));
            }
        }
    }
    Ok(())
}

/// Probe `i`'s disc of diameter `dia` (m) centred at `x` (m): on one face, inside its edges,
/// not covered by another box standing on the face.
fn disc(
    i: usize,
    x: &[f64],
    dia: f64,
    geometry: &GeometrySpec,
    obstacles: &[ObstacleSpec],
) -> Result<(), String> {
    if !(dia.is_finite() && dia > 0.0) {
        return Err(format!(
            "`probe[{i}].diameter` must be positive and finite (m), got {dia}"
        ));
    }
    let face = face_at(x, &geometry.tank, obstacles).map_err(|m| {
        format!("`probe[{i}]` has a `diameter`, so its position must lie on a wall face: it {m}")
    })?;
    let r = 0.5 * dia;
    for j in (0..x.len()).filter(|&j| j != face.axis) {
        if x[j] - r < face.lo[j] - ON_FACE || x[j] + r > face.hi[j] + ON_FACE {
            return Err(format!(
                "`probe[{i}]`'s disc (diameter {dia} m) sticks out of its face on axis {j}: {} ± {r} m is not within [{}, {}] m",
                x[j], face.lo[j], face.hi[j]
            ));
        }
    }
    for (j, o) in obstacles.iter().enumerate() {
        if face.owner == FaceOwner::Obstacle(j) {
            continue;
        }
        let (k, p) = (face.axis, face.plane);
        // the box fills the fluid side of the plane next to it
        let touches = if face.normal > 0.0 {
            o.min[k] <= p + ON_FACE && o.max[k] > p + ON_FACE
        } else {
            o.max[k] >= p - ON_FACE && o.min[k] < p - ON_FACE
        };
        let overlaps = (0..x.len())
            .filter(|&m| m != k)
            .all(|m| x[m] - r < o.max[m] - ON_FACE && o.min[m] + ON_FACE < x[m] + r);
        if touches && overlaps {
            return Err(format!(
                "`probe[{i}]`'s disc (diameter {dia} m) lies partly under `obstacle[{j}]`"
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::WallCondition;

    fn geometry() -> GeometrySpec {
        GeometrySpec {
            tank: vec![3.0, 1.0, 1.0],
            column_min: vec![2.0, 0.0, 0.0],
            column_max: vec![3.0, 1.0, 0.5],
            walls: WallCondition::FreeSlip,
        }
    }

    fn boxes() -> Vec<ObstacleSpec> {
        vec![ObstacleSpec {
            min: vec![0.6, 0.3, 0.0],
            max: vec![0.8, 0.7, 0.2],
        }]
    }

    fn probe(position: [f64; 3], diameter: Option<f64>, rate: Option<f64>) -> ProbeSpec {
        ProbeSpec {
            name: "P".into(),
            position: position.to_vec(),
            diameter,
            sample_rate: rate,
        }
    }

    fn check(p: ProbeSpec) -> Result<(), String> {
        validate(&[p], &geometry(), &boxes(), 0.001, false)
    }

    #[test]
    fn the_face_of_a_position_is_found_on_the_tank_and_on_a_box() {
        let f = face_at(&[0.8, 0.5, 0.05], &geometry().tank, &boxes()).unwrap();
        assert_eq!(
            (f.axis, f.normal, f.owner),
            (0, 1.0, FaceOwner::Obstacle(0))
        );
        let f = face_at(&[0.7, 0.5, 0.2], &geometry().tank, &boxes()).unwrap();
        assert_eq!((f.axis, f.normal), (2, 1.0));
        let f = face_at(&[3.0, 0.5, 0.1], &geometry().tank, &boxes()).unwrap();
        assert_eq!((f.axis, f.normal, f.owner), (0, -1.0, FaceOwner::Tank));
        let f = face_at(&[1.5, 0.5, 0.0], &geometry().tank, &boxes()).unwrap();
        assert_eq!((f.axis, f.normal), (2, 1.0));
        // the box's bottom lies on the floor: no face there
        assert!(
            faces(&geometry().tank, &boxes())
                .iter()
                .all(|f| !(f.owner != FaceOwner::Tank && f.axis == 2 && f.normal < 0.0))
        );
        // an edge of the box, and a point in the fluid
        assert!(
            face_at(&[0.8, 0.5, 0.2], &geometry().tank, &boxes())
                .unwrap_err()
                .contains("edge")
        );
        assert!(
            face_at(&[1.5, 0.5, 0.3], &geometry().tank, &boxes())
                .unwrap_err()
                .contains("no wall face")
        );
    }

    #[test]
    fn discs_and_rates_are_checked() {
        assert!(check(probe([0.8, 0.5, 0.05], Some(0.04), Some(1000.0))).is_ok());
        // a point probe may lie anywhere (it is clamped into the tank)
        assert!(check(probe([1.5, 0.5, 0.3], None, None)).is_ok());
        let e = check(probe([0.8, 0.5, 0.05], Some(0.0), None)).unwrap_err();
        assert!(e.contains("`probe[0].diameter` must be positive"), "{e}");
        let e = check(probe([1.5, 0.5, 0.3], Some(0.02), None)).unwrap_err();
        assert!(e.contains("must lie on a wall face"), "{e}");
        // 0.05 − 0.06 < 0: below the box's foot
        let e = check(probe([0.8, 0.5, 0.05], Some(0.12), None)).unwrap_err();
        assert!(e.contains("sticks out of its face on axis 2"), "{e}");
        // on the floor beside the box, the disc reaching under it
        let e = check(probe([0.55, 0.5, 0.0], Some(0.2), None)).unwrap_err();
        assert!(e.contains("under `obstacle[0]`"), "{e}");
        assert!(check(probe([0.55, 0.5, 0.0], Some(0.1), None)).is_ok());
        let e = check(probe([0.8, 0.5, 0.05], None, Some(-1.0))).unwrap_err();
        assert!(e.contains("`probe[0].sample_rate` must be positive"), "{e}");
        let e = check(probe([0.8, 0.5, 0.05], None, Some(500.0))).unwrap_err();
        assert!(e.contains("must equal 1/`output.probe_interval`"), "{e}");
        let e = validate(
            &[probe([0.8, 0.5, 0.05], None, Some(1000.0))],
            &geometry(),
            &boxes(),
            0.001,
            true,
        )
        .unwrap_err();
        assert!(e.contains("levels"), "{e}");
    }
}
