//! The map: the track on its local plane coloured by lean, the
//! start/finish line, the corner numbers (clickable), and a cursor dot the
//! script moves with the plots' cursor. Wheel zooms, drag pans (script).

use super::corner_table::Entry;
use super::lap_table::Plane;
use super::svg::{self, Axes, Series};
use crate::laps::Line;
use std::fmt::Write;

/// Most segments drawn on the map (each its own colour).
const MAX_SEGMENTS: usize = 4000;

/// The map's SVG and each row's position in its pixels (NaN without a fix).
pub(super) struct MapOut {
    /// The `<svg>` element.
    pub svg: String,
    /// Pixel x of each main-log row.
    pub px: Vec<f64>,
    /// Pixel y of each main-log row.
    pub py: Vec<f64>,
}

/// Draw the map of `plane`, coloured by `lean` (rad, on the same rows).
pub(super) fn map(
    plane: &Plane,
    lean: Option<&[f64]>,
    line: Option<&Line>,
    corners: &[Entry],
) -> Option<MapOut> {
    let outline = Series {
        label: "",
        colour: "#999",
        points: plane
            .x
            .iter()
            .zip(&plane.y)
            .map(|(&a, &b)| (a, b))
            .collect(),
    };
    let mut f = svg::Frame::new(
        std::slice::from_ref(&outline),
        &Axes {
            x_label: "east [m]",
            y_label: "north [m]",
            equal: true,
        },
    )?;
    let n = plane.x.len();
    let ok = |i: usize| plane.x[i].is_finite() && plane.y[i].is_finite();
    match lean {
        Some(l) => {
            let max = l
                .iter()
                .filter(|v| v.is_finite())
                .fold(0.0f64, |m, v| m.max(v.abs().to_degrees()))
                .max(1.0);
            let step = n.div_ceil(MAX_SEGMENTS).max(1);
            // Consecutive segments of one colour go in one path: fewer
            // elements for the browser to lay out.
            let mut run: Option<(String, Vec<(f64, f64)>)> = None;
            let mut i = 0;
            while i + 1 < n {
                let j = (i + step).min(n - 1);
                let c = (ok(i) && ok(j)).then(|| svg::lean_colour(l[i].to_degrees(), max));
                let same = matches!((&run, &c), (Some((rc, _)), Some(c)) if rc == c);
                if same {
                    if let Some((_, pts)) = run.as_mut() {
                        pts.push((plane.x[j], plane.y[j]));
                    }
                } else {
                    if let Some((rc, pts)) = run.take() {
                        f.line(
                            &Series {
                                label: "",
                                colour: &rc,
                                points: pts,
                            },
                            2.5,
                        );
                    }
                    run = c.map(|c| (c, vec![(plane.x[i], plane.y[i]), (plane.x[j], plane.y[j])]));
                }
                i = j;
            }
            if let Some((rc, pts)) = run {
                f.line(
                    &Series {
                        label: "",
                        colour: &rc,
                        points: pts,
                    },
                    2.5,
                );
            }
            f.legend(&[(
                &format!("lean: blue upright, red {max:.0} deg"),
                "hsl(0,80%,45%)",
            )]);
        }
        None => f.line(&outline, 2.0),
    }
    if let Some(l) = line {
        f.line(
            &Series {
                label: "",
                colour: "#000",
                points: vec![l.a, l.b],
            },
            3.0,
        );
    }
    let mut marks = String::new();
    let mut shown = Vec::new();
    for e in corners {
        let Some((x, y)) = e.at else { continue };
        // One label per turn number (its first lap's apex).
        if shown.contains(&e.number) {
            continue;
        }
        shown.push(e.number);
        let _ = write!(
            marks,
            r#"<g class="corner-mark jump" data-t0="{}" data-t1="{}" data-corner="{}"><circle cx="{:.1}" cy="{:.1}" r="7"/><text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text></g>"#,
            e.corner.start,
            e.corner.end,
            e.number,
            f.px(x),
            f.py(y),
            f.px(x),
            f.py(y) + 3.5,
            e.number
        );
    }
    let px = plane.x.iter().map(|&x| f.px(x)).collect();
    let py = plane.y.iter().map(|&y| f.py(y)).collect();
    let mut svg = f.finish();
    let tail = format!(
        r#"<g id="map-marks">{marks}</g><circle id="map-cursor" r="5" cx="-100" cy="-100"/></svg>"#
    );
    svg.truncate(svg.len() - "</svg>".len());
    svg.push_str(&tail);
    let svg = svg.replacen("<svg ", r#"<svg id="map" "#, 1);
    Some(MapOut { svg, px, py })
}
