//! Tests of the distance alignment.

use super::*;
use std::f64::consts::{PI, TAU};

/// Roll as a function of the distance along the road, rad.
const L: f64 = 200.0;
fn roll_at(a: f64) -> f64 {
    0.5 * (TAU * a / L).sin()
}

/// A log on clock `t0 + t`, rows every `dt` s at the arc positions
/// `a(t)`, placed by `at(a)` (east, north), roll `roll_at(a)`.
fn log(
    name: &str,
    t0: f64,
    dt: f64,
    n: usize,
    a: impl Fn(f64) -> f64,
    at: impl Fn(f64) -> [f64; 2],
) -> Log {
    let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let arc: Vec<f64> = t.iter().map(|&t| a(t)).collect();
    let p: Vec<[f64; 2]> = arc.iter().map(|&a| at(a)).collect();
    Log::from_columns(
        name,
        ["t", "t_log", "pos_e_ref", "pos_n_ref", "roll", "arc"]
            .map(String::from)
            .to_vec(),
        vec![
            t.clone(),
            t.iter().map(|x| x + t0).collect(),
            p.iter().map(|p| p[0]).collect(),
            p.iter().map(|p| p[1]).collect(),
            arc.iter().map(|&a| roll_at(a)).collect(),
            arc,
        ],
    )
    .unwrap()
}

/// A 270 degree arc of radius `R`, centre `(cx, 0)`.
const R: f64 = 80.0;
fn arc_at(cx: f64) -> impl Fn(f64) -> [f64; 2] {
    move |a| [cx + R * (a / R).cos(), R * (a / R).sin()]
}

#[test]
fn another_rider_on_another_clock_and_rate_is_read_at_the_same_places() {
    let len = 1.5 * PI * R;
    let (v1, v2) = (15.0, 12.0);
    let a = log(
        "a.csv",
        0.0,
        0.1,
        (len / v1 / 0.1) as usize + 1,
        |t| v1 * t,
        arc_at(0.0),
    );
    let dt2 = 1.0 / 7.0;
    let b = log(
        "b.csv",
        1000.0,
        dt2,
        (len / v2 / dt2) as usize + 1,
        |t| v2 * t,
        arc_at(0.0),
    );
    let m = distance_map(&a, &b).unwrap();
    assert!(!m.closed && m.passes == 1);
    assert!(m.median_residual < 0.01, "{}", m.median_residual);
    let roll = read(b.column("roll").unwrap(), &m.at);
    // Error at input 1's vertex i: linear interpolation over b's spacing
    // h in arc length, h^2/8 max|f''|, plus the arc-against-chord offset
    // of the distance coordinate over the n chords of a's between b's
    // rows and the vertex, each R (theta - 2 sin(theta/2)), times max|f'|.
    let (h, c) = (v2 * dt2, v1 * 0.1);
    let theta = c / R;
    let delta = R * (theta - 2.0 * (theta / 2.0).sin());
    let n = (h / c).ceil() + 1.0;
    let k = TAU / L;
    let bound = h * h / 8.0 * 0.5 * k * k + n * delta * 0.5 * k + 1e-9;
    let b_end = b.column("arc").unwrap().last().copied().unwrap();
    let arc_a = a.column("arc").unwrap();
    let mut covered = 0;
    for (i, (&r, &s)) in roll.iter().zip(arc_a).enumerate() {
        if s < b_end - 1e-6 {
            assert!(r.is_finite(), "row {i} at {s} m is within b");
            assert!(
                (r - roll_at(s)).abs() <= bound,
                "row {i}: {r} vs {} (bound {bound})",
                roll_at(s)
            );
            covered += 1;
        } else if s > b_end + 1e-6 {
            assert!(
                r.is_nan(),
                "row {i} at {s} m is beyond b's last row at {b_end} m"
            );
        }
    }
    assert!(covered as f64 > 0.95 * a.len() as f64);
}

#[test]
fn a_ride_on_another_road_is_refused_naming_both() {
    let len = 1.5 * PI * R;
    let a = log(
        "a.csv",
        0.0,
        0.1,
        (len / 15.0 / 0.1) as usize,
        |t| 15.0 * t,
        arc_at(0.0),
    );
    let b = log(
        "b.csv",
        0.0,
        0.1,
        (len / 15.0 / 0.1) as usize,
        |t| 15.0 * t,
        arc_at(100.0),
    );
    let e = distance_map(&a, &b).unwrap_err();
    assert!(
        e.contains("a.csv") && e.contains("b.csv") && e.contains("not on the same road"),
        "{e}"
    );
}

