//! Racelogic VBOX text files (`.vbo`; RaceChrono and converters write them
//! too): `[section]` lines, the `[column names]` section naming the
//! space-separated cells of every `[data]` row.
//!
//! Columns are found by name, not position, since every logger writes its
//! own set: `time` (UTC, `HHMMSS.ss`), `lat` and `long` (minutes; latitude
//! north positive, longitude **west positive**, so `lon_deg = -long / 60`)
//! are required; `sats`, `velocity` (km/h), `height` (m) and a lean column
//! (`lean-angle`, `lean_angle`, `leanangle` or `lean`, degrees, kept as
//! [`RideRecord::roll_ref`] with the file's sign) are read when present.
//! `heading` is not read as [`RideRecord::course`]: a converted file's
//! heading may be computed from the positions (the Grattan file's is, by
//! its converter, feeding degrees to sin and cos), not the receiver's
//! Doppler course that field promises.
//!
//! - Time of day wraps at midnight: a step back of more than 12 h is the
//!   next day (a real clock fault steps back by seconds, and is left to the
//!   cleaner to report).
//! - `sats`: Racelogic adds 64 for the brake trigger and 128 for DGPS to
//!   the satellite count, so `sats mod 64 = 0` is a row without a fix,
//!   dropped and counted as [`Repair::NoFix`].
//! - A `height` column of zeros only is a converter's placeholder, not a
//!   sea-level ride, and is read as no altitude.
//! - A last row without its line end is where the file broke off (a cut
//!   number still parses), so it is dropped and the rows before it kept with
//!   a [`Repair::Truncated`]. A short row anywhere else is an error.
//!
//! The Grattan file (`grattan.vbo`, converted from the SpeedAngle trace)
//! labels its velocity `velocity kmh` but holds the SpeedAngle's mph
//! numbers unchanged, so read by the format its speeds are 1.609 times too
//! low; the reader follows the format, not the one file.

use super::text::{self, error, number};
use super::{Repair, RideError, RideRecord};
use std::path::Path;

/// Seconds in a day, for the midnight wrap.
const DAY: f64 = 86_400.0;

/// Seconds of the day of `HHMMSS.ss`, `None` when not a time.
fn time_of_day(x: f64) -> Option<f64> {
    let h = (x / 10_000.0).floor();
    let m = ((x - h * 10_000.0) / 100.0).floor();
    let s = x - h * 10_000.0 - m * 100.0;
    ((0.0..24.0).contains(&h) && (0.0..60.0).contains(&m) && (0.0..61.0).contains(&s))
        .then_some(h * 3600.0 + m * 60.0 + s)
}

/// Indices of the columns the reader uses, from `[column names]`.
struct Columns {
    names: Vec<String>,
    time: usize,
    lat: usize,
    lon: usize,
    sats: Option<usize>,
    velocity: Option<usize>,
    height: Option<usize>,
    lean: Option<usize>,
}

impl Columns {
    fn new(names: Vec<String>) -> Result<Columns, String> {
        let find = |aliases: &[&str]| names.iter().position(|n| aliases.contains(&n.as_str()));
        let need = |aliases: &[&str]| {
            find(aliases).ok_or_else(|| {
                format!(
                    "[column names] has no '{}' column (it has: {})",
                    aliases[0],
                    names.join(" ")
                )
            })
        };
        Ok(Columns {
            time: need(&["time"])?,
            lat: need(&["lat", "latitude"])?,
            lon: need(&["long", "lon", "longitude"])?,
            sats: find(&["sats", "satellites"]),
            velocity: find(&["velocity"]),
            height: find(&["height"]),
            lean: find(&["lean-angle", "lean_angle", "leanangle", "lean"]),
            names,
        })
    }
}

