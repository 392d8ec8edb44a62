//! Car road slope and bank: the streaming [`CarObserver`] and the batch
//! `estimate_car`, with the options of `leanest estimate car`.

use std::path::PathBuf;
use std::sync::Mutex;

use leanest::car::{CarMethod, CarOptions, TRACE_COLUMNS};
use leanest::core::observer::{self, CarColumns, CarSample, Tuning};
use leanest::io::log::{LogError, Metadata};
use leanest::sim::car::CarParams;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::columns::{attrs, float_column, frame, slice_of, Frame};
use crate::errors::{fail, guard, protect, Context, Failure};
use crate::imu_batch::input_log;

/// Inputs of one car sample, in `CarObserver.update`'s order: the
/// observers' columns ([`CarColumns::NAMES`]), then `t`.
const INPUTS: [&str; 10] = {
    let mut out = ["t"; 10];
    let mut i = 0;
    while i < CarColumns::NAMES.len() {
        out[i] = CarColumns::NAMES[i];
        i += 1;
    }
    out
};

/// The vehicle as the CLI finds it: a preset's name, else a TOML file.
pub fn vehicle(name: &str) -> Result<CarParams, Failure> {
    if CarParams::preset(name).is_some() {
        return Ok(leanest::car::vehicle(name, None)?);
    }
    let text = std::fs::read_to_string(name).context(|| {
        format!(
            "vehicle='{}' is neither a preset ({}) nor a readable TOML file",
            name,
            CarParams::PRESETS.join(", ")
        )
    })?;
    leanest::car::vehicle(name, Some(&text)).context(|| format!("in {name}"))
}

fn method(name: &str) -> Result<CarMethod, Failure> {
    CarMethod::from_name(name).map_or_else(
        || {
            fail(format!(
                "method='{name}': choose one of smo, super-twisting, levant, accel, kalman"
            ))
        },
        Ok,
    )
}

struct State {
    obs: observer::CarObserver,
    prev: f64,
    rows: u64,
}

/// The CLI's check of the time `t` of 1-based row `row` after `prev`
/// (NaN before the first row).
fn check_time(t: f64, row: u64, prev: f64) -> Result<(), Failure> {
    if !t.is_finite() {
        return fail(format!(
            "CarObserver, row {row}: time t = {t} is not a finite number of seconds"
        ));
    }
    if prev.is_finite() && t <= prev {
        return Err(LogError::TimeNotIncreasing {
            file: "CarObserver".into(),
            row,
            line: row + 1,
            t,
            prev_row: row - 1,
            prev_t: prev,
        }
        .into());
    }
    Ok(())
}

/// The CLI's error for the first infinite channel of `v` (in [`INPUTS`]
/// order) at 1-based row `row`: a file cannot carry an infinity, so the
/// stream refuses one too (NaN is a missing sample, as in a file).
fn check_values(v: &[f64; 10], row: u64) -> Result<(), Failure> {
    match v[..9].iter().position(|x| x.is_infinite()) {
        Some(i) => Err(value_error(INPUTS[i], v[i], row)),
        None => Ok(()),
    }
}

/// The CLI's error for an infinite value of `column` at 1-based row `row`.
fn value_error(column: &str, value: f64, row: u64) -> Failure {
    LogError::NonFinite {
        file: "CarObserver".into(),
        row,
        line: row + 1,
        column: column.into(),
        text: value.to_string(),
    }
    .into()
}

impl State {
    /// One sample (`v` in [`INPUTS`] order), as `run_observer` steps it.
    fn push(&mut self, v: &[f64; 10]) -> Result<[f64; 7], Failure> {
        let t = v[9];
        let row = self.rows + 1;
        check_time(t, row, self.prev)?;
        check_values(v, row)?;
        let dt = if self.prev.is_finite() {
            t - self.prev
        } else {
            0.0
        };
        self.prev = t;
        self.rows = row;
        let s = CarSample {
            wheel_speed: [v[0], v[1], v[2], v[3]],
            drive_torque: v[4],
            acc_x: v[5],
            acc_y: v[6],
            gyro_x: v[7],
            gyro_z: v[8],
        };
        let e = self.obs.update(&s, dt);
        Ok([
            e.slope,
            e.bank,
            (e.slope.cos() * e.roll.sin()).asin(),
            e.speed,
            e.accel,
            e.fx,
            if e.valid { 1.0 } else { 0.0 },
        ])
    }
}

