//! Why an IMU estimate or a warping fit could not be made.

use thiserror::Error;

use leanest_core::roll::RollError;
use leanest_io::log::LogError;

/// Errors of the IMU pipeline; each says what was wrong and what to do.
#[derive(Debug, Error)]
pub enum ImuError {
    /// The log lacks columns the method needs.
    #[error("{file}: method `{method}` needs {needs}; missing {}; the file has {}. Add the columns or map them with --map COL=SRC:UNIT", missing.join(", "), has.join(", "))]
    MissingColumns {
        /// Log name.
        file: String,
        /// Method name.
        method: &'static str,
        /// Human description of the requirement.
        needs: &'static str,
        /// The missing columns.
        missing: Vec<String>,
        /// The columns the log has.
        has: Vec<String>,
    },
    /// The calibration window is malformed.
    #[error("calibration window {start}:{end} s is not usable: {why}")]
    BadWindow {
        /// Window start, s (log time).
        start: f64,
        /// Window end, s (log time).
        end: f64,
        /// What is wrong.
        why: &'static str,
    },
    /// The log does not open with a straight long enough to calibrate on.
    #[error("{file}: no opening straight of at least {min_s} s found (the run turned, rolled or changed speed after {found_s:.2} s); give the window with --calibration START:END")]
    NoStraight {
        /// Log name.
        file: String,
        /// Shortest straight accepted, s.
        min_s: f64,
        /// How long the opening straight lasted, s.
        found_s: f64,
    },
    /// The log ended inside the calibration window.
    #[error("{file}: the log ended at t = {t_end} s, inside the calibration window ending at {window_end} s")]
    EndedInWindow {
        /// Log name.
        file: String,
        /// Last time of the log, s.
        t_end: f64,
        /// End of the window, s.
        window_end: f64,
    },
    /// The window held no sample of the roll gyro.
    #[error("{file}: the calibration window {start}:{end} s holds no gyro_x sample")]
    EmptyWindow {
        /// Log name.
        file: String,
        /// Window start, s.
        start: f64,
        /// Window end, s.
        end: f64,
    },
    /// A parameter of an estimator or fit was invalid.
    #[error(transparent)]
    Roll(#[from] RollError),
    /// Reading or writing a log failed.
    #[error(transparent)]
    Log(#[from] LogError),
    /// No steady-state segment to fit the warping on.
    #[error("{file}: {found} steady-state segment(s) of at least {min_s} s with a turn found, {need} needed (distinct leans); record steady circles at several leans both ways")]
    TooFewSegments {
        /// Log name.
        file: String,
        /// Segments found.
        found: usize,
        /// Segments needed.
        need: usize,
        /// Shortest segment accepted, s.
        min_s: f64,
    },
    /// A warping TOML file could not be read or parsed.
    #[error("warping file {file}: {why}")]
    WarpingFile {
        /// File name.
        file: String,
        /// What went wrong.
        #[source]
        why: WarpingError,
    },
}

/// What is wrong with a warping file.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum WarpingError {
    /// The file could not be read.
    #[error("cannot read it: {0}")]
    Read(#[from] std::io::Error),
    /// Not valid TOML, or not the warping file's keys.
    #[error(transparent)]
    Toml(#[from] toml::de::Error),
    /// A `kind` other than `"polynomial"`.
    #[error("kind = \"{kind}\": only \"polynomial\" is known")]
    Kind {
        /// The kind given.
        kind: String,
    },
    /// No coefficients, or more than five.
    #[error("{count} coefficients: give 1 to 5 (c1, c3, ..., c9)")]
    Coefficients {
        /// How many were given.
        count: usize,
    },
    /// A coefficient is NaN or infinite.
    #[error("coefficient {index} is not a finite number")]
    NonFinite {
        /// Its index (0 for c1).
        index: usize,
    },
    /// `x_max` outside `(0, pi/2)`.
    #[error("x_max = {x_max}: expected 0 < x_max < pi/2 rad")]
    XMax {
        /// The value given, rad.
        x_max: f64,
    },
}
