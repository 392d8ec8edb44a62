//! The gyro calibration window: given (`--calibration START:END`), or found
//! in the log (standstills, else the opening straight), or none at all (the
//! estimators learn the zero rates on-line).
//!
//! **Which, when not given** ([`CalibrationWindow::Auto`]), in order of
//! preference, over the first `search_s` seconds of the log:
//!
//! 1. **Standstills** ([`super::standstill`]): every body rate is truly zero
//!    there, so they carry no model error. Every standstill window found is
//!    used, pooled: `b_i = sum_k w_i[k] / N` over all their samples. The
//!    pooled mean, not a trend, because the zero rate's drift is what the
//!    estimators track on-line after calibration (the blend's bias states,
//!    the straight-running tracker); a line fitted through a few windows of
//!    a few seconds each and extrapolated to the ride's start would roughly
//!    double each window's noise, for a drift that the simulator's
//!    0.005 deg/s/sqrt(s) random walk keeps to 0.12 deg/s over 600 s. The
//!    spread of the windows' means is reported, so a drifting gyro shows.
//! 2. **The opening straight** (the detector below), the paper's window.
//! 3. **On-line learning**: every zero rate starts at 0 and the estimator
//!    learns it (see [`super::method::EstimatorOptions::build_online`]).
//!
//! **The opening straight.** Boniolo et al. open every test with 10 s of straight running at constant
//! speed and take the mean of each gyro there as its zero rate. The detector
//! finds that stretch without being told: from the first sample it tracks
//! the running mean of `gyro_x`, `gyro_z` and `speed` and a 0.5 Hz low-pass
//! of each; the straight ends at the first sample where a low-pass leaves
//! its running mean by more than the tolerance (0.03 rad/s: at 20 m/s a
//! 670 m radius, 3.5 degrees of lean, i.e. the entry of the first corner;
//! speed: 5 % or 0.5 m/s). A turn-on bias is common to mean and low-pass, so it does
//! not trigger. The window then ends `margin` seconds before the detection
//! (the low-pass lags the corner entry by about `1/(2*pi*0.5)` = 0.3 s), and
//! is capped at `max_s` (the paper's 10 s).

use std::fmt;

use super::standstill::StandstillWindow;

/// Which samples calibrate the gyros.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CalibrationWindow {
    /// Find the calibration in the log (module docs): the standstills in the
    /// first `search_s` seconds, else the opening straight (at least
    /// `min_s`, at most `max_s`), else learn on-line.
    Auto {
        /// Shortest acceptable straight, s.
        min_s: f64,
        /// Longest straight window used, s.
        max_s: f64,
        /// How far into the log standstills are looked for, s (the samples
        /// before the choice are buffered, so this bounds the memory).
        search_s: f64,
    },
    /// Log times `start..=end`, s.
    Fixed {
        /// Start, s (log time).
        start: f64,
        /// End, s (log time).
        end: f64,
    },
    /// No calibration: every zero rate is 0.
    None,
}

impl Default for CalibrationWindow {
    fn default() -> Self {
        CalibrationWindow::Auto {
            min_s: 3.0,
            max_s: 10.0,
            search_s: DEFAULT_SEARCH_S,
        }
    }
}

/// How far into a log [`CalibrationWindow::Auto`] looks for standstills by
/// default, s: ten minutes (at 100 Hz about 6 MB of buffered samples).
pub const DEFAULT_SEARCH_S: f64 = 600.0;

/// Where the zero rates came from.
#[derive(Debug, Clone, PartialEq)]
pub enum CalibrationSource {
    /// The window given with `--calibration START:END`.
    Given,
    /// Every standstill found (pooled).
    Standstill {
        /// The standstill stretches used, in log order.
        windows: Vec<StandstillWindow>,
        /// Largest difference between two windows' means, rad/s, of the
        /// roll and yaw gyros (0 with one window): the drift between them.
        spread: [f64; 2],
    },
    /// The detected opening straight.
    OpeningStraight,
    /// None found: zero rates start at 0 and are learnt on-line.
    Online,
    /// `--calibration none`: zero rates 0 (the estimators' own on-line
    /// learning still runs).
    None,
}

/// What calibration was used (for the user's stderr, the output's metadata
/// and the bench).
#[derive(Debug, Clone, PartialEq)]
pub struct WindowReport {
    /// Window start, s (log time): the first standstill's start for
    /// standstills, the first sample for on-line learning.
    pub start: f64,
    /// Window end, s (log time): the last standstill's end.
    pub end: f64,
    /// Samples averaged.
    pub samples: usize,
    /// `true` if the calibration was found in the log, `false` if given.
    pub detected: bool,
    /// Zero rates found, rad/s: `[x, y, z, y45, z45]`.
    pub zero: [f64; 5],
    /// Where they came from.
    pub source: CalibrationSource,
}

impl fmt::Display for WindowReport {
    /// One line: the source with its times, then the zero rates in deg/s.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = |v: f64| v.to_degrees();
        match &self.source {
            CalibrationSource::Given => write!(
                f,
                "given window t = {:.2} .. {:.2} s ({} samples)",
                self.start, self.end, self.samples
            )?,
            CalibrationSource::OpeningStraight => write!(
                f,
                "opening straight t = {:.2} .. {:.2} s ({} samples)",
                self.start, self.end, self.samples
            )?,
            CalibrationSource::Standstill { windows, spread } => {
                write!(f, "standstill, {} window(s) at t =", windows.len())?;
                for (i, w) in windows.iter().enumerate() {
                    let sep = if i == 0 { " " } else { ", " };
                    write!(f, "{sep}{:.2} .. {:.2} s", w.start, w.end)?;
                }
                write!(
                    f,
                    " ({} samples; spread between windows x {:.3}, z {:.3} deg/s)",
                    self.samples,
                    d(spread[0]),
                    d(spread[1])
                )?;
            }
            CalibrationSource::Online => {
                return write!(
                    f,
                    "on-line learning (no standstill of at least 2 s and no opening straight found): \
                     zero rates start at 0 and are learnt while riding; roll_std is larger until they settle"
                )
            }
            CalibrationSource::None => {
                return write!(f, "none (--calibration none): zero rates 0")
            }
        }
        write!(
            f,
            "; zero rates deg/s: x {:+.3}, y {:+.3}, z {:+.3}, y45 {:+.3}, z45 {:+.3}",
            d(self.zero[0]),
            d(self.zero[1]),
            d(self.zero[2]),
            d(self.zero[3]),
            d(self.zero[4])
        )
    }
}

/// The streaming detector of the opening straight, in the no_std core
/// (see the module docs for what it detects).
pub use leanest_core::roll::StraightDetector;
