//! Compare: several estimates of the same ride (methods, or riders on the
//! same track) overlaid on the first one.
//!
//! **Alignment by time.** Each input is read on its own clock
//! ([`Log::time_axis`]: `t_log`, the file's clock, where written, else `t`)
//! and its channels are interpolated linearly onto the first input's rows
//! at the same instants (NaN outside its range or across a gap). So every
//! plot row and every corner window means one moment for all inputs, and
//! the first input's rows, corners and map are the frame of the report.
//!
//! **Alignment by distance** ([`super::by_distance`]): for riders or
//! sessions on the same road with different clocks, input k is read at the
//! places input 1 was, by projecting its positions on input 1's track.
//! [`AlignMode::Auto`] takes time when the clock spans overlap by at least
//! [`MOST`] of the shorter one, else distance.
//!
//! **Per-corner differences.** A corner is found on the first input (the
//! catalogue's rows); on the same window `[start, end]` each input gives
//! its max |roll|, its apex (minimum) speed and its max |acc_lat|, and the
//! difference `x_k - x_1` against the first.

use super::by_distance::{self, distance_map, DistanceMap};
use super::corner_table::Entry;
use super::rows::{channel, main_log, resample};
use super::{esc, Overlay, ReportInput};
use crate::laps::Lap;
use leanest_core::G;
use leanest_io::log::Log;
use std::fmt::Write;

/// Line colours of the inputs, in order (the first is the single report's
/// estimate colour); more inputs than colours reuse them.
const PALETTE: [&str; 6] = [
    "#1f5fbf", "#e67e22", "#2e8b57", "#8e44ad", "#c0392b", "#16a085",
];

/// The colour of input `k`.
pub(super) fn colour(k: usize) -> &'static str {
    PALETTE[k % PALETTE.len()]
}

/// The common time span `[max(starts), min(ends)]` of two logs on their
/// own clocks ([`Log::time_axis`]), or `None` when they do not overlap.
pub fn overlap(a: &Log, b: &Log) -> Option<(f64, f64)> {
    let (ta, tb) = (a.time_axis(), b.time_axis());
    let lo = ta.first()?.max(*tb.first()?);
    let hi = ta.last()?.min(*tb.last()?);
    (hi > lo).then_some((lo, hi))
}

/// Share of the shorter clock span two inputs must have in common for
/// [`AlignMode::Auto`] to align them by time ("most of").
pub const MOST: f64 = 0.5;

/// How to line up the inputs of a compare report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AlignMode {
    /// Time when the clocks overlap by at least half (`MOST`) of the
    /// shorter span, else distance.
    #[default]
    Auto,
    /// By clock.
    Time,
    /// By position along input 1's track.
    Distance,
}

/// How one input was lined up with input 1, and why (for the header).
#[derive(Debug, Clone)]
pub enum Alignment {
    /// By clock.
    Time {
        /// Why, for the header.
        why: String,
    },
    /// By position along input 1's track.
    Distance {
        /// Input k's rows at input 1's.
        map: DistanceMap,
        /// Why, for the header.
        why: String,
    },
}

/// Share of the shorter of the two clock spans that they have in common.
fn overlap_share(a: &Log, b: &Log) -> f64 {
    let span = |l: &Log| {
        let t = l.time_axis();
        t.last().zip(t.first()).map_or(0.0, |(z, a)| z - a)
    };
    let shorter = span(a).min(span(b));
    match overlap(a, b) {
        // `overlap` needs `hi > lo`, so both spans are positive here.
        Some((lo, hi)) if shorter > 0.0 => ((hi - lo) / shorter).min(1.0),
        _ => 0.0,
    }
}

