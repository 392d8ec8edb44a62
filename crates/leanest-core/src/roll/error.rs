//! Typed errors of the roll estimators' set-up (the per-sample path never
//! fails: it flags, holds and carries on).

use core::fmt;

/// What was wrong with a roll estimator's configuration or fit data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RollError {
    /// A parameter is non-finite or out of its range.
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What would be accepted.
        expected: &'static str,
    },
    /// Two slices that must pair up have different lengths.
    LengthMismatch {
        /// Length of the abscissa slice.
        x: usize,
        /// Length of the ordinate slice.
        y: usize,
    },
    /// Not enough usable points for the requested fit.
    TooFewPoints {
        /// Finite points found.
        got: usize,
        /// Points needed.
        need: usize,
    },
    /// The least-squares normal equations are singular (points all at zero
    /// or degenerate).
    Singular,
    /// A calibration window saw no sample of a required channel.
    EmptyWindow {
        /// The channel without samples.
        channel: &'static str,
    },
}

impl fmt::Display for RollError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RollError::BadParameter {
                name,
                value,
                expected,
            } => write!(f, "parameter `{name}` = {value}: expected {expected}"),
            RollError::LengthMismatch { x, y } => {
                write!(f, "{x} abscissae but {y} ordinates: give one of each per point")
            }
            RollError::TooFewPoints { got, need } => write!(
                f,
                "{got} usable points, need at least {need}: record more steady-state runs"
            ),
            RollError::Singular => write!(
                f,
                "least-squares system is singular: the points need several distinct non-zero leans"
            ),
            RollError::EmptyWindow { channel } => write!(
                f,
                "no `{channel}` sample inside the calibration window: widen it or check the column mapping"
            ),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for RollError {}

/// `Ok(x)` when `x` is finite and `lo <= x <= hi`, else a
/// [`RollError::BadParameter`].
pub(crate) fn check(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    expected: &'static str,
) -> Result<f64, RollError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(RollError::BadParameter {
            name,
            value,
            expected,
        })
    }
}
