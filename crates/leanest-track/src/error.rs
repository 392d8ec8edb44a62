//! The parameter errors shared by the track's options, the OCP parameters,
//! the fits' settings and the antenna mount: which parameter, the value it
//! had, and what it must be, so a caller can match on them.

use core::fmt;

/// What a parameter must be (the allowed set of an [`ParamError::OutOfRange`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Allowed {
    /// A finite number above zero.
    Positive,
    /// A finite number at or above zero.
    NonNegative,
    /// A finite number.
    Finite,
    /// A finite number in `[min, max]`, in `unit` (`""` for none).
    Between {
        /// Lower bound (inclusive).
        min: f64,
        /// Upper bound (inclusive).
        max: f64,
        /// The unit both bounds and the value are in.
        unit: &'static str,
    },
    /// A finite number at or above `min` and below `max`, where `max` is
    /// `what` (another parameter's value, such as half the CoG height).
    Below {
        /// Lower bound (inclusive).
        min: f64,
        /// Upper bound (exclusive).
        max: f64,
        /// What the upper bound is.
        what: &'static str,
    },
}

impl fmt::Display for Allowed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Allowed::Positive => f.write_str("a positive number"),
            Allowed::NonNegative => f.write_str("a non-negative number"),
            Allowed::Finite => f.write_str("a finite number"),
            Allowed::Between { min, max, unit: "" } => write!(f, "between {min} and {max}"),
            Allowed::Between { min, max, unit } => write!(f, "between {min} and {max} {unit}"),
            Allowed::Below { min, max, what } => {
                write!(f, "at least {min} and below {what} ({max} m)")
            }
        }
    }
}

/// A parameter is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParamError {
    /// `name` is `value`, outside `allowed`.
    #[error("{name} must be {allowed}, got {value}")]
    OutOfRange {
        /// The parameter (its TOML key, dotted for nested tables).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        allowed: Allowed,
    },
    /// A count is below its minimum.
    #[error("{name} must be at least {min}, got {value}")]
    TooSmall {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: usize,
        /// Its minimum.
        min: usize,
    },
    /// `name` must be smaller than `other`.
    #[error("{name} must be smaller than {other} ({value} >= {limit})")]
    NotSmaller {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The parameter it must stay below.
        other: &'static str,
        /// That parameter's value.
        limit: f64,
    },
    /// A vehicle file's `base` names no preset.
    #[error("base = {name:?} is no vehicle preset (expected one of {})", expected.join(", "))]
    UnknownPreset {
        /// The name given.
        name: String,
        /// The presets there are.
        expected: &'static [&'static str],
    },
    /// A vehicle file's `base` is not a string.
    #[error("base must be a preset name, got {got}")]
    PresetNotName {
        /// The TOML value given, as written.
        got: String,
    },
}

/// `Ok` if `value` is in `allowed`, else [`ParamError::OutOfRange`].
pub fn check(name: &'static str, value: f64, allowed: Allowed) -> Result<(), ParamError> {
    let ok = value.is_finite()
        && match allowed {
            Allowed::Positive => value > 0.0,
            Allowed::NonNegative => value >= 0.0,
            Allowed::Finite => true,
            Allowed::Between { min, max, .. } => (min..=max).contains(&value),
            Allowed::Below { min, max, .. } => value >= min && value < max,
        };
    if ok {
        Ok(())
    } else {
        Err(ParamError::OutOfRange {
            name,
            value,
            allowed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_names_the_parameter() {
        let e = check("mass", -1.0, Allowed::Positive).unwrap_err();
        assert!(matches!(
            e,
            ParamError::OutOfRange {
                name: "mass",
                allowed: Allowed::Positive,
                ..
            }
        ));
        assert_eq!(e.to_string(), "mass must be a positive number, got -1");
        assert!(check("x", f64::NAN, Allowed::Finite).is_err());
        assert!(check(
            "x",
            3.0,
            Allowed::Between {
                min: 0.0,
                max: 3.0,
                unit: "m"
            }
        )
        .is_ok());
    }

    #[test]
    fn ocp_parameters_report_the_field() {
        use crate::ocp::{OcpError, Params};
        let p = Params {
            mass: -1.0,
            ..Params::default()
        };
        assert!(matches!(
            p.validate(),
            Err(OcpError::Params(ParamError::OutOfRange {
                name: "mass",
                ..
            }))
        ));
        assert!(matches!(
            Params::from_toml("mass = \"heavy\""),
            Err(OcpError::Toml(_))
        ));
        let e = crate::vehicle::from_file_text("base = \"tricycle\"").unwrap_err();
        assert!(matches!(
            e,
            OcpError::Params(ParamError::UnknownPreset { ref name, .. }) if name == "tricycle"
        ));
    }
}