/// Parse `bytes` into raw records (time in seconds from the first row's
/// midnight, UTC) and repairs.
pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
    let text = text::utf8(path, bytes, "VBO")?;
    let mut section = String::new();
    let mut cols: Option<Columns> = None;
    let mut data_line = None;
    let (mut day, mut last_tod) = (0.0, f64::NAN);
    let (mut no_fix, mut any_height) = (0usize, false);
    let mut truncated = None;
    let mut out = Vec::new();
    for line in text::lines(text) {
        let s = line.text.trim();
        if s.starts_with('[') && s.ends_with(']') {
            section = s.to_ascii_lowercase();
            if section == "[data]" {
                data_line = Some(line.no);
            }
            continue;
        }
        if s.is_empty() {
            continue;
        }
        match section.as_str() {
            "[column names]" if cols.is_none() => {
                let names = s.split_whitespace().map(str::to_ascii_lowercase).collect();
                cols = Some(
                    Columns::new(names)
                        .map_err(|e| error(path, format!("VBO line {}: {e}", line.no)))?,
                );
            }
            "[data]" => {}
            _ => continue,
        }
        let Some(c) = &cols else {
            return Err(error(
                path,
                format!("VBO line {}: [data] before [column names]", line.no),
            ));
        };
        if section != "[data]" {
            continue;
        }
        let cells: Vec<&str> = s.split_whitespace().collect();
        if !line.ended {
            truncated = Some((line.offset, line.no));
            break;
        }
        if cells.len() < c.names.len() {
            return Err(error(
                path,
                format!(
                    "VBO line {}: {} cells, [column names] has {}",
                    line.no,
                    cells.len(),
                    c.names.len()
                ),
            ));
        }
        let num = |i: usize| number(path, "VBO", line.no, i + 1, &c.names[i], cells[i]);
        let opt = |i: Option<usize>| i.map(num).transpose();
        let stamp = num(c.time)?;
        let tod = time_of_day(stamp).ok_or_else(|| {
            error(
                path,
                format!(
                    "VBO line {}, column {} (time): '{}' is not a time HHMMSS.ss",
                    line.no,
                    c.time + 1,
                    cells[c.time]
                ),
            )
        })?;
        if tod < last_tod - DAY / 2.0 {
            day += DAY;
        }
        last_tod = tod;
        let (lat, lon) = (num(c.lat)? / 60.0, -num(c.lon)? / 60.0);
        let (sats, velocity) = (opt(c.sats)?, opt(c.velocity)?);
        let (height, lean) = (opt(c.height)?, opt(c.lean)?);
        if sats.is_some_and(|n| n.rem_euclid(64.0) == 0.0) {
            no_fix += 1;
            continue;
        }
        any_height |= height.is_some_and(|h| h != 0.0);
        let mut r = RideRecord::at(day + tod, lat, lon);
        r.alt = height;
        r.speed = velocity.map(|v| v / 3.6);
        r.roll_ref = lean.map(f64::to_radians);
        out.push(r);
    }
    let Some(at) = data_line else {
        return Err(error(path, "VBO: no [data] section".into()));
    };
    if out.is_empty() {
        let why = if no_fix > 0 {
            format!("all {no_fix} rows are without a fix (0 satellites)")
        } else {
            "no rows: the logger recorded no fixes".to_string()
        };
        return Err(error(path, format!("VBO [data] at line {at}: {why}")));
    }
    if !any_height {
        for r in &mut out {
            r.alt = None;
        }
    }
    let mut repairs = Vec::new();
    if no_fix > 0 {
        repairs.push(Repair::NoFix { count: no_fix });
    }
    if let Some((offset, no)) = truncated {
        repairs.push(Repair::Truncated {
            offset,
            records_kept: out.len(),
            reason: format!("line {no} cut mid-row (no line end)"),
        });
    }
    Ok((out, repairs))
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str =
        "[header]\nsatellites\n\n[column names]\nsats time lat long velocity height\n\n[data]\n";

    fn parse(body: &str) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
        read(Path::new("x.vbo"), format!("{HEAD}{body}").as_bytes())
    }

    #[test]
    fn minutes_west_positive_and_midnight() {
        let (r, rep) = parse(
            "010 235959.90 2585.669760 5123.369760 36.0 0\n000 000000.00 0 0 0 0\n010 000000.10 +2585.67 5123.37 72.0 0\n",
        )
        .unwrap();
        assert_eq!(r.len(), 2);
        assert!((r[0].lat_deg - 43.094496).abs() < 1e-12);
        assert!((r[0].lon_deg + 85.389496).abs() < 1e-12);
        assert!(
            (r[1].t - r[0].t - 0.2).abs() < 1e-6,
            "{} {}",
            r[0].t,
            r[1].t
        );
        assert_eq!(r[1].speed, Some(20.0));
        assert_eq!(r[0].alt, None, "all-zero heights are a placeholder");
        assert_eq!(r[0].roll_ref, None);
        assert_eq!(rep, vec![Repair::NoFix { count: 1 }]);
    }

    #[test]
    fn bad_input_names_line_and_column() {
        let e = parse("010 140151.00 2585.6 51x3.3 61 0\n").unwrap_err();
        assert!(
            e.to_string().contains("line 8, column 4 (long): '51x3.3'"),
            "{e}"
        );
        let e = parse("010 146151.00 2585.6 5123.3 61 0\n").unwrap_err();
        assert!(e.to_string().contains("not a time"), "{e}");
        let e = parse("010 140151.00 2585.6\n").unwrap_err();
        assert!(e.to_string().contains("line 8: 3 cells"), "{e}");
        let e = parse("").unwrap_err();
        assert!(e.to_string().contains("no rows"), "{e}");
        let e = read(
            Path::new("x.vbo"),
            b"[column names]\nsats lat long\n[data]\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("no 'time' column"), "{e}");
    }

    #[test]
    fn a_cut_row_is_dropped_and_reported() {
        let row = "010 140151.00 2585.669760 5123.369760 61.00 0\n";
        let (r, rep) = parse(&format!("{row}010 140151.10 2585.66")).unwrap();
        assert_eq!(r.len(), 1);
        let offset = HEAD.len() + row.len();
        assert!(
            matches!(&rep[..], [Repair::Truncated { offset: o, records_kept: 1, .. }] if *o == offset),
            "{rep:?}"
        );
    }
}
