//! One self-contained HTML report of an estimate: no script, no network, no
//! font file; SVG charts drawn here, CSS inline, readable on a phone.
//!
//! What it shows, where the data allows: a header (files, method, its
//! parameters, software version), scores against a reference, roll against
//! time with the reference and the error, the track on a local map plane
//! coloured by lean, the g-g diagram with the friction ellipse, a histogram
//! of lean, the corner table and a benchmark table.

mod corners;
pub mod svg;

pub use corners::{find_corners, Corner};

use crate::evaluate::{align, evaluate, EvalOptions, Evaluation};
use crate::log::Log;
use leanest_core::geodesy::{Geodetic, LocalNed};
use leanest_core::G;
use std::fmt::Write;
use svg::{Axes, Series};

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

/// Local-plane track (east, north) of the log that has positions.
fn track(input: &ReportInput) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    for log in [input.est, input.truth].into_iter().flatten() {
        if let (Some(n), Some(e)) = (log.column("pos_n_ref"), log.column("pos_e_ref")) {
            return Some((axis(input, log).to_vec(), e.to_vec(), n.to_vec()));
        }
        if let (Some(lat), Some(lon)) = (log.column("lat"), log.column("lon")) {
            let first = lat
                .iter()
                .zip(lon)
                .position(|(a, b)| a.is_finite() && b.is_finite())?;
            let ned = LocalNed::new(Geodetic {
                lat_deg: lat[first],
                lon_deg: lon[first],
                alt: 0.0,
            });
            let (mut t, mut x, mut y) = (Vec::new(), Vec::new(), Vec::new());
            for i in 0..lat.len() {
                if lat[i].is_finite() && lon[i].is_finite() {
                    let p = ned.to_ned(Geodetic {
                        lat_deg: lat[i],
                        lon_deg: lon[i],
                        alt: 0.0,
                    });
                    t.push(axis(input, log)[i]);
                    x.push(p.e);
                    y.push(p.n);
                }
            }
            return Some((t, x, y));
        }
    }
    None
}

/// `y` of `(t, y)` at the times `at` (linear interpolation, NaN outside).
fn resample(t: &[f64], y: &[f64], at: &[f64]) -> Vec<f64> {
    let a = align(
        at,
        &vec![0.0; at.len()],
        t,
        y,
        f64::NEG_INFINITY,
        f64::INFINITY,
        false,
    );
    let mut out = vec![f64::NAN; at.len()];
    let mut j = 0;
    for (k, &ti) in at.iter().enumerate() {
        while j < a.t.len() && a.t[j] < ti {
            j += 1;
        }
        if j < a.t.len() && a.t[j] == ti {
            out[k] = -a.err[j];
        }
    }
    out
}

fn map_section(input: &ReportInput, out: &mut String) {
    let Some((t, x, y)) = track(input) else {
        return;
    };
    let lean: Option<Vec<f64>> = input
        .est
        .and_then(|e| e.column("roll").map(|r| resample(axis(input, e), r, &t)))
        .or_else(|| reference(input, "roll").map(|(rt, r)| resample(rt, r, &t)));
    let outline = Series {
        label: "",
        colour: "#999",
        points: x.iter().zip(&y).map(|(&a, &b)| (a, b)).collect(),
    };
    let Some(mut f) = svg::Frame::new(
        std::slice::from_ref(&outline),
        &Axes {
            x_label: "east [m]",
            y_label: "north [m]",
            equal: true,
        },
    ) else {
        return;
    };
    let step = (t.len() / MAX_POINTS).max(1);
    match &lean {
        Some(l) => {
            let max = l
                .iter()
                .filter(|v| v.is_finite())
                .fold(0.0f64, |m, v| m.max(v.abs().to_degrees()))
                .max(1.0);
            let mut i = 0;
            while i + step < t.len() {
                let j = i + step;
                let c = svg::lean_colour(l[i].to_degrees(), max);
                let seg = Series {
                    label: "",
                    colour: &c,
                    points: vec![(x[i], y[i]), (x[j], y[j])],
                };
                f.line(&seg, 2.5);
                i = j;
            }
            let _ = write!(out, "<h2>Track, coloured by lean</h2><p class=\"note\">blue upright, red {max:.0} deg</p>");
        }
        None => {
            f.line(&outline, 2.0);
            let _ = write!(out, "<h2>Track</h2>");
        }
    }
    out.push_str(&f.finish());
}