/// Streaming car road slope and bank by sliding-mode observers (Jaballah
/// et al. 2009), one sample at a time, bit-identical to `leanest estimate
/// car` on a log with `drive_torque`.
///
/// Arguments:
///     method: smo, super-twisting, levant (default), accel, kalman.
///     vehicle: bmw-320i (default), ford-escort, vw-vanagon, or a TOML file.
///     cal_time: the opening zero-offset calibration, s (default 9, the
///         core's `Tuning::cal_time`: the drive must open with about 10 s
///         straight, level, at constant speed, and the window stays inside
///         it; 0 for none).
///
/// Inputs (SI): t (s), wheel_speed_fl/fr/rl/rr (rad/s), drive_torque (N m),
/// acc_x, acc_y (m/s^2), gyro_x, gyro_z (rad/s).
/// Outputs: slope, bank, roll (rad), speed (m/s), accel (m/s^2), fx (N),
/// valid (False: held at a wheel lock, spin, dropout or standstill).
///
/// Example:
///     >>> obs = leanest.CarObserver(method="levant", vehicle="bmw-320i")
///     >>> w = 20.0 / 0.31  # 20 m/s on a 0.31 m wheel
///     >>> slope, bank, roll, v, a, fx, ok = obs.update(0.0, w, w, w, w, 0.0, 0.0, 0.0, 0.0, 0.0)
#[pyclass(module = "leanest")]
pub struct CarObserver {
    state: Mutex<State>,
    method: CarMethod,
    vehicle: String,
}

#[pymethods]
impl CarObserver {
    #[new]
    #[pyo3(signature = (method="levant", vehicle="bmw-320i", cal_time=None))]
    fn new(method: &str, vehicle: &str, cal_time: Option<f64>) -> PyResult<Self> {
        guard(|| {
            let m = self::method(method)?;
            let params = self::vehicle(vehicle)?;
            let opts = CarOptions {
                method: m,
                vehicle: params,
                tuning: Tuning::default(),
                ..CarOptions::default()
            };
            opts.validate()?;
            let mut tuning = Tuning::default();
            if let Some(c) = cal_time {
                if !(c.is_finite() && c >= 0.0) {
                    return fail(format!("cal_time={c}: give the opening zero-offset calibration in seconds >= 0 (0: none)"));
                }
                tuning.cal_time = c;
            }
            Ok(CarObserver {
                state: Mutex::new(State {
                    obs: observer::CarObserver::new(opts.model(), m, tuning),
                    prev: f64::NAN,
                    rows: 0,
                }),
                method: m,
                vehicle: opts.vehicle.name.clone(),
            })
        })
    }

