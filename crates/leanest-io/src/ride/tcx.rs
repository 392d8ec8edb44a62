//! TCX (Garmin Training Center XML) through `roxmltree`: every `Trackpoint`
//! in document order, with the optional heart rate, cadence, distance and the
//! `ns3:TPX` extension's `Speed` and `Watts`.

use super::{Repair, RideError, RideRecord};
use std::path::Path;

fn child<'a>(n: roxmltree::Node<'a, 'a>, name: &str) -> Option<roxmltree::Node<'a, 'a>> {
    n.children().find(|c| c.tag_name().name() == name)
}

fn num(n: Option<roxmltree::Node>) -> Option<f64> {
    n?.text()?.trim().parse().ok()
}

/// Parse `bytes` into raw records (time in Unix seconds) and repairs.
pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<(Vec<RideRecord>, Vec<Repair>), RideError> {
    let perr = |reason: String| RideError::Parse {
        file: path.to_path_buf(),
        reason,
    };
    let text = std::str::from_utf8(bytes).map_err(|e| perr(format!("TCX is not UTF-8: {e}")))?;
    let doc = roxmltree::Document::parse(text).map_err(|e| perr(format!("TCX: {e}")))?;
    let (mut out, mut no_fix) = (Vec::new(), 0);
    for tp in doc
        .descendants()
        .filter(|n| n.tag_name().name() == "Trackpoint")
    {
        let t = child(tp, "Time")
            .and_then(|n| n.text())
            .and_then(super::parse_iso_time);
        let pos = child(tp, "Position");
        let lat = num(pos.and_then(|p| child(p, "LatitudeDegrees")));
        let lon = num(pos.and_then(|p| child(p, "LongitudeDegrees")));
        let (Some(t), Some(lat), Some(lon)) = (t, lat, lon) else {
            no_fix += 1;
            continue;
        };
        let mut r = RideRecord::at(t, lat, lon);
        r.alt = num(child(tp, "AltitudeMeters"));
        r.distance = num(child(tp, "DistanceMeters"));
        r.cadence = num(child(tp, "Cadence"));
        r.heart_rate = num(child(tp, "HeartRateBpm").and_then(|h| child(h, "Value")));
        if let Some(tpx) = tp.descendants().find(|n| n.tag_name().name() == "TPX") {
            r.speed = num(child(tpx, "Speed"));
            r.power = num(child(tpx, "Watts"));
        }
        out.push(r);
    }
    let mut repairs = Vec::new();
    if no_fix > 0 {
        repairs.push(Repair::NoFix { count: no_fix });
    }
    Ok((out, repairs))
}
