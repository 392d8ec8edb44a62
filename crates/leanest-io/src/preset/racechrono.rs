//! RaceChrono (lap timer app, Android and iOS) "CSV v3" exports.
//!
//! The layout, from the app's export and the parsers published for it:
//!
//! ```text
//! This file is created using RaceChrono v9.1.3 ( http://racechrono.com/ ).
//! Format,3
//! Session title,"..."            (more `key,value` lines: type, track,
//! Created,21/02/2026,22:12        driver, date, note)
//!
//! timestamp,fragment_id,lap_number,elapsed_time,...,latitude,longitude,...   names
//! unix time,,,s,...,deg,deg,...                                              units
//! ,,,,,100: gps,100: gps,...,101: acc,...,102: gyro,...                      sources
//! 1740175925.12,0,,0.000,...                                                 data
//! ```
//!
//! - A preamble of `key,value` lines, `Format,3` among them (another format
//!   number is refused), then three header rows: channel names, units, and
//!   the source of each channel (`100: gps`, `101: acc`, `102: gyro`,
//!   `calc` for what the app derived). Names repeat across sources (`speed`
//!   from the GNSS and `speed` calculated; one `device_update_rate` per
//!   source), so a channel is found by name AND source.
//! - `timestamp`: Unix time, s; one clock for every source (`elapsed_time`
//!   is used when `timestamp` is missing).
//! - Sources log at their own rates on interleaved rows; a cell is blank
//!   where its source had no new sample.
//! - GNSS: `latitude`, `longitude` (deg), `altitude` (m), `speed` (m/s or
//!   km/h by the units row), `bearing` (deg, course over ground); a
//!   `fix_type` of 0 marks a row without a fix.
//! - `x_acc`, `y_acc`, `z_acc` in G (or m/s^2 by the units row) from the
//!   phone's or the external logger's accelerometer, in the device's axes:
//!   the specific force (about +1 G along the axis pointing up at rest), so
//!   `f = G a`, unlike iOS Core Motion's sign (see the SensorLog preset).
//! - `x_rate_of_rotation`, ... in deg/s (or rad/s), right-handed about the
//!   same axes.
//! - The derived `calc` channels (`lean_angle`, `lateral_acc`, ...) are not
//!   used: leanest estimates those itself.
//!
//! Assumed, not checked on a real export here: the acceleration sign above
//! (it follows Android's sensor convention and the "+1 G at rest" that
//! readers of real files report) and the blank cells between a source's
//! samples (a file that repeats values on every row also loads, with the
//! GNSS at the row rate). The mounting is estimated from the data either way.

use super::assemble::{assemble, Gnss, Stream};
use super::join::keep_increasing;
use super::mount::Mount;
use super::table::Table;
use super::{PresetError, PresetReport};
use crate::log::Log;
use std::path::Path;

const PRESET: &str = "racechrono";

/// Where the header block starts and what the preamble said.
struct Preamble {
    /// Lines before the channel-name row.
    lines: u64,
    /// Byte offset of the channel-name row.
    offset: usize,
    /// `Format` value, if given.
    format: Option<String>,
    /// The first line (the app version), for the report.
    created_by: Option<String>,
}

fn first_cell(line: &str) -> &str {
    line.split(',')
        .next()
        .unwrap_or("")
        .trim()
        .trim_matches('"')
}

fn preamble(file: &str, bytes: &[u8]) -> Result<Preamble, PresetError> {
    let (mut offset, mut format, mut created_by) = (0usize, None, None);
    // Byte lines, so the offset stays exact whatever the preamble's encoding.
    for (i, line) in bytes.split_inclusive(|&b| b == b'\n').enumerate() {
        let text = String::from_utf8_lossy(line);
        let l = text
            .trim_end_matches(['\r', '\n'])
            .trim_start_matches('\u{feff}');
        if i == 0 && l.to_ascii_lowercase().contains("racechrono") {
            created_by = Some(l.trim().to_string());
        }
        let first = first_cell(l);
        if first.eq_ignore_ascii_case("format") {
            format = l
                .split(',')
                .nth(1)
                .map(|v| v.trim().trim_matches('"').to_string());
        }
        if first.eq_ignore_ascii_case("timestamp") || first.eq_ignore_ascii_case("elapsed_time") {
            return Ok(Preamble {
                lines: i as u64,
                offset,
                format,
                created_by,
            });
        }
        offset += line.len();
    }
    Err(PresetError::MissingColumn {
        file: file.to_string(),
        column: "timestamp".into(),
        hint: "is this a RaceChrono CSV v3 export? Export the session as \"CSV v3\" in RaceChrono"
            .into(),
    })
}