/// Line `other` up with `main` as `mode` says. Errors (clocks that do not
/// overlap when asked for time, no positions, not the same road) name
/// both logs.
pub fn choose(main: &Log, other: &Log, mode: AlignMode) -> Result<Alignment, String> {
    let share = overlap_share(main, other);
    let clocks = format!(
        "the clocks overlap {:.0} % of the shorter span",
        100.0 * share
    );
    let by_distance = |why: String| {
        let map = distance_map(main, other)?;
        Ok(Alignment::Distance { map, why })
    };
    match mode {
        AlignMode::Time if share > 0.0 => Ok(Alignment::Time {
            why: format!("asked; {clocks}"),
        }),
        AlignMode::Time => Err(format!(
            "{} and {} do not overlap in time: align them by distance instead",
            main.source(),
            other.source()
        )),
        AlignMode::Distance => by_distance(format!("asked; {clocks}")),
        AlignMode::Auto if share >= MOST => Ok(Alignment::Time {
            why: format!("{clocks} (at least {:.0} %)", 100.0 * MOST),
        }),
        AlignMode::Auto => by_distance(format!("{clocks} (under {:.0} %)", 100.0 * MOST)),
    }
}

impl Alignment {
    /// The header's sentence for this input.
    pub fn describe(&self) -> String {
        match self {
            Alignment::Time { why } => format!(
                "by time ({why}): on its own clock (t_log where written, else t), interpolated onto the rows of input 1"
            ),
            Alignment::Distance { map, why } => {
                let covered = map.at.iter().filter(|x| x.is_some()).count();
                let laps = if map.closed {
                    format!(
                        "; input 1's track is closed: matched in order from where each starts (input k's lap n on input 1's lap n), only input k's first pass over input 1's whole track is compared ({} passes seen)",
                        map.passes
                    )
                } else {
                    String::new()
                };
                format!(
                    "by distance ({why}): its positions ({}) projected on input 1's track, searched forward from the previous match, median distance to the track {:.1} m (at most {:.0}), interpolated in distance onto {covered} of the {} rows of input 1 (the rest are gaps){laps}",
                    map.positions,
                    map.median_residual,
                    by_distance::GATE_M,
                    map.at.len()
                )
            }
        }
    }
}

/// One input's channels on the first input's rows.
pub(super) struct Series {
    /// Legend name.
    pub label: String,
    /// Line colour.
    pub colour: &'static str,
    /// Roll, rad.
    pub roll: Option<Vec<f64>>,
    /// Speed, m/s.
    pub speed: Option<Vec<f64>>,
    /// Lateral acceleration, m/s².
    pub acc_lat: Option<Vec<f64>>,
    /// Longitudinal acceleration, m/s².
    pub acc_long: Option<Vec<f64>>,
}

/// Column `name` of `other` on the rows of `main`, aligned by `how`.
pub(super) fn aligned(main: &Log, other: &Log, how: &Alignment, name: &str) -> Option<Vec<f64>> {
    let c = other.column(name)?;
    Some(match how {
        Alignment::Time { .. } => resample(other.time_axis(), c, main.time_axis()),
        Alignment::Distance { map, .. } => by_distance::read(c, &map.at),
    })
}

/// Channel `name` of input `k` on the first input's rows, with the
/// single report's fallback (its speed and
/// acceleration panels): the input's own `name`, else the truth's (`--truth`),
/// else the same two for `name_ref` (a simulated ride carries its own truth).
///
/// The truth is input 1's reference, on input 1's clock: for another input
/// it stands in only when that input is aligned by time, so that the
/// truth's row at input 1's instant is the same instant of input k's ride.
/// Aligned by distance, input k is another ride and gets no truth of input 1.
/// Outside input k's own time span the fallback is NaN (a gap).
fn with_fallback(
    input: &ReportInput,
    main: &Log,
    other: Option<(&Log, &Alignment)>,
    name: &str,
) -> Option<Vec<f64>> {
    let get = |name: &str| match other {
        // Input 1: exactly the single report's lookup.
        None => channel(input, name),
        Some((log, how)) => aligned(main, log, how, name).or_else(|| match (how, input.truth) {
            (Alignment::Time { .. }, Some(truth)) => truth.column(name).map(|c| {
                // Only where input k has rows: before its start or after
                // its end the truth is no reading of input k.
                let at = super::axis(input, main);
                let own = log.time_axis();
                let (lo, hi) = (own.first().copied(), own.last().copied());
                let mut v = resample(super::axis(input, truth), c, at);
                for (x, &ti) in v.iter_mut().zip(at) {
                    if !(lo.is_some_and(|lo| ti >= lo) && hi.is_some_and(|hi| ti <= hi)) {
                        *x = f64::NAN;
                    }
                }
                v
            }),
            _ => None,
        }),
    };
    get(name).or_else(|| get(&format!("{name}_ref")))
}

