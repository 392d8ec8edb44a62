//! The streaming core: calibrate on the window, then one estimator `update`
//! per sample with the real `dt`.
//!
//! Samples are buffered only until the calibration is chosen (the zero
//! rates must be known before the first `update`, or the HF integral and the
//! LF ratio start from a biased state): a given window's end, or, when the
//! calibration is found in the log, `search_s` seconds (the standstills
//! may come at any stop) or the log's end. They are then replayed through
//! the estimator, so the output still starts at the first sample, and the
//! buffer is dropped. After that, memory is constant whatever the log's
//! length.
//!
//! The same buffer gives the accelerometer's x offset for the blend's pitch
//! term ([`leanest_core::roll::grade`], "Offset") on a level window: the
//! opening straight (the paper's protocol rides it on the level) when one
//! was detected or given, else the standstills. A log with neither gets no
//! pitch term: its offset, as large as a 20 % grade on a phone, is unknown.

use leanest_core::roll::grade::LevelWindow;
use leanest_core::roll::{GyroZero, ImuSample, RollEstimate, RollEstimator};

use super::calibration::{CalibrationSource, CalibrationWindow, StraightDetector, WindowReport};
use super::channels::ImuColumns;
use super::error::ImuError;
use super::method::EstimatorOptions;
use super::standstill::{StandstillConfig, StandstillDetector, StandstillWindow};

/// Columns of an IMU estimate log (`valid`, `saturated`: 1 or 0;
/// `lean_lead`: the rider's lean lead in use, s; an internal the method
/// does not have is an empty cell).
pub const OUTPUT_COLUMNS: [&str; 12] = [
    "t",
    "roll",
    "roll_hf",
    "roll_lf",
    "roll_lf_speed",
    "roll_lf_gyro",
    "gyro_x_bias",
    "gyro_z_bias",
    "roll_std",
    "valid",
    "saturated",
    "lean_lead",
];

/// Longest span buffered for a calibration window, s.
pub const MAX_WINDOW_SPAN: f64 = 600.0;

enum State {
    Calibrating {
        buf: Vec<(f64, ImuSample)>,
        det: Box<StraightDetector>,
        /// The opening straight's end once the detector has decided
        /// (`Some(None)`: shorter than `min_s`).
        straight: Option<Option<f64>>,
        // Boxed: both detectors are dropped once running, so the running
        // state need not carry their size.
        stand: Box<StandstillDetector>,
    },
    Running(Box<dyn RollEstimator + Send>),
}

/// How the buffered samples calibrate, once chosen.
enum Choice {
    /// The mean over `start..=end` (a given window or the opening straight).
    Window {
        start: f64,
        end: f64,
        source: CalibrationSource,
    },
    /// The pooled mean over these standstills.
    Standstill(Vec<StandstillWindow>),
    /// Zero rates 0, learnt on-line.
    Online,
    /// `--calibration none`.
    None,
}

/// The streaming estimator over rows of a log (see module docs).
pub struct Pipeline {
    opts: EstimatorOptions,
    file: String,
    cols: ImuColumns,
    state: State,
    t0: Option<f64>,
    last_imu_t: Option<f64>,
    last_t: f64,
    report: Option<WindowReport>,
}

/// One estimate as an output row in [`OUTPUT_COLUMNS`] order.
#[inline]
pub fn output_row(t: f64, e: &RollEstimate) -> [f64; 12] {
    let o = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let b = |v: bool| if v { 1.0 } else { 0.0 };
    [
        t,
        e.roll,
        o(e.roll_hf),
        o(e.roll_lf),
        o(e.roll_lf_speed),
        o(e.roll_lf_gyro),
        o(e.bias_x),
        o(e.bias_z),
        o(e.roll_std),
        b(e.valid),
        b(e.saturated),
        o(e.lean_lead),
    ]
}

