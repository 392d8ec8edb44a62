//! Rides: the record type every ride-file reader (`leanest-io`'s `ride`:
//! FIT, GPX, TCX, canonical CSV, SpeedAngle `.sa`, Racelogic `.vbo`)
//! produces, and the cleaning ([`clean`]) with every repair reported,
//! never silent.
//!
//! Time `t` is seconds from the first record that has a position fix; the
//! first fix is also the origin of the local plane ([`crate::plane`]).

mod clean;
mod faults;

pub use clean::{clean, clean_with_origin, CleanConfig};

use std::path::PathBuf;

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
