//! The kernel support radius a user gives: h itself, or a smoothing length h_s with a support
//! factor F (h = F·h_s), one for all particles or one per particle.
//!
//! The command line and the Python package take the same rule from here, each with its own
//! spelling of the parameters ([`Names`]), so that both accept the same combinations and give
//! the same radii bit for bit.
//!
//! ```
//! use sphmoments_core::moments::support::{Length, Names, Support, SupportError};
//! let names = Names::PYTHON;
//! // h = F·h_s
//! let s = Support::new(None, Some(Length::One(0.1)), Some(2.0), &names).unwrap();
//! assert_eq!(s, Support::Radius(0.2));
//! // a smoothing length per particle: the factor now, the radii once the values are known
//! let s = Support::new(None, Some(Length::PerParticle), Some(2.0), &names).unwrap();
//! assert_eq!(s.per_particle(&[0.1, 0.15], "smoothing_length").unwrap(), vec![0.2, 0.3]);
//! // h and a smoothing length together are refused
//! let e = Support::new(Some(Length::One(0.3)), Some(Length::One(0.1)), Some(2.0), &names);
//! assert!(matches!(e, Err(SupportError::Both { .. })));
//! ```

use crate::error::Error;

/// How a length was given: one value for every particle, or one per particle (the values are
/// checked by [`Support::per_particle`] once they are read).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Length {
    /// One value for every particle.
    One(f64),
    /// One value per particle.
    PerParticle,
}

/// The spelling of the parameters in the messages (`--h` on the command line, `h` in Python).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Names {
    /// The support radius h.
    pub h: &'static str,
    /// One smoothing length for all particles.
    pub smoothing_length: &'static str,
    /// Smoothing lengths per particle (the same name as `smoothing_length` where one parameter
    /// takes both).
    pub smoothing_length_per_particle: &'static str,
    /// The support factor F.
    pub support_factor: &'static str,
}

impl Names {
    /// The command line's flags.
    pub const CLI: Names = Names {
        h: "--h",
        smoothing_length: "--smoothing-length",
        smoothing_length_per_particle: "--smoothing-length-from",
        support_factor: "--support-factor",
    };
    /// The Python package's arguments.
    pub const PYTHON: Names = Names {
        h: "h",
        smoothing_length: "smoothing_length",
        smoothing_length_per_particle: "smoothing_length",
        support_factor: "support_factor",
    };

    /// "smoothing_length" or "--smoothing-length or --smoothing-length-from".
    fn any_smoothing_length(&self) -> String {
        if self.smoothing_length == self.smoothing_length_per_particle {
            self.smoothing_length.to_string()
        } else {
            format!(
                "{} or {}",
                self.smoothing_length, self.smoothing_length_per_particle
            )
        }
    }
}

/// A support radius that cannot be formed from what was given.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SupportError {
    /// Neither h nor a smoothing length.
    #[error("give {h}, or {smoothing_length} with {support_factor}")]
    Missing {
        /// The name of h.
        h: &'static str,
        /// The name of the smoothing length.
        smoothing_length: &'static str,
        /// The name of the support factor.
        support_factor: &'static str,
    },
    /// h and a smoothing length together.
    #[error("give {h}, or {smoothing_length} with {support_factor}, not both")]
    Both {
        /// The name of h.
        h: &'static str,
        /// The name of the smoothing length.
        smoothing_length: &'static str,
        /// The name of the support factor.
        support_factor: &'static str,
    },
    /// A smoothing length without the support factor.
    #[error("{smoothing_length} needs {support_factor}")]
    NeedsFactor {
        /// The name of the smoothing length given.
        smoothing_length: &'static str,
        /// The name of the support factor.
        support_factor: &'static str,
    },
    /// The support factor without a smoothing length.
    #[error("{support_factor} goes with {smoothing_length}")]
    FactorAlone {
        /// The name of the support factor.
        support_factor: &'static str,
        /// The names of the smoothing lengths it goes with.
        smoothing_length: String,
    },
    /// h is not a positive finite length.
    #[error("{h} must be a positive length, got {value}")]
    NotPositive {
        /// The name of h.
        h: &'static str,
        /// The value given.
        value: f64,
    },
    /// The support factor is not positive.
    #[error("{support_factor} must be positive, got {value}")]
    FactorNotPositive {
        /// The name of the support factor.
        support_factor: &'static str,
        /// The value given.
        value: f64,
    },
    /// The smoothing length or the support factor is not positive.
    #[error("{smoothing_length} and {support_factor} must be positive, got {hs} and {factor}")]
    ScaledNotPositive {
        /// The name of the smoothing length.
        smoothing_length: &'static str,
        /// The name of the support factor.
        support_factor: &'static str,
        /// The smoothing length given.
        hs: f64,
        /// The support factor given.
        factor: f64,
    },
    /// A per-particle smoothing length that is not positive (`row` 1-based).
    #[error("row {row} of `{name}` is not a positive smoothing length: {value}")]
    Row {
        /// The name of the array.
        name: String,
        /// The 1-based row.
        row: usize,
        /// The value found.
        value: f64,
    },
}

impl From<SupportError> for Error {
    fn from(e: SupportError) -> Self {
        Error::InvalidInput(e.to_string())
    }
}

