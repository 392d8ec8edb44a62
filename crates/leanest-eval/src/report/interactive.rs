//! The data of the interactive plots, as one JSON object the script
//! (`assets/report.js`) reads: the drawn rows ([`super::rows`]) on a time
//! and, where the log has it, a distance axis; one panel per quantity; the
//! `source` of each fix; each row's map position; the laps.

use super::compare;
use super::rows::{channel, decimate, main_log, roll_any, roll_reference, MAX_ROWS};
use super::ReportInput;
use crate::laps::Lap;
use leanest_core::G;
use std::fmt::Write;

/// One line of a panel.
struct Line {
    label: String,
    colour: &'static str,
    y: Vec<f64>,
}

/// One plot.
struct Panel {
    id: &'static str,
    title: &'static str,
    unit: &'static str,
    lines: Vec<Line>,
    /// Indices into `lines` of a band's lower and upper edge.
    band: Option<(usize, usize)>,
}

fn scaled(v: Option<Vec<f64>>, f: impl Fn(f64) -> f64) -> Option<Vec<f64>> {
    v.map(|v| v.into_iter().map(&f).collect())
}

/// Relative elevation from the slope: `h(s) = integral of sin(slope) ds`,
/// trapezoidal; NaN slopes count as flat.
fn elevation_from_slope(s: &[f64], slope: &[f64]) -> Vec<f64> {
    let mut h = vec![0.0; s.len()];
    for i in 1..s.len() {
        let ds = s[i] - s[i - 1];
        let g = |v: f64| if v.is_finite() { v.sin() } else { 0.0 };
        h[i] = h[i - 1]
            + if ds.is_finite() {
                0.5 * (g(slope[i]) + g(slope[i - 1])) * ds
            } else {
                0.0
            };
    }
    h
}

