//! The report's laps: crossings of the start/finish line (from the track
//! plan, else one found across the track, see [`crate::laps::auto_line`]),
//! and a table per lap of its time, the gap to the best, the largest lean
//! each side, the largest lateral acceleration and the lowest speed.

use super::rows::{channel, main_log, roll_any};
use super::{esc, ReportInput};
use crate::laps::{auto_line, crossings, default_min_away, laps, line_on, Lap, Line};
use leanest_core::geodesy::{Geodetic, LocalNed};
use leanest_core::G;
use std::fmt::Write;

/// Half width of a line found from the track, m: a circuit's width plus
/// GPS error either side.
const AUTO_HALF_WIDTH: f64 = 15.0;

/// The main log's rows on a local plane (east, north; NaN without a fix).
pub(super) struct Plane {
    /// East, m.
    pub x: Vec<f64>,
    /// North, m.
    pub y: Vec<f64>,
    /// The plane's origin (the first fix), when positions are geodetic.
    pub ned: Option<LocalNed>,
}

/// `v` with its rows between two finite ones filled linearly in `t` (a
/// log whose fixes come at a slower rate than its rows); the ends stay NaN.
/// A straight line at a constant speed between fixes is also what the lap
/// crossings assume, so filling changes no lap time.
fn fill_gaps(t: &[f64], v: &mut [f64]) {
    let mut last: Option<usize> = None;
    for i in 0..v.len() {
        if !v[i].is_finite() {
            continue;
        }
        if let Some(j) = last.filter(|&j| j + 1 < i) {
            for k in j + 1..i {
                v[k] = v[j] + (v[i] - v[j]) * (t[k] - t[j]) / (t[i] - t[j]);
            }
        }
        last = Some(i);
    }
}

/// The track of the report on its main rows: a simulated ride's
/// `pos_e_ref`/`pos_n_ref`, else lat/lon; rows between fixes filled.
pub(super) fn plane(input: &ReportInput) -> Option<Plane> {
    let (_, t) = main_log(input)?;
    let mut p = plane_raw(input)?;
    fill_gaps(t, &mut p.x);
    fill_gaps(t, &mut p.y);
    Some(p)
}

fn plane_raw(input: &ReportInput) -> Option<Plane> {
    // A simulated ride's true path is at every row; its GNSS fixes are not.
    // (Without lat/lon there is no plane origin, so no track-plan laps.)
    if input.start_line.is_none() {
        if let (Some(e), Some(n)) = (channel(input, "pos_e_ref"), channel(input, "pos_n_ref")) {
            return Some(Plane {
                x: e,
                y: n,
                ned: None,
            });
        }
    }
    if let (Some(lat), Some(lon)) = (channel(input, "lat"), channel(input, "lon")) {
        let first = (0..lat.len()).find(|&i| lat[i].is_finite() && lon[i].is_finite())?;
        let ned = LocalNed::new(Geodetic {
            lat_deg: lat[first],
            lon_deg: lon[first],
            alt: 0.0,
        });
        let (mut x, mut y) = (Vec::with_capacity(lat.len()), Vec::with_capacity(lat.len()));
        for (&la, &lo) in lat.iter().zip(&lon) {
            if la.is_finite() && lo.is_finite() {
                let p = ned.to_ned(Geodetic {
                    lat_deg: la,
                    lon_deg: lo,
                    alt: 0.0,
                });
                x.push(p.e);
                y.push(p.n);
            } else {
                x.push(f64::NAN);
                y.push(f64::NAN);
            }
        }
        return Some(Plane {
            x,
            y,
            ned: Some(ned),
        });
    }
    let (e, n) = (channel(input, "pos_e_ref")?, channel(input, "pos_n_ref")?);
    Some(Plane {
        x: e,
        y: n,
        ned: None,
    })
}

/// Laps of the report, with the line they were timed on and where it
/// came from ("track plan" or "found from the track").
pub(super) fn find_laps(input: &ReportInput, p: &Plane) -> Option<(Vec<Lap>, Line, &'static str)> {
    let (_, t) = main_log(input)?;
    let (line, how) = match (input.start_line, &p.ned) {
        (Some((a, b)), Some(ned)) => (line_on(ned, a, b), "track plan"),
        _ => {
            let speed = channel(input, "speed")
                .or_else(|| channel(input, "speed_ref"))
                .or_else(|| channel(input, "gnss_speed"))?;
            (
                auto_line(&p.x, &p.y, &speed, AUTO_HALF_WIDTH)?,
                "found from the track",
            )
        }
    };
    let c = crossings(t, &p.x, &p.y, &line, default_min_away(&line));
    let l = laps(&c);
    // One lap from a found line is any loop ridden once: not a circuit.
    let enough = if how == "track plan" { 1 } else { 2 };
    (l.len() >= enough).then_some((l, line, how))
}