impl Pipeline {
    /// A pipeline for a log with header `names` (after mapping); `file`
    /// names the log in errors. Checks the method's columns and the window.
    pub fn new<S: AsRef<str>>(
        opts: EstimatorOptions,
        names: &[S],
        file: &str,
    ) -> Result<Self, ImuError> {
        ImuColumns::check(names, opts.method, file)?;
        match opts.calibration {
            CalibrationWindow::Fixed { start, end } => {
                let why = if !(start.is_finite() && end.is_finite()) {
                    Some("both ends must be finite numbers of seconds")
                } else if end <= start {
                    Some("END must be after START")
                } else {
                    None
                };
                if let Some(why) = why {
                    return Err(ImuError::BadWindow { start, end, why });
                }
            }
            CalibrationWindow::Auto {
                min_s,
                max_s,
                search_s,
            } => {
                if !(min_s.is_finite() && max_s.is_finite() && min_s > 0.0 && max_s >= min_s) {
                    return Err(ImuError::BadWindow {
                        start: min_s,
                        end: max_s,
                        why: "the detected window needs 0 < min <= max seconds",
                    });
                }
                if !(search_s.is_finite() && search_s > 0.0 && search_s <= MAX_WINDOW_SPAN) {
                    return Err(ImuError::BadWindow {
                        start: 0.0,
                        end: search_s,
                        why: "standstills are searched for over 0 to 600 s",
                    });
                }
            }
            CalibrationWindow::None => {}
        }
        let cols = ImuColumns::from_names(names);
        Ok(Pipeline {
            opts,
            file: file.to_string(),
            cols,
            state: State::Calibrating {
                buf: Vec::new(),
                det: Box::default(),
                straight: None,
                stand: Box::new(StandstillDetector::new(
                    StandstillConfig::default(),
                    cols.speed.is_some(),
                )),
            },
            t0: None,
            last_imu_t: None,
            last_t: f64::NAN,
            report: None,
        })
    }

    /// The calibration used, once chosen.
    pub fn window(&self) -> Option<&WindowReport> {
        self.report.as_ref()
    }

    /// Feed one row (`t` and the values in header order); every estimate
    /// that becomes available goes to `out` as an [`OUTPUT_COLUMNS`] row.
    pub fn push(
        &mut self,
        t: f64,
        values: &[f64],
        out: &mut dyn FnMut(&[f64; 12]) -> Result<(), ImuError>,
    ) -> Result<(), ImuError> {
        let t0 = *self.t0.get_or_insert(t);
        self.last_t = t;
        // dt since the previous IMU row: GNSS-only rows do not reset it.
        let dt = self.last_imu_t.map_or(0.0, |p| t - p);
        let Some(s) = self.cols.sample(values, dt) else {
            return Ok(());
        };
        self.last_imu_t = Some(t);
        let close = match &mut self.state {
            State::Running(e) => return out(&output_row(t, &e.update(&s))),
            State::Calibrating {
                buf,
                det,
                straight,
                stand,
            } => {
                buf.push((t, s));
                match self.opts.calibration {
                    CalibrationWindow::None => Some(Choice::None),
                    CalibrationWindow::Fixed { start, end } => {
                        if t - t0 > MAX_WINDOW_SPAN && t <= end {
                            return Err(ImuError::BadWindow {
                                start,
                                end,
                                why: "it ends more than 600 s into the log (the samples before it are buffered)",
                            });
                        }
                        (t > end).then_some(Choice::Window {
                            start,
                            end,
                            source: CalibrationSource::Given,
                        })
                    }
                    CalibrationWindow::Auto {
                        min_s,
                        max_s,
                        search_s,
                    } => {
                        if straight.is_none() {
                            if t - t0 >= max_s {
                                *straight = Some(Some(t0 + max_s));
                            } else if !det.push(&s) {
                                let end = t - det.margin;
                                *straight = Some((end - t0 >= min_s).then_some(end));
                            }
                        }
                        let c = s.clean();
                        stand.push(
                            t,
                            [c.gyro_x, c.gyro_y, c.gyro_z, c.gyro_y45, c.gyro_z45],
                            c.speed,
                        );
                        (t - t0 >= search_s).then(|| self.choose(t0, t))
                    }
                }
            }
        };
        match close {
            Some(choice) => self.close_window(t0, choice, out),
            None => Ok(()),
        }
    }

    /// The found calibration, in order of preference (see
    /// [`super::calibration`]), over a buffer whose last sample is at `t`.
    fn choose(&mut self, t0: f64, t: f64) -> Choice {
        let State::Calibrating {
            straight, stand, ..
        } = &mut self.state
        else {
            return Choice::Online;
        };
        let CalibrationWindow::Auto { min_s, .. } = self.opts.calibration else {
            return Choice::Online;
        };
        // `choose` runs once: the pipeline then leaves this state.
        let empty = StandstillDetector::new(StandstillConfig::default(), false);
        let windows = std::mem::replace(&mut **stand, empty).finish();
        if !windows.is_empty() {
            return Choice::Standstill(windows);
        }
        // A straight still open at the end of the buffer lasted all of it.
        let end = straight.unwrap_or_else(|| (t - t0 >= min_s).then_some(t));
        match end {
            Some(end) => Choice::Window {
                start: t0,
                end,
                source: CalibrationSource::OpeningStraight,
            },
            None => Choice::Online,
        }
    }

