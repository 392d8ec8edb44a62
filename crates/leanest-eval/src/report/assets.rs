//! The files every report inlines: uPlot 1.6.32 (MIT, by Leon Sorokin;
//! see `assets/uplot/README.md`) and the report's own script and style.
//! Inlined, not linked, so a report opens offline as one file.

/// uPlot's minified script, unmodified.
pub const UPLOT_JS: &str = include_str!("assets/uplot/uPlot.iife.min.js");
/// uPlot's style sheet, unmodified.
pub const UPLOT_CSS: &str = include_str!("assets/uplot/uPlot.min.css");
/// uPlot's licence, kept in every report beside the code it covers.
pub const UPLOT_LICENSE: &str = include_str!("assets/uplot/LICENSE");
/// The report's script: charts, linked cursor, map, jumps.
pub const REPORT_JS: &str = include_str!("assets/report.js");
/// The report's style sheet.
pub const REPORT_CSS: &str = include_str!("assets/report.css");
