//! Fit the speed method's warping function from steady circles against a
//! reference roll, as Boniolo et al. do on a steering pad.
//!
//! 1. Gyro zero rates from the calibration window (as [`super::Pipeline`]).
//! 2. Steady-state segments: a 0.5 Hz low-pass of the yaw rate and of the
//!    speed stays within tolerance of the segment's running mean (yaw rate
//!    5 % or 0.01 rad/s, speed 3 % or 0.3 m/s) with `|wz| >= min_yaw_rate`
//!    for at least `min_segment_s`; `trim_s` is cut at both ends (entry and
//!    exit transients).
//! 3. In each segment, the means `v`, `wz` (bias-corrected) and the mean
//!    reference roll `phi_ref`; the balance angle is
//!    `phi_tilde = atan(v*wz/g)` (the LF values of a steady state are its
//!    means).
//! 4. Least squares `W(x) = sum_i c_i x^(2i+1)` through the pairs
//!    `(phi_tilde, phi_ref)` ([`fit_odd_polynomial`]); residuals per
//!    segment.
//!
//! The compact per-row record (time, yaw rate, speed, reference) is kept in
//! memory: a steering-pad log is minutes long, and the segments are only
//! known after the fact.

use std::path::Path;

use leanest_core::roll::{fit_odd_polynomial, OddPolynomial, WarpingFunction};
use leanest_core::split::FrequencySplit;
use leanest_core::G;
use serde::{Deserialize, Serialize};

use super::calibration::{CalibrationWindow, StraightDetector};
use super::error::ImuError;
pub use super::error::WarpingError;
use leanest_core::roll::ImuSample;

/// How to find segments and fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// Reference roll column (`roll_ref`).
    pub reference: String,
    /// Odd terms of the polynomial (1..=5).
    pub terms: usize,
    /// Shortest steady segment after trimming, s.
    pub min_segment_s: f64,
    /// Cut at both ends of each segment, s.
    pub trim_s: f64,
    /// Smallest yaw rate counted as a turn, rad/s.
    pub min_yaw_rate: f64,
    /// Gyro calibration window.
    pub calibration: CalibrationWindow,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            reference: "roll_ref".to_string(),
            terms: 3,
            min_segment_s: 4.0,
            trim_s: 2.0,
            min_yaw_rate: 0.05,
            calibration: CalibrationWindow::default(),
        }
    }
}

/// One steady-state segment and its fit residual.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Segment {
    /// First and last time used, s.
    pub span: [f64; 2],
    /// Mean speed, m/s.
    pub speed: f64,
    /// Mean bias-corrected yaw rate, rad/s.
    pub yaw_rate: f64,
    /// Balance angle `atan(v*wz/g)`, rad.
    pub phi_tilde: f64,
    /// Mean reference roll, rad.
    pub roll_ref: f64,
    /// `W(phi_tilde) - roll_ref`, rad.
    pub residual: f64,
}

/// A fitted warping and the data behind it.
#[derive(Debug, Clone, PartialEq)]
pub struct WarpingFit {
    /// The polynomial.
    pub polynomial: OddPolynomial,
    /// Segments used.
    pub segments: Vec<Segment>,
    /// RMS residual, rad.
    pub rms: f64,
    /// Largest absolute residual, rad.
    pub max_abs: f64,
    /// Yaw-gyro zero rate used, rad/s.
    pub yaw_zero: f64,
}

#[derive(Clone, Copy)]
struct Rec {
    t: f64,
    wz: f64,
    v: f64,
    r: f64,
}

/// Streaming collector of the rows a fit needs.
pub struct WarpingFitter {
    opts: FitOptions,
    file: String,
    idx: [usize; 3],
    recs: Vec<Rec>,
}

impl WarpingFitter {
    /// For a log with header `names`; needs `gyro_z`, `speed` and the
    /// reference column.
    pub fn new<S: AsRef<str>>(opts: FitOptions, names: &[S], file: &str) -> Result<Self, ImuError> {
        let at = |n: &str| names.iter().position(|x| x.as_ref() == n);
        let want = ["gyro_z", "speed", opts.reference.as_str()];
        let missing: Vec<String> = want
            .iter()
            .filter(|c| at(c).is_none())
            .map(|c| c.to_string())
            .collect();
        match want.map(at) {
            [Some(a), Some(b), Some(c)] => Ok(WarpingFitter {
                opts,
                file: file.to_string(),
                idx: [a, b, c],
                recs: Vec::new(),
            }),
            _ => Err(ImuError::MissingColumns {
                file: file.to_string(),
                method: "calibrate warping",
                needs: "gyro_z, speed and a reference roll (--reference, default roll_ref)",
                missing,
                has: names.iter().map(|n| n.as_ref().to_string()).collect(),
            }),
        }
    }

