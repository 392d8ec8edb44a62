//! Ride files: FIT, GPX, TCX, canonical CSV and the motorsport loggers'
//! SpeedAngle `.sa` and Racelogic `.vbo` read into one record type
//! ([`RideRecord`]), then cleaned ([`clean`]) with every repair reported,
//! never silent. The record, ride and repair types and the cleaning live in
//! `leanest_track::ride` (the GPS pipeline consumes them) and are
//! re-exported here.
//!
//! Time `t` is seconds from the first record that has a position fix; the
//! first fix is also the origin of the local plane (`leanest_track::plane`).

mod csv_log;
mod fit;
mod gpx_file;
mod record_csv;
mod sa;
mod sa_plan;
mod tcx;
mod text;
mod vbo;

pub use leanest_track::ride::{
    clean, clean_with_origin, CleanConfig, Repair, Ride, RideError, RideRecord,
};

pub use sa_plan::{read_sa_track_plan, LoggedCrossing, SaTrackPlan, TimingLine};

use std::path::Path;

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
