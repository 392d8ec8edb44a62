//! Standstill detection: where the vehicle stands still, every body rate is
//! truly zero (no lean change, no yaw, no pitch), so the mean of each gyro
//! there is its zero rate with no model error at all.
//!
//! **Test.** The log is cut into sub-blocks of `window_s / 2` (1 s). A
//! window of two consecutive sub-blocks (2 s) is a standstill when
//!
//! * every speed sample in it is `<= speed_max` (0.3 m/s), where the log has
//!   a speed channel (a wheel encoder reads 0 at rest; GNSS Doppler speed
//!   reads a few 0.1 m/s of noise; 0.3 m/s is a fifth of walking pace, so a
//!   bike pushed along is not taken as standing); a window without a speed
//!   sample in a log that has one is not a standstill (unknown is not
//!   stopped);
//! * and every gyro present is quiet: its sample standard deviation over the
//!   window `s_i = sqrt(sum(w^2)/N - (sum(w)/N)^2) <= rate_std_max`.
//!
//! **Why 0.1 rad/s.** A MEMS gyro at rest reads its white noise, datasheet
//! density 0.005-0.015 deg/s/sqrt(Hz) over a 10-50 Hz bandwidth, i.e.
//! 0.02-0.1 deg/s (0.002 rad/s) RMS; the simulator's gyro reads about
//! 0.05 deg/s. A running engine adds vibration: the shared SensorLog phone
//! log, standing with the engine on (t = 0..2 s), reads 0.047 rad/s on its
//! noisiest axis. The threshold is twice that, so an idling machine
//! qualifies, while a machine being handled does not: rocking it on its
//! stand by +-3 deg at 1 Hz gives a rate of RMS `2 pi f A / sqrt(2)` =
//! 0.23 rad/s.
//!
//! **What a window's mean is worth.** Vibration and noise of RMS `s` over
//! `N` samples leave `s/sqrt(N)` (less with correlated vibration: `N` is
//! then the number of independent samples). A sway of amplitude `A` left in
//! a window of length `T` moves the mean by at most `2A/T` (the rate
//! integrates to the angle, which changes by at most `2A`). Pooling every
//! standstill window shrinks both.

/// Thresholds of the standstill test (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandstillConfig {
    /// Window length, s (tested in two halves, so standstills are found to
    /// half a window).
    pub window_s: f64,
    /// Largest speed at a standstill, m/s.
    pub speed_max: f64,
    /// Largest sample standard deviation of any gyro over a window, rad/s.
    pub rate_std_max: f64,
}

impl Default for StandstillConfig {
    fn default() -> Self {
        // Chosen on the home scenarios before the tune/test split; not yet re-checked on tune.
        StandstillConfig {
            window_s: 2.0,
            speed_max: 0.3,
            rate_std_max: 0.1,
        }
    }
}

/// One stretch of standstill: consecutive standstill sub-blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandstillWindow {
    /// First sample time, s (log time).
    pub start: f64,
    /// Last sample time, s (log time).
    pub end: f64,
    /// Samples of the roll gyro in it.
    pub samples: usize,
    /// Mean of each gyro over it, rad/s: `[x, y, z, y45, z45]` (`NaN`: the
    /// channel has no sample here).
    pub mean: [f64; 5],
}

/// Sums over one sub-block.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Block {
    start: f64,
    end: f64,
    sum: [f64; 5],
    sum_sq: [f64; 5],
    n: [usize; 5],
    speed_max: f64,
    speed_n: usize,
}

impl Block {
    fn merged(&self, o: &Block) -> Block {
        Block {
            start: self.start.min(o.start),
            end: self.end.max(o.end),
            sum: std::array::from_fn(|i| self.sum[i] + o.sum[i]),
            sum_sq: std::array::from_fn(|i| self.sum_sq[i] + o.sum_sq[i]),
            n: std::array::from_fn(|i| self.n[i] + o.n[i]),
            speed_max: self.speed_max.max(o.speed_max),
            speed_n: self.speed_n + o.speed_n,
        }
    }
}

/// Streaming standstill detector over the calibration buffer (see module
/// docs). Memory: one [`StandstillWindow`] per stretch of standstill.
#[derive(Debug, Clone, PartialEq)]
pub struct StandstillDetector {
    cfg: StandstillConfig,
    has_speed: bool,
    cur: Option<Block>,
    prev: Option<Block>,
    /// Whether `prev` was already counted in the open stretch.
    prev_in: bool,
    open: Option<Block>,
    windows: Vec<StandstillWindow>,
}

impl StandstillDetector {
    /// A detector; `has_speed`: the log has a speed channel, which must then
    /// read about 0.
    pub fn new(cfg: StandstillConfig, has_speed: bool) -> Self {
        StandstillDetector {
            cfg,
            has_speed,
            cur: None,
            prev: None,
            prev_in: false,
            open: None,
            windows: Vec::new(),
        }
    }