    /// Feed one row (values in header order).
    pub fn push(&mut self, t: f64, values: &[f64]) {
        let g = |i: usize| values.get(i).copied().unwrap_or(f64::NAN);
        let rec = Rec {
            t,
            wz: g(self.idx[0]),
            v: g(self.idx[1]),
            r: g(self.idx[2]),
        };
        if rec.wz.is_finite() && rec.v.is_finite() && rec.r.is_finite() && t.is_finite() {
            self.recs.push(rec);
        }
    }

    fn yaw_zero(&self) -> Result<f64, ImuError> {
        let recs = &self.recs;
        let Some(t0) = recs.first().map(|r| r.t) else {
            return Err(ImuError::TooFewSegments {
                file: self.file.clone(),
                found: 0,
                need: self.opts.terms,
                min_s: self.opts.min_segment_s,
            });
        };
        let (start, end) = match self.opts.calibration {
            CalibrationWindow::None => return Ok(0.0),
            CalibrationWindow::Fixed { start, end } => (start, end),
            CalibrationWindow::Auto { min_s, max_s, .. } => {
                let mut det = StraightDetector::default();
                let mut end = t0 + max_s;
                let mut prev = t0;
                for r in recs {
                    let s = ImuSample {
                        dt: r.t - prev,
                        gyro_x: 0.0,
                        gyro_z: Some(r.wz),
                        speed: Some(r.v),
                        ..Default::default()
                    };
                    prev = r.t;
                    if r.t - t0 >= max_s {
                        break;
                    }
                    if !det.push(&s) {
                        end = r.t - det.margin;
                        break;
                    }
                }
                if end - t0 < min_s {
                    return Err(ImuError::NoStraight {
                        file: self.file.clone(),
                        min_s,
                        found_s: end - t0 + StraightDetector::default().margin,
                    });
                }
                (t0, end)
            }
        };
        let w: Vec<f64> = recs
            .iter()
            .filter(|r| r.t >= start && r.t <= end)
            .map(|r| r.wz)
            .collect();
        if w.is_empty() {
            return Err(ImuError::EmptyWindow {
                file: self.file.clone(),
                start,
                end,
            });
        }
        Ok(w.iter().sum::<f64>() / w.len() as f64)
    }

    /// Find the segments and fit.
    pub fn finish(&self) -> Result<WarpingFit, ImuError> {
        let bz = self.yaw_zero()?;
        let mut segs = Vec::new();
        let o = &self.opts;
        let (mut lw, mut lv) = (FrequencySplit::new(0.5, 0.0), FrequencySplit::new(0.5, 0.0));
        let mut start: Option<usize> = None;
        let (mut sw, mut sv, mut n) = (0.0, 0.0, 0.0);
        let mut prev_t = self.recs.first().map_or(0.0, |r| r.t);
        for (k, r) in self.recs.iter().enumerate() {
            if k == 0 {
                lw.reset(r.wz - bz);
                lv.reset(r.v);
            }
            let w = lw.update(r.wz - bz, r.t - prev_t).lf;
            let v = lv.update(r.v, r.t - prev_t).lf;
            prev_t = r.t;
            let steady = start.is_some() && {
                let (mw, mv) = (sw / n, sv / n);
                (w - mw).abs() <= (0.05 * mw.abs()).max(0.01)
                    && (v - mv).abs() <= (0.03 * mv).max(0.3)
            };
            if steady {
                sw += w;
                sv += v;
                n += 1.0;
                continue;
            }
            if let Some(s) = start.take() {
                if let Some(seg) = self.segment(s, k, bz) {
                    segs.push(seg);
                }
            }
            if w.abs() >= o.min_yaw_rate {
                start = Some(k);
                (sw, sv, n) = (w, v, 1.0);
            }
        }
        if let Some(s) = start {
            if let Some(seg) = self.segment(s, self.recs.len(), bz) {
                segs.push(seg);
            }
        }
        let xs: Vec<f64> = segs.iter().map(|s| s.phi_tilde).collect();
        let ys: Vec<f64> = segs.iter().map(|s| s.roll_ref).collect();
        let mut distinct: Vec<i64> = xs.iter().map(|x| (x.abs() * 100.0) as i64).collect();
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() < o.terms {
            return Err(ImuError::TooFewSegments {
                file: self.file.clone(),
                found: segs.len(),
                need: o.terms,
                min_s: o.min_segment_s,
            });
        }
        let fit = fit_odd_polynomial(&xs, &ys, o.terms)?;
        for s in &mut segs {
            s.residual = fit.polynomial.eval(s.phi_tilde).0 - s.roll_ref;
        }
        Ok(WarpingFit {
            polynomial: fit.polynomial,
            segments: segs,
            rms: fit.rms,
            max_abs: fit.max_abs,
            yaw_zero: bz,
        })
    }

