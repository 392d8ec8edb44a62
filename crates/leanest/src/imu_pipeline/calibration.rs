//! The gyro calibration window: given (`--calibration START:END`) or the
//! detected opening straight.
//!
//! Boniolo et al. open every test with 10 s of straight running at constant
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

use leanest_core::roll::ImuSample;
use leanest_core::split::FrequencySplit;

/// Which samples calibrate the gyros.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CalibrationWindow {
    /// Detect the opening straight: at least `min_s`, at most `max_s`.
    Auto {
        /// Shortest acceptable straight, s.
        min_s: f64,
        /// Longest window used, s.
        max_s: f64,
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
        }
    }
}

/// What calibration was used (for the user's stderr and the bench).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowReport {
    /// Window start, s (log time).
    pub start: f64,
    /// Window end, s (log time).
    pub end: f64,
    /// Samples averaged.
    pub samples: usize,
    /// `true` if the window was detected, `false` if given.
    pub detected: bool,
    /// Zero rates found, rad/s: `[x, y, z, y45, z45]`.
    pub zero: [f64; 5],
}

/// Streaming detector of the opening straight (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightDetector {
    /// Largest departure of a low-passed rate from its running mean, rad/s.
    pub rate_tol: f64,
    /// Largest relative speed departure (with a 0.5 m/s floor).
    pub speed_tol: f64,
    /// Seconds cut before the detected end.
    pub margin: f64,
    lp: [FrequencySplit; 3],
    sum: [f64; 3],
    n: [u64; 3],
    seen: [bool; 3],
}

/// Cut-off of the detector's low-passes, Hz.
const FC_DETECT: f64 = 0.5;

impl Default for StraightDetector {
    fn default() -> Self {
        StraightDetector {
            rate_tol: 0.03,
            speed_tol: 0.05,
            margin: 1.0,
            lp: [FrequencySplit::new(FC_DETECT, 0.0); 3],
            sum: [0.0; 3],
            n: [0; 3],
            seen: [false; 3],
        }
    }
}

impl StraightDetector {
    /// Feed one sample; `false` once the straight has ended (at this sample).
    pub fn push(&mut self, s: &ImuSample) -> bool {
        let c = s.clean();
        let ch = [c.gyro_x, c.gyro_z, c.speed];
        let mut straight = true;
        for (i, v) in ch.into_iter().enumerate() {
            let Some(v) = v else { continue };
            if !self.seen[i] {
                self.lp[i].reset(v);
                self.seen[i] = true;
            }
            let lp = self.lp[i].update(v, c.dt).lf;
            self.sum[i] += v;
            self.n[i] += 1;
            let mean = self.sum[i] / self.n[i] as f64;
            let tol = if i == 2 {
                (self.speed_tol * mean.abs()).max(0.5)
            } else {
                self.rate_tol
            };
            if (lp - mean).abs() > tol {
                straight = false;
            }
        }
        straight
    }
}
