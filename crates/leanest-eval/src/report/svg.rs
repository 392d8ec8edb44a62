//! Small self-contained SVG charts: axes, polylines, scatter, bars.
//!
//! The report's static charts (map, g-g diagram, histogram): plain SVG
//! that reads without the script. Coordinates are data units mapped into a
//! fixed viewBox that scales with the page.

use std::fmt::Write;

/// Width and height of every chart's viewBox, px.
const W: f64 = 720.0;
const H: f64 = 300.0;
/// Margins: left, right, top, bottom.
const M: (f64, f64, f64, f64) = (56.0, 16.0, 14.0, 38.0);

/// One series of a line or scatter chart.
#[derive(Debug, Clone)]
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// CSS colour.
    pub colour: &'a str,
    /// Points (x, y); non-finite points break the line.
    pub points: Vec<(f64, f64)>,
}

/// Axis ranges and labels of a chart.
#[derive(Debug, Clone)]
pub struct Axes<'a> {
    /// x-axis label.
    pub x_label: &'a str,
    /// y-axis label.
    pub y_label: &'a str,
    /// Keep one data unit the same length on both axes (maps, g-g diagrams).
    pub equal: bool,
}

/// Data-space bounds `(x0, x1, y0, y1)` of every finite point, padded.
fn bounds(series: &[Series]) -> Option<(f64, f64, f64, f64)> {
    let pts = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        return None;
    }
    let pad = |a: f64, b: f64| {
        if b - a > 0.0 {
            0.03 * (b - a)
        } else {
            0.5f64.max(a.abs() * 0.1)
        }
    };
    let (px, py) = (pad(x0, x1), pad(y0, y1));
    Some((x0 - px, x1 + px, y0 - py, y1 + py))
}

/// "Nice" tick values covering `[a, b]`: steps of 1, 2 or 5 times a power of ten.
pub fn ticks(a: f64, b: f64, target: usize) -> Vec<f64> {
    if a.is_nan() || b.is_nan() || b <= a {
        return vec![a];
    }
    let raw = (b - a) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * mag);
    let mut t = (a / step).ceil() * step;
    let mut out = Vec::new();
    while t <= b + 1e-9 * step && out.len() < 50 {
        out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    out
}

