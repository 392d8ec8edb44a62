//! A FIT file's record messages exported as CSV (python-fitparse and FIT
//! SDK style dumps): `timestamp`, `position_lat`, `position_long`, and
//! optionally `altitude` (or `enhanced_altitude`), `speed` (or
//! `enhanced_speed`), `distance`, `power`, `cadence`, `heart_rate`.
//!
//! Positions are FIT semicircles (`deg = sc * 180 / 2^31`) when the median
//! magnitude of the latitudes is above 90 (degrees cannot be), else
//! degrees: a semicircle count under 90 is a point within 4e-6 deg of the
//! equator, and one corrupt row cannot flip the whole file (it fails the
//! cleaner's range check instead). Times are UNIX seconds (a plain number;
//! FIT's own 1989 epoch is not assumed), ISO 8601, or the
//! `Date.toString()` form such dumps print (`Sun Sep 25 06:00:22 PDT
//! 2011`) with an unambiguous zone abbreviation from a short table (`CST`
//! and `BST`, which name two zones each, are refused); any other zone is an
//! error naming the row, never a guess.

use super::csv_log::number;
use super::{parse_iso_time, Repair, RideError, RideRecord};
use std::path::Path;

/// FIT semicircles to degrees.
const SEMI: f64 = 180.0 / 2_147_483_648.0;

/// True when `header` names this layout (and not the canonical one).
pub(super) fn matches(header: &csv::StringRecord) -> bool {
    let has = |n: &str| header.iter().any(|h| h == n);
    has("timestamp") && has("position_lat") && has("position_long")
}

/// UTC offset, hours, of the zone abbreviations such dumps print.
fn zone_offset(abbr: &str) -> Option<f64> {
    Some(match abbr {
        "UTC" | "GMT" | "Z" | "WET" => 0.0,
        "CET" | "WEST" => 1.0,
        "CEST" | "EET" => 2.0,
        "EEST" | "MSK" => 3.0,
        "EDT" => -4.0,
        "EST" | "CDT" => -5.0,
        "MDT" => -6.0,
        "MST" | "PDT" => -7.0,
        "PST" => -8.0,
        "JST" => 9.0,
        "AEST" => 10.0,
        "AEDT" => 11.0,
        _ => return None,
    })
}

/// Seconds since the Unix epoch of `Sun Sep 25 06:00:22 PDT 2011`.
fn parse_date_string(text: &str) -> Option<f64> {
    let f: Vec<&str> = text.split_whitespace().collect();
    let [_, month, day, hms, zone, year] = f.as_slice() else {
        return None;
    };
    const MONTHS: [&str; 12] = [
        "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
    ];
    let mo = MONTHS.iter().position(|m| m == month)? + 1;
    let day: u32 = day.parse().ok()?;
    let year: i32 = year.parse().ok()?;
    let iso = format!("{year:04}-{mo:02}-{day:02}T{hms}Z");
    let offset = zone_offset(zone)?;
    Some(parse_iso_time(&iso)? - offset * 3600.0)
}

fn parse_time(cell: &str) -> Option<f64> {
    cell.parse::<f64>()
        .ok()
        .or_else(|| parse_iso_time(cell))
        .or_else(|| parse_date_string(cell))
}