    /// The segment of records `a..b` after trimming, if long enough.
    fn segment(&self, a: usize, b: usize, bz: f64) -> Option<Segment> {
        let recs = &self.recs[a..b];
        let (t0, t1) = (
            recs.first()?.t + self.opts.trim_s,
            recs.last()?.t - self.opts.trim_s,
        );
        if t1 - t0 < self.opts.min_segment_s {
            return None;
        }
        let inner: Vec<&Rec> = recs.iter().filter(|r| r.t >= t0 && r.t <= t1).collect();
        let n = inner.len() as f64;
        let mean = |f: &dyn Fn(&Rec) -> f64| inner.iter().map(|r| f(r)).sum::<f64>() / n;
        let (v, wz, r) = (mean(&|r| r.v), mean(&|r| r.wz - bz), mean(&|r| r.r));
        Some(Segment {
            span: [t0, t1],
            speed: v,
            yaw_rate: wz,
            phi_tilde: (v * wz / G).atan(),
            roll_ref: r,
            residual: 0.0,
        })
    }
}

/// The TOML form of a fitted warping (what `--warping FILE` reads).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WarpingFile {
    /// Always `"polynomial"`.
    pub kind: String,
    /// `c1, c3, c5, ...` of `roll = sum c_i * phi_tilde^(2i+1)` (rad).
    pub coefficients: Vec<f64>,
    /// Largest `|phi_tilde|` of the fit, rad: beyond it the speed method
    /// holds its value and flags saturation.
    pub x_max: f64,
    /// RMS residual of the fit, degrees (informative).
    #[serde(default)]
    pub rms_deg: f64,
    /// Largest residual of the fit, degrees (informative).
    #[serde(default)]
    pub max_deg: f64,
    /// Segments fitted (informative).
    #[serde(default)]
    pub segments: usize,
}

impl WarpingFit {
    /// As a [`WarpingFunction`].
    pub fn warping(&self) -> WarpingFunction {
        WarpingFunction::Polynomial(self.polynomial)
    }

    /// The TOML file content.
    pub fn to_toml(&self, terms: usize) -> String {
        let f = WarpingFile {
            kind: "polynomial".to_string(),
            coefficients: self.polynomial.coefficients[..terms.min(5)].to_vec(),
            x_max: self.polynomial.x_max,
            rms_deg: self.rms.to_degrees(),
            max_deg: self.max_abs.to_degrees(),
            segments: self.segments.len(),
        };
        let body = toml::to_string(&f).unwrap_or_default();
        format!(
            "# leanest warping function (speed-based LF roll, Boniolo et al.):\n\
             # roll = c1*x + c3*x^3 + ..., x = atan(v_LF*wz_LF/g), angles in rad\n{body}"
        )
    }
}

/// Read a warping TOML file written by `leanest calibrate warping`.
pub fn load_warping(path: impl AsRef<Path>) -> Result<WarpingFunction, ImuError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let err = |why: WarpingError| ImuError::WarpingFile {
        file: file.clone(),
        why,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(e.into()))?;
    parse_warping(&text).map_err(err)
}

/// Parse the TOML text of a warping file (error: what is wrong, in words).
pub fn parse_warping(text: &str) -> Result<WarpingFunction, WarpingError> {
    let f: WarpingFile = toml::from_str(text)?;
    if f.kind != "polynomial" {
        return Err(WarpingError::Kind { kind: f.kind });
    }
    let n = f.coefficients.len();
    if n == 0 || n > 5 {
        return Err(WarpingError::Coefficients { count: n });
    }
    if let Some(index) = f.coefficients.iter().position(|c| !c.is_finite()) {
        return Err(WarpingError::NonFinite { index });
    }
    if !(f.x_max.is_finite() && f.x_max > 0.0 && f.x_max < std::f64::consts::FRAC_PI_2) {
        return Err(WarpingError::XMax { x_max: f.x_max });
    }
    let mut coefficients = [0.0; 5];
    coefficients[..n].copy_from_slice(&f.coefficients);
    Ok(WarpingFunction::Polynomial(OddPolynomial {
        coefficients,
        x_max: f.x_max,
    }))
}