fn fmt_tick(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A chart frame: maps data to pixels and draws axes, grid and legend.
pub struct Frame {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    out: String,
}

impl Frame {
    /// A frame around `series`; `None` when there is nothing finite to draw.
    pub fn new(series: &[Series], axes: &Axes) -> Option<Frame> {
        let (mut x0, mut x1, mut y0, mut y1) = bounds(series)?;
        if axes.equal {
            // Grow the tighter axis so one unit has one length.
            let (pw, ph) = (W - M.0 - M.1, H - M.2 - M.3);
            let scale = ((x1 - x0) / pw).max((y1 - y0) / ph);
            let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
            (x0, x1, y0, y1) = (
                cx - 0.5 * scale * pw,
                cx + 0.5 * scale * pw,
                cy - 0.5 * scale * ph,
                cy + 0.5 * scale * ph,
            );
        }
        let mut f = Frame {
            x0,
            x1,
            y0,
            y1,
            out: String::new(),
        };
        let _ = write!(
            f.out,
            r#"<svg viewBox="0 0 {W} {H}" xmlns="http://www.w3.org/2000/svg" role="img" class="chart">"#
        );
        f.axes(axes);
        Some(f)
    }

    /// Data x to pixels.
    pub fn px(&self, x: f64) -> f64 {
        M.0 + (x - self.x0) / (self.x1 - self.x0) * (W - M.0 - M.1)
    }
    /// Data y to pixels.
    pub fn py(&self, y: f64) -> f64 {
        H - M.3 - (y - self.y0) / (self.y1 - self.y0) * (H - M.2 - M.3)
    }

    fn axes(&mut self, axes: &Axes) {
        let (l, r, t, b) = (M.0, W - M.1, M.2, H - M.3);
        let mut s = String::new();
        for x in ticks(self.x0, self.x1, 8) {
            let p = self.px(x);
            let _ = write!(
                s,
                r#"<line x1="{p:.1}" y1="{t}" x2="{p:.1}" y2="{b}" class="grid"/><text x="{p:.1}" y="{:.1}" class="tick" text-anchor="middle">{}</text>"#,
                b + 14.0,
                fmt_tick(x)
            );
        }
        for y in ticks(self.y0, self.y1, 6) {
            let p = self.py(y);
            let _ = write!(
                s,
                r#"<line x1="{l}" y1="{p:.1}" x2="{r}" y2="{p:.1}" class="grid"/><text x="{:.1}" y="{:.1}" class="tick" text-anchor="end">{}</text>"#,
                l - 4.0,
                p + 4.0,
                fmt_tick(y)
            );
        }
        let _ = write!(
            s,
            r#"<rect x="{l}" y="{t}" width="{}" height="{}" class="frame"/><text x="{:.1}" y="{:.1}" class="label" text-anchor="middle">{}</text><text transform="translate(14 {:.1}) rotate(-90)" class="label" text-anchor="middle">{}</text>"#,
            r - l,
            b - t,
            0.5 * (l + r),
            H - 4.0,
            escape(axes.x_label),
            0.5 * (t + b),
            escape(axes.y_label)
        );
        self.out.push_str(&s);
    }

    /// Draw `s` as a line (broken at non-finite points).
    pub fn line(&mut self, s: &Series, width: f64) {
        let mut d = String::new();
        let mut pen_up = true;
        for &(x, y) in &s.points {
            if !(x.is_finite() && y.is_finite()) {
                pen_up = true;
                continue;
            }
            let _ = write!(
                d,
                "{}{:.1} {:.1}",
                if pen_up { "M" } else { "L" },
                self.px(x),
                self.py(y)
            );
            pen_up = false;
        }
        if !d.is_empty() {
            let _ = write!(
                self.out,
                r#"<path d="{d}" fill="none" stroke="{}" stroke-width="{width}"/>"#,
                s.colour
            );
        }
    }

    /// Draw `s` as dots of radius `r`.
    pub fn dots(&mut self, s: &Series, r: f64) {
        let _ = write!(self.out, r#"<g fill="{}" fill-opacity="0.5">"#, s.colour);
        for &(x, y) in s
            .points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
        {
            let _ = write!(
                self.out,
                r#"<circle cx="{:.1}" cy="{:.1}" r="{r}"/>"#,
                self.px(x),
                self.py(y)
            );
        }
        self.out.push_str("</g>");
    }

    /// A bar from `x0` to `x1` (data units), from 0 up to `y`.
    pub fn bar(&mut self, x0: f64, x1: f64, y: f64, colour: &str) {
        let (xa, xb, ya, yb) = (self.px(x0), self.px(x1), self.py(y), self.py(0.0));
        let _ = write!(
            self.out,
            r#"<rect x="{xa:.1}" y="{ya:.1}" width="{:.1}" height="{:.1}" fill="{colour}"/>"#,
            (xb - xa - 0.5).max(0.5),
            (yb - ya).max(0.0)
        );
    }

    /// Legend entries in the top-left corner.
    pub fn legend(&mut self, entries: &[(&str, &str)]) {
        for (i, (label, colour)) in entries.iter().enumerate() {
            let y = M.2 + 14.0 + 15.0 * i as f64;
            let _ = write!(
                self.out,
                r#"<rect x="{:.1}" y="{:.1}" width="12" height="4" fill="{colour}"/><text x="{:.1}" y="{:.1}" class="legend">{}</text>"#,
                M.0 + 8.0,
                y - 4.0,
                M.0 + 24.0,
                y,
                escape(label)
            );
        }
    }

    /// The top of a y range from `bottom` that keeps data up to `top`
    /// clear of `rows` legend lines: the legend's last line sits
    /// `d = 14 + 15 (rows - 1)` px (plus a 6 px gap) below the plot's top
    /// edge, so with `r = d / plot height` the range must reach
    /// `bottom + (top - bottom) / (1 - r)` (the frame's 3 % padding only adds room).
    pub fn legend_room(top: f64, bottom: f64, rows: usize) -> f64 {
        let d = 14.0 + 15.0 * rows.saturating_sub(1) as f64 + 6.0;
        let r = d / (H - M.2 - M.3);
        bottom + (top - bottom) / (1.0 - r)
    }

    /// Finish the SVG.
    pub fn finish(mut self) -> String {
        self.out.push_str("</svg>");
        self.out
    }
}

/// A line chart of `series`, or a note when there is nothing to draw.
pub fn line_chart(series: &[Series], axes: &Axes) -> String {
    let Some(mut f) = Frame::new(series, axes) else {
        return empty();
    };
    for s in series {
        f.line(s, 1.2);
    }
    let entries: Vec<(&str, &str)> = series.iter().map(|s| (s.label, s.colour)).collect();
    f.legend(&entries);
    f.finish()
}

/// A histogram of `values` in `bins` equal bins.
pub fn histogram(values: &[f64], bins: usize, axes: &Axes, colour: &str) -> String {
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if v.is_empty() || bins == 0 {
        return empty();
    }
    let width = if hi > lo {
        (hi - lo) / bins as f64
    } else {
        1.0
    };
    let mut counts = vec![0usize; bins];
    for x in &v {
        counts[(((x - lo) / width) as usize).min(bins - 1)] += 1;
    }
    let share: Vec<f64> = counts
        .iter()
        .map(|&c| 100.0 * c as f64 / v.len() as f64)
        .collect();
    let corners = Series {
        label: "",
        colour,
        points: vec![
            (lo, 0.0),
            (
                lo + width * bins as f64,
                share.iter().cloned().fold(0.0, f64::max),
            ),
        ],
    };
    let Some(mut f) = Frame::new(&[corners], axes) else {
        return empty();
    };
    for (i, s) in share.iter().enumerate() {
        let (xa, xb) = (
            f.px(lo + width * i as f64),
            f.px(lo + width * (i + 1) as f64),
        );
        let (ya, yb) = (f.py(*s), f.py(0.0));
        let _ = write!(
            f.out,
            r#"<rect x="{xa:.1}" y="{ya:.1}" width="{:.1}" height="{:.1}" fill="{colour}"/>"#,
            (xb - xa - 1.0).max(0.5),
            (yb - ya).max(0.0)
        );
    }
    f.finish()
}

/// The placeholder drawn when a chart has no data.
pub fn empty() -> String {
    format!(
        r#"<svg viewBox="0 0 {W} 40" xmlns="http://www.w3.org/2000/svg" class="chart"><text x="10" y="25" class="label">no data for this chart</text></svg>"#
    )
}

/// Colour of a lean angle (degrees) on a blue-to-red scale, 0 to `max`.
pub fn lean_colour(lean_deg: f64, max: f64) -> String {
    let f = (lean_deg.abs() / max.max(1e-9)).clamp(0.0, 1.0);
    // hue 220 (blue, upright) down to 0 (red, full lean), in 23 steps of
    // 10: a difference the eye cannot see anyway, and runs of one colour
    // draw as one path.
    format!("hsl({:.0},80%,45%)", (22.0 * (1.0 - f)).round() * 10.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_under_a_legend_room_top_clears_the_legend() {
        let top = Frame::legend_room(10.0, 0.0, 2);
        let pts = Series {
            label: "",
            colour: "",
            points: vec![(0.0, 0.0), (1.0, top)],
        };
        let axes = Axes {
            x_label: "x",
            y_label: "y",
            equal: false,
        };
        let f = Frame::new(&[pts], &axes).unwrap();
        // Second legend line's baseline, then its 6 px gap.
        assert!(f.py(10.0) >= M.2 + 14.0 + 15.0 + 6.0, "{}", f.py(10.0));
    }

    #[test]
    fn ticks_are_nice_and_cover_the_range() {
        assert_eq!(ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = ticks(-0.37, 0.52, 6);
        assert!(t.first().unwrap() >= &-0.37 && t.last().unwrap() <= &0.52 && t.len() >= 4);
    }

    #[test]
    fn a_line_chart_has_a_path_per_series_and_no_data_gives_a_note() {
        let s = Series {
            label: "a",
            colour: "red",
            points: vec![(0.0, 1.0), (1.0, 2.0), (f64::NAN, 0.0), (2.0, 0.5)],
        };
        let svg = line_chart(
            &[s],
            &Axes {
                x_label: "t",
                y_label: "y",
                equal: false,
            },
        );
        assert_eq!(svg.matches("<path").count(), 1);
        let d = svg
            .split("<path d=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .unwrap();
        assert_eq!(
            d.matches('M').count(),
            2,
            "the NaN breaks the line in two: {d}"
        );
        let none = line_chart(
            &[],
            &Axes {
                x_label: "t",
                y_label: "y",
                equal: false,
            },
        );
        assert!(none.contains("no data"));
    }
}
