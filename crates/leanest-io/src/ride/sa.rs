//! SpeedAngle logger traces (`.sa`, "GMOS Trace"): `;` comment lines,
//! `#KEY=value=` header lines, a `<trackplan>` of start/finish and sector
//! lines, a `<timer #unit=...>` block of lap splits, and a `<trace #pt=N>`
//! block of comma-separated rows.
//!
//! What each trace column is was worked out on the Grattan Raceway file
//! (`GRATTAN 083020 140151.sa`, 6080 rows) against its VBO conversion
//! (`grattan.vbo`, whose columns are named) and against the positions:
//!
//! | column | meaning | evidence |
//! |---|---|---|
//! | 1, 2 | latitude, longitude, degrees (west negative) | VBO lat/long = these x 60 (minutes), exactly |
//! | 3 | lean, integer degrees, > 0 right | the VBO's `lean-angle`, exactly; correlation 0.84 with v * yaw rate from the positions' heading (yaw > 0 turning right) |
//! | 4 | a second lean channel | equals column 3 to 0.02 deg on average (at most 20 deg apart); not read |
//! | 5, 6 | longitudinal acceleration (two channels) | correlation 0.94 with dv/dt, 0.01 with v * yaw rate; not read (no field) |
//! | 7 | speed, in the `<timer #unit=...>` unit (`MILE/h` here) | x 0.44704 it matches the positions' speed at 10 Hz to 0.9 % (median) |
//! | 8 | unknown: -80 in 59 % of the rows, else 28..43 | uncorrelated with speed, lean or acceleration; not read |
//! | 9 | satellites (9..12 here) | the VBO's `sats`; 0 is read as "no fix" |
//! | 10 | 1 in every row (a fix flag?) | not read: never seen otherwise |
//! | 11 | `F` at a start/finish crossing, a digit at a sector line, else 0 | rows x 0.1 s at the `F`s fall within 0.1 s of the `<timer>` splits; not read |
//!
//! Time: rows carry none. The logger writes one row every 0.1 s from the
//! `#D=MM-DD-YYYY HH:MM:SS=` start: the VBO's time column is exactly that
//! start plus 0.1 s per row (its converter made it so), and, independently,
//! the `F` rows' index x 0.1 s lands within 0.1 s of the logger's own lap
//! timer over 8.5 minutes (row 5118 = 511.8 s, timer 8:31.873), so the
//! rate is 10 Hz to better than 2e-4. Row `k` (no-fix rows included, as the
//! logger keeps its clock through them) is at `start + 0.1 k`, the start
//! read as UTC (the file names no zone). `<trace #pt=N>` said 6079 for 6080
//! rows, so it is not used as a row count.
//!
//! The lean is the logger's own estimate: [`RideRecord::roll_ref`]. The
//! track plan and the timer are read by [`super::read_sa_track_plan`].
//!
//! Truncation: a complete trace ends with `</trace>`. Without it the file
//! broke off; a last row without its line end may be cut mid-number (a
//! shorter number still parses), so it is dropped, and the rows before it
//! are kept with a [`Repair::Truncated`].

use super::text::{self, error, number};
use super::{Repair, RideError, RideRecord};
use std::path::Path;

/// Seconds between trace rows (see the module doc).
const ROW_PERIOD: f64 = 0.1;

/// Metres per second per mile per hour (1609.344 m / 3600 s).
const MPH: f64 = 0.44704;

/// Unix seconds of the `#D=` value `08-30-2020 14:01:51=`.
fn start_time(value: &str) -> Option<f64> {
    let v = value.trim().trim_end_matches('=');
    let (date, hms) = v.split_once(' ')?;
    let mut d = date.split('-');
    let (mo, day, year) = (d.next()?, d.next()?, d.next()?);
    super::parse_iso_time(&format!("{year}-{mo}-{day}T{}Z", hms.trim()))
}

/// Metres per second per unit of the `<timer #unit=...>` tag.
fn speed_unit(tag: &str) -> Result<f64, String> {
    let unit = tag
        .split_once("#unit=")
        .map(|(_, u)| u.trim_end_matches('>').trim())
        .ok_or_else(|| format!("'{tag}' names no #unit"))?;
    match unit.to_ascii_uppercase().as_str() {
        "MILE/H" | "MPH" => Ok(MPH),
        "KM/H" | "KMH" | "KPH" => Ok(1.0 / 3.6),
        _ => Err(format!("unknown speed unit '{unit}' (known: MILE/h, KM/h)")),
    }
}