/// Every input of a compare report, the first one's channels first; empty
/// for a single-input report. Roll is each input's own estimate (the
/// reference is drawn as its own line); speed and accelerations fall back
/// to the truth as in the single report (`with_fallback`).
pub(super) fn series(input: &ReportInput) -> Vec<Series> {
    if input.compare.is_empty() {
        return Vec::new();
    }
    let Some((main, _)) = main_log(input) else {
        return Vec::new();
    };
    let first = |name: &str| with_fallback(input, main, None, name);
    let mut out = vec![Series {
        label: first_label(input),
        colour: colour(0),
        roll: main.column("roll").map(<[f64]>::to_vec),
        speed: first("speed"),
        acc_lat: first("acc_lat"),
        acc_long: first("acc_long"),
    }];
    for (k, Overlay { label, log, align }) in input.compare.iter().enumerate() {
        let get = |name: &str| with_fallback(input, main, Some((log, align)), name);
        out.push(Series {
            label: label.clone(),
            colour: colour(k + 1),
            roll: aligned(main, log, align, "roll"),
            speed: get("speed"),
            acc_lat: get("acc_lat"),
            acc_long: get("acc_long"),
        });
    }
    out
}

/// The first input's legend name: its label, else its method, else its file.
pub(super) fn first_label(input: &ReportInput) -> String {
    input
        .label
        .clone()
        .or_else(|| input.method.clone())
        .or_else(|| input.est.map(|e| e.source().to_string()))
        .unwrap_or_else(|| "estimate".into())
}

/// One input's numbers over one corner window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CornerStats {
    /// Max |roll|, deg.
    pub max_lean: Option<f64>,
    /// Apex (minimum) speed, km/h.
    pub apex_speed: Option<f64>,
    /// Max |acc_lat|, g.
    pub max_acc_lat: Option<f64>,
}

/// `s`'s numbers on the rows of `t` within `[start, end]` (NaN skipped).
pub(super) fn corner_stats(t: &[f64], s: &Series, start: f64, end: f64) -> CornerStats {
    let over = |c: &Option<Vec<f64>>, f: fn(f64) -> f64, pick: fn(f64, f64) -> f64| {
        c.as_ref().and_then(|c| {
            t.iter()
                .zip(c)
                .filter(|(&ti, v)| ti >= start && ti <= end && v.is_finite())
                .map(|(_, &v)| f(v))
                .reduce(pick)
        })
    };
    CornerStats {
        max_lean: over(&s.roll, |v| v.abs().to_degrees(), f64::max),
        apex_speed: over(&s.speed, |v| 3.6 * v, f64::min),
        max_acc_lat: over(&s.acc_lat, |v| v.abs() / G, f64::max),
    }
}

/// The header lines of a compare report: the other inputs and how they
/// are aligned.
pub(super) fn header_rows(input: &ReportInput) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if input.compare.is_empty() {
        return out;
    }
    let file = input
        .est
        .map_or(String::new(), |e| format!(" ({})", e.source()));
    out.push(("input 1".into(), format!("{}{file}", first_label(input))));
    for (k, o) in input.compare.iter().enumerate() {
        out.push((
            format!("input {}", k + 2),
            format!(
                "{} ({}, {} rows, {:.1} s)",
                o.label,
                o.log.source(),
                o.log.len(),
                o.log.duration()
            ),
        ));
        out.push((format!("alignment of input {}", k + 2), o.align.describe()));
    }
    out.push(("frame".into(), FRAME.into()));
    out
}

/// What the inputs share, said in the report.
pub(super) const FRAME: &str = "the rows, map, corners and laps are those of input 1";