fn panels(input: &ReportInput) -> Vec<Panel> {
    let deg = 1f64.to_degrees();
    let mut out = Vec::new();
    // A panel whose every line is constant (a flat road's zero slope) says
    // nothing a sentence would not: left out.
    let varies = |y: &[f64]| {
        let (lo, hi) = y
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        hi > lo
    };
    let mut push = |p: Panel| {
        if p.lines.iter().any(|l| varies(&l.y)) {
            out.push(p)
        }
    };
    // Compare: one line per input in the speed, acceleration and roll
    // panels, on the first input's rows.
    let cmp = compare::series(input);
    let per_input = |get: fn(&compare::Series) -> &Option<Vec<f64>>, f: fn(f64) -> f64| {
        cmp.iter()
            .filter_map(|s| {
                scaled(get(s).clone(), f).map(|y| Line {
                    label: s.label.clone(),
                    colour: s.colour,
                    y,
                })
            })
            .collect::<Vec<_>>()
    };
    let speed = channel(input, "speed").or_else(|| channel(input, "speed_ref"));
    let mut lines = Vec::new();
    if !cmp.is_empty() {
        lines = per_input(|s| &s.speed, |v| 3.6 * v);
    } else if let Some(v) = scaled(speed, |v| 3.6 * v) {
        lines.push(Line {
            label: "speed".into(),
            colour: "#1f5fbf",
            y: v,
        });
    }
    push(Panel {
        id: "speed",
        title: "Speed",
        unit: "km/h",
        lines,
        band: None,
    });

    let slope = channel(input, "slope").or_else(|| channel(input, "slope_ref"));
    let mut lines = Vec::new();
    if let Some(alt) = channel(input, "alt") {
        lines.push(Line {
            label: "altitude".into(),
            colour: "#6b4f2a",
            y: alt,
        });
    } else if let (Some(s), Some(sl)) = (channel(input, "s"), slope.as_ref()) {
        lines.push(Line {
            label: "elevation from the slope (relative)".into(),
            colour: "#6b4f2a",
            y: elevation_from_slope(&s, sl),
        });
    }
    push(Panel {
        id: "elevation",
        title: "Elevation",
        unit: "m",
        lines,
        band: None,
    });
    let mut lines = Vec::new();
    if let Some(v) = scaled(slope, |v| 100.0 * v.tan()) {
        lines.push(Line {
            label: "road slope".into(),
            colour: "#8a6d3b",
            y: v,
        });
    }
    push(Panel {
        id: "slope",
        title: "Road slope",
        unit: "%",
        lines,
        band: None,
    });

    for (id, title, get) in [
        (
            "acc-lat",
            "Lateral acceleration acc_lat",
            (|s| &s.acc_lat) as fn(&compare::Series) -> &Option<Vec<f64>>,
        ),
        ("acc-long", "Longitudinal acceleration acc_long", |s| {
            &s.acc_long
        }),
    ] {
        if !cmp.is_empty() {
            push(Panel {
                id,
                title,
                unit: "g",
                lines: per_input(get, |v| v / G),
                band: None,
            });
        }
    }
    let mut lines = Vec::new();
    for (name, label, colour) in [
        ("acc_long", "acc_long", "#2e8b57"),
        ("acc_lat", "acc_lat", "#c0392b"),
    ] {
        let v = channel(input, name).or_else(|| channel(input, &format!("{name}_ref")));
        if let Some(v) = scaled(v, |v| v / G).filter(|_| cmp.is_empty()) {
            lines.push(Line {
                label: label.into(),
                colour,
                y: v,
            });
        }
    }
    push(Panel {
        id: "acc",
        title: "Acceleration",
        unit: "g",
        lines,
        band: None,
    });

    let est_roll = input
        .est
        .and_then(|e| e.column("roll"))
        .map(<[f64]>::to_vec);
    let reference = roll_reference(input);
    let mut lines = Vec::new();
    let mut band = None;
    if let (Some(r), Some(sd)) = (est_roll.as_ref(), channel(input, "roll_std")) {
        let edge = |k: f64| r.iter().zip(&sd).map(|(a, b)| (a + k * b) * deg).collect();
        lines.push(Line {
            label: "roll - 2 roll_std".into(),
            colour: "rgba(31,95,191,0.3)",
            y: edge(-2.0),
        });
        lines.push(Line {
            label: "roll + 2 roll_std".into(),
            colour: "rgba(31,95,191,0.3)",
            y: edge(2.0),
        });
        band = Some((0, 1));
    }
    if !cmp.is_empty() {
        lines.extend(per_input(|s| &s.roll, f64::to_degrees));
    } else if let Some(v) = scaled(est_roll.clone(), |v| v * deg) {
        lines.push(Line {
            label: "roll (estimate)".into(),
            colour: "#1f5fbf",
            y: v,
        });
    }
    if let Some(v) = scaled(reference.clone(), |v| v * deg) {
        lines.push(Line {
            label: "roll (reference)".into(),
            colour: "#222",
            y: v,
        });
    }
    push(Panel {
        id: "roll",
        title: "Roll (lean), > 0 right",
        unit: "deg",
        lines,
        band,
    });
    if let Some(rr) = reference {
        let err = |r: &[f64]| r.iter().zip(&rr).map(|(a, b)| (a - b) * deg).collect();
        let lines = if cmp.is_empty() {
            est_roll
                .map(|r| Line {
                    label: "error".into(),
                    colour: "#c0392b",
                    y: err(&r),
                })
                .into_iter()
                .collect()
        } else {
            cmp.iter()
                .filter_map(|s| {
                    s.roll.as_ref().map(|r| Line {
                        label: s.label.clone(),
                        colour: s.colour,
                        y: err(r),
                    })
                })
                .collect()
        };
        push(Panel {
            id: "roll-error",
            title: "Roll error (estimate - reference)",
            unit: "deg",
            lines,
            band: None,
        });
    }
    out
}

