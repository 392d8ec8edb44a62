//! The report's tables of scores, and a benchmark table given as markdown.

use super::esc;
use crate::evaluate::Evaluation;
use std::fmt::Write;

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
