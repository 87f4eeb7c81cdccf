//! The placement of the resolution levels' zones as the flow goes (`[adaptivity] method =
//! "levels"` with `trigger = "criterion"`, `"criterion-or-surface"` or `"vorticity"`; the keys
//! in [`super::levels`]): the documented defaults and the checks of the keys.

use super::adaptivity::{AdaptivitySpec, Trigger};
use super::levels::{MAX_LEVEL, Method, validate_zones};

/// How the zones of a levels run are placed, with the documented defaults resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// What flags a particle of level ℓ, whose block then joins level ℓ + 1's zone.
    pub trigger: Trigger,
    /// The finest level the trigger creates (1 or 2).
    pub max_level: u8,
    /// Time between placements (s).
    pub update_interval: f64,
    /// Placements a block stays unflagged before it leaves the zone.
    pub release_after: u32,
    /// Side of the block grid's cells (m).
    pub block: f64,
    /// Smallest side of a zone box (m).
    pub min_box: f64,
    /// `vorticity`: the flag threshold of |ω| h_ℓ / √(gH) (dimensionless).
    pub vorticity_threshold: f64,
}

impl Placement {
    /// The placement of `spec` (`None` for fixed boxes, `trigger = "region"`), for reference
    /// length `length` H (m), gravity `g` (m/s²) and base support radius `h0` (m).
    pub fn of(spec: &AdaptivitySpec, length: f64, g: f64, h0: f64) -> Option<Self> {
        if spec.method != Method::Levels || spec.trigger == Trigger::Region {
            return None;
        }
        let block = spec.block.unwrap_or(h0);
        Some(Self {
            trigger: spec.trigger,
            max_level: spec.max_level.unwrap_or(1),
            update_interval: spec
                .update_interval
                .unwrap_or(0.05 * (length / g.abs().max(1e-300)).sqrt()),
            release_after: spec.release_after.unwrap_or(2),
            block,
            min_box: spec.min_box.unwrap_or(2.0 * block),
            vorticity_threshold: spec.vorticity_threshold.unwrap_or(0.5),
        })
    }
}

/// The first placement key that `spec` sets, for the message that refuses it outside levels.
fn placement_key(spec: &AdaptivitySpec) -> Option<&'static str> {
    [
        ("max_level", spec.max_level.is_some()),
        ("update_interval", spec.update_interval.is_some()),
        ("release_after", spec.release_after.is_some()),
        ("block", spec.block.is_some()),
        ("min_box", spec.min_box.is_some()),
        ("vorticity_threshold", spec.vorticity_threshold.is_some()),
    ]
    .into_iter()
    .find(|e| e.1)
    .map(|e| e.0)
}

/// Check the levels' zones and placement for dimension `d`: fixed boxes need no trigger, a
/// placing trigger may come without boxes.
fn validate_placement(spec: &AdaptivitySpec, d: usize) -> Result<(), String> {
    if spec.trigger == Trigger::Region {
        if let Some(key) = placement_key(spec) {
            return Err(format!(
                "`adaptivity.{key}` needs a placing `trigger` (\"criterion\", \"criterion-or-surface\" or \"vorticity\"); the fixed boxes of `trigger = \"region\"` do not move"
            ));
        }
        return validate_zones(&spec.zone, d);
    }
    if let Some(l) = spec.max_level
        && !(1..=MAX_LEVEL).contains(&l)
    {
        return Err(format!("`adaptivity.max_level` must be 1 or 2, got {l}"));
    }
    let positive = [
        ("update_interval", spec.update_interval),
        ("block", spec.block),
        ("min_box", spec.min_box),
        ("vorticity_threshold", spec.vorticity_threshold),
    ];
    for (key, v) in positive {
        if let Some(x) = v
            && !(x.is_finite() && x > 0.0)
        {
            return Err(format!("`adaptivity.{key}` must be positive, got {x}"));
        }
    }
    if spec.vorticity_threshold.is_some() && spec.trigger != Trigger::Vorticity {
        return Err("`adaptivity.vorticity_threshold` belongs to `trigger = \"vorticity\"`".into());
    }
    if spec.zone.is_empty() {
        Ok(())
    } else {
        validate_zones(&spec.zone, d)
    }
}

/// Check the placement keys of `spec` for dimension `d`: outside `method = "levels"` none may
/// be set; with it, the zones and the placement (after [`AdaptivitySpec::validate`]).
pub(super) fn validate(spec: &AdaptivitySpec, d: usize) -> Result<(), String> {
    if spec.method != Method::Levels {
        return match placement_key(spec) {
            Some(key) => Err(format!(
                "`adaptivity.{key}` belongs to `method = \"levels\"` with a placing trigger"
            )),
            None => Ok(()),
        };
    }
    validate_placement(spec, d)
}