/// The columns of one file: names, units and sources side by side.
struct Columns<'a> {
    table: &'a Table,
    units: Vec<String>,
    sources: Vec<String>,
}

impl Columns<'_> {
    /// Column named `name` whose source mentions `source` (`gps`, `acc`,
    /// `gyro`); without such a column, the first `name` not calculated.
    fn find(&self, name: &str, source: &str) -> Option<usize> {
        let named: Vec<usize> = (0..self.table.width())
            .filter(|&c| super::table::key(self.table.header(c)) == name)
            .collect();
        let src = |c: usize| self.sources.get(c).map_or("", String::as_str);
        named
            .iter()
            .copied()
            .find(|&c| src(c).to_ascii_lowercase().contains(source))
            .or_else(|| {
                named
                    .iter()
                    .copied()
                    .find(|&c| !src(c).eq_ignore_ascii_case("calc"))
            })
    }

    fn need(&self, name: &str, source: &str) -> Result<usize, PresetError> {
        self.find(name, source)
            .ok_or_else(|| PresetError::MissingColumn {
                file: self.table.file.clone(),
                column: format!("{name} ({source})"),
                hint: format!(
                    "RaceChrono logs it only with a {source} source: pair the device (or enable the phone's sensor) before recording, or map the columns with --map"
                ),
            })
    }

    /// Factor to SI of column `col`, from its unit cell; `allowed` lists
    /// `(unit, factor)` pairs, the first one also used for a blank unit.
    fn scale(&self, col: usize, allowed: &[(&str, f64)]) -> Result<f64, PresetError> {
        let unit = self.units.get(col).map_or("", String::as_str);
        let u = unit.trim().to_ascii_lowercase().replace('²', "2");
        if u.is_empty() {
            return Ok(allowed[0].1);
        }
        allowed
            .iter()
            .find(|(a, _)| *a == u)
            .map(|&(_, f)| f)
            .ok_or_else(|| PresetError::Inputs {
                preset: PRESET,
                reason: format!(
                    "{}: column '{}' is in '{unit}', expected one of {}",
                    self.table.file,
                    self.table.header(col),
                    allowed.iter().map(|a| a.0).collect::<Vec<_>>().join(", ")
                ),
            })
    }
}

const ACC_UNITS: &[(&str, f64)] = &[("g", leanest_core::G), ("m/s2", 1.0), ("m/s^2", 1.0)];
const RATE_UNITS: &[(&str, f64)] = &[("deg/s", std::f64::consts::PI / 180.0), ("rad/s", 1.0)];
const SPEED_UNITS: &[(&str, f64)] = &[("m/s", 1.0), ("km/h", 1.0 / 3.6), ("mph", 0.44704)];

fn stream(
    c: &Columns,
    time: usize,
    name: &'static str,
    axes: [&str; 3],
    source: &str,
    units: &[(&str, f64)],
) -> Result<Stream, PresetError> {
    let cols = [
        c.need(axes[0], source)?,
        c.need(axes[1], source)?,
        c.need(axes[2], source)?,
    ];
    let k = [
        c.scale(cols[0], units)?,
        c.scale(cols[1], units)?,
        c.scale(cols[2], units)?,
    ];
    let mut s = c.table.samples(time, &cols)?;
    let dropped = keep_increasing(&mut s);
    Ok(Stream {
        name,
        t: s.t,
        v: s.v
            .iter()
            .map(|v| [v[0] * k[0], v[1] * k[1], v[2] * k[2]])
            .collect(),
        dropped,
    })
}

