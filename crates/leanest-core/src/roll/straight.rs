//! The opening straight, detected while streaming.
//!
//! Boniolo et al. open every test with 10 s of straight running at constant
//! speed and take the mean of each gyro there as its zero rate. The
//! detector finds that stretch without being told: from the first sample
//! it tracks the running mean of `gyro_x`, `gyro_z` and `speed` and a
//! 0.5 Hz low-pass of each; the straight ends at the first sample where a
//! low-pass leaves its running mean by more than the tolerance (0.03 rad/s:
//! at 20 m/s a 670 m radius, 3.5 degrees of lean, i.e. the entry of the
//! first corner; speed: 5 % or 0.5 m/s). A turn-on bias is common to mean
//! and low-pass, so it does not trigger. A caller ends the window `margin`
//! seconds before the detection: the low-pass lags the corner entry by
//! about `1/(2 pi 0.5 Hz)` = 0.3 s.

use super::sample::ImuSample;
use crate::split::FrequencySplit;

/// Streaming detector of the opening straight (module docs).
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