    /// Output column names of `update_batch`, in order (`t` first).
    #[classattr]
    fn columns() -> Vec<&'static str> {
        TRACE_COLUMNS.to_vec()
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> &'static str {
        self.method.name()
    }

    fn __repr__(&self) -> String {
        format!(
            "CarObserver(method='{}', vehicle='{}')",
            self.method.name(),
            self.vehicle
        )
    }

    /// Feed one sample; returns `(slope, bank, roll, speed, accel, fx, valid)`.
    #[allow(clippy::too_many_arguments)]
    fn update(
        &self,
        t: f64,
        wheel_speed_fl: f64,
        wheel_speed_fr: f64,
        wheel_speed_rl: f64,
        wheel_speed_rr: f64,
        drive_torque: f64,
        acc_x: f64,
        acc_y: f64,
        gyro_x: f64,
        gyro_z: f64,
    ) -> PyResult<(f64, f64, f64, f64, f64, f64, bool)> {
        guard(|| {
            let v = [
                wheel_speed_fl,
                wheel_speed_fr,
                wheel_speed_rl,
                wheel_speed_rr,
                drive_torque,
                acc_x,
                acc_y,
                gyro_x,
                gyro_z,
                t,
            ];
            let mut s = self
                .state
                .lock()
                .map_err(|_| Failure("CarObserver: poisoned by an earlier panic".into()))?;
            let r = s.push(&v)?;
            Ok((r[0], r[1], r[2], r[3], r[4], r[5], r[6] == 1.0))
        })
    }

    /// Feed many samples: 1-D contiguous float64 arrays of one length, read
    /// in place with the GIL released; returns a dict of arrays named as
    /// `CarObserver.columns` (`t` first). Equal to one `update` per row.
    #[allow(clippy::too_many_arguments)]
    fn update_batch<'py>(
        &self,
        py: Python<'py>,
        t: Bound<'py, PyAny>,
        wheel_speed_fl: Bound<'py, PyAny>,
        wheel_speed_fr: Bound<'py, PyAny>,
        wheel_speed_rl: Bound<'py, PyAny>,
        wheel_speed_rr: Bound<'py, PyAny>,
        drive_torque: Bound<'py, PyAny>,
        acc_x: Bound<'py, PyAny>,
        acc_y: Bound<'py, PyAny>,
        gyro_x: Bound<'py, PyAny>,
        gyro_z: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let given = [
            wheel_speed_fl,
            wheel_speed_fr,
            wheel_speed_rl,
            wheel_speed_rr,
            drive_torque,
            acc_x,
            acc_y,
            gyro_x,
            gyro_z,
            t,
        ];
        let out = guard(|| {
            let arrays: Vec<PyReadonlyArray1<'py, f64>> = given
                .iter()
                .zip(INPUTS)
                .map(|(a, n)| float_column(n, a))
                .collect::<Result<_, _>>()?;
            let mut slices = Vec::with_capacity(10);
            for (a, n) in arrays.iter().zip(INPUTS) {
                slices.push(slice_of(n, a)?);
            }
            let n = slices[9].len();
            if let Some((_, name)) = slices.iter().zip(INPUTS).find(|(s, _)| s.len() != n) {
                return fail(format!("column '{name}': not as long as t ({n} values)"));
            }
            let mut s = self
                .state
                .lock()
                .map_err(|_| Failure("CarObserver: poisoned by an earlier panic".into()))?;
            let st: &mut State = &mut s;
            py.detach(|| {
                protect(|| {
                    // Every time and value is checked before the first row
                    // is fed, so a refused batch changes nothing. As for
                    // `ImuRoll`, the error names the first bad time, else
                    // the earliest row with an infinite value.
                    let mut prev = st.prev;
                    for (k, &t) in slices[9].iter().enumerate() {
                        check_time(t, st.rows + 1 + k as u64, prev)?;
                        prev = t;
                    }
                    let bad = slices[..9]
                        .iter()
                        .enumerate()
                        .filter_map(|(i, c)| {
                            c.iter().position(|x| x.is_infinite()).map(|k| (k, i, c[k]))
                        })
                        .min_by_key(|&(k, i, _)| (k, i));
                    if let Some((k, i, x)) = bad {
                        return Err(value_error(INPUTS[i], x, st.rows + 1 + k as u64));
                    }
                    let mut out: Vec<Vec<f64>> = (0..8).map(|_| Vec::with_capacity(n)).collect();
                    let mut v = [0.0; 10];
                    for k in 0..n {
                        for (x, c) in v.iter_mut().zip(&slices) {
                            *x = c[k];
                        }
                        out[0].push(v[9]);
                        for (o, x) in out[1..].iter_mut().zip(st.push(&v)?) {
                            o.push(x);
                        }
                    }
                    Ok(out)
                })
            })
        })?;
        let d = PyDict::new(py);
        for (name, col) in TRACE_COLUMNS.iter().zip(out) {
            d.set_item(*name, numpy::PyArray1::from_vec(py, col))?;
        }
        Ok(d)
    }
}

/// `roll_gradient=` as given: a number of deg/g, or a name (`vehicle`).
enum RollGradientArg {
    Number(f64),
    Name(String),
    /// Neither (its `str`).
    Other(String),
}

