//! Ride files: FIT, GPX, TCX, canonical CSV and the motorsport loggers'
//! SpeedAngle `.sa` and Racelogic `.vbo` read into one record type,
//! then cleaned ([`clean`]) with every repair reported, never silent.
//!
//! Time `t` is seconds from the first record that has a position fix; the
//! first fix is also the origin of the local plane ([`crate::plane`]).

mod clean;
mod csv_log;
mod faults;
mod fit;
mod gpx_file;
mod record_csv;
mod sa;
mod tcx;
mod text;
mod vbo;

pub use clean::{clean, clean_with_origin, CleanConfig};

use std::path::{Path, PathBuf};

/// One position fix of a ride with whatever the device logged beside it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RideRecord {
    /// Seconds from the first fix.
    pub t: f64,
    /// WGS84 latitude, degrees.
    pub lat_deg: f64,
    /// WGS84 longitude, degrees.
    pub lon_deg: f64,
    /// Altitude above the ellipsoid or mean sea level (as the device logs it), m.
    pub alt: Option<f64>,
    /// Speed, m/s.
    pub speed: Option<f64>,
    /// Cumulative distance logged by the device, m.
    pub distance: Option<f64>,
    /// Power, W.
    pub power: Option<f64>,
    /// Cadence, rpm.
    pub cadence: Option<f64>,
    /// Heart rate, beats per minute.
    pub heart_rate: Option<f64>,
    /// Course over ground from the receiver's Doppler velocity, rad from
    /// north towards east; when a ride has it, the curvature comes from it
    /// rather than from the positions (see `clothoid::CourseCurvature`).
    pub course: Option<f64>,
    /// Roll the file itself logs, rad, > 0 leaning right: the logger's own
    /// estimate (its IMU and GNSS), not ground truth; motorsport loggers
    /// (SpeedAngle, VBO `lean-angle`) carry one at integer-degree resolution.
    pub roll_ref: Option<f64>,
}

impl RideRecord {
    /// A record with only time and position.
    pub fn at(t: f64, lat_deg: f64, lon_deg: f64) -> Self {
        RideRecord {
            t,
            lat_deg,
            lon_deg,
            alt: None,
            speed: None,
            distance: None,
            power: None,
            cadence: None,
            heart_rate: None,
            course: None,
            roll_ref: None,
        }
    }
}

/// Something the reader or the cleaner changed or noticed in a ride.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Repair {
    /// Records without a position fix (no lat/lon) were skipped.
    NoFix {
        /// How many.
        count: usize,
    },
    /// Fixes at exactly lat = lon = 0 (a receiver's "no fix" placeholder) were dropped.
    ZeroFix {
        /// How many.
        count: usize,
    },
    /// Fixes with a non-finite or out-of-range coordinate were dropped.
    InvalidFix {
        /// How many.
        count: usize,
    },
    /// Records repeating an earlier timestamp were dropped (the first one kept).
    DuplicateTime {
        /// How many.
        count: usize,
        /// Time of the first duplicate, s.
        first_t: f64,
    },
    /// Records whose time went backwards were dropped.
    TimeWentBack {
        /// How many.
        count: usize,
        /// Time of the first such record, s.
        first_t: f64,
    },
    /// A gap in the fixes while the rider moved (GPS dropout), or a jump
    /// of the position after which the track goes on from the new place.
    Dropout {
        /// Time of the last fix before the gap, s.
        t: f64,
        /// Gap length, s.
        duration: f64,
        /// Straight-line distance covered during the gap, m.
        distance: f64,
    },
    /// A gap in the fixes while the rider stood still (auto-pause or a stop).
    Pause {
        /// Time of the last fix before the pause, s.
        t: f64,
        /// Pause length, s.
        duration: f64,
    },
    /// A receiver holding its last fix: repeats of one position while the
    /// logged speed says the vehicle moved were dropped.
    StaleFix {
        /// How many.
        count: usize,
        /// Time of the first, s.
        first_t: f64,
    },
    /// Fixes off the track and back (faster than any vehicle, or off the
    /// neighbours' chord by more than any acceleration explains) were dropped.
    PositionJump {
        /// How many.
        count: usize,
        /// Time of the first, s.
        first_t: f64,
    },
    /// Altitudes jumping faster than any climb and back were set to none.
    AltitudeSpike {
        /// How many.
        count: usize,
        /// Time of the first, s.
        first_t: f64,
    },
    /// The logged speed disagrees with the speed between the fixes by a
    /// constant factor (a unit mislabelled: mph written as km/h, say): the
    /// logged speed was set aside and the fixes' own speed used.
    SpeedMismatch {
        /// Median of logged speed over the fixes' speed.
        ratio: f64,
        /// Fix pairs compared.
        pairs: usize,
    },
    /// The file broke off; the records before the break were kept.
    Truncated {
        /// Byte offset of the break.
        offset: usize,
        /// Records decoded before it.
        records_kept: usize,
        /// What the decoder said.
        reason: String,
    },
    /// The file's checksum did not match; its records were still decoded.
    BadChecksum {
        /// Checksum stored in the file.
        stored: u16,
        /// Checksum computed from the data.
        computed: u16,
    },
}