#[test]
fn a_long_ride_on_another_road_is_refused_in_linear_time() {
    // Two 30 km straight rides at 10 Hz, 15 m/s (20,000 fixes each),
    // 40 m apart: every fix of b is beyond the gate, and a scan of all
    // of a's segments per fix would measure 4e8 distances. The grid
    // reads at most 3 x 3 cells of 50 m per fix, each listing the
    // segments (1.5 m long) whose box touches it: at most 50 / 1.5 + 2
    // per cell on a straight road crossing three cells along it.
    let n = 20_000;
    let a = log("a.csv", 0.0, 0.1, n, |t| 15.0 * t, |s| [s, 0.0]);
    let b = log("b.csv", 0.0, 0.1, n, |t| 15.0 * t, |s| [s, 40.0]);
    EVALUATIONS.with(|c| c.set(0));
    let e = distance_map(&a, &b).unwrap_err();
    let evals = EVALUATIONS.with(|c| c.get());
    assert!(
        e.contains("a.csv") && e.contains("b.csv") && e.contains("not on the same road"),
        "{e}"
    );
    assert!(e.contains("100 % of them over it"), "{e}");
    let per_fix = 3.0 * (50.0 / 1.5 + 2.0);
    assert!(
        (evals as f64) <= per_fix * n as f64,
        "{evals} distances measured for {n} fixes"
    );
}

/// Lemniscate of Bernoulli of half width `A` (crossing itself at right
/// angles at the origin), sampled by arc length: (points, arc).
const A: f64 = 100.0;
fn lemniscate() -> (Vec<[f64; 2]>, Vec<f64>) {
    let n = 200_000;
    let p: Vec<[f64; 2]> = (0..=n)
        .map(|i| {
            let u = TAU * i as f64 / n as f64;
            let d = 1.0 + u.sin().powi(2);
            [A * u.cos() / d, A * u.sin() * u.cos() / d]
        })
        .collect();
    let mut s = vec![0.0];
    for w in p.windows(2) {
        s.push(s.last().unwrap() + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
    }
    (p, s)
}

#[test]
fn a_figure_eight_is_followed_through_its_crossing() {
    let (p, s) = lemniscate();
    let len = *s.last().unwrap();
    // Point at arc `a`, moved `off` m to the left of the direction of travel.
    let at = |off: f64| {
        let (p, s) = (p.clone(), s.clone());
        move |a: f64| {
            let j = s.partition_point(|&x| x < a).clamp(1, s.len() - 1);
            let (q0, q1) = (p[j - 1], p[j]);
            let f = (a - s[j - 1]) / (s[j] - s[j - 1]);
            let (dx, dy) = (q1[0] - q0[0], q1[1] - q0[1]);
            let l = dx.hypot(dy);
            [q0[0] + f * dx - off * dy / l, q0[1] + f * dy + off * dx / l]
        }
    };
    // Another rider 3 m to the side: near the crossing the other branch
    // is nearer than its own for a nearest-point search.
    let a = log(
        "a.csv",
        0.0,
        0.1,
        (len / 15.0 / 0.1) as usize,
        |t| 15.0 * t,
        at(0.0),
    );
    let b = log(
        "b.csv",
        5000.0,
        0.1,
        (len / 12.0 / 0.1) as usize,
        |t| 12.0 * t,
        at(3.0),
    );
    let m = distance_map(&a, &b).unwrap();
    assert!(
        (m.median_residual - 3.0).abs() < 0.1,
        "{}",
        m.median_residual
    );
    let (arc_a, arc_b) = (a.column("arc").unwrap(), b.column("arc").unwrap());
    let mut covered = 0;
    for (i, x) in m.at.iter().enumerate() {
        if let Some((j, f)) = *x {
            let sb = arc_b[j] + f * (arc_b[(j + 1).min(arc_b.len() - 1)] - arc_b[j]);
            // On the 3 m offset line the chord foot moves by at most
            // off * theta per chord; 1 m is generous, a jump is a half loop.
            assert!(
                (sb - arc_a[i]).abs() < 1.0,
                "row {i}: b at {sb} m, a at {} m",
                arc_a[i]
            );
            covered += 1;
        }
    }
    assert!(
        covered as f64 > 0.95 * a.len() as f64,
        "{covered} of {}",
        a.len()
    );
}