/// `v` as a JSON array with `decimals` digits, null for NaN, at rows `idx`.
fn array(out: &mut String, v: &[f64], idx: &[usize], decimals: usize) {
    out.push('[');
    for (k, &i) in idx.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        let x = v[i];
        if x.is_finite() {
            let s = format!("{x:.decimals$}");
            let s = if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.')
            } else {
                &s
            };
            out.push_str(if s == "-0" { "0" } else { s });
        } else {
            out.push_str("null");
        }
    }
    out.push(']');
}

fn string(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

/// The plots' JSON (safe inside a `<script>` element), or `None` when the
/// report has no log.
pub(super) fn data_json(
    input: &ReportInput,
    map_px: Option<(&[f64], &[f64])>,
    laps: &[Lap],
) -> Option<String> {
    let (_, t) = main_log(input)?;
    let ps = panels(input);
    let chans: Vec<&[f64]> = ps
        .iter()
        .flat_map(|p| p.lines.iter().map(|l| l.y.as_slice()))
        .collect();
    let idx = decimate(t.len(), &chans, MAX_ROWS);
    let mut o = String::with_capacity(64 * idx.len());
    o.push_str("{\"rows\":");
    let _ = write!(o, "{},\"n\":{},\"t\":", idx.len(), t.len());
    array(&mut o, t, &idx, 2);
    o.push_str(",\"s\":");
    match channel(input, "s").filter(|s| s.windows(2).all(|w| w[1] >= w[0])) {
        Some(s) if s.iter().all(|v| v.is_finite()) => array(&mut o, &s, &idx, 1),
        _ => o.push_str("null"),
    }
    o.push_str(",\"source\":");
    match channel(input, "source") {
        Some(src) => array(&mut o, &src, &idx, 0),
        None => o.push_str("null"),
    }
    o.push_str(",\"mx\":");
    match map_px {
        Some((x, _)) => array(&mut o, x, &idx, 1),
        None => o.push_str("null"),
    }
    o.push_str(",\"my\":");
    match map_px {
        Some((_, y)) => array(&mut o, y, &idx, 1),
        None => o.push_str("null"),
    }
    o.push_str(",\"laps\":[");
    for (k, l) in laps.iter().enumerate() {
        let _ = write!(
            o,
            "{}[{:.3},{:.3}]",
            if k > 0 { "," } else { "" },
            l.start,
            l.end
        );
    }
    o.push_str("],\"panels\":[");
    for (k, p) in ps.iter().enumerate() {
        if k > 0 {
            o.push(',');
        }
        let _ = write!(
            o,
            "{{\"id\":{},\"title\":{},\"unit\":{},\"band\":",
            string(p.id),
            string(p.title),
            string(p.unit)
        );
        match p.band {
            Some((a, b)) => {
                let _ = write!(o, "[{a},{b}]");
            }
            None => o.push_str("null"),
        }
        o.push_str(",\"lines\":[");
        for (j, l) in p.lines.iter().enumerate() {
            let _ = write!(
                o,
                "{}{{\"label\":{},\"colour\":{},\"y\":",
                if j > 0 { "," } else { "" },
                string(&l.label),
                string(l.colour)
            );
            array(&mut o, &l.y, &idx, 3);
            o.push('}');
        }
        o.push_str("]}");
    }
    o.push_str("]}");
    Some(o.replace("</", "<\\/"))
}

/// Whether the report has anything for the plots to draw.
pub(super) fn has_plots(input: &ReportInput) -> bool {
    !panels(input).is_empty() || roll_any(input).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elevation_integrates_the_slope() {
        let s = [0.0, 100.0, 200.0];
        let h = elevation_from_slope(&s, &[0.1, 0.1, f64::NAN]);
        assert!((h[1] - 100.0 * 0.1f64.sin()).abs() < 1e-12);
        assert!((h[2] - h[1] - 50.0 * 0.1f64.sin()).abs() < 1e-12);
    }

    #[test]
    fn arrays_are_short_and_null_for_no_sample() {
        let mut o = String::new();
        array(&mut o, &[1.5, f64::NAN, -0.0001, 2.0], &[0, 1, 2, 3], 3);
        assert_eq!(o, "[1.5,null,0,2]");
    }
}
