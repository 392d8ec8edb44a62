//! SensorLog (iOS app by Bernd Thomas) CSV exports: one wide CSV, one row
//! per logging tick, each sensor with its own timestamp column and blank
//! cells where it had no new sample.
//!
//! Conventions, checked on a real export (2016-08-09-Motorbike-SensorLog):
//! - `accelerometerAcceleration{X,Y,Z}` are in g and are the NEGATIVE of the
//!   specific force (Core Motion: a phone lying face up reads z = -1 g, while
//!   the specific force points up, along +z out of the screen). So
//!   `f = -G a`. The yaw-rate / course-rate correlation the mounting reports
//!   is positive only with this sign.
//! - `gyroRotation{X,Y,Z}`: rad/s, right-handed about the phone axes.
//! - IMU timestamps `*_sinceReboot` (s, device uptime); location and heading
//!   timestamps `*_since1970` (Unix s). The offset between the two clocks is
//!   the median of `heading_since1970 - accelerometer_sinceReboot` over rows
//!   holding both (a heading sample and an accelerometer sample logged in the
//!   same tick are within one tick, ~20 ms, of each other); without headings,
//!   the largest `location_since1970 - accelerometer_sinceReboot` (a fix is
//!   older than the tick that logs it, so the largest is the closest).
//! - `locationSpeed` m/s and `locationCourse` deg, -1 when invalid;
//!   `locationHorizontalAccuracy` < 0 marks an invalid fix.
//! - `loggingTime` (local wall clock, no zone) is not used.

use super::assemble::{assemble, Gnss, Stream};
use super::join::keep_increasing;
use super::mount::Mount;
use super::table::{Sampled, Table};
use super::{PresetError, PresetReport};
use crate::log::Log;
use std::path::Path;

fn need(t: &Table, name: &str) -> Result<usize, PresetError> {
    t.find(name).ok_or_else(|| PresetError::MissingColumn {
        file: t.file.clone(),
        column: name.to_string(),
        hint: "is this a SensorLog CSV export? Turn the sensor on in SensorLog, or map the columns with --map".into(),
    })
}

fn stream(
    t: &Table,
    name: &'static str,
    ts: &str,
    axes: [&str; 3],
    scale: f64,
) -> Result<Stream, PresetError> {
    let ts = need(t, ts)?;
    let cols = [need(t, axes[0])?, need(t, axes[1])?, need(t, axes[2])?];
    let mut s = t.samples(ts, &cols)?;
    let dropped = keep_increasing(&mut s);
    Ok(Stream {
        name,
        t: s.t,
        v: s.v
            .iter()
            .map(|v| [v[0] * scale, v[1] * scale, v[2] * scale])
            .collect(),
        dropped,
    })
}

/// `since1970 - sinceReboot`, s, and how it was found.
fn clock_offset(t: &Table, acc_ts: usize) -> Result<Option<(f64, String)>, PresetError> {
    let pairs = |col: usize| -> Result<Vec<f64>, PresetError> {
        let s = t.samples(col, &[acc_ts])?;
        Ok(s.t.iter().zip(&s.v).map(|(a, b)| a - b[0]).collect())
    };
    if let Some(h) = t.find("locationHeadingTimestamp_since1970") {
        let mut d = pairs(h)?;
        if d.len() >= 5 {
            d.sort_by(f64::total_cmp);
            let spread = d[d.len() * 9 / 10] - d[d.len() / 10];
            return Ok(Some((
                d[d.len() / 2],
                format!(
                    "median of heading minus accelerometer timestamps over {} rows (10-90 % spread {:.3} s)",
                    d.len(),
                    spread
                ),
            )));
        }
    }
    if let Some(l) = t.find("locationTimestamp_since1970") {
        let d = pairs(l)?;
        if let Some(m) = d.iter().copied().max_by(f64::total_cmp) {
            return Ok(Some((
                m,
                format!(
                    "largest location minus accelerometer timestamp over {} rows",
                    d.len()
                ),
            )));
        }
    }
    Ok(None)
}