impl std::fmt::Display for Repair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Repair::NoFix { count } => write!(f, "skipped {count} records without a position fix"),
            Repair::ZeroFix { count } => write!(f, "dropped {count} fixes at lat = lon = 0"),
            Repair::InvalidFix { count } => {
                write!(f, "dropped {count} fixes with an invalid coordinate")
            }
            Repair::DuplicateTime { count, first_t } => write!(
                f,
                "dropped {count} records repeating a timestamp (first at t = {first_t} s)"
            ),
            Repair::TimeWentBack { count, first_t } => write!(
                f,
                "dropped {count} records whose time went backwards (first at t = {first_t} s)"
            ),
            Repair::Dropout { t, duration, distance } => write!(
                f,
                "GPS dropout at t = {t} s: no fix for {duration} s while moving {distance:.0} m"
            ),
            Repair::Pause { t, duration } => write!(f, "pause at t = {t} s for {duration} s"),
            Repair::StaleFix { count, first_t } => write!(
                f,
                "dropped {count} repeats of a held fix while the logged speed said moving (first at t = {first_t} s)"
            ),
            Repair::PositionJump { count, first_t } => write!(
                f,
                "dropped {count} fixes off the track and back (first at t = {first_t} s)"
            ),
            Repair::SpeedMismatch { ratio, pairs } => write!(
                f,
                "the logged speed is {ratio:.3} times the speed between the fixes (median of {pairs} pairs): a wrong unit; logged speed ignored, the fixes' speed used"
            ),
            Repair::AltitudeSpike { count, first_t } => write!(
                f,
                "cleared {count} altitude spikes (first at t = {first_t} s)"
            ),
            Repair::Truncated { offset, records_kept, reason } => write!(
                f,
                "file breaks off at byte {offset} ({reason}); kept the {records_kept} records before it"
            ),
            Repair::BadChecksum { stored, computed } => write!(
                f,
                "checksum mismatch (stored {stored:#06x}, computed {computed:#06x}); records kept"
            ),
        }
    }
}

/// Fixes closer than this in both latitude and longitude (degrees, about
/// 1 cm) count as the same position.
const STILL_DEG: f64 = 1e-7;

/// A ride: its cleaned fixes in time order and what was repaired on the way.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Ride {
    /// Where it came from (file path or a label).
    pub source: String,
    /// Fixes, strictly increasing in `t`, first at `t = 0`.
    pub records: Vec<RideRecord>,
    /// The first fix's time in the file's own clock, s: `records[i].t +
    /// time_origin` is the time stamp the file gave (seconds since the UNIX
    /// epoch for FIT, GPX and TCX; the log's `t` for canonical CSV).
    pub time_origin: f64,
    /// Every repair, in the order they were made.
    pub repairs: Vec<Repair>,
}