    /// Feed one sample at log time `t`: the gyros `[x, y, z, y45, z45]` and
    /// the speed, each `None` where absent or implausible.
    pub fn push(&mut self, t: f64, gyro: [Option<f64>; 5], speed: Option<f64>) {
        let half = 0.5 * self.cfg.window_s;
        if self.cur.is_some_and(|b| t - b.start >= half) {
            self.close_block();
        }
        let b = self.cur.get_or_insert(Block {
            start: t,
            end: t,
            ..Block::default()
        });
        b.end = t;
        for (i, w) in gyro.into_iter().enumerate() {
            if let Some(w) = w {
                b.sum[i] += w;
                b.sum_sq[i] += w * w;
                b.n[i] += 1;
            }
        }
        if let Some(v) = speed {
            b.speed_max = b.speed_max.max(v);
            b.speed_n += 1;
        }
    }

    /// Every standstill stretch found so far, the open one included.
    pub fn finish(mut self) -> Vec<StandstillWindow> {
        self.close_block();
        self.close_stretch();
        self.windows
    }

    fn quiet(&self, b: &Block) -> bool {
        if b.n[0] < 2 {
            return false;
        }
        if self.has_speed && (b.speed_n == 0 || b.speed_max > self.cfg.speed_max) {
            return false;
        }
        (0..5).all(|i| {
            if b.n[i] < 2 {
                return true;
            }
            let n = b.n[i] as f64;
            let mean = b.sum[i] / n;
            // max(0): the difference of two sums can round below zero.
            let var = (b.sum_sq[i] / n - mean * mean).max(0.0);
            var <= self.cfg.rate_std_max * self.cfg.rate_std_max
        })
    }

    fn close_block(&mut self) {
        let Some(cur) = self.cur.take() else { return };
        let mut cur_in = false;
        if let Some(prev) = self.prev {
            if self.quiet(&prev.merged(&cur)) {
                let add = if self.prev_in { cur } else { prev.merged(&cur) };
                self.open = Some(match self.open {
                    Some(o) => o.merged(&add),
                    None => add,
                });
                cur_in = true;
            } else if self.prev_in {
                self.close_stretch();
            }
        }
        self.prev = Some(cur);
        self.prev_in = cur_in;
    }

    fn close_stretch(&mut self) {
        if let Some(o) = self.open.take() {
            self.windows.push(StandstillWindow {
                start: o.start,
                end: o.end,
                samples: o.n[0],
                mean: std::array::from_fn(|i| {
                    if o.n[i] > 0 {
                        o.sum[i] / o.n[i] as f64
                    } else {
                        f64::NAN
                    }
                }),
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feed(d: &mut StandstillDetector, t0: f64, t1: f64, w: impl Fn(f64) -> f64, v: f64) {
        let mut t = t0;
        while t < t1 {
            d.push(t, [Some(w(t)), None, Some(w(t)), None, None], Some(v));
            t += 0.01;
        }
    }

    #[test]
    fn finds_the_stop_and_only_the_stop() {
        let mut d = StandstillDetector::new(StandstillConfig::default(), true);
        // Riding (speed 10, weaving), stopped and quiet 5 s, riding again.
        let weave = |t: f64| 0.02 + 0.3 * (3.0 * t).sin();
        feed(&mut d, 0.0, 10.0, weave, 10.0);
        feed(&mut d, 10.0, 15.0, |t| 0.02 + 0.01 * (40.0 * t).sin(), 0.0);
        feed(&mut d, 15.0, 25.0, weave, 10.0);
        let w = d.finish();
        assert_eq!(w.len(), 1, "{w:?}");
        // Found to within a sub-block (1 s) of each end.
        assert!(w[0].start >= 10.0 && w[0].start <= 11.0, "{:?}", w[0]);
        assert!(w[0].end <= 15.0 && w[0].end >= 14.0, "{:?}", w[0]);
        assert!((w[0].mean[0] - 0.02).abs() < 0.002);
        assert!(w[0].mean[1].is_nan());
    }

    #[test]
    fn a_rocked_machine_or_a_missing_speed_is_not_a_standstill() {
        let mut d = StandstillDetector::new(StandstillConfig::default(), true);
        // +-3 deg at 1 Hz on the stand: rate RMS 0.23 rad/s.
        let a = 3f64.to_radians() * std::f64::consts::TAU;
        feed(
            &mut d,
            0.0,
            10.0,
            |t| a * (std::f64::consts::TAU * t).cos(),
            0.0,
        );
        assert!(d.finish().is_empty());
        let mut d = StandstillDetector::new(StandstillConfig::default(), true);
        let mut t = 0.0;
        while t < 10.0 {
            d.push(t, [Some(0.01), None, Some(0.0), None, None], None);
            t += 0.01;
        }
        assert!(d.finish().is_empty());
    }
}
