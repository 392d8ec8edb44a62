//! The report's tables: corners found from the lean, the scores, and a
//! benchmark table given as markdown.

use super::{axis, esc, find_corners, ReportInput};
use crate::evaluate::Evaluation;
use std::fmt::Write;

pub(super) fn corner_section(input: &ReportInput, out: &mut String) {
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

pub(super) fn scores_section(eval: &Evaluation, out: &mut String) {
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
pub(super) fn markdown_table(md: &str) -> String {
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