impl Ride {
    /// The receiver's course at every record, rad (NaN where not logged),
    /// as [`crate::ocp::pipeline::Courses`] takes it.
    pub fn courses(&self) -> Vec<f64> {
        self.records
            .iter()
            .map(|r| r.course.unwrap_or(f64::NAN))
            .collect()
    }

    /// Clean raw records (any time origin) with the default [`CleanConfig`]
    /// into a ride; `repairs` are those the reader already made.
    pub fn from_records(
        source: impl Into<String>,
        raw: Vec<RideRecord>,
        repairs: Vec<Repair>,
    ) -> Result<Ride, RideError> {
        let source = source.into();
        let (records, mut more, time_origin) = clean_with_origin(raw, &CleanConfig::default());
        if records.len() < 2 {
            return Err(RideError::TooFewFixes {
                file: PathBuf::from(&source),
                count: records.len(),
            });
        }
        // A receiver that never got a fix, or a file of a stationary trainer
        // session, repeats one position: no track to fit or lean to find.
        let first = &records[0];
        let same = |r: &RideRecord| {
            (r.lat_deg - first.lat_deg).abs() < STILL_DEG
                && (r.lon_deg - first.lon_deg).abs() < STILL_DEG
        };
        if records.iter().all(same) {
            return Err(RideError::NoMovement {
                file: PathBuf::from(&source),
                count: records.len(),
                duration: records.last().map_or(0.0, |r| r.t),
            });
        }
        let mut all = repairs;
        all.append(&mut more);
        Ok(Ride {
            source,
            records,
            time_origin,
            repairs: all,
        })
    }
}

/// Why a ride file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum RideError {
    /// The file could not be opened or read.
    #[error("{}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// Neither the extension nor the first bytes name a known format.
    #[error("{}: unknown ride format (expected .fit, .gpx, .tcx, .csv, .sa or .vbo)", file.display())]
    UnknownFormat {
        /// The file.
        file: PathBuf,
    },
    /// A FIT file that cannot be decoded (bad header, or broken before any fix).
    #[error("{}: corrupt FIT file at byte {offset} after {records} records: {reason}", file.display())]
    Fit {
        /// The file.
        file: PathBuf,
        /// Byte offset where decoding failed.
        offset: usize,
        /// Data records decoded before the failure.
        records: usize,
        /// What the decoder said.
        reason: String,
    },
    /// A GPX, TCX, CSV, SA or VBO file that does not parse.
    #[error("{}: {reason}", file.display())]
    Parse {
        /// The file.
        file: PathBuf,
        /// What was wrong, with a line or record number where known.
        reason: String,
    },
    /// Fewer than two usable fixes remain.
    #[error("{}: only {count} usable position fixes (need at least 2); was the GPS on? `leanest inspect` lists what the file holds and every record dropped", file.display())]
    TooFewFixes {
        /// The file.
        file: PathBuf,
        /// How many remained.
        count: usize,
    },
    /// Every fix is at the same position (GPS without a fix, or an indoor
    /// trainer session).
    #[error("{}: all {count} fixes over {duration:.0} s are at one position: the ride never moves (GPS stuck or an indoor session); nothing to estimate", file.display())]
    NoMovement {
        /// The file.
        file: PathBuf,
        /// How many fixes.
        count: usize,
        /// Their time span, s.
        duration: f64,
    },
}

/// File formats [`read_ride`] knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Garmin/ANT FIT.
    Fit,
    /// GPX 1.0/1.1.
    Gpx,
    /// Garmin Training Center XML.
    Tcx,
    /// Canonical leanest CSV log with `lat`/`lon` columns.
    Csv,
    /// SpeedAngle logger trace (`.sa`).
    Sa,
    /// Racelogic VBOX text (`.vbo`, also written by RaceChrono).
    Vbo,
}

