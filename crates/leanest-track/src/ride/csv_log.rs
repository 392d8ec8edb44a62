//! The canonical leanest CSV log (the simulator's output): a `t` column and
//! `lat`/`lon` columns, empty (or NaN) between GNSS fixes. Optional columns by
//! name: `alt`, `speed` (else `gnss_speed`), `distance`, `power`, `cadence`,
//! `heart_rate`, `course` (rad from north towards east).

use super::{Repair, RideError, RideRecord};
use std::path::Path;

/// Parse `bytes` into raw records and repairs. Rows without a fix are the
/// normal case in a high-rate log and are skipped without a repair.
pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
    let perr = |reason: String| RideError::Parse {
        file: path.to_path_buf(),
        reason,
    };
    let mut rd = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(bytes);
    let head = rd
        .headers()
        .map_err(|e| perr(format!("CSV header: {e}")))?
        .clone();
    let col = |name: &str| head.iter().position(|h| h == name);
    let (Some(it), Some(ilat), Some(ilon)) = (col("t"), col("lat"), col("lon")) else {
        if super::record_csv::matches(&head) {
            return super::record_csv::read(path, bytes);
        }
        return Err(perr(
            "CSV needs columns t, lat and lon (a leanest log), or timestamp, position_lat and position_long (a FIT record dump)".into(),
        ));
    };
    let ialt = col("alt");
    let icourse = col("course");
    let ispeed = col("speed").or(col("gnss_speed"));
    let (idist, ipow, icad, ihr) = (
        col("distance"),
        col("power"),
        col("cadence"),
        col("heart_rate"),
    );
    let mut out = Vec::new();
    for (row, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| perr(format!("CSV row {}: {e}", row + 2)))?;
        let get = |i: Option<usize>| -> Result<Option<f64>, RideError> {
            let Some(cell) = i.and_then(|i| rec.get(i)) else {
                return Ok(None);
            };
            if cell.is_empty() {
                return Ok(None);
            }
            let x: f64 = cell
                .parse()
                .map_err(|_| perr(format!("CSV row {}: '{cell}' is not a number", row + 2)))?;
            Ok(x.is_finite().then_some(x))
        };
        let (Some(t), Some(lat), Some(lon)) = (get(Some(it))?, get(Some(ilat))?, get(Some(ilon))?)
        else {
            continue;
        };
        let mut r = RideRecord::at(t, lat, lon);
        r.alt = get(ialt)?;
        r.speed = get(ispeed)?;
        r.course = get(icourse)?;
        r.distance = get(idist)?;
        r.power = get(ipow)?;
        r.cadence = get(icad)?;
        r.heart_rate = get(ihr)?;
        out.push(r);
    }
    Ok((out, Vec::new()))
}
