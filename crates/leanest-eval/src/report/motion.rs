//! The ride's static charts: the g-g diagram with its friction ellipse and
//! the lean histogram while cornering.

use super::rows::{resample, roll_any};
use super::svg::{self, Axes, Series};
use super::{axis, ReportInput};
use leanest_core::G;

/// Most dots on the g-g diagram.
const MAX_POINTS: usize = 3000;
use std::fmt::Write;

pub(super) fn gg_section(input: &ReportInput, out: &mut String) {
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

/// |roll| above which a moment counts as cornering in the lean histogram,
/// deg: above the few degrees a rider weaves on a straight.
pub const CORNERING_DEG: f64 = 5.0;

/// Lean histogram over cornering time only (|roll| above
/// [`CORNERING_DEG`]), left and right side by side, in per cent of the
/// cornering time.
pub(super) fn histogram_section(input: &ReportInput, out: &mut String) {
    let Some(roll) = roll_any(input) else { return };
    let deg: Vec<f64> = roll
        .iter()
        .filter(|r| r.is_finite())
        .map(|r| r.to_degrees())
        .collect();
    let total = deg.len();
    let corner: Vec<f64> = deg
        .into_iter()
        .filter(|d| d.abs() > CORNERING_DEG)
        .collect();
    if corner.is_empty() {
        return;
    }
    let top = corner.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    let width = ((top - CORNERING_DEG) / 20.0).max(1.0).ceil();
    let bins = ((top - CORNERING_DEG) / width).ceil().max(1.0) as usize;
    let (mut left, mut right) = (vec![0usize; bins], vec![0usize; bins]);
    for d in &corner {
        let k = (((d.abs() - CORNERING_DEG) / width) as usize).min(bins - 1);
        if *d < 0.0 {
            left[k] += 1;
        } else {
            right[k] += 1;
        }
    }
    let n = corner.len() as f64;
    let pct = |c: usize| 100.0 * c as f64 / n;
    let peak = left
        .iter()
        .chain(&right)
        .map(|&c| pct(c))
        .fold(0.0, f64::max);
    let hi = CORNERING_DEG + width * bins as f64;
    let frame_pts = Series {
        label: "",
        colour: "",
        // Room above the tallest bar for the two legend lines.
        points: vec![
            (CORNERING_DEG, 0.0),
            (hi, svg::Frame::legend_room(peak, 0.0, 2)),
        ],
    };
    let Some(mut f) = svg::Frame::new(
        &[frame_pts],
        &Axes {
            x_label: "|roll| [deg]",
            y_label: "cornering time [%]",
            equal: false,
        },
    ) else {
        return;
    };
    for k in 0..bins {
        let a = CORNERING_DEG + width * k as f64;
        let m = a + 0.5 * width;
        f.bar(a, m, pct(left[k]), "#1f5fbf");
        f.bar(m, a + width, pct(right[k]), "#c0392b");
    }
    let (nl, nr) = (left.iter().sum::<usize>(), right.iter().sum::<usize>());
    f.legend(&[
        (
            &format!("left, {:.0} % of cornering", 100.0 * nl as f64 / n),
            "#1f5fbf",
        ),
        (&format!("right, {:.0} %", 100.0 * nr as f64 / n), "#c0392b"),
    ]);
    let _ = write!(
        out,
        "<h2>Lean histogram, cornering only</h2><p class=\"note\">Samples with |roll| above {CORNERING_DEG} deg: {:.0} % of the ride's {total} samples.</p>{}",
        100.0 * n / total.max(1) as f64,
        f.finish()
    );
}