/// The support radius: one for all particles, one per particle given as radii, or the factor
/// F that turns per-particle smoothing lengths into radii.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Support {
    /// One support radius h for every particle (h itself, or F·h_s).
    Radius(f64),
    /// A support radius per particle, given as radii (checked by the moments input).
    RadiusPerParticle,
    /// h_a = F·h_s,a from a smoothing length per particle.
    Factor(f64),
}

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

impl Support {
    /// The rule: h, or a smoothing length with the support factor F (h = F·h_s), never both.
    pub fn new(
        h: Option<Length>,
        smoothing_length: Option<Length>,
        support_factor: Option<f64>,
        names: &Names,
    ) -> Result<Self, SupportError> {
        let hs_name = match smoothing_length {
            Some(Length::PerParticle) => names.smoothing_length_per_particle,
            _ => names.smoothing_length,
        };
        match (h, smoothing_length, support_factor) {
            (Some(_), Some(_), _) => Err(SupportError::Both {
                h: names.h,
                smoothing_length: names.smoothing_length,
                support_factor: names.support_factor,
            }),
            (_, Some(_), None) => Err(SupportError::NeedsFactor {
                smoothing_length: hs_name,
                support_factor: names.support_factor,
            }),
            (_, None, Some(_)) => Err(SupportError::FactorAlone {
                support_factor: names.support_factor,
                smoothing_length: names.any_smoothing_length(),
            }),
            (None, None, None) => Err(SupportError::Missing {
                h: names.h,
                smoothing_length: names.smoothing_length,
                support_factor: names.support_factor,
            }),
            (Some(Length::One(h)), None, None) if positive(h) => Ok(Support::Radius(h)),
            (Some(Length::One(value)), None, None) => {
                Err(SupportError::NotPositive { h: names.h, value })
            }
            (Some(Length::PerParticle), None, None) => Ok(Support::RadiusPerParticle),
            (None, Some(Length::One(hs)), Some(f)) if positive(hs) && positive(f) => {
                Ok(Support::Radius(hs * f))
            }
            (None, Some(Length::One(hs)), Some(factor)) => Err(SupportError::ScaledNotPositive {
                smoothing_length: names.smoothing_length,
                support_factor: names.support_factor,
                hs,
                factor,
            }),
            (None, Some(Length::PerParticle), Some(f)) if positive(f) => Ok(Support::Factor(f)),
            (None, Some(Length::PerParticle), Some(value)) => {
                Err(SupportError::FactorNotPositive {
                    support_factor: names.support_factor,
                    value,
                })
            }
        }
    }

    /// True when every particle has a support radius of its own.
    pub fn is_per_particle(&self) -> bool {
        !matches!(self, Support::Radius(_))
    }

    /// The support radii of particles given `values` per particle: the radii themselves
    /// ([`Support::RadiusPerParticle`], checked later by the moments input), or F·h_s,a with
    /// every h_s,a positive ([`Support::Factor`]); `name` names the array in the message.
    /// With one radius for all, that radius for each value.
    pub fn per_particle(&self, values: &[f64], name: &str) -> Result<Vec<f64>, SupportError> {
        match *self {
            Support::Radius(h) => Ok(vec![h; values.len()]),
            Support::RadiusPerParticle => Ok(values.to_vec()),
            Support::Factor(f) => values
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    if positive(v) {
                        Ok(f * v)
                    } else {
                        Err(SupportError::Row {
                            name: name.to_string(),
                            row: i + 1,
                            value: v,
                        })
                    }
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const N: Names = Names::CLI;

    #[test]
    fn the_command_lines_messages() {
        let msg = |h, hs, f| Support::new(h, hs, f, &N).unwrap_err().to_string();
        assert_eq!(
            msg(None, None, None),
            "give --h, or --smoothing-length with --support-factor"
        );
        assert_eq!(
            msg(None, Some(Length::One(0.1)), None),
            "--smoothing-length needs --support-factor"
        );
        assert_eq!(
            msg(None, Some(Length::PerParticle), None),
            "--smoothing-length-from needs --support-factor"
        );
        assert_eq!(
            msg(Some(Length::One(0.1)), None, Some(2.0)),
            "--support-factor goes with --smoothing-length or --smoothing-length-from"
        );
        assert_eq!(
            msg(Some(Length::One(-0.1)), None, None),
            "--h must be a positive length, got -0.1"
        );
        assert_eq!(
            msg(None, Some(Length::One(0.1)), Some(0.0)),
            "--smoothing-length and --support-factor must be positive, got 0.1 and 0"
        );
        assert_eq!(
            msg(None, Some(Length::PerParticle), Some(-1.0)),
            "--support-factor must be positive, got -1"
        );
    }

    #[test]
    fn radii_are_the_factor_times_the_smoothing_lengths() {
        let s = Support::new(None, Some(Length::One(0.125)), Some(3.0), &N).unwrap();
        assert_eq!(s, Support::Radius(0.375));
        assert!(!s.is_per_particle());
        let s = Support::new(None, Some(Length::PerParticle), Some(2.0), &N).unwrap();
        assert!(s.is_per_particle());
        assert_eq!(s.per_particle(&[0.5, 0.25], "hs").unwrap(), vec![1.0, 0.5]);
        let e = s.per_particle(&[0.5, f64::NAN], "hs").unwrap_err();
        assert_eq!(
            e.to_string(),
            "row 2 of `hs` is not a positive smoothing length: NaN"
        );
        let r = Support::new(Some(Length::PerParticle), None, None, &N).unwrap();
        assert_eq!(r.per_particle(&[0.5], "h").unwrap(), vec![0.5]);
    }
}
