//! The canonical leanest CSV log (the simulator's output): a `t` column and
//! `lat`/`lon` columns, empty (or NaN) between GNSS fixes. Optional columns by
//! name: `alt`, `speed` (else `gnss_speed`), `distance`, `power`, `cadence`,
//! `heart_rate`, `course` (rad from north towards east).

use super::{Repair, RideError, RideRecord};
use std::path::Path;

/// The number in column `i` of `rec` (file line `line`), `None` when the
/// column is absent, the cell empty or not finite; an error naming file,
/// line and column when the cell is not a number.
pub(super) fn number(
    path: &Path,
    head: &csv::StringRecord,
    rec: &csv::StringRecord,
    i: Option<usize>,
    line: usize,
) -> Result<Option<f64>, RideError> {
    let Some((i, cell)) = i.and_then(|i| Some((i, rec.get(i)?))) else {
        return Ok(None);
    };
    if cell.is_empty() {
        return Ok(None);
    }
    let x: f64 = cell.parse().map_err(|_| RideError::Parse {
        file: path.to_path_buf(),
        reason: format!(
            "CSV row {line}, column {}: '{cell}' is not a number",
            head.get(i).unwrap_or("?")
        ),
    })?;
    Ok(x.is_finite().then_some(x))
}

/// Parse `bytes` into raw records. Rows without a fix are the normal case
/// in a high-rate log and are skipped without a repair. A FIT record dump
/// (see [`super::record_csv`]) is handed on with the header already read.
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
            return super::record_csv::read(path, rd, &head);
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
        let line = row + 2;
        let rec = rec.map_err(|e| perr(format!("CSV row {line}: {e}")))?;
        let get = |i: Option<usize>| number(path, &head, &rec, i, line);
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