/// Largest of `f(v)` over the rows of `t` in `[a, b]`.
fn extreme(t: &[f64], v: &[f64], a: f64, b: f64, f: impl Fn(f64) -> f64) -> Option<f64> {
    t.iter()
        .zip(v)
        .filter(|(&ti, &vi)| ti >= a && ti <= b && vi.is_finite())
        .map(|(_, &vi)| f(vi))
        .reduce(f64::max)
}

/// The per-lap table.
pub(super) fn lap_section(input: &ReportInput, l: &[Lap], how: &str, out: &mut String) {
    let Some((_, t)) = main_log(input) else {
        return;
    };
    let roll = roll_any(input);
    let acc = channel(input, "acc_lat");
    let speed = channel(input, "speed").or_else(|| channel(input, "speed_ref"));
    let best = l.iter().map(Lap::time).fold(f64::INFINITY, f64::min);
    let _ = write!(
        out,
        "<h2>Laps</h2><p class=\"note\">{} laps timed on the start/finish line ({}), crossings interpolated between fixes; best {}. Click a row to show that lap.</p>\
<div class=\"scroll\"><table id=\"laps\"><tr><th>lap</th><th>start [s]</th><th>time</th><th>gap [s]</th><th>max lean left [deg]</th><th>max lean right [deg]</th><th>max |acc_lat| [g]</th><th>min speed [km/h]</th><th>max speed [km/h]</th></tr>",
        l.len(),
        esc(how),
        clock(best)
    );
    let f = |v: Option<f64>, scale: f64| v.map_or("-".to_string(), |x| format!("{:.1}", x * scale));
    for (i, lap) in l.iter().enumerate() {
        let (a, b) = (lap.start, lap.end);
        let r = |sign: f64| {
            roll.as_ref()
                .and_then(|r| extreme(t, r, a, b, |v| sign * v))
                .filter(|v| *v > 0.0)
        };
        let acc_max = acc.as_ref().and_then(|c| extreme(t, c, a, b, f64::abs));
        let smin = speed
            .as_ref()
            .and_then(|c| extreme(t, c, a, b, |v| -v))
            .map(|v| -v);
        let smax = speed.as_ref().and_then(|c| extreme(t, c, a, b, |v| v));
        let is_best = lap.time() == best;
        let _ = write!(
            out,
            "<tr class=\"jump{}\" data-t0=\"{a}\" data-t1=\"{b}\"><td>{}</td><td>{a:.1}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            if is_best { " best" } else { "" },
            i + 1,
            clock(lap.time()),
            if is_best { "best".to_string() } else { format!("+{:.2}", lap.time() - best) },
            f(r(-1.0), 1f64.to_degrees()),
            f(r(1.0), 1f64.to_degrees()),
            acc_max.map_or("-".to_string(), |v| format!("{:.2}", v / G)),
            f(smin, 3.6),
            f(smax, 3.6),
        );
    }
    out.push_str("</table></div>");
}

/// `M:SS.ss`, as a lap timer shows it.
pub(super) fn clock(s: f64) -> String {
    // Round to the hundredth first, so 59.996 s shows as 1:00.00.
    let cs = (s * 100.0).round() as i64;
    format!("{}:{:02}.{:02}", cs / 6000, (cs % 6000) / 100, cs % 100)
}

#[cfg(test)]
mod tests {
    use super::{clock, fill_gaps};

    #[test]
    fn gaps_between_fixes_are_filled_linearly_in_time() {
        let t = [0.0, 1.0, 3.0, 4.0, 5.0];
        let mut v = [f64::NAN, 2.0, f64::NAN, 8.0, f64::NAN];
        fill_gaps(&t, &mut v);
        assert_eq!(v[2], 6.0);
        assert!(v[0].is_nan() && v[4].is_nan());
    }

    #[test]
    fn lap_clock() {
        assert_eq!(clock(92.006), "1:32.01");
        assert_eq!(clock(59.994), "0:59.99");
        assert_eq!(clock(59.996), "1:00.00");
        assert_eq!(clock(3.5), "0:03.50");
    }
}