    /// End of the log: closes a window still open (a detected straight that
    /// lasted the whole log, if long enough) and flushes its estimates.
    pub fn finish(
        &mut self,
        out: &mut dyn FnMut(&[f64; 12]) -> Result<(), ImuError>,
    ) -> Result<(), ImuError> {
        if matches!(self.state, State::Running(_)) {
            return Ok(());
        }
        let Some(t0) = self.t0 else { return Ok(()) };
        let t_end = self.last_t;
        let choice = match self.opts.calibration {
            CalibrationWindow::None => Choice::None,
            CalibrationWindow::Fixed { end, .. } => {
                return Err(ImuError::EndedInWindow {
                    file: self.file.clone(),
                    t_end,
                    window_end: end,
                })
            }
            CalibrationWindow::Auto { .. } => self.choose(t0, t_end),
        };
        self.close_window(t0, choice, out)
    }

    fn close_window(
        &mut self,
        t0: f64,
        choice: Choice,
        out: &mut dyn FnMut(&[f64; 12]) -> Result<(), ImuError>,
    ) -> Result<(), ImuError> {
        let State::Calibrating { buf, straight, .. } = &mut self.state else {
            return Ok(());
        };
        let buf = std::mem::take(buf);
        let in_choice = |t: f64| match &choice {
            Choice::Window { start, end, .. } => t >= *start && t <= *end,
            Choice::Standstill(ws) => ws.iter().any(|w| t >= w.start && t <= w.end),
            Choice::Online | Choice::None => false,
        };
        // The level window for the accelerometer (module docs): the opening
        // straight if the detector found one long enough, else the choice's.
        let min_s = match self.opts.calibration {
            CalibrationWindow::Auto { min_s, .. } => min_s,
            _ => f64::INFINITY,
        };
        let opening = straight.flatten().filter(|end| end - t0 >= min_s);
        let in_level = |t: f64| match opening {
            Some(end) if matches!(choice, Choice::Standstill(_)) => t >= t0 && t <= end,
            _ => in_choice(t),
        };
        let mut level = LevelWindow::default();
        for (t, s) in buf.iter().filter(|(t, _)| in_level(*t)) {
            let c = s.clean();
            level.push(*t, c.acc.map(|a| a.x), c.speed);
        }
        let mut sum = [0.0; 5];
        let mut n = [0usize; 5];
        for (_, s) in buf.iter().filter(|(t, _)| in_choice(*t)) {
            let c = s.clean();
            let ch = [c.gyro_x, c.gyro_y, c.gyro_z, c.gyro_y45, c.gyro_z45];
            for (i, v) in ch.into_iter().enumerate() {
                if let Some(v) = v {
                    sum[i] += v;
                    n[i] += 1;
                }
            }
        }
        let zero: [f64; 5] =
            std::array::from_fn(|i| if n[i] > 0 { sum[i] / n[i] as f64 } else { 0.0 });
        let t_last = buf.last().map_or(t0, |(t, _)| *t);
        let (start, end, detected, source) = match choice {
            Choice::Window { start, end, source } => {
                if n[0] == 0 {
                    return Err(ImuError::EmptyWindow {
                        file: self.file.clone(),
                        start,
                        end,
                    });
                }
                let detected = source != CalibrationSource::Given;
                (start, end, detected, source)
            }
            Choice::Standstill(windows) => {
                let spread = |i: usize| {
                    let m = windows.iter().map(|w| w.mean[i]).filter(|v| v.is_finite());
                    let (lo, hi) = m.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(v), b.max(v))
                    });
                    if hi >= lo {
                        hi - lo
                    } else {
                        0.0
                    }
                };
                let spread = [spread(0), spread(2)];
                let (a, b) = (windows[0].start, windows[windows.len() - 1].end);
                (
                    a,
                    b,
                    true,
                    CalibrationSource::Standstill { windows, spread },
                )
            }
            Choice::Online => (t0, t_last, true, CalibrationSource::Online),
            Choice::None => (t0, t0, false, CalibrationSource::None),
        };
        let online = source == CalibrationSource::Online;
        self.report = Some(WindowReport {
            start,
            end,
            samples: n[0],
            detected,
            zero,
            source,
        });
        let zero = GyroZero {
            x: zero[0],
            y: zero[1],
            z: zero[2],
            y45: zero[3],
            z45: zero[4],
        };
        let mut est = if online {
            self.opts.build_online()
        } else {
            self.opts.build_level(zero, level.offset())
        };
        for (t, s) in &buf {
            out(&output_row(*t, &est.update(s)))?;
        }
        self.state = State::Running(est);
        Ok(())
    }
}
