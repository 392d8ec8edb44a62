//! Two-wheeler roll from gyros and wheel speed: the streaming
//! [`ImuRoll`] and the batch `estimate_imu`, with the options of
//! `leanest estimate imu`.

use std::path::PathBuf;
use std::sync::Mutex;

use leanest::core::roll::{GyroZero, LeadConfig, LeanLeadMode, TyreGeometry, WarpingFunction};
use leanest::imu::{CalibrationWindow, ImuMethod, ImuOptions, ImuOptionsError, OUTPUT_COLUMNS};
use leanest_pipeline::imu_pipeline::warping_fit::load_warping;
use numpy::{PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::columns::{float_column, slice_of};
use crate::errors::{fail, guard, protect, Context, Failure};
use crate::imu_stream::{Channel, Stream, CHANNELS, OUT};

/// `auto` or a lead in seconds in `[0, 10]` (the CLI's `--lean-lead`).
fn lean_lead(value: &Bound<'_, PyAny>) -> Result<LeanLeadMode, Failure> {
    if let Ok(s) = value.extract::<String>() {
        if s.trim() == "auto" {
            return Ok(LeanLeadMode::Online(LeadConfig::default()));
        }
    } else if let Ok(v) = value.extract::<f64>() {
        if (0.0..=10.0).contains(&v) {
            return Ok(LeanLeadMode::Fixed(v));
        }
    }
    fail(format!(
        "lean_lead={value}: expected 'auto' or a lead in seconds between 0 and 10, e.g. 0.1"
    ))
}

/// The options of `leanest estimate imu` from the keyword arguments, with
/// the CLI's checks and messages (named by the keyword, not the flag).
pub fn imu_options(
    method: &str,
    fc: f64,
    warping: Option<PathBuf>,
    tyre_radius: Option<f64>,
    cog_height: Option<f64>,
    lead: &Bound<'_, PyAny>,
    gyro_delay: f64,
) -> Result<ImuOptions, Failure> {
    let method: ImuMethod = method.parse().or_else(|e: String| fail(e))?;
    let warping = match (warping, tyre_radius, cog_height) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            return fail(
                "warping= cannot be used with tyre_radius= / cog_height=: give one warping",
            )
        }
        (Some(p), None, None) => load_warping(&p).map_err(|e| Failure(format!("{e:#}")))?,
        (None, Some(ct), Some(h)) => WarpingFunction::Tyre(
            TyreGeometry::new(ct, h).context(|| "tyre_radius= / cog_height=".into())?,
        ),
        (None, Some(_), None) | (None, None, Some(_)) => {
            return fail("tyre_radius= and cog_height= go together: give both")
        }
        (None, None, None) => WarpingFunction::Ideal,
    };
    let opts = ImuOptions {
        method,
        fc_hz: fc,
        warping,
        calibration: CalibrationWindow::default(),
        lean_lead: lean_lead(lead)?,
        gyro_delay,
        // The pitch term needs a level window measured before the ride
        // (`estimate imu --grade-time`); a stream has none, so it is off.
        grade_time: 0.0,
        ..ImuOptions::default()
    };
    opts.validate().or_else(|e| match e {
        ImuOptionsError::Cutoff(fc) => fail(format!(
            "fc={fc}: give a cut-off in Hz > 0 (Boniolo: 0.1-0.4, default 0.15)"
        )),
        ImuOptionsError::GyroDelay(d) => fail(format!(
            "gyro_delay={d}: give the gyros' filter delay in seconds, 0 to 0.5 (a 10 Hz second-order filter: 0.0225)"
        )),
        // Unreachable here (grade_time is 0 above), kept so a future
        // grade_time= argument gets its message.
        ImuOptionsError::GradeTime(t) => fail(format!(
            "grade_time={t}: give the pitch term's time constant in seconds, 0 to 600 (0: off)"
        )),
        ImuOptionsError::Config(c) if c.field.starts_with("warping") => {
            fail(format!("warping=: {c}"))
        }
        ImuOptionsError::Config(c) => fail(c.to_string()),
    })?;
    Ok(opts)
}

