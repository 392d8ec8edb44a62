//! One self-contained HTML report of an estimate: no script, no network, no
//! font file; SVG charts drawn here, CSS inline, readable on a phone.
//!
//! What it shows, where the data allows: a header (files, method, its
//! parameters, software version), scores against a reference, roll against
//! time with the reference and the error, the track on a local map plane
//! coloured by lean, the g-g diagram with the friction ellipse, a histogram
//! of lean, the corner table and a benchmark table.

mod corners;
mod motion;
pub mod svg;
mod tables;

pub use corners::{find_corners, Corner};

use crate::evaluate::{align, evaluate, EvalOptions};
use leanest_io::log::Log;
use motion::{gg_section, histogram_section, map_section};
use std::fmt::Write;
use svg::{Axes, Series};
use tables::{corner_section, markdown_table, scores_section};

/// Largest number of points drawn per series (min/max decimation keeps peaks).
const MAX_POINTS: usize = 3000;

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
    /// A benchmark table in Markdown (pipe table), shown as is.
    pub bench_markdown: Option<String>,
    /// Friction coefficients `(mu_x, mu_y)` of the ellipse on the g-g diagram.
    pub mu: (f64, f64),
    /// Warm-up excluded from the scores, s.
    pub warmup: f64,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Indices to draw for a series of `n` points: all of them, or per bucket the
/// first, the minimum and the maximum of `y` (so spikes survive).
fn decimate(y: &[f64]) -> Vec<usize> {
    let n = y.len();
    if n <= MAX_POINTS {
        return (0..n).collect();
    }
    let bucket = n.div_ceil(MAX_POINTS / 3);
    let mut idx = Vec::with_capacity(MAX_POINTS + 3);
    for start in (0..n).step_by(bucket) {
        let end = (start + bucket).min(n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
        }
        let mut three = [start, lo, hi];
        three.sort_unstable();
        for i in three {
            if idx.last() != Some(&i) {
                idx.push(i);
            }
        }
    }
    idx
}

fn series<'a>(label: &'a str, colour: &'a str, t: &[f64], y: &[f64], scale: f64) -> Series<'a> {
    let idx = decimate(y);
    Series {
        label,
        colour,
        points: idx.into_iter().map(|i| (t[i], y[i] * scale)).collect(),
    }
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

fn roll_section(input: &ReportInput, out: &mut String) {
    let Some(est) = input.est else { return };
    let deg = 1f64.to_degrees();
    let mut lines = Vec::new();
    if let Some(roll) = est.column("roll") {
        lines.push(series("estimate", "#1f5fbf", axis(input, est), roll, deg));
    }
    let reference = reference(input, "roll");
    if let Some((t, r)) = reference {
        lines.push(series("reference", "#222", t, r, deg));
    }
    if lines.is_empty() {
        return;
    }
    let _ = write!(
        out,
        "<h2>Roll</h2>{}",
        svg::line_chart(
            &lines,
            &Axes {
                x_label: "t [s]",
                y_label: "roll [deg]",
                equal: false
            }
        )
    );
    if let (Some(roll), Some((rt, r))) = (est.column("roll"), reference) {
        let a = align(
            axis(input, est),
            roll,
            rt,
            r,
            f64::NEG_INFINITY,
            f64::INFINITY,
            false,
        );
        if !a.t.is_empty() {
            let e = series("error", "#c0392b", &a.t, &a.err, deg);
            let _ = write!(
                out,
                "{}",
                svg::line_chart(
                    &[e],
                    &Axes {
                        x_label: "t [s]",
                        y_label: "roll error [deg]",
                        equal: false
                    }
                )
            );
        }
    }
}

const STYLE: &str = "body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:0 auto;max-width:980px;padding:12px;color:#222}\
h1{font-size:1.4em;margin:.2em 0}h2{font-size:1.1em;margin:1.2em 0 .3em;border-bottom:1px solid #ddd}\
.chart{width:100%;height:auto;background:#fff}.grid{stroke:#eee;stroke-width:1}.frame{fill:none;stroke:#888}\
.tick{font-size:11px;fill:#555}.label{font-size:12px;fill:#333}.legend{font-size:11px;fill:#333}\
table{border-collapse:collapse;font-size:.85em}td,th{border:1px solid #ddd;padding:3px 6px;text-align:right}th{background:#f4f4f4}\
.scroll{overflow-x:auto}.meta td{text-align:left}.note{font-size:.85em;color:#555;margin:0}";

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
    meta.extend(input.params.iter().cloned());
    meta.push((
        "software".into(),
        format!("leanest {}", env!("CARGO_PKG_VERSION")),
    ));
    for (k, v) in &meta {
        let _ = write!(body, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
    }
    body.push_str("</table>");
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
    roll_section(input, body);
    map_section(input, body);
    gg_section(input, body);
    histogram_section(input, body);
    corner_section(input, body);
    if let Some(md) = &input.bench_markdown {
        let _ = write!(body, "<h2>Benchmark</h2>{}", markdown_table(md));
    }
}

fn document(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
<title>{}</title><style>{STYLE}</style></head><body>{body}</body></html>\n",
        esc(title)
    )
}

/// The whole report as one HTML document.
pub fn render(input: &ReportInput) -> String {
    let mut out = String::new();
    body(input, &mut out);
    document(&input.title, &out)
}

/// Several reports in one HTML document titled `title`, one after the
/// other, each with its own header (the demo's motorcycle and bicycle).
pub fn render_all(title: &str, inputs: &[ReportInput]) -> String {
    let mut out = String::new();
    for (i, input) in inputs.iter().enumerate() {
        if i > 0 {
            out.push_str("<hr>");
        }
        body(input, &mut out);
    }
    document(title, &out)
}