/// The format of `bytes` from its magic bytes, else from the extension of `path`.
pub fn detect_format(path: &Path, bytes: &[u8]) -> Option<Format> {
    if bytes.len() >= 12 && &bytes[8..12] == b".FIT" {
        return Some(Format::Fit);
    }
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(4096)]);
    if head.contains("<gpx") {
        return Some(Format::Gpx);
    }
    if head.contains("<TrainingCenterDatabase") {
        return Some(Format::Tcx);
    }
    if head.starts_with("; GMOS Trace") || head.contains("<trace") {
        return Some(Format::Sa);
    }
    // The [data] section may start past the first 4 kB (long headers).
    if head.contains("[header]") && bytes.windows(6).any(|w| w == b"[data]") {
        return Some(Format::Vbo);
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("fit") => Some(Format::Fit),
        Some("gpx") => Some(Format::Gpx),
        Some("tcx") => Some(Format::Tcx),
        Some("csv") => Some(Format::Csv),
        Some("sa") => Some(Format::Sa),
        Some("vbo") => Some(Format::Vbo),
        _ => None,
    }
}

/// Read and clean a ride file of any known format.
pub fn read_ride(path: impl AsRef<Path>) -> Result<Ride, RideError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| RideError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    read_ride_bytes(path, &bytes)
}

/// Read and clean a ride held in memory; `path` names it in errors and its
/// extension decides the format when the bytes do not (CSV).
pub fn read_ride_bytes(path: impl AsRef<Path>, bytes: &[u8]) -> Result<Ride, RideError> {
    let path = path.as_ref();
    let (raw, repairs) = match detect_format(path, bytes) {
        Some(Format::Fit) => fit::read(path, bytes)?,
        Some(Format::Gpx) => gpx_file::read(path, bytes)?,
        Some(Format::Tcx) => tcx::read(path, bytes)?,
        Some(Format::Csv) => csv_log::read(path, bytes)?,
        Some(Format::Sa) => sa::read(path, bytes)?,
        Some(Format::Vbo) => vbo::read(path, bytes)?,
        None => {
            return Err(RideError::UnknownFormat {
                file: path.to_path_buf(),
            })
        }
    };
    Ride::from_records(path.display().to_string(), raw, repairs)
}

/// Seconds since the Unix epoch of an ISO-8601 / RFC 3339 UTC time
/// `YYYY-MM-DDTHH:MM:SS[.fff][Z|+hh:mm]` (GPX and TCX timestamps).
pub(crate) fn parse_iso_time(text: &str) -> Option<f64> {
    let s = text.trim();
    let num = |a: usize, b: usize| s.get(a..b)?.parse::<i64>().ok();
    let (y, mo, d) = (num(0, 4)?, num(5, 7)?, num(8, 10)?);
    let (h, mi) = (num(11, 13)?, num(14, 16)?);
    let rest = s.get(17..)?;
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(rest.len());
    let sec: f64 = rest[..end].parse().ok()?;
    let tz = &rest[end..];
    let offset = match tz {
        "" | "Z" => 0,
        _ => {
            let sign = if tz.starts_with('-') { -1 } else { 1 };
            let hh: i64 = tz.get(1..3)?.parse().ok()?;
            let mm: i64 = tz.get(4..6).and_then(|m| m.parse().ok()).unwrap_or(0);
            sign * (hh * 3600 + mm * 60)
        }
    };
    if !(1..=12).contains(&mo) || !(1..=31).contains(&d) {
        return None;
    }
    // Days from the civil date (proleptic Gregorian), Howard Hinnant's formula.
    let yy = if mo <= 2 { y - 1 } else { y };
    let era = yy.div_euclid(400);
    let yoe = yy - era * 400;
    let mp = (mo + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Some((days * 86_400 + h * 3600 + mi * 60 - offset) as f64 + sec)
}

#[cfg(test)]
mod tests {
    use super::parse_iso_time;

    #[test]
    fn iso_times() {
        assert_eq!(parse_iso_time("1970-01-01T00:00:00Z"), Some(0.0));
        // 2008-12-28T16:13:27Z = 1230480807 (date -d ... +%s).
        assert_eq!(
            parse_iso_time("2008-12-28T16:13:27Z"),
            Some(1_230_480_807.0)
        );
        assert_eq!(
            parse_iso_time("2008-12-28T17:13:27.5+01:00"),
            Some(1_230_480_807.5)
        );
        assert_eq!(parse_iso_time("garbage"), None);
    }
}
