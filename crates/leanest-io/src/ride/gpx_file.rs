//! GPX through the `gpx` crate: every track point of every track and segment
//! in file order (routes and waypoints are not a ride and are ignored).

use super::{Repair, RideError, RideRecord};
use std::path::Path;

/// Parse `bytes` into raw records (time in Unix seconds) and repairs.
pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
    let doc = gpx::read(std::io::Cursor::new(bytes)).map_err(|e| RideError::Parse {
        file: path.to_path_buf(),
        reason: format!("GPX: {e}"),
    })?;
    let mut out = Vec::new();
    let mut untimed = 0;
    for track in &doc.tracks {
        for seg in &track.segments {
            for p in &seg.points {
                let t = p
                    .time
                    .and_then(|t| t.format().ok())
                    .and_then(|s| super::parse_iso_time(&s));
                let Some(t) = t else {
                    untimed += 1;
                    continue;
                };
                let pt = p.point();
                let mut r = RideRecord::at(t, pt.y(), pt.x());
                r.alt = p.elevation;
                r.speed = p.speed;
                out.push(r);
            }
        }
    }
    let mut repairs = Vec::new();
    if untimed > 0 {
        // Without a time a point cannot be placed in the ride.
        repairs.push(Repair::NoFix { count: untimed });
    }
    Ok((out, repairs))
}
