//! The batch `estimate_imu` (`leanest estimate imu` over a whole log) and
//! the input logs of the batch functions: the columns given, or a file
//! through a preset or a mapping.

use std::path::PathBuf;

use leanest::imu::{CalibrationWindow, ImuMethod, OUTPUT_COLUMNS};
use leanest::io::log::{Log, Metadata};
use leanest::io::preset::{self, Mount, PresetOptions};
use leanest_pipeline::imu_pipeline::{
    DEFAULT_GRADE_TIME, DEFAULT_RATIO_SHARE_STD, DEFAULT_ROLL_SHARE_STD, MAX_RATIO_SHARE_STD,
    MAX_ROLL_SHARE_STD,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::columns::{attrs, frame, Frame};
use crate::errors::{fail, guard, protect, Context, Failure};
use crate::imu::imu_options;
use crate::io::mapping_from;

/// `START:END` seconds, a pair, `none`, or `None` (the CLI's default).
fn calibration_window(cal: Option<&Bound<'_, PyAny>>) -> Result<CalibrationWindow, Failure> {
    let Some(cal) = cal else {
        return Ok(CalibrationWindow::default());
    };
    if let Ok((a, b)) = cal.extract::<(f64, f64)>() {
        return Ok(CalibrationWindow::Fixed { start: a, end: b });
    }
    let text: String = cal.extract().or_else(|_| {
        fail(format!(
            "calibration={cal}: expected None (find it), 'none', 'START:END' or (start, end) in seconds"
        ))
    })?;
    if text.trim() == "none" {
        return Ok(CalibrationWindow::None);
    }
    let Some((a, b)) = text.split_once(':') else {
        return fail(format!(
            "calibration='{text}': expected START:END in seconds, e.g. 0:10, or none"
        ));
    };
    let num = |s: &str| {
        s.trim().parse::<f64>().or_else(|_| {
            fail(format!(
                "calibration='{text}': '{s}' is not a number of seconds"
            ))
        })
    };
    Ok(CalibrationWindow::Fixed {
        start: num(a)?,
        end: num(b)?,
    })
}

/// The log of `estimate_imu`/`estimate_car`: the columns given, or a file
/// through its preset (`report` gets the preset's account) or mapping.
pub fn input_log(
    columns: Option<&Bound<'_, PyDict>>,
    path: Option<PathBuf>,
    preset_name: Option<&str>,
    mount: Option<&str>,
    mapping: Option<&Bound<'_, PyAny>>,
    report: &mut String,
) -> Result<(Log, String), Failure> {
    match (columns, path) {
        (Some(d), None) => Ok((
            crate::columns::log_from_dict("DataFrame", d)?,
            "DataFrame".into(),
        )),
        (None, Some(p)) => {
            let source = p.display().to_string();
            let log = match preset_name {
                Some(name) => {
                    if mapping.is_some() {
                        return fail("preset= cannot be used with mapping=");
                    }
                    let mount = mount.map(Mount::from_axes).transpose()?;
                    let (log, r) =
                        preset::load(name, std::slice::from_ref(&p), &PresetOptions { mount })
                            .context(|| format!("reading {source} through preset {name}"))?;
                    *report = r.to_string();
                    log
                }
                None => {
                    if mount.is_some() {
                        return fail("mount= needs preset=");
                    }
                    let m = mapping_from(mapping)?;
                    Log::read_path(&p, &m)?
                }
            };
            Ok((log, source))
        }
        _ => fail("give the columns or a path, not both"),
    }
}

/// Batch roll over a log (`leanest estimate imu`).
#[pyfunction]
#[pyo3(signature = (columns=None, path=None, *, method="blend", fc=0.15, warping=None, tyre_radius=None, cog_height=None, calibration=None, lean_lead=None, gyro_delay=0.0, grade_time=DEFAULT_GRADE_TIME, ratio_share_std=DEFAULT_RATIO_SHARE_STD, roll_share_std=DEFAULT_ROLL_SHARE_STD, preset=None, mount=None, mapping=None))]
#[allow(clippy::too_many_arguments)]
pub fn estimate_imu<'py>(
    py: Python<'py>,
    columns: Option<Bound<'py, PyDict>>,
    path: Option<PathBuf>,
    method: &str,
    fc: f64,
    warping: Option<PathBuf>,
    tyre_radius: Option<f64>,
    cog_height: Option<f64>,
    calibration: Option<Bound<'py, PyAny>>,
    lean_lead: Option<Bound<'py, PyAny>>,
    gyro_delay: f64,
    grade_time: f64,
    ratio_share_std: f64,
    roll_share_std: f64,
    preset: Option<&str>,
    mount: Option<&str>,
    mapping: Option<Bound<'py, PyAny>>,
) -> PyResult<Frame<'py>> {
    let (est, meta, report) = guard(|| {
        let auto = "auto".into_pyobject(py)?.into_any();
        let lead = lean_lead.unwrap_or(auto);
        let mut opts = imu_options(
            method,
            fc,
            warping,
            tyre_radius,
            cog_height,
            &lead,
            gyro_delay,
        )?;
        opts.calibration = calibration_window(calibration.as_ref())?;
        // As `leanest estimate imu`: the blend's pitch term on by default, its
        // accelerometer offset measured on the level window (a stream,
        // `ImuRoll`, has none and keeps it off).
        opts.grade_time = grade_time;
        if opts.validate().is_err() {
            return fail(format!(
                "grade_time={grade_time}: give the pitch term's time constant in seconds, 0 to 600 (0: off)"
            ));
        }
        // As `--ratio-share-std`: the blend's gyro-ratio shares' prior.
        if !(ratio_share_std.is_finite() && (0.0..=MAX_RATIO_SHARE_STD).contains(&ratio_share_std))
        {
            return fail(format!(
                "ratio_share_std={ratio_share_std}: give the shares' prior sigma, 0 (not learnt) to {MAX_RATIO_SHARE_STD}"
            ));
        }
        opts.ratio_share_std = ratio_share_std;
        // As `--roll-share-std`: the roll gyro's share of the pitch rate.
        if !(roll_share_std.is_finite() && (0.0..=MAX_ROLL_SHARE_STD).contains(&roll_share_std)) {
            return fail(format!(
                "roll_share_std={roll_share_std}: give the share's prior sigma, 0 (not learnt) to {MAX_ROLL_SHARE_STD}"
            ));
        }
        opts.roll_share_std = roll_share_std;
        let mut report = String::new();
        let (mut log, source) = input_log(
            columns.as_ref(),
            path,
            preset,
            mount,
            mapping.as_ref(),
            &mut report,
        )?;
        if preset.is_some() && preset::gnss_speed_as_wheel_speed(&mut log)? {
            report.push_str(
                "  note: no wheel speed: GNSS ground speed stands in for it (speed = gnss_speed)\n",
            );
        }
        let meta = Metadata::new()
            .source(source.clone())
            .method(opts.method.name())
            .param("fc_hz", fc)
            .param("warping", format!("{:?}", opts.warping))
            .param("calibration", format!("{:?}", opts.calibration))
            .param("lean_lead", format!("{:?}", opts.lean_lead))
            .param("gyro_delay", opts.gyro_delay);
        let meta = if matches!(opts.method, ImuMethod::Blend) {
            meta.param("grade_time", opts.grade_time)
                .param("ratio_share_std", opts.ratio_share_std)
                .param("roll_share_std", opts.roll_share_std)
        } else {
            meta
        };
        let est = py
            .detach(|| protect(|| Ok(leanest::imu::estimate(&log, &opts)?)))
            .context(|| format!("estimating roll over {source}"))?;
        Ok((est, meta, report))
    })?;
    let mut meta = meta;
    if let Some(w) = &est.summary.window {
        meta.insert("leanest.param.calibration_used", w.to_string());
    }
    let a = attrs(py, &meta, &OUTPUT_COLUMNS)?;
    a.set_item("rows_in", est.summary.rows_in)?;
    a.set_item("rows_out", est.summary.rows_out)?;
    a.set_item("saturated", est.summary.saturated)?;
    a.set_item("invalid", est.summary.invalid)?;
    a.set_item("report", report)?;
    let names = est.log.names().to_vec();
    Ok(frame(py, names, est.log.columns().to_vec(), a))
}
