//! phyphox CSV exports: one file per sensor, every file on the experiment's
//! clock (`Time (s)` from the start), so they join by time directly.
//!
//! Headers, as phyphox writes them: `"Time (s)","Acceleration x (m/s^2)",...`
//! (Accelerometer.csv, "Acceleration with g": the specific force, +9.81 on z
//! lying face up, on Android and iOS alike), `"Time (s)","Gyroscope x
//! (rad/s)",...` (Gyroscope.csv), and `"Time (s)","Latitude (°)","Longitude
//! (°)","Height (m)","Velocity (m/s)","Direction (°)","Horizontal Accuracy
//! (m)","Vertical Accuracy (m)"` (Location.csv; NaN where unknown). Files are
//! recognised by their header, not their name. "Linear Acceleration" (gravity
//! removed) cannot give the mounting and is refused.

use super::assemble::{assemble, Gnss, Stream};
use super::join::keep_increasing;
use super::mount::Mount;
use super::table::Table;
use super::{PresetError, PresetReport};
use crate::log::Log;
use std::path::{Path, PathBuf};

fn inputs(paths: &[PathBuf]) -> Result<Vec<PathBuf>, PresetError> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let rd = std::fs::read_dir(p).map_err(|error| PresetError::Io {
                file: p.display().to_string(),
                error,
            })?;
            let mut found: Vec<PathBuf> = rd
                .filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|f| f.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")))
                .collect();
            found.sort();
            files.extend(found);
        } else {
            files.push(p.clone());
        }
    }
    Ok(files)
}

fn xyz(t: &Table, prefix: &str) -> Option<[usize; 4]> {
    Some([
        t.find_prefix("Time")?,
        t.find_prefix(&format!("{prefix} x"))?,
        t.find_prefix(&format!("{prefix} y"))?,
        t.find_prefix(&format!("{prefix} z"))?,
    ])
}

fn stream(t: &Table, name: &'static str, c: [usize; 4]) -> Result<Stream, PresetError> {
    let mut s = t.samples(c[0], &c[1..])?;
    let dropped = keep_increasing(&mut s);
    Ok(Stream {
        name,
        t: s.t,
        v: s.v.iter().map(|v| [v[0], v[1], v[2]]).collect(),
        dropped,
    })
}

fn location(t: &Table) -> Result<Option<Gnss>, PresetError> {
    let (Some(ts), Some(lat), Some(lon)) = (
        t.find_prefix("Time"),
        t.find_prefix("Latitude"),
        t.find_prefix("Longitude"),
    ) else {
        return Ok(None);
    };
    let mut s = t.samples(ts, &[lat, lon])?;
    let dropped = keep_increasing(&mut s);
    let get = |row: usize, col: Option<usize>| -> Result<f64, PresetError> {
        Ok(match col {
            Some(c) => t.number(row, c)?.unwrap_or(f64::NAN),
            None => f64::NAN,
        })
    };
    let (h, v, d) = (
        t.find_prefix("Height"),
        t.find_prefix("Velocity"),
        t.find_prefix("Direction"),
    );
    let mut g = Gnss {
        t: s.t.clone(),
        lat: s.v.iter().map(|x| x[0]).collect(),
        lon: s.v.iter().map(|x| x[1]).collect(),
        alt: Vec::new(),
        speed: Vec::new(),
        course_deg: Vec::new(),
        dropped,
        invalid: 0,
    };
    for &row in &s.row {
        g.alt.push(get(row, h)?);
        let speed = get(row, v)?;
        let course = get(row, d)?;
        g.invalid += usize::from(!speed.is_finite()) + usize::from(!course.is_finite());
        g.speed.push(if speed >= 0.0 { speed } else { f64::NAN });
        g.course_deg.push(course);
    }
    Ok(Some(g))
}

/// Load a phyphox export: a directory, or the per-sensor CSV files.
pub(crate) fn load(
    paths: &[PathBuf],
    mount: Option<Mount>,
) -> Result<(Log, PresetReport), PresetError> {
    let files = inputs(paths)?;
    let (mut gyro, mut acc, mut gnss) = (None, None, None);
    let mut sources = Vec::new();
    for f in &files {
        let t = Table::read(f, None)?;
        if let Some(c) = xyz(&t, "Gyroscope") {
            gyro = Some(stream(&t, "gyroscope", c)?);
        } else if t.find_prefix("Linear Acceleration x").is_some() {
            continue;
        } else if let Some(c) = xyz(&t, "Acceleration") {
            acc = Some(stream(&t, "accelerometer", c)?);
        } else if t.find_prefix("Latitude").is_some() {
            gnss = location(&t)?;
        } else {
            continue;
        }
        sources.push(t.file.clone());
    }
    let name = |p: &Path| p.display().to_string();
    let label = paths.first().map(|p| name(p)).unwrap_or_default();
    let missing = |what: &str, file: &str| {
        PresetError::Inputs {
        preset: "phyphox",
        reason: format!(
            "no {what} among {} (looked for a CSV whose header has 'Time (s)' and '{file} x'); export the \"Acceleration with g\" and \"Gyroscope\" sensors as CSV",
            files.iter().map(|p| name(p)).collect::<Vec<_>>().join(", ")
        ),
    }
    };
    let gyro = gyro.ok_or_else(|| missing("gyroscope file", "Gyroscope"))?;
    let acc = acc.ok_or_else(|| missing("accelerometer file (with g)", "Acceleration"))?;
    let mut report = PresetReport::new("phyphox", sources);
    report.time_base = "Gyroscope.csv Time (s)".into();
    report.accelerometer = "m/s^2, specific force as is (phyphox \"Acceleration with g\")".into();
    assemble(&label, gyro, acc, gnss, mount, report)
}
