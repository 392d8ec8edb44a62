//! One self-contained HTML report of an estimate: one file, no network,
//! no font file; the plots are drawn by uPlot (inlined with its licence,
//! see `report/assets/uplot/README.md`) and the tables and static charts are HTML and SVG.
//!
//! What it shows, where the data allows: a header (files, method, its
//! parameters, software version), scores against a reference, linked
//! zoomable plots of speed, elevation, slope, accelerations and roll (with
//! its `roll_std` band and the `source` of each fix as a background), the
//! track on a local map plane coloured by lean with a cursor linked to the
//! plots and the corners numbered, the laps, the g-g diagram with the
//! friction ellipse, a histogram of lean while cornering, the corner
//! catalogue and a benchmark table.
//!
//! Drawing is decimated ([`rows`]); numbers never are.

mod assets;
pub mod by_distance;
mod compare;
mod corner_table;
mod corners;
mod interactive;
mod lap_table;
mod map;
mod motion;
pub mod rows;
mod segment_grid;
pub mod svg;
mod tables;

pub use compare::{choose, overlap, AlignMode, Alignment};
pub use corner_table::CORNER_THRESHOLD_DEG;
pub use corners::{find_corners, Corner};
pub use motion::CORNERING_DEG;

use crate::evaluate::{evaluate, EvalOptions};
use leanest_io::log::Log;
use motion::{gg_section, histogram_section};
use std::fmt::Write;
use tables::{markdown_table, scores_section};

/// What goes into a report.
#[derive(Debug, Clone, Default)]
pub struct ReportInput<'a> {
    /// Title line.
    pub title: String,
    /// The estimate (or any canonical log).
    pub est: Option<&'a Log>,
    /// The reference, if any (`*_ref` columns).
    pub truth: Option<&'a Log>,
    /// Method name and parameters, shown in the header.
    pub method: Option<String>,
    /// `(name, value)` parameters of the method.
    pub params: Vec<(String, String)>,
    /// `(name, value)` lines always shown in the header (where the
    /// estimate came from, what wrote it).
    pub provenance: Vec<(String, String)>,
    /// A benchmark table in Markdown (pipe table), shown as is.
    pub bench_markdown: Option<String>,
    /// Friction coefficients `(mu_x, mu_y)` of the ellipse on the g-g diagram.
    pub mu: (f64, f64),
    /// Warm-up excluded from the scores, s.
    pub warmup: f64,
    /// Start/finish line, ends as (latitude, longitude) in degrees (from a
    /// track plan); without it laps are timed on a line found from the
    /// track, if it is a circuit.
    pub start_line: Option<((f64, f64), (f64, f64))>,
    /// Legend name of `est` when other estimates are overlaid (default:
    /// the method, else the file).
    pub label: Option<String>,
    /// Other estimates of the same ride overlaid on `est` (compare); empty
    /// for the single report.
    pub compare: Vec<Overlay<'a>>,
}

/// Another estimate of the same ride, drawn over the report's `est` and
/// aligned with it by time or by distance along its track (see
/// [`choose`]).
#[derive(Debug, Clone)]
pub struct Overlay<'a> {
    /// Legend name (a method, a rider).
    pub label: String,
    /// The estimate.
    pub log: &'a Log,
    /// How it is lined up with `est`.
    pub align: Alignment,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A log's time axis in this report: with a truth log, the input log's own
/// clock (`t_log`, so an estimate whose `t` counts from its first fix meets
/// the truth); alone, its `t` (a FIT file's clock is UNIX seconds, no axis
/// to read).
fn axis<'a>(input: &ReportInput, log: &'a Log) -> &'a [f64] {
    if input.truth.is_some() {
        log.time_axis()
    } else {
        log.t()
    }
}

/// The reference column for `name`: from the truth log if given, else from
/// the estimate itself (a simulated ride carries its own `_ref` columns).
fn reference<'a>(input: &ReportInput<'a>, name: &str) -> Option<(&'a [f64], &'a [f64])> {
    let key = format!("{name}_ref");
    for log in [input.truth, input.est].into_iter().flatten() {
        if let Some(c) = log.column(&key) {
            return Some((axis(input, log), c));
        }
    }
    None
}

