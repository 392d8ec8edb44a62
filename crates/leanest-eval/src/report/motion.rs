//! The ride's motion sections of the report: the map coloured by lean, the
//! g-g diagram with its friction ellipse, and the lean histogram.

use super::svg::{self, Axes, Series};
use super::{axis, reference, ReportInput, MAX_POINTS};
use crate::evaluate::align;
use leanest_core::geodesy::{Geodetic, LocalNed};
use leanest_core::G;
use std::fmt::Write;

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

pub(super) fn map_section(input: &ReportInput, out: &mut String) {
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

pub(super) fn histogram_section(input: &ReportInput, out: &mut String) {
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