/// One estimate of `ImuRoll.update` (SI units: s, rad, rad/s).
#[pyclass(module = "leanest", frozen, get_all)]
pub struct RollEstimate {
    /// Time, s.
    t: f64,
    /// Roll, rad (> 0 leaning right).
    roll: f64,
    /// High-frequency roll, rad (NaN for a method without it).
    roll_hf: f64,
    /// Low-frequency roll, rad.
    roll_lf: f64,
    /// Speed-based LF roll, rad.
    roll_lf_speed: f64,
    /// Gyro-based LF roll, rad.
    roll_lf_gyro: f64,
    /// Roll-gyro zero rate in use, rad/s.
    gyro_x_bias: f64,
    /// Yaw-gyro zero rate in use, rad/s.
    gyro_z_bias: f64,
    /// Standard deviation of the roll, rad.
    roll_std: f64,
    /// The estimate carries information.
    valid: bool,
    /// The speed method is past its sensitivity.
    saturated: bool,
    /// The rider's lean lead in use, s.
    lean_lead: f64,
}

#[pymethods]
impl RollEstimate {
    fn __repr__(&self) -> String {
        format!(
            "RollEstimate(t={}, roll={}, roll_std={}, valid={})",
            self.t, self.roll, self.roll_std, self.valid
        )
    }
}

/// Streaming two-wheeler roll from gyros and wheel speed (Boniolo et al.
/// 2008), one sample at a time, bit-identical to `leanest estimate imu
/// --calibration none` (or with the given zero rates) on the same samples.
///
/// Methods: `speed` (gyro_x, gyro_z, speed), `gyro` (gyro_x and two of
/// gyro_y/z/y45/z45), `blend` (default: Kalman fusion of both), and the
/// baselines `naive`, `inclinometer`, `madgwick`, `mahony`, `fusion`.
///
/// Arguments:
///     method: the estimator's name.
///     fc: frequency-separator cut-off, Hz (Boniolo: 0.1-0.4).
///     warping: path of a warping polynomial from `leanest calibrate warping`.
///     tyre_radius, cog_height: toroidal-tyre warping, m (both or neither).
///     lean_lead: "auto" (learnt from the ride) or a fixed lead in seconds.
///     gyro_delay: group delay of the gyros' own low-pass, s (blend only).
///     calibration: "none" (zero rates 0, the default), "online" (learnt
///         while riding), or a dict of zero rates in rad/s with keys
///         x, y, z, y45, z45 (e.g. the means over a standstill).
///
/// Units are SI: t in s, gyros in rad/s, speed in m/s, accelerations in
/// m/s^2; roll in rad, > 0 leaning right (body frame x forward, y right,
/// z down). `t` must be finite and strictly increasing across calls.
///
/// Example:
///     >>> import numpy as np, leanest
///     >>> est = leanest.ImuRoll(method="speed", fc=0.15, lean_lead=0.0)
///     >>> e = est.update(0.0, gyro_x=0.0, gyro_z=0.0, speed=10.0)
///     >>> e.roll, e.valid
///     (0.0, True)
///     >>> t = np.arange(1, 1001) * 0.01
///     >>> out = est.update_batch(t, gyro_x=np.zeros(1000), gyro_z=np.full(1000, 0.3),
///     ...                        speed=np.full(1000, 10.0))
///     >>> sorted(out)[:3]
///     ['gyro_x_bias', 'gyro_z_bias', 'lean_lead']
#[pyclass(module = "leanest")]
pub struct ImuRoll {
    inner: Mutex<Stream>,
    opts: ImuOptions,
    calibration: String,
}

fn gyro_zero(cal: &Bound<'_, PyAny>) -> Result<(Option<GyroZero>, String), Failure> {
    if let Ok(s) = cal.extract::<String>() {
        return match s.as_str() {
            "none" => Ok((Some(GyroZero::default()), "none".into())),
            "online" => Ok((None, "online".into())),
            _ => fail(format!(
                "calibration='{s}': expected 'none', 'online' or a dict of zero rates (rad/s) with keys x, y, z, y45, z45"
            )),
        };
    }
    let Ok(d) = cal.cast::<PyDict>() else {
        return fail(format!(
            "calibration={cal}: expected 'none', 'online' or a dict of zero rates (rad/s)"
        ));
    };
    let mut z = GyroZero::default();
    for (k, v) in d.iter() {
        let key: String = k.extract().unwrap_or_default();
        let v: f64 = v
            .extract()
            .or_else(|_| fail(format!("calibration['{key}']: expected a number in rad/s")))?;
        if !v.is_finite() {
            return fail(format!(
                "calibration['{key}'] = {v}: expected a finite rate"
            ));
        }
        match key.as_str() {
            "x" => z.x = v,
            "y" => z.y = v,
            "z" => z.z = v,
            "y45" => z.y45 = v,
            "z45" => z.z45 = v,
            _ => {
                return fail(format!(
                    "calibration: unknown key '{key}' (x, y, z, y45, z45)"
                ))
            }
        }
    }
    Ok((Some(z), format!("{z:?}")))
}