fn gg_section(input: &ReportInput, out: &mut String) {
    let pick = |name: &str| -> Option<(&[f64], &[f64])> {
        for log in [input.est, input.truth].into_iter().flatten() {
            for key in [name.to_string(), format!("{name}_ref")] {
                if let Some(c) = log.column(&key) {
                    return Some((axis(input, log), c));
                }
            }
        }
        None
    };
    let (Some((tl, long)), Some((ta, lat))) = (pick("acc_long"), pick("acc_lat")) else {
        return;
    };
    let lat_at = resample(ta, lat, tl);
    let step = (tl.len() / MAX_POINTS).max(1);
    let pts: Vec<(f64, f64)> = (0..tl.len())
        .step_by(step)
        .map(|i| (lat_at[i] / G, long[i] / G))
        .collect();
    let (mx, my) = input.mu;
    let ellipse: Vec<(f64, f64)> = (0..=72)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 72.0;
            (my * a.cos(), mx * a.sin())
        })
        .collect();
    let dots = Series {
        label: "samples",
        colour: "#1f5fbf",
        points: pts,
    };
    let ring = Series {
        label: "friction ellipse",
        colour: "#c0392b",
        points: ellipse,
    };
    let Some(mut f) = svg::Frame::new(
        &[dots.clone(), ring.clone()],
        &Axes {
            x_label: "lateral [g]",
            y_label: "longitudinal [g]",
            equal: true,
        },
    ) else {
        return;
    };
    f.dots(&dots, 1.3);
    f.line(&ring, 1.5);
    f.legend(&[
        ("samples", "#1f5fbf"),
        (&format!("friction ellipse mu_x {mx}, mu_y {my}"), "#c0392b"),
    ]);
    let _ = write!(out, "<h2>g-g diagram</h2>{}", f.finish());
}

fn histogram_section(input: &ReportInput, out: &mut String) {
    let roll = input
        .est
        .and_then(|e| e.column("roll"))
        .or_else(|| reference(input, "roll").map(|r| r.1));
    let Some(roll) = roll else { return };
    let deg: Vec<f64> = roll.iter().map(|r| r.to_degrees()).collect();
    let _ = write!(
        out,
        "<h2>Lean histogram</h2>{}",
        svg::histogram(
            &deg,
            36,
            &Axes {
                x_label: "roll [deg]",
                y_label: "time [%]",
                equal: false
            },
            "#1f5fbf"
        )
    );
}

fn corner_section(input: &ReportInput, out: &mut String) {
    let est = input.est.filter(|e| e.has("roll")).map(|e| (e, "roll"));
    let truth = [input.truth, input.est]
        .into_iter()
        .flatten()
        .find(|l| l.has("roll_ref"))
        .map(|l| (l, "roll_ref"));
    let Some((log, roll_name)) = est.or(truth) else {
        return;
    };
    // On the plots' axis: with a truth log, the file's own clock.
    let corners = find_corners(log, axis(input, log), roll_name, 10f64.to_radians(), 1.0);
    if corners.is_empty() {
        return;
    }
    out.push_str("<h2>Corners</h2><div class=\"scroll\"><table><tr><th>#</th><th>start [s]</th><th>duration [s]</th><th>side</th><th>peak lean [deg]</th><th>entry speed [m/s]</th><th>exit speed [m/s]</th><th>min speed [m/s]</th></tr>");
    let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.1}"));
    for (i, c) in corners.iter().enumerate() {
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{:.1}</td><td>{:.1}</td><td>{}</td><td>{:.1}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            i + 1,
            c.start,
            c.end - c.start,
            if c.peak_roll > 0.0 { "right" } else { "left" },
            c.peak_roll.abs().to_degrees(),
            f(c.entry_speed),
            f(c.exit_speed),
            f(c.min_speed)
        );
    }
    out.push_str("</table></div>");
}

fn scores_section(eval: &Evaluation, out: &mut String) {
    out.push_str("<h2>Scores</h2><div class=\"scroll\"><table><tr><th>estimate</th><th>reference</th><th>unit</th><th>n</th><th>RMSE</th><th>peak</th><th>ESR</th><th>bias</th></tr>");
    for p in &eval.pairs {
        match &p.metrics {
            Some(m) => {
                let esr = m
                    .esr
                    .map_or("-".to_string(), |e| format!("{:.2} %", 100.0 * e));
                let _ = write!(
                    out,
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td>{:.3}</td><td>{esr}</td><td>{:+.3}</td></tr>",
                    esc(&p.column),
                    esc(&p.reference),
                    esc(&p.unit),
                    m.n,
                    m.rmse,
                    m.peak,
                    m.mean
                );
            }
            None => {
                let _ = write!(
                    out,
                    "<tr><td>{}</td><td>{}</td><td colspan=6>no aligned samples</td></tr>",
                    esc(&p.column),
                    esc(&p.reference)
                );
            }
        }
    }
    out.push_str("</table></div>");
}

/// Markdown pipe table to HTML (anything else is shown preformatted).
fn markdown_table(md: &str) -> String {
    let rows: Vec<Vec<&str>> = md
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with('|'))
        .map(|l| l.trim_matches('|').split('|').map(str::trim).collect())
        .collect();
    if rows.len() < 2 {
        return format!("<pre>{}</pre>", esc(md));
    }
    let mut out = String::from("<div class=\"scroll\"><table>");
    for (i, r) in rows.iter().enumerate() {
        if i == 1
            && r.iter()
                .all(|c| c.chars().all(|ch| matches!(ch, '-' | ':' | ' ')))
        {
            continue;
        }
        let tag = if i == 0 { "th" } else { "td" };
        out.push_str("<tr>");
        for c in r {
            let _ = write!(out, "<{tag}>{}</{tag}>", esc(c));
        }
        out.push_str("</tr>");
    }
    out.push_str("</table></div>");
    out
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
