//! G1 Hermite clothoids against analytic cases, round trips, and splines.

use leanest_track::clothoid::{g1_hermite, ClothoidSpline, FitMethod};
use std::f64::consts::PI;

#[test]
fn straight_line() {
    let c = g1_hermite(1.0, 2.0, 0.9272952180016122, 4.0, 6.0, 0.9272952180016122).unwrap();
    // atan2(4, 3) = 0.9273... (east over north): the chord itself, length 5.
    assert!(
        (c.length - 5.0).abs() < 1e-10 && c.kappa0.abs() < 1e-10 && c.dkappa.abs() < 1e-10,
        "{c:?}"
    );
}

#[test]
fn circle_arcs() {
    // From heading 0 at the origin, a right turn of radius R through angle α
    // ends at (R sin α, R (1 - cos α)) with heading α: κ0 = 1/R, κ' = 0, L = R α
    // (R < 0 with α < 0 is the mirrored left turn).
    for &(r, alpha) in &[
        (10.0, 0.3),
        (25.0, PI / 2.0),
        (5.0, 2.5),
        (-100.0, -1.0),
        (1e4, 1e-4),
    ] {
        // 1 - cos α = 2 sin²(α/2), without cancellation for tiny α.
        let (x1, y1) = (r * f64::sin(alpha), 2.0 * r * f64::sin(0.5 * alpha).powi(2));
        let c = g1_hermite(0.0, 0.0, 0.0, x1, y1, alpha).unwrap();
        let tol = 1e-10;
        assert!(
            (c.kappa0 - 1.0 / r).abs() < tol / r.abs(),
            "R={r} a={alpha}: {c:?}"
        );
        assert!(c.dkappa.abs() < tol / (r * r), "R={r} a={alpha}: {c:?}");
        assert!(
            (c.length - r * alpha).abs() < tol * r.abs().max(1.0),
            "R={r} a={alpha}: {c:?}"
        );
    }
}

#[test]
fn round_trip_end_pose() {
    // Deterministic sweep of start/end headings over (-π, π) and chord directions.
    let mut worst: f64 = 0.0;
    for i in 0..23 {
        for j in 0..23 {
            let th0 = -3.0 + 6.0 * i as f64 / 22.0;
            let th1 = -3.0 + 6.0 * j as f64 / 22.0 + 0.01;
            let (x1, y1) = (3.0 + 0.1 * i as f64, -2.0 + 0.2 * j as f64);
            let c = g1_hermite(1.0, -1.0, th0, x1, y1, th1).unwrap();
            let (x, y, th) = c.end_pose();
            let dth = leanest_core::kinematics::wrap_pi(th - th1);
            worst = worst.max((x - x1).abs()).max((y - y1).abs()).max(dth.abs());
        }
    }
    assert!(worst < 1e-10, "worst end-pose error {worst}");
}

#[test]
fn clothoid_curvature_recovered() {
    // A true clothoid κ(s) = 0.01 + 0.002 s, sampled at 2 m: the G1 segment
    // through two samples with exact headings is that clothoid (uniqueness).
    let truth = leanest_track::clothoid::Clothoid {
        x0: 0.0,
        y0: 0.0,
        theta0: 0.2,
        kappa0: 0.01,
        dkappa: 0.002,
        length: 30.0,
    };
    let p = truth.position(30.0);
    let c = g1_hermite(0.0, 0.0, 0.2, p[0], p[1], truth.heading(30.0)).unwrap();
    assert!(
        (c.kappa0 - 0.01).abs() < 1e-12
            && (c.dkappa - 0.002).abs() < 1e-13
            && (c.length - 30.0).abs() < 1e-10,
        "{c:?}"
    );
}

fn circle_points(r: f64, n: usize, step: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let a = i as f64 * step / r;
            [r * a.sin(), r * (1.0 - a.cos())]
        })
        .collect()
}

