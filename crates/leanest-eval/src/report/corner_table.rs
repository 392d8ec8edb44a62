//! The corner catalogue: corners found from the lean ([`find_corners`]),
//! numbered, each row clickable (the plots jump to it) and each number
//! drawn on the map. On a circuit the same bend of every lap gets the same
//! number (its apex within [`SAME_TURN`] m of the first lap's), so a turn
//! can be compared lap by lap against the best lap.

use super::lap_table::Plane;
use super::rows::{channel, main_log};
use super::{find_corners, Corner, ReportInput};
use crate::laps::Lap;
use leanest_core::G;
use std::fmt::Write;

/// |roll| a corner must exceed, rad (10 deg: above a rider's weaving).
pub const CORNER_THRESHOLD_DEG: f64 = 10.0;
/// Shortest corner, s.
const MIN_CORNER: f64 = 1.0;
/// Apexes closer than this are the same turn of the circuit, m: a bend's
/// apex moves by a few metres between laps; two bends are further apart.
const SAME_TURN: f64 = 40.0;

/// One corner of the catalogue.
pub(super) struct Entry {
    /// Its number (a turn's number on a circuit).
    pub number: usize,
    /// Lap it is in (1-based), if laps were found.
    pub lap: Option<usize>,
    /// The corner.
    pub corner: Corner,
    /// Apex position on the plane (east, north), m.
    pub at: Option<(f64, f64)>,
    /// Largest friction use `sqrt((ax/mu_x)^2 + (ay/mu_y)^2) / g` in it.
    pub friction: Option<f64>,
}

/// The corners of the report, numbered.
pub(super) fn catalogue(input: &ReportInput, plane: Option<&Plane>, laps: &[Lap]) -> Vec<Entry> {
    let Some((log, t)) = main_log(input) else {
        return Vec::new();
    };
    let roll = if log.has("roll") { "roll" } else { "roll_ref" };
    let corners = find_corners(log, t, roll, CORNER_THRESHOLD_DEG.to_radians(), MIN_CORNER);
    let (long, lat) = (channel(input, "acc_long"), channel(input, "acc_lat"));
    let (mx, my) = input.mu;
    let mut turns: Vec<(f64, f64)> = Vec::new();
    let mut out = Vec::new();
    for (k, c) in corners.into_iter().enumerate() {
        let i = c.peak_index;
        let at = plane
            .map(|p| (p.x[i], p.y[i]))
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let lap = laps
            .iter()
            .position(|l| t[i] >= l.start && t[i] < l.end)
            .map(|n| n + 1);
        let number = match (at, laps.is_empty()) {
            (Some(p), false) => {
                match turns
                    .iter()
                    .position(|q| (q.0 - p.0).hypot(q.1 - p.1) < SAME_TURN)
                {
                    Some(n) => n + 1,
                    None => {
                        turns.push(p);
                        turns.len()
                    }
                }
            }
            _ => k + 1,
        };
        let friction = match (&long, &lat) {
            (Some(ax), Some(ay)) if mx > 0.0 && my > 0.0 => t
                .iter()
                .enumerate()
                .filter(|(_, &ti)| ti >= c.start && ti <= c.end)
                .map(|(j, _)| (ax[j] / mx).hypot(ay[j] / my) / G)
                .filter(|v| v.is_finite())
                .reduce(f64::max),
            _ => None,
        };
        out.push(Entry {
            number,
            lap,
            corner: c,
            at,
            friction,
        });
    }
    out
}

/// The corner table; on a circuit with laps, also the apex speed against
/// the best lap's at the same turn.
pub(super) fn corner_section(entries: &[Entry], laps: &[Lap], out: &mut String) {
    if entries.is_empty() {
        return;
    }
    let best = laps
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.time().total_cmp(&b.1.time()))
        .map(|(i, _)| i + 1);
    let best_apex = |number: usize| {
        entries
            .iter()
            .find(|e| e.number == number && e.lap == best && best.is_some())
            .and_then(|e| e.corner.min_speed)
    };
    let with_laps = !laps.is_empty();
    let _ = write!(
        out,
        "<h2>Corners</h2><p class=\"note\">|roll| above {CORNER_THRESHOLD_DEG} deg for at least {MIN_CORNER} s; numbered on the map{}. Click a row or a number to show it on the plots.</p><div class=\"scroll\"><table id=\"corners\"><tr><th>#</th>{}<th>start [s]</th><th>duration [s]</th><th>side</th><th>entry [km/h]</th><th>apex (min) [km/h]</th><th>exit [km/h]</th><th>max lean [deg]</th><th>max |acc_lat| [g]</th><th>friction use</th>{}</tr>",
        if with_laps { ", the same number for the same turn on every lap" } else { "" },
        if with_laps { "<th>lap</th>" } else { "" },
        if with_laps { "<th>apex vs best lap [km/h]</th>" } else { "" },
    );
    let f = |v: Option<f64>, scale: f64, digits: usize| {
        v.map_or("-".to_string(), |x| format!("{:.*}", digits, x * scale))
    };
    for e in entries {
        let c = &e.corner;
        let lap_cell = if with_laps {
            format!(
                "<td>{}</td>",
                e.lap.map_or("-".to_string(), |l| l.to_string())
            )
        } else {
            String::new()
        };
        let vs_best = if with_laps {
            let d = match (c.min_speed, best_apex(e.number)) {
                (Some(a), Some(b)) if e.lap.is_some() && e.lap != best => {
                    format!("{:+.1}", 3.6 * (a - b))
                }
                (Some(_), Some(_)) if e.lap.is_some() => "best lap".to_string(),
                _ => "-".to_string(),
            };
            format!("<td>{d}</td>")
        } else {
            String::new()
        };
        let _ = write!(
            out,
            "<tr class=\"jump\" data-t0=\"{}\" data-t1=\"{}\" data-corner=\"{}\"><td>{}</td>{lap_cell}<td>{:.1}</td><td>{:.1}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1}</td><td>{}</td><td>{}</td>{vs_best}</tr>",
            c.start,
            c.end,
            e.number,
            e.number,
            c.start,
            c.end - c.start,
            if c.peak_roll > 0.0 { "right" } else { "left" },
            f(c.entry_speed, 3.6, 1),
            f(c.min_speed, 3.6, 1),
            f(c.exit_speed, 3.6, 1),
            c.peak_roll.abs().to_degrees(),
            f(c.max_acc_lat, 1.0 / G, 2),
            f(e.friction, 1.0, 2),
        );
    }
    out.push_str("</table></div>");
}