/// Parse the rows of a record-message CSV whose header `head` the caller
/// has read from `rd`. Rows without a position are counted and reported as
/// [`Repair::NoFix`].
pub(super) fn read(
    path: &Path,
    mut rd: csv::Reader<&[u8]>,
    head: &csv::StringRecord,
) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
    let perr = |reason: String| RideError::Parse {
        file: path.to_path_buf(),
        reason,
    };
    let col = |name: &str| head.iter().position(|h| h == name);
    let (Some(it), Some(ilat), Some(ilon)) =
        (col("timestamp"), col("position_lat"), col("position_long"))
    else {
        return Err(perr(
            "CSV needs columns timestamp, position_lat and position_long".into(),
        ));
    };
    let (ialt_e, ialt) = (col("enhanced_altitude"), col("altitude"));
    let (ispeed_e, ispeed) = (col("enhanced_speed"), col("speed"));
    let (idist, ipow, icad, ihr) = (
        col("distance"),
        col("power"),
        col("cadence"),
        col("heart_rate"),
    );
    let mut rows = Vec::new();
    let mut no_fix = 0;
    for (row, rec) in rd.records().enumerate() {
        let line = row + 2;
        let rec = rec.map_err(|e| perr(format!("CSV row {line}: {e}")))?;
        let get = |i: Option<usize>| number(path, head, &rec, i, line);
        let cell = rec.get(it).unwrap_or("");
        let t = parse_time(cell).ok_or_else(|| {
            perr(format!(
                "CSV row {line}, column timestamp: '{cell}' is not a time (seconds, ISO 8601, or 'Sun Sep 25 06:00:22 PDT 2011' with a known zone)"
            ))
        })?;
        let (Some(lat), Some(lon)) = (get(Some(ilat))?, get(Some(ilon))?) else {
            no_fix += 1;
            continue;
        };
        let mut r = RideRecord::at(t, lat, lon);
        // Per row, as the FIT reader does: an enhanced field left blank
        // falls back to the plain one.
        r.alt = get(ialt_e)?.or(get(ialt)?);
        r.speed = get(ispeed_e)?.or(get(ispeed)?);
        r.distance = get(idist)?;
        r.power = get(ipow)?;
        r.cadence = get(icad)?;
        r.heart_rate = get(ihr)?;
        rows.push(r);
    }
    let mut lat_mag: Vec<f64> = rows.iter().map(|r| r.lat_deg.abs()).collect();
    lat_mag.sort_by(f64::total_cmp);
    let semicircles = lat_mag.get(lat_mag.len() / 2).is_some_and(|m| *m > 90.0);
    if semicircles {
        for r in &mut rows {
            r.lat_deg *= SEMI;
            r.lon_deg *= SEMI;
        }
    }
    let repairs = if no_fix > 0 {
        vec![Repair::NoFix { count: no_fix }]
    } else {
        Vec::new()
    };
    Ok((rows, repairs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn java_date_strings() {
        // 2011-09-25 06:00:22 PDT = 13:00:22 UTC = 1316955622 (date -d ... +%s).
        assert_eq!(
            parse_date_string("Sun Sep 25 06:00:22 PDT 2011"),
            Some(1_316_955_622.0)
        );
        assert_eq!(
            parse_date_string("Sun Sep 25 13:00:22 UTC 2011"),
            Some(1_316_955_622.0)
        );
        assert_eq!(parse_date_string("Sun Sep 25 06:00:22 XYZ 2011"), None);
        // Two zones each: refused, not guessed.
        assert_eq!(parse_date_string("Sun Sep 25 06:00:22 CST 2011"), None);
        assert_eq!(parse_time("12.5"), Some(12.5));
    }

    #[test]
    fn semicircles_and_missing_fixes() {
        let text = "timestamp,position_lat,position_long,speed\n\
                    0,521521093,-946874053,5.9\n\
                    1,,,6.0\n\
                    2,521520850,-946875435,6.1\n";
        let (rows, rep) = super::super::csv_log::read(Path::new("x.csv"), text.as_bytes()).unwrap();
        assert_eq!(rows.len(), 2);
        assert!((rows[0].lat_deg - 521_521_093.0 * SEMI).abs() < 1e-12);
        assert_eq!(rep, vec![Repair::NoFix { count: 1 }]);
        // One corrupt row does not turn a degree file into semicircles.
        let deg = "timestamp,position_lat,position_long\n0,52.1,-94.6\n1,52.2,-94.7\n2,1e9,-94.8\n";
        let (rows, _) = super::super::csv_log::read(Path::new("x.csv"), deg.as_bytes()).unwrap();
        assert_eq!(rows[0].lat_deg, 52.1);
        let bad = "timestamp,position_lat,position_long\nyesterday,1,2\n";
        let e = super::super::csv_log::read(Path::new("x.csv"), bad.as_bytes()).unwrap_err();
        assert!(e.to_string().contains("row 2, column timestamp"), "{e}");
    }
}