#[test]
fn interpolating_spline_on_a_circle() {
    let pts = circle_points(40.0, 30, 8.0);
    let sp = ClothoidSpline::fit(&pts, FitMethod::interpolate()).unwrap();
    // Three-point headings are exact on a circle, so every segment is the arc.
    for k in 0..100 {
        let s = sp.length() * k as f64 / 99.0;
        assert!(
            (sp.curvature(s) - 1.0 / 40.0).abs() < 1e-9,
            "{}",
            sp.curvature(s)
        );
    }
    assert!((sp.length() - 29.0 * 8.0).abs() < 1e-8);
    let (s, off) = sp.project([40.0, 40.0]); // the centre-facing point a quarter round
    assert!(
        (s - 40.0 * PI / 2.0).abs() < 1e-6 && (off - 0.0).abs() < 1e-6,
        "{s} {off}"
    );
    assert!(sp
        .fix_s()
        .iter()
        .zip(0..)
        .all(|(s, i)| (s - 8.0 * i as f64).abs() < 1e-8));
}

#[test]
fn smoothing_spline_on_a_clean_circle() {
    let pts = circle_points(60.0, 60, 7.0);
    let sp = ClothoidSpline::fit(&pts, FitMethod::smooth()).unwrap();
    // Noise-free points: the fit should pass within millimetres, curvature
    // within a few percent (the penalty only pulls κ' towards 0, which a circle has).
    assert!(sp.residual_rms() < 1e-2, "rms {}", sp.residual_rms());
    for k in 5..95 {
        let s = sp.length() * k as f64 / 100.0;
        assert!(
            (sp.curvature(s) * 60.0 - 1.0).abs() < 0.02,
            "{}",
            sp.curvature(s) * 60.0
        );
    }
    assert!(sp.max_gap() < 1e-3, "gap {}", sp.max_gap());
}

#[test]
fn bad_input_is_an_error() {
    assert!(g1_hermite(0.0, 0.0, 0.0, 0.0, 0.0, 1.0).is_err());
    assert!(g1_hermite(f64::NAN, 0.0, 0.0, 1.0, 0.0, 1.0).is_err());
    assert!(ClothoidSpline::fit(&[[0.0, 0.0]], FitMethod::interpolate()).is_err());
    assert!(ClothoidSpline::fit(&[[0.0, 0.0], [1.0, f64::NAN]], FitMethod::smooth()).is_err());
}

/// Dense noisy fixes (10 Hz at 10 m/s: 1 m apart, each off the path by up
/// to ±0.4 m, uniform and independent): the raw chords are longer than
/// the circle by `E[e^2] / (2 L)` a chord, `e` the difference of two
/// offsets (variance 2 · 0.4^2 / 3 = 0.107 m^2), i.e. 5 %, which a curve
/// of fixed length could only put into loops. Over chords of at least
/// 4.7 m (the fit's sigma at 10 Hz, `1.5 sqrt(10)`) the excess is
/// 0.107 / 9.4 / 4.7 = 0.24 % and the cut corners 4.7^2 / (24 · 60^2) =
/// 0.03 %: the fitted length must be within 1 % of the circle's, and the
/// curvature within 20 % of 1/60 everywhere (a loop would reverse it).
#[test]
fn dense_noisy_fixes_do_not_lengthen_the_curve() {
    let r = 60.0;
    let n = (2.0 * PI * r).round() as usize;
    let pts: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let a = i as f64 / r;
            let h = (i as f64 * 12.9898).sin() * 43758.5453;
            let off = 0.8 * (h - h.floor() - 0.5);
            [(r + off) * a.sin(), r - (r + off) * a.cos()]
        })
        .collect();
    let cfg = leanest_track::clothoid::SmoothConfig {
        sigma: 1.5 * 10f64.sqrt(),
        // Fixes 1 m apart with a per-second sigma: their errors are not
        // independent at the fit's sigma, so no cross-validation (the
        // pipeline turns it off below 0.9 s between fixes too).
        lambda_from_fixes: false,
        ..Default::default()
    };
    let sp = ClothoidSpline::fit(&pts, FitMethod::Smooth(cfg)).unwrap();
    let want = (n - 1) as f64;
    assert!(
        (sp.length() / want - 1.0).abs() < 0.01,
        "length {} against {want}",
        sp.length()
    );
    for k in 5..95 {
        let s = sp.length() * k as f64 / 100.0;
        let c = sp.curvature(s) * r;
        assert!((c - 1.0).abs() < 0.2, "curvature x R {c} at {s}");
    }
}