/// The alignment in one phrase for the notes under the legend and table.
fn alignment_note(input: &ReportInput) -> String {
    let time = input
        .compare
        .iter()
        .all(|o| matches!(o.align, Alignment::Time { .. }));
    let dist = input
        .compare
        .iter()
        .all(|o| matches!(o.align, Alignment::Distance { .. }));
    let how = if time {
        "by time"
    } else if dist {
        "by distance along the track of input 1"
    } else {
        "by time or distance (see the header)"
    };
    format!("{how}; {FRAME}")
}
/// The legend above the plots: one swatch and name per input.
pub(super) fn legend(input: &ReportInput, series: &[Series], out: &mut String) {
    if series.is_empty() {
        return;
    }
    out.push_str("<div class=\"controls\" id=\"compare-legend\">");
    for s in series {
        let _ = write!(
            out,
            "<span class=\"entry\"><span class=\"swatch\" style=\"background:{}\"></span>{}</span>",
            s.colour,
            esc(&s.label)
        );
    }
    let _ = write!(
        out,
        "</div><p class=\"note\">Inputs aligned {}.</p>",
        esc(&alignment_note(input))
    );
}

/// The corners of input 1, with each input's max lean, apex speed and max
/// |acc_lat| on the same window and its difference against input 1.
pub(super) fn corner_section(
    input: &ReportInput,
    series: &[Series],
    entries: &[Entry],
    laps: &[Lap],
    out: &mut String,
) {
    let Some((_, t)) = main_log(input) else {
        return;
    };
    if series.len() < 2 || entries.is_empty() {
        return;
    }
    let _ = write!(
        out,
        "<h2>Corners compared</h2><p class=\"note\">The corners of input 1 ({}); on the same window every input's max lean [deg], apex (minimum) speed [km/h] and max |acc_lat| [g], and in brackets its difference from input 1. Inputs aligned {}.</p><div class=\"scroll\"><table id=\"corners-compared\"><tr><th rowspan=\"2\">#</th>{}",
        esc(&series[0].label),
        esc(&alignment_note(input)),
        if laps.is_empty() { "" } else { "<th rowspan=\"2\">lap</th>" }
    );
    let n = series.len();
    for what in ["max lean [deg]", "apex speed [km/h]", "max |acc_lat| [g]"] {
        let _ = write!(out, "<th colspan=\"{n}\">{what}</th>");
    }
    out.push_str("</tr><tr>");
    for _ in 0..3 {
        for s in series {
            let _ = write!(out, "<th>{}</th>", esc(&s.label));
        }
    }
    out.push_str("</tr>");
    for e in entries {
        let c = &e.corner;
        let stats: Vec<CornerStats> = series
            .iter()
            .map(|s| corner_stats(t, s, c.start, c.end))
            .collect();
        let _ = write!(
            out,
            "<tr class=\"jump\" data-t0=\"{}\" data-t1=\"{}\" data-corner=\"{}\"><td>{}</td>",
            c.start, c.end, e.number, e.number
        );
        if !laps.is_empty() {
            let _ = write!(
                out,
                "<td>{}</td>",
                e.lap.map_or("-".to_string(), |l| l.to_string())
            );
        }
        let metrics: [(Metric, usize); 3] = [
            (|s| s.max_lean, 1),
            (|s| s.apex_speed, 1),
            (|s| s.max_acc_lat, 2),
        ];
        for (get, digits) in metrics {
            let first = get(&stats[0]);
            for (k, st) in stats.iter().enumerate() {
                let cell = match (get(st), first) {
                    (Some(v), _) if k == 0 => format!("{v:.digits$}"),
                    (Some(v), Some(f)) => format!("{v:.digits$} ({})", signed(v - f, digits)),
                    (Some(v), None) => format!("{v:.digits$}"),
                    (None, _) => "-".into(),
                };
                let _ = write!(out, "<td>{cell}</td>");
            }
        }
        out.push_str("</tr>");
    }
    out.push_str("</table></div>");
}

/// One number of [`CornerStats`].
type Metric = fn(&CornerStats) -> Option<f64>;

/// `d` with its sign and `digits` decimals; one that rounds to zero is
/// `+0.0`, not `-0.0`.
fn signed(d: f64, digits: usize) -> String {
    let s = format!("{d:+.digits$}");
    if s[1..].chars().all(|c| c == '0' || c == '.') {
        s.replacen('-', "+", 1)
    } else {
        s
    }
}

#[cfg(test)]
mod tests;
