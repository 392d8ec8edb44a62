//! The ride's local plane: NED at the first fix (issue item 2). Horizontal
//! positions `[north, east]` feed the clothoid fits; `down` keeps the
//! altitude in the same frame (earth curvature included, so it differs from
//! `-(alt - alt0)` by `d²/(2R)`, 0.8 m at 3.2 km).

use crate::ride::Ride;
use leanest_core::geodesy::{Geodetic, LocalNed};

/// A ride's fixes in the local NED plane of its first fix.
#[derive(Debug, Clone)]
pub struct LocalTrack {
    /// The plane (origin = first fix, at its altitude or 0 m without one).
    pub plane: LocalNed,
    /// `[north, east]` of each fix, m.
    pub points: Vec<[f64; 2]>,
    /// Down coordinate of each fix, m (`None` where the fix has no altitude).
    pub down: Vec<Option<f64>>,
}

/// Map every fix of `ride` to the local plane of its first fix.
pub fn local_track(ride: &Ride) -> LocalTrack {
    let first = ride.records.first();
    let alt0 = first.and_then(|r| r.alt).unwrap_or(0.0);
    let plane = LocalNed::new(Geodetic {
        lat_deg: first.map_or(0.0, |r| r.lat_deg),
        lon_deg: first.map_or(0.0, |r| r.lon_deg),
        alt: alt0,
    });
    let mut points = Vec::with_capacity(ride.records.len());
    let mut down = Vec::with_capacity(ride.records.len());
    for r in &ride.records {
        let p = plane.to_ned(Geodetic {
            lat_deg: r.lat_deg,
            lon_deg: r.lon_deg,
            alt: r.alt.unwrap_or(alt0),
        });
        points.push([p.n, p.e]);
        down.push(r.alt.map(|_| p.d));
    }
    LocalTrack {
        plane,
        points,
        down,
    }
}