fn gnss(t: &Table, offset: f64) -> Result<Option<Gnss>, PresetError> {
    let (Some(ts), Some(lat), Some(lon)) = (
        t.find("locationTimestamp_since1970"),
        t.find("locationLatitude"),
        t.find("locationLongitude"),
    ) else {
        return Ok(None);
    };
    let mut s: Sampled = t.samples(ts, &[lat, lon])?;
    let dropped = keep_increasing(&mut s);
    if s.t.is_empty() {
        return Ok(None);
    }
    let cell = |row: usize, name: &str| -> Result<f64, PresetError> {
        Ok(match t.find(name) {
            Some(c) => t.number(row, c)?.unwrap_or(f64::NAN),
            None => f64::NAN,
        })
    };
    let mut g = Gnss {
        t: s.t.iter().map(|x| x - offset).collect(),
        lat: Vec::new(),
        lon: Vec::new(),
        alt: Vec::new(),
        speed: Vec::new(),
        course_deg: Vec::new(),
        dropped,
        invalid: 0,
    };
    for (k, &row) in s.row.iter().enumerate() {
        let accuracy = cell(row, "locationHorizontalAccuracy")?;
        let fix_ok = accuracy.is_nan() || accuracy >= 0.0;
        let mut valid = |x: f64, ok: bool| {
            if ok && x.is_finite() {
                x
            } else {
                g.invalid += 1;
                f64::NAN
            }
        };
        let (la, lo) = (s.v[k][0], s.v[k][1]);
        let speed = cell(row, "locationSpeed")?;
        let course = cell(row, "locationCourse")?;
        let alt = cell(row, "locationAltitude")?;
        let vlat = valid(la, fix_ok);
        let vlon = valid(lo, fix_ok);
        let vs = valid(speed, speed >= 0.0);
        let vc = valid(course, course >= 0.0);
        g.lat.push(vlat);
        g.lon.push(vlon);
        g.speed.push(vs);
        g.course_deg.push(vc);
        g.alt.push(if fix_ok { alt } else { f64::NAN });
    }
    Ok(Some(g))
}

/// Load one SensorLog CSV export.
pub(crate) fn load(path: &Path, mount: Option<Mount>) -> Result<(Log, PresetReport), PresetError> {
    let table = Table::read(path, None)?;
    let file = table.file.clone();
    let g = leanest_core::G;
    let gyro = stream(
        &table,
        "gyroscope",
        "gyroTimestamp_sinceReboot",
        ["gyroRotationX", "gyroRotationY", "gyroRotationZ"],
        1.0,
    )?;
    let acc = stream(
        &table,
        "accelerometer",
        "accelerometerTimestamp_sinceReboot",
        [
            "accelerometerAccelerationX",
            "accelerometerAccelerationY",
            "accelerometerAccelerationZ",
        ],
        -g,
    )?;
    let mut report = PresetReport::new("sensorlog", vec![file.clone()]);
    report.time_base = "gyroTimestamp_sinceReboot".into();
    report.accelerometer = "g, negated: specific force f = -9.80665 * acceleration (Core Motion reads -1 g on z lying face up)".into();
    let acc_ts = need(&table, "accelerometerTimestamp_sinceReboot")?;
    let gnss = match clock_offset(&table, acc_ts)? {
        Some((offset, how)) => {
            report.clock_offset = Some(offset);
            report.notes.push(format!(
                "GNSS clock (since 1970) to IMU clock (since reboot): {offset:.3} s, {how}"
            ));
            gnss(&table, offset)?
        }
        None => None,
    };
    if let Some(c) = table.find("motionRoll") {
        let any = (0..table.len()).any(|r| matches!(table.number(r, c), Ok(Some(_))));
        report.notes.push(if any {
            "motionRoll present (Core Motion attitude, gravity-referenced, phone axes): not used"
                .into()
        } else {
            "motion* columns are blank in this file (device motion was not logged)".into()
        });
    }
    assemble(&file, gyro, acc, gnss, mount, report)
}