fn gnss(c: &Columns, time: usize) -> Result<Option<Gnss>, PresetError> {
    let (Some(lat), Some(lon)) = (c.find("latitude", "gps"), c.find("longitude", "gps")) else {
        return Ok(None);
    };
    let mut s = c.table.samples(time, &[lat, lon])?;
    let dropped = keep_increasing(&mut s);
    if s.t.is_empty() {
        return Ok(None);
    }
    let speed_col = c.find("speed", "gps");
    let speed_k = match speed_col {
        Some(col) => c.scale(col, SPEED_UNITS)?,
        None => 1.0,
    };
    let cell = |row: usize, col: Option<usize>| -> Result<f64, PresetError> {
        Ok(match col {
            Some(col) => c.table.number(row, col)?.unwrap_or(f64::NAN),
            None => f64::NAN,
        })
    };
    let (alt, course, fix) = (
        c.find("altitude", "gps"),
        c.find("bearing", "gps"),
        c.find("fix_type", "gps"),
    );
    let mut g = Gnss {
        t: s.t.clone(),
        lat: Vec::new(),
        lon: Vec::new(),
        alt: Vec::new(),
        speed: Vec::new(),
        course_deg: Vec::new(),
        dropped,
        invalid: 0,
    };
    for (k, &row) in s.row.iter().enumerate() {
        let f = cell(row, fix)?;
        let ok = f.is_nan() || f > 0.0;
        if !ok {
            g.invalid += 1;
        }
        let keep = |x: f64| if ok { x } else { f64::NAN };
        g.lat.push(keep(s.v[k][0]));
        g.lon.push(keep(s.v[k][1]));
        g.alt.push(keep(cell(row, alt)?));
        g.speed.push(keep(cell(row, speed_col)? * speed_k));
        g.course_deg.push(keep(cell(row, course)?));
    }
    Ok(Some(g))
}

/// Load one RaceChrono CSV v3 export.
pub(crate) fn load(path: &Path, mount: Option<Mount>) -> Result<(Log, PresetReport), PresetError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|error| PresetError::Io {
        file: file.clone(),
        error,
    })?;
    let pre = preamble(&file, &bytes)?;
    if let Some(f) = pre.format.as_deref().filter(|f| *f != "3") {
        return Err(PresetError::Inputs {
            preset: PRESET,
            reason: format!(
                "{file} is RaceChrono CSV format {f}; export the session as \"CSV v3\""
            ),
        });
    }
    let mut table = Table::parse_at(&file, &bytes[pre.offset..], Some(b','), pre.lines)?;
    let row = |r: usize| -> Vec<String> {
        (0..table.width())
            .map(|c| table.cell(r, c).to_string())
            .collect()
    };
    // The units row holds text where data rows hold numbers; the sources
    // row names its sources (`100: gps`, `calc`). Both are looked for
    // rather than assumed, so a hand-trimmed file still reads.
    let texty = |r: &[String]| r.iter().any(|c| !c.is_empty() && c.parse::<f64>().is_err());
    let mut units = row(0);
    let has_units = texty(&units);
    if !has_units {
        units.clear();
    }
    let mut sources = row(usize::from(has_units));
    let has_sources = sources.iter().any(|s| s.contains(':') || s == "calc");
    if !has_sources {
        sources.clear();
    }
    table.skip_rows(usize::from(has_units) + usize::from(has_sources));
    let c = Columns {
        table: &table,
        units,
        sources,
    };
    let time_name = if c.find("timestamp", "").is_some() {
        "timestamp"
    } else {
        "elapsed_time"
    };
    let time = c.need(time_name, "")?;
    let gyro = stream(
        &c,
        time,
        "gyroscope",
        [
            "x_rate_of_rotation",
            "y_rate_of_rotation",
            "z_rate_of_rotation",
        ],
        "gyro",
        RATE_UNITS,
    )?;
    let acc = stream(
        &c,
        time,
        "accelerometer",
        ["x_acc", "y_acc", "z_acc"],
        "acc",
        ACC_UNITS,
    )?;
    let mut report = PresetReport::new(PRESET, vec![file.clone()]);
    report.time_base = format!("{time_name} at the gyro samples");
    report.accelerometer =
        "G (or m/s^2 by the units row), the specific force in the device axes: f = 9.80665 * a"
            .into();
    if let Some(v) = pre.created_by {
        report.notes.push(v);
    }
    let gnss = gnss(&c, time)?;
    if c.find("lean_angle", "calc").is_some() {
        report
            .notes
            .push("RaceChrono's own lean_angle (calc) present: not used".into());
    }
    assemble(&file, gyro, acc, gnss, mount, report)
}