/// Parse `bytes` into raw records (time in Unix seconds) and repairs.
pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
    let text = text::utf8(path, bytes, "SA")?;
    let mut start = None;
    // Without a unit the speed column is not read: a guessed unit would
    // be silently wrong by 1.6 times.
    let mut unit = None;
    let mut trace_line = None;
    let mut closed = false;
    let mut cut_at = None;
    let (mut rows, mut no_fix) = (0usize, 0usize);
    let mut out = Vec::new();
    for line in text::lines(text) {
        let s = line.text.trim();
        if trace_line.is_none() {
            if let Some(v) = s.strip_prefix("#D=") {
                start = Some(start_time(v).ok_or_else(|| {
                    error(
                        path,
                        format!(
                            "SA line {}: start '{v}' is not MM-DD-YYYY HH:MM:SS",
                            line.no
                        ),
                    )
                })?);
            } else if s.starts_with("<timer") {
                unit = Some(
                    speed_unit(s).map_err(|e| error(path, format!("SA line {}: {e}", line.no)))?,
                );
            } else if s.starts_with("<trace") {
                trace_line = Some(line.no);
            }
            continue;
        }
        if s.starts_with("</trace") {
            closed = true;
            break;
        }
        if s.is_empty() {
            continue;
        }
        if !line.ended {
            cut_at = Some((line.offset, line.no));
            break;
        }
        let cells: Vec<&str> = s.split(',').collect();
        if cells.len() < 7 {
            return Err(error(
                path,
                format!(
                    "SA line {}: {} cells, a trace row has at least 7 (lat, lon, lean, lean, acc, acc, speed)",
                    line.no,
                    cells.len()
                ),
            ));
        }
        let num = |i: usize, name: &str| number(path, "SA", line.no, i + 1, name, cells[i]);
        let (lat, lon, lean) = (num(0, "lat")?, num(1, "lon")?, num(2, "lean")?);
        let speed = num(6, "speed")?;
        let sats = match cells.get(8) {
            Some(_) => Some(num(8, "satellites")?),
            None => None,
        };
        let t = start.unwrap_or(0.0) + ROW_PERIOD * rows as f64;
        rows += 1;
        if sats == Some(0.0) {
            no_fix += 1;
            continue;
        }
        let mut r = RideRecord::at(t, lat, lon);
        r.speed = unit.map(|u| speed * u);
        r.roll_ref = Some(lean.to_radians());
        out.push(r);
    }
    let Some(trace_at) = trace_line else {
        return Err(error(
            path,
            "SA: no <trace> section (a SpeedAngle trace holds its rows there)".into(),
        ));
    };
    if out.is_empty() {
        let why = if no_fix > 0 {
            format!("all {no_fix} rows are without a fix (0 satellites)")
        } else {
            "it holds no rows: the logger recorded no fixes".to_string()
        };
        return Err(error(path, format!("SA <trace> at line {trace_at}: {why}")));
    }
    let mut repairs = Vec::new();
    if no_fix > 0 {
        repairs.push(Repair::NoFix { count: no_fix });
    }
    if !closed {
        let (offset, reason) = match cut_at {
            Some((offset, no)) => (offset, format!("line {no} cut mid-row, no </trace>")),
            None => (text.len(), "no </trace> at the end".to_string()),
        };
        repairs.push(Repair::Truncated {
            offset,
            records_kept: out.len(),
            reason,
        });
    }
    Ok((out, repairs))
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "; GMOS Trace\r\n#D=08-30-2020 14:01:51=\r\n<timer #unit=MILE/h>\r\n</timer>\r\n<trace #pt=3>\r\n";

    fn parse(body: &str) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
        read(Path::new("x.sa"), format!("{HEAD}{body}").as_bytes())
    }

    #[test]
    fn rows_are_ten_hertz_from_the_start() {
        let (r, rep) = parse(
            "43.1,-85.3,10,10,0,0,100,-80,10,1,0\r\n43.1,-85.3,0,0,0,0,0,-80,0,1,0\r\n43.2,-85.4,-5,-5,0,0,50,-80,9,1,F\r\n</trace>\r\n",
        )
        .unwrap();
        assert_eq!(r.len(), 2);
        // 2020-08-30T14:01:51Z = 1598796111.
        assert_eq!(r[0].t, 1_598_796_111.0);
        assert!(
            (r[1].t - r[0].t - 0.2).abs() < 1e-6,
            "the no-fix row keeps its 0.1 s"
        );
        assert!((r[0].speed.unwrap() - 44.704).abs() < 1e-9);
        assert!((r[1].roll_ref.unwrap() + 5f64.to_radians()).abs() < 1e-12);
        assert_eq!(rep, vec![Repair::NoFix { count: 1 }]);
    }

    #[test]
    fn bad_input_names_line_and_column() {
        let e = parse("43.1,-85.3,1x,10,0,0,100,-80,10,1,0\r\n</trace>\r\n").unwrap_err();
        assert!(
            e.to_string().contains("line 6, column 3 (lean): '1x'"),
            "{e}"
        );
        let e = parse("43.1,-85.3\r\n</trace>\r\n").unwrap_err();
        assert!(e.to_string().contains("line 6: 2 cells"), "{e}");
        let e = parse("</trace>\r\n").unwrap_err();
        assert!(e.to_string().contains("no rows"), "{e}");
        let e = read(Path::new("x.sa"), b"<timer #unit=FURLONG/h>\n<trace>\n").unwrap_err();
        assert!(e.to_string().contains("FURLONG/h"), "{e}");
    }

    #[test]
    fn a_cut_row_is_dropped_and_reported() {
        let (r, rep) = parse("43.1,-85.3,10,10,0,0,100,-80,10,1,0\r\n43.2,-85.").unwrap();
        assert_eq!(r.len(), 1);
        let offset = HEAD.len() + "43.1,-85.3,10,10,0,0,100,-80,10,1,0\r\n".len();
        assert!(
            matches!(&rep[..], [Repair::Truncated { offset: o, records_kept: 1, .. }] if *o == offset),
            "{rep:?}"
        );
    }
}