/// Batch slope and bank over a car log (`leanest estimate car`).
///
/// `roll_gradient`: the body's steady roll gradient for the bank estimator,
/// deg/g (a number, or `"vehicle"` for the vehicle's own springs), as
/// `--roll-gradient`; `fit_roll_gradient=True` learns it from the drive, as
/// `--fit-roll-gradient`. Neither: the population-typical prior.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (columns=None, path=None, *, method="levant", vehicle=None, preset=None, mount=None, roll_gradient=None, fit_roll_gradient=false))]
pub fn estimate_car<'py>(
    py: Python<'py>,
    columns: Option<Bound<'py, PyDict>>,
    path: Option<PathBuf>,
    method: &str,
    vehicle: Option<&str>,
    preset: Option<&str>,
    mount: Option<&str>,
    roll_gradient: Option<Bound<'py, PyAny>>,
    fit_roll_gradient: bool,
) -> PyResult<Frame<'py>> {
    // A number or a name, read before the GIL-free part.
    let gradient_spec =
        roll_gradient
            .as_ref()
            .map(|g| match (g.extract::<f64>(), g.extract::<String>()) {
                // A bool extracts as 1.0 or 0.0: name its type instead.
                _ if g.is_instance_of::<pyo3::types::PyBool>() => {
                    RollGradientArg::Other(g.to_string())
                }
                (Ok(x), _) => RollGradientArg::Number(x),
                (_, Ok(name)) => RollGradientArg::Name(name),
                _ => RollGradientArg::Other(g.to_string()),
            });
    let (trace, substituted, meta, report) = guard(|| {
        let m = self::method(method)?;
        // The CLI's default: the Ford Escort for comma2k19 drives.
        let default = match preset {
            Some(p) if p.eq_ignore_ascii_case("comma2k19") => "ford-escort",
            _ => "bmw-320i",
        };
        let vehicle_name = vehicle.unwrap_or(default);
        let params = self::vehicle(vehicle_name)?;
        if fit_roll_gradient && gradient_spec.is_some() {
            return fail("roll_gradient and fit_roll_gradient=True conflict: a fixed gradient is not fitted (give one)");
        }
        let fixed_gradient = match &gradient_spec {
            None => None,
            Some(RollGradientArg::Number(x)) => Some(*x),
            Some(RollGradientArg::Name(s)) => Some(
                leanest::car::roll_gradient_of(s, &params, vehicle_name)
                    .context(|| "roll_gradient".to_string())?,
            ),
            Some(RollGradientArg::Other(s)) => {
                return fail(format!(
                    "roll_gradient={s}: give deg/g as a number, or 'vehicle'"
                ))
            }
        };
        let mut tuning = Tuning::default();
        if fit_roll_gradient {
            tuning.roll_gradient_noise = leanest::core::observer::roll_gradient::FIT_NOISE;
        }
        let mut report = String::new();
        let (log, source) = input_log(columns.as_ref(), path, preset, mount, None, &mut report)?;
        if preset.is_some() {
            tuning.cal_time = 0.0;
            report.push_str("  note: no opening zero-offset calibration (the preset's mounting levels the IMU)\n");
        }
        let opts = CarOptions {
            method: m,
            vehicle: params,
            tuning,
            roll_gradient: fixed_gradient,
            ..CarOptions::default()
        };
        let est = py
            .detach(|| protect(|| Ok(leanest::car::estimate(&log, &opts)?)))
            .context(|| format!("estimating from {source}"))?;
        // As `leanest estimate car` writes it.
        let meta = opts
            .settings(&est.trace)
            .into_iter()
            .fold(
                Metadata::new().source(source.clone()).method(m.name()),
                |md, (k, v)| md.param(k, v),
            )
            .params_of(&opts.vehicle);
        Ok((est.trace, est.torque_substituted, meta, report))
    })?;
    let a = attrs(py, &meta, &TRACE_COLUMNS)?;
    a.set_item("torque_substituted", substituted)?;
    a.set_item("report", report)?;
    let names = TRACE_COLUMNS.iter().map(|s| s.to_string()).collect();
    Ok(frame(py, names, trace.columns(), a))
}