/// The sections of one report: header, scores, plots, tables.
fn body(input: &ReportInput, out: &mut String) {
    let body = out;
    let _ = write!(body, "<h1>{}</h1><table class=\"meta\">", esc(&input.title));
    let mut meta: Vec<(String, String)> = Vec::new();
    if let Some(e) = input.est {
        meta.push((
            "file".into(),
            format!("{} ({} rows, {:.1} s)", e.source(), e.len(), e.duration()),
        ));
    }
    if let Some(t) = input.truth {
        meta.push(("reference".into(), t.source().to_string()));
    }
    if let Some(m) = &input.method {
        meta.push(("method".into(), m.clone()));
    }
    // A handful of parameters stay in sight; a long list (a whole vehicle
    // and solver set from the metadata) folds away below the header.
    const SHOWN: usize = 8;
    meta.extend(input.provenance.iter().cloned());
    meta.extend(compare::header_rows(input));
    if input.params.len() <= SHOWN {
        meta.extend(input.params.iter().cloned());
    }
    meta.push((
        "software".into(),
        format!("leanest {}", env!("CARGO_PKG_VERSION")),
    ));
    for (k, v) in &meta {
        let _ = write!(body, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
    }
    body.push_str("</table>");
    if input.params.len() > SHOWN {
        let _ = write!(
            body,
            "<details><summary>{} parameters of the method</summary><table class=\"meta\">",
            input.params.len()
        );
        for (k, v) in &input.params {
            let _ = write!(body, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
        }
        body.push_str("</table></details>");
    }
    if let (Some(est), Some(truth)) = (input.est, input.truth.or(input.est)) {
        if let Ok(eval) = evaluate(
            est,
            truth,
            &EvalOptions {
                warmup: input.warmup,
            },
        ) {
            scores_section(&eval, body);
        }
    }
    plots_and_tables(input, body);
    if let Some(md) = &input.bench_markdown {
        let _ = write!(body, "<h2>Benchmark</h2>{}", markdown_table(md));
    }
}

/// The interactive plots, the map, laps, corners and the static charts.
fn plots_and_tables(input: &ReportInput, out: &mut String) {
    let plane = lap_table::plane(input);
    let found = plane.as_ref().and_then(|p| lap_table::find_laps(input, p));
    let laps = found.as_ref().map_or(&[][..], |f| &f.0[..]);
    let catalogue = corner_table::catalogue(input, plane.as_ref(), laps);
    let series = compare::series(input);
    let lean = rows::roll_any(input);
    let drawn = plane
        .as_ref()
        .and_then(|p| map::map(p, lean.as_deref(), found.as_ref().map(|f| &f.1), &catalogue));
    if interactive::has_plots(input) {
        let px = drawn.as_ref().map(|m| (&m.px[..], &m.py[..]));
        if let Some(json) = interactive::data_json(input, px, laps) {
            let distance = rows::channel(input, "s").is_some();
            let _ = write!(
                out,
                "<h2>Plots</h2><p class=\"note\">Drag to zoom, wheel to zoom, shift-drag to pan, double-click to reset; the cursor is linked across the plots and the map.</p>\
<div class=\"controls\"><label><input type=\"radio\" name=\"xaxis\" value=\"t\" checked> time</label>{}<button id=\"reset-zoom\" type=\"button\">reset zoom</button>{}</div>\
{}<div id=\"plots\"></div><script type=\"application/json\" id=\"leanest-data\">{json}</script>",
                if distance {
                    "<label><input type=\"radio\" name=\"xaxis\" value=\"s\"> distance</label>"
                } else {
                    ""
                },
                if rows::channel(input, "source").is_some() {
                    "<span class=\"swatch\" style=\"background:rgba(230,150,0,0.3)\"></span>steady or fallback<span class=\"swatch\" style=\"background:rgba(120,120,120,0.3)\"></span>standing<span class=\"swatch\"></span>OCP"
                } else {
                    ""
                },
                {
                    let mut l = String::new();
                    compare::legend(input, &series, &mut l);
                    l
                }
            );
        }
    }
    if let Some(m) = &drawn {
        let _ = write!(
            out,
            "<h2>Track, coloured by lean</h2><p class=\"note\">Wheel to zoom, drag to pan, double-click to reset; hover to move the plots' cursor; click a number to show that corner{}.</p>{}",
            if catalogue.iter().map(|e| e.number).max().unwrap_or(0) > 40 {
                "; with this many corners the map numbers only those in the plots' window, none within 16 px of another"
            } else {
                ""
            },
            m.svg
        );
    }
    if let Some((l, _, how)) = &found {
        lap_table::lap_section(input, l, how, out);
    }
    gg_section(input, out);
    histogram_section(input, out);
    corner_table::corner_section(&catalogue, laps, out);
    compare::corner_section(input, &series, &catalogue, laps, out);
}

fn document(title: &str, body: &str, scripts: bool) -> String {
    let (uplot_css, css) = (assets::UPLOT_CSS, assets::REPORT_CSS);
    let js = if scripts {
        format!(
            "<script>/* uPlot 1.6.32, MIT licence:\n{}*/\n{}</script><script>{}</script>",
            assets::UPLOT_LICENSE.replace("*/", "* /"),
            assets::UPLOT_JS,
            assets::REPORT_JS
        )
    } else {
        String::new()
    };
    format!(
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
<title>{}</title><style>{uplot_css}\n{css}</style></head><body>{body}{js}</body></html>\n",
        esc(title)
    )
}

/// The whole report as one HTML document.
pub fn render(input: &ReportInput) -> String {
    let mut out = String::new();
    body(input, &mut out);
    document(&input.title, &out, true)
}

/// Several reports in one HTML document titled `title`, one after the
/// other, each with its own header and its own linked interactive plots
/// (the demo's motorcycle and bicycle): each is a `section` whose element
/// ids end in `-k` for the k-th report after the first, which the script
/// reads from its `data-suffix`.
pub fn render_all(title: &str, inputs: &[ReportInput]) -> String {
    let mut out = String::new();
    for (i, input) in inputs.iter().enumerate() {
        let sfx = if i == 0 {
            String::new()
        } else {
            out.push_str("<hr>");
            format!("-{}", i + 1)
        };
        let mut part = String::new();
        body(input, &mut part);
        let _ = write!(
            out,
            "<section class=\"report\" data-suffix=\"{sfx}\">{}</section>",
            suffixed(&part, &sfx)
        );
    }
    document(title, &out, true)
}

/// Element ids the script and the tests find a report's parts by.
const IDS: [&str; 10] = [
    "leanest-data",
    "plots",
    "reset-zoom",
    "compare-legend",
    "map",
    "map-cursor",
    "laps",
    "corners",
    "corners-compared",
    "map-marks",
];

/// `html` with its ids and its x-axis radio group ending in `sfx`.
fn suffixed(html: &str, sfx: &str) -> String {
    if sfx.is_empty() {
        return html.to_string();
    }
    let mut s = html.replace("name=\"xaxis\"", &format!("name=\"xaxis{sfx}\""));
    for id in IDS {
        s = s.replace(&format!("id=\"{id}\""), &format!("id=\"{id}{sfx}\""));
    }
    s
}