#[pymethods]
impl ImuRoll {
    #[new]
    #[pyo3(signature = (method="blend", fc=0.15, warping=None, tyre_radius=None, cog_height=None, lean_lead=None, gyro_delay=0.0, calibration=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        method: &str,
        fc: f64,
        warping: Option<PathBuf>,
        tyre_radius: Option<f64>,
        cog_height: Option<f64>,
        lean_lead: Option<Bound<'_, PyAny>>,
        gyro_delay: f64,
        calibration: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(|| {
            let auto = "auto".into_pyobject(py)?.into_any();
            let lead = lean_lead.unwrap_or(auto);
            let opts = imu_options(
                method,
                fc,
                warping,
                tyre_radius,
                cog_height,
                &lead,
                gyro_delay,
            )?;
            let none = "none".into_pyobject(py)?.into_any();
            let (zero, label) = gyro_zero(&calibration.unwrap_or(none))?;
            let est = match zero {
                Some(z) => opts.build(z),
                None => opts.build_online(),
            };
            Ok(ImuRoll {
                inner: Mutex::new(Stream::new(est, opts.method)),
                opts,
                calibration: label,
            })
        })
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> &'static str {
        self.opts.method.name()
    }

    /// Output column names of `update_batch`, in order.
    #[classattr]
    fn columns() -> Vec<&'static str> {
        OUTPUT_COLUMNS.to_vec()
    }

    fn __repr__(&self) -> String {
        format!(
            "ImuRoll(method='{}', fc={}, warping={:?}, lean_lead={:?}, gyro_delay={}, calibration={})",
            self.opts.method.name(),
            self.opts.fc_hz,
            self.opts.warping,
            self.opts.lean_lead,
            self.opts.gyro_delay,
            self.calibration
        )
    }

    /// Feed one sample and return its estimate (a `RollEstimate` with
    /// `t, roll, roll_hf, roll_lf, roll_lf_speed, roll_lf_gyro,
    /// gyro_x_bias, gyro_z_bias, roll_std, valid, saturated, lean_lead`),
    /// or None for a sample without any channel (the time still advances
    /// `dt` for the next one). A channel not given (None) or NaN is no
    /// sample of it; the method's channels must be given. An infinite value
    /// is refused, as the CLI refuses it in a file; a refused sample
    /// changes nothing.
    ///
    /// Example:
    ///     >>> est = leanest.ImuRoll()
    ///     >>> est.update(0.0, gyro_x=0.01, gyro_z=0.0, speed=8.0).roll_std > 0
    ///     True
    #[pyo3(signature = (t, gyro_x=None, gyro_z=None, speed=None, gyro_y=None, gyro_y45=None, gyro_z45=None, acc_x=None, acc_y=None, acc_z=None))]
    #[allow(clippy::too_many_arguments)]
    fn update(
        &self,
        t: f64,
        gyro_x: Option<f64>,
        gyro_z: Option<f64>,
        speed: Option<f64>,
        gyro_y: Option<f64>,
        gyro_y45: Option<f64>,
        gyro_z45: Option<f64>,
        acc_x: Option<f64>,
        acc_y: Option<f64>,
        acc_z: Option<f64>,
    ) -> PyResult<Option<RollEstimate>> {
        guard(|| {
            let given = [
                gyro_x, gyro_y, gyro_z, gyro_y45, gyro_z45, acc_x, acc_y, acc_z, speed,
            ];
            let mut v = [f64::NAN; 10];
            v[0] = t;
            let mut mask = 0u16;
            for (i, g) in given.iter().enumerate() {
                if let Some(x) = g {
                    mask |= 1 << i;
                    v[i + 1] = *x;
                }
            }
            let mut s = self
                .inner
                .lock()
                .map_err(|_| Failure("ImuRoll: poisoned by an earlier panic".into()))?;
            s.check_channels(mask)?;
            Ok(s.push(&v)?.map(|r| RollEstimate {
                t: r[0],
                roll: r[1],
                roll_hf: r[2],
                roll_lf: r[3],
                roll_lf_speed: r[4],
                roll_lf_gyro: r[5],
                gyro_x_bias: r[6],
                gyro_z_bias: r[7],
                roll_std: r[8],
                valid: r[9] == 1.0,
                saturated: r[10] == 1.0,
                lean_lead: r[11],
            }))
        })
    }

    /// Feed many samples at once: 1-D contiguous float64 numpy arrays of
    /// one length, read in place (no copy) with the GIL released. Returns a
    /// dict of float64 arrays named as `ImuRoll.columns`, one row per input
    /// row (a row without any channel gives NaN, valid 0); they are views
    /// of one (12, n) block. The state goes on: `update_batch` and `update`
    /// may be mixed, in time order, and give the same numbers as one
    /// `update` per sample. The whole batch is checked (times finite and
    /// increasing, no infinite value) before its first row is fed, so a
    /// refused batch changes nothing.
    ///
    /// Example:
    ///     >>> t = np.arange(1000) * 0.01
    ///     >>> out = leanest.ImuRoll().update_batch(t, gyro_x=np.zeros(1000),
    ///     ...     gyro_z=np.zeros(1000), speed=np.full(1000, 5.0))
    ///     >>> out["roll"].shape
    ///     (1000,)
    #[pyo3(signature = (t, gyro_x=None, gyro_z=None, speed=None, gyro_y=None, gyro_y45=None, gyro_z45=None, acc_x=None, acc_y=None, acc_z=None))]
    #[allow(clippy::too_many_arguments)]
    fn update_batch<'py>(
        &self,
        py: Python<'py>,
        t: Bound<'py, PyAny>,
        gyro_x: Option<Bound<'py, PyAny>>,
        gyro_z: Option<Bound<'py, PyAny>>,
        speed: Option<Bound<'py, PyAny>>,
        gyro_y: Option<Bound<'py, PyAny>>,
        gyro_y45: Option<Bound<'py, PyAny>>,
        gyro_z45: Option<Bound<'py, PyAny>>,
        acc_x: Option<Bound<'py, PyAny>>,
        acc_y: Option<Bound<'py, PyAny>>,
        acc_z: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let given = [
            gyro_x, gyro_y, gyro_z, gyro_y45, gyro_z45, acc_x, acc_y, acc_z, speed,
        ];
        let out = guard(|| {
            let t = float_column("t", &t)?;
            let mut arrays: Vec<Option<PyReadonlyArray1<'py, f64>>> = Vec::with_capacity(9);
            let mut mask = 0u16;
            for (i, g) in given.iter().enumerate() {
                arrays.push(match g {
                    Some(a) => {
                        mask |= 1 << i;
                        Some(float_column(CHANNELS[i], a)?)
                    }
                    None => None,
                });
            }
            let ts = slice_of("t", &t)?;
            let n = ts.len();
            let mut channels: Vec<Channel<'_>> = Vec::with_capacity(9);
            for (i, a) in arrays.iter().enumerate() {
                if let Some(a) = a {
                    let s = slice_of(CHANNELS[i], a)?;
                    if s.len() != n {
                        return fail(format!(
                            "column '{}': {} values, but t has {}",
                            CHANNELS[i],
                            s.len(),
                            n
                        ));
                    }
                    channels.push((i + 1, s));
                }
            }
            let mut s = self
                .inner
                .lock()
                .map_err(|_| Failure("ImuRoll: poisoned by an earlier panic".into()))?;
            s.check_channels(mask)?;
            // The samples are read in place and the outputs written
            // without the GIL: other Python threads run meanwhile. The
            // whole batch is checked before its first row is fed.
            let st: &mut Stream = &mut s;
            py.detach(|| {
                protect(|| {
                    st.check_batch(ts, &channels)?;
                    Ok(st.run_batch(ts, &channels))
                })
            })
        })?;
        // One block of OUT columns; each output is a contiguous row of it
        // (a view: one allocation instead of twelve).
        let n = out.len() / OUT;
        let block = numpy::PyArray1::from_vec(py, out).reshape([OUT, n])?;
        let d = PyDict::new(py);
        for (j, name) in OUTPUT_COLUMNS.iter().enumerate() {
            d.set_item(*name, block.get_item(j)?)?;
        }
        Ok(d)
    }
}
