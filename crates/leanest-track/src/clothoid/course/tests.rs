//! Tests of the course fit: exact cases, the Huber penalty, the swing.

use super::*;

/// A criterium corner's curvature at `u` m from its start: a 6 m
/// clothoid into a 14 m radius, 16 m of arc, 6 m out.
fn corner(u: f64) -> f64 {
    let kmax = 1.0 / 14.0;
    if !(0.0..=28.0).contains(&u) {
        0.0
    } else if u < 6.0 {
        kmax * u / 6.0
    } else if u <= 22.0 {
        kmax
    } else {
        kmax * (28.0 - u) / 6.0
    }
}

/// Heading at `x` by fine trapezoid integration of `kappa` from 0.
fn heading(kappa: impl Fn(f64) -> f64, x: f64) -> f64 {
    let n = 4000;
    let d = x / n as f64;
    (0..n)
        .map(|i| 0.5 * d * (kappa(i as f64 * d) + kappa((i + 1) as f64 * d)))
        .sum()
}

/// Uniform noise of standard deviation `sigma` (xorshift from `seed`).
fn noise(seed: u64, sigma: f64) -> impl FnMut() -> f64 {
    let mut x = seed;
    move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x as f64 / u64::MAX as f64 - 0.5) * 2.0 * sigma * 3f64.sqrt()
    }
}

/// A clothoid's exact headings are reproduced: the model holds
/// `θ = θ0 + κ0 s + c s² / 2` exactly, so without the penalty (every
/// segment holding a fix keeps the system regular) the fit is exact
/// to rounding.
#[test]
fn exact_on_a_clothoid() {
    let (th0, k0, c) = (0.3, 0.01, 2e-4);
    let s: Vec<f64> = (0..60).map(|i| 3.0 + 7.3 * i as f64).collect();
    let course: Vec<f64> = s
        .iter()
        .map(|&x| wrap_pi(th0 + k0 * (x - 3.0) + 0.5 * c * (x - 3.0).powi(2)))
        .collect();
    let v = vec![10.0; s.len()];
    let cfg = CourseFitConfig {
        lambda: 0.0,
        knot_spacing: 10.0,
        ..CourseFitConfig::default()
    };
    let f = CourseCurvature::fit(&s, &course, &v, &cfg, 0.0).unwrap();
    for &x in &[3.0, 50.0, 200.0, 400.0] {
        assert!((f.curvature(x) - (k0 + c * (x - 3.0))).abs() < 1e-7, "{x}");
    }
    assert!(CourseCurvature::fit(&s[..2], &course[..2], &v[..2], &cfg, 0.0).is_err());
}

/// A criterium corner (straight, 6 m clothoid into a 14 m radius, 16 m
/// of arc, 6 m out, straight) seen by courses 12.5 m apart with 0.016
/// rad of noise, at four phases of the fixes against the corner: the
/// Huber penalty keeps the corner sharper than the quadratic one.
#[test]
fn huber_penalty_keeps_a_sharp_corner() {
    let kappa = |x: f64| corner(x - 100.0);
    let mut rnd = noise(0x9e37_79b9_7f4a_7c15u64, 0.016);
    let (mut err_l2, mut err_huber) = (0.0, 0.0);
    for phase in [0.0, 3.1, 6.2, 9.4] {
        let s: Vec<f64> = (0..18).map(|i| phase + 12.5 * i as f64).collect();
        let course: Vec<f64> = s.iter().map(|&x| heading(kappa, x) + rnd()).collect();
        let v = vec![12.5; s.len()];
        // The quadratic penalty at its own best weight (session 5),
        // not at the total-variation defaults' λ.
        let l2 = CourseFitConfig {
            huber_rate: 0.0,
            lambda: 30.0,
            ..CourseFitConfig::default()
        };
        let fit_l2 = CourseCurvature::fit(&s, &course, &v, &l2, 0.0).unwrap();
        let fit_h =
            CourseCurvature::fit(&s, &course, &v, &CourseFitConfig::default(), 0.0).unwrap();
        for j in 0..=400 {
            let x = 80.0 + 0.17 * j as f64;
            err_l2 += (fit_l2.curvature(x) - kappa(x)).powi(2);
            err_huber += (fit_h.curvature(x) - kappa(x)).powi(2);
        }
    }
    assert!(err_huber < 0.8 * err_l2, "huber {err_huber} vs l2 {err_l2}");
}

/// A chicane (6 m clothoids into a 14 m right-hand arc of 16 m, then
/// the same to the left) at 12 m/s, fixes 12 m apart at four phases,
/// the courses those of an antenna 0.9 m up a bike whose rider leans
/// in balance 0.15 s ahead of the path, plus 0.01 rad of noise. Fitted
/// with the swing modelled, the curvature comes out closer to the road's
/// than with the swing left in the courses.
#[test]
fn modelling_the_swing_recovers_a_chicane() {
    let (v, lead, height) = (12.0, 0.15, 0.9);
    let kappa = |x: f64| corner(x - 100.0) - corner(x - 128.0);
    // The antenna's swing `height cos(phi) phi' / v`, with the lean
    // rate by central difference of the led balance along the path.
    let lean = |x: f64| (v * v * kappa(x + v * lead) / G).atan();
    let swing = |x: f64| {
        let d = 0.05;
        height * lean(x).cos() * (lean(x + d) - lean(x - d)) / (2.0 * d)
    };
    let mut rnd = noise(0x2545_f491_4f6c_dd1du64, 0.01);
    let cfg = CourseFitConfig {
        antenna: AntennaMount { ahead: 0.0, height },
        ..CourseFitConfig::default()
    };
    let off = CourseFitConfig {
        swing: false,
        ..cfg
    };
    let (mut err_on, mut err_off, mut swing_rms) = (0.0, 0.0, 0.0);
    for phase in [0.0, 3.1, 6.2, 9.4] {
        let s: Vec<f64> = (0..22).map(|i| phase + 12.0 * i as f64).collect();
        let course: Vec<f64> = s
            .iter()
            .map(|&x| heading(kappa, x) + swing(x) + rnd())
            .collect();
        swing_rms += s.iter().map(|&x| swing(x).powi(2)).sum::<f64>();
        let sp = vec![v; s.len()];
        let on = CourseCurvature::fit(&s, &course, &sp, &cfg, lead).unwrap();
        let no = CourseCurvature::fit(&s, &course, &sp, &off, lead).unwrap();
        for j in 0..=500 {
            let x = 90.0 + 0.15 * j as f64;
            err_on += (on.curvature(x) - kappa(x)).powi(2);
            err_off += (no.curvature(x) - kappa(x)).powi(2);
        }
    }
    let rms = |e: f64| (e / 2004.0).sqrt();
    eprintln!(
        "swing at the fixes {:.3} rad RMS; curvature RMSE with the swing modelled {:.4}, left in {:.4} 1/m",
        (swing_rms / 88.0).sqrt(),
        rms(err_on),
        rms(err_off)
    );
    assert!(err_on < 0.7 * err_off, "on {err_on} vs off {err_off}");
}

/// Courses that are exactly the module's model, `θ + β <(v² κ)'>`, for
/// a corner whose speed drops 2 m/s as it turns in (a knot-aligned
/// 8 m ramp to 0.05 1/m and back, fixes every 2 m, a nearly free
/// penalty; the speed's kinks on fixes, as the fit's speeds are linear
/// between them): the fit gives the curvature back (to 1e-7 1/m), and
/// the same courses read with a constant speed (which changes the
/// swing's `v²`, its `v(x) / v_i` and the led station) miss it by
/// 3e-3 1/m.
#[test]
fn the_swing_follows_the_speed_change() {
    let kappa = |x: f64| {
        let up = ((x - 100.0) / 8.0).clamp(0.0, 1.0);
        let down = ((x - 200.0) / 8.0).clamp(0.0, 1.0);
        0.05 * (up - down)
    };
    let speed = |x: f64| {
        let slow = ((x - 90.0) / 20.0).clamp(0.0, 1.0);
        let fast = ((x - 196.0) / 20.0).clamp(0.0, 1.0);
        12.5 - 2.0 * (slow - fast)
    };
    let (height, lead) = (0.9, 0.15);
    let s: Vec<f64> = (0..=150).map(|i| 2.0 * i as f64).collect();
    let v: Vec<f64> = s.iter().map(|&x| speed(x)).collect();
    let theta = |x: f64| {
        let n = (x / 0.01).round() as usize;
        (0..n)
            .map(|j| 0.01 * kappa((j as f64 + 0.5) * 0.01))
            .sum::<f64>()
    };
    let u = |x: f64| speed(x).powi(2) * kappa(x);
    let course: Vec<f64> = s
        .iter()
        .zip(&v)
        .map(|(&si, &vi)| {
            // Half the fix spacing either side of the lean.
            let x = si + vi * lead;
            let (lo, hi) = ((x - 1.0).max(0.0), (x + 1.0).min(300.0));
            let cos_phi = 1.0 / (u(x) / G).hypot(1.0);
            let beta = height * cos_phi.powi(3) * speed(x) / (G * vi);
            theta(si) + beta * (u(hi) - u(lo)) / (hi - lo)
        })
        .collect();
    let cfg = CourseFitConfig {
        lambda: 1e-6,
        huber_rate: 0.0,
        antenna: AntennaMount { ahead: 0.0, height },
        ..CourseFitConfig::default()
    };
    let err = |f: &CourseCurvature| {
        (0..=2600)
            .map(|j| 20.0 + 0.1 * j as f64)
            .map(|x| (f.curvature(x) - kappa(x)).abs())
            .fold(0.0f64, f64::max)
    };
    let fit = CourseCurvature::fit(&s, &course, &v, &cfg, lead).unwrap();
    let flat = vec![11.5; s.len()];
    let constant = CourseCurvature::fit(&s, &course, &flat, &cfg, lead).unwrap();
    let (a, b) = (err(&fit), err(&constant));
    eprintln!("largest curvature error: speeds given {a:.2e}, constant speed {b:.2e} 1/m");
    assert!(a < 1e-6, "{a}");
    assert!(b > 1e-3, "{a} vs {b}");
}

/// A lead or a speed far beyond a bicycle's only reaches
/// [`MAX_SWING_REACH`] knots: the band stays narrow and the fit
/// finishes, finite; a NaN lead is refused.
#[test]
fn an_absurd_lead_stays_bounded() {
    let s: Vec<f64> = (0..2000).map(|i| 12.0 * i as f64).collect();
    let course: Vec<f64> = s.iter().map(|&x| (x / 500.0).sin()).collect();
    let mut v = vec![12.0; s.len()];
    v[700] = 200.0;
    let cfg = CourseFitConfig {
        antenna: AntennaMount {
            ahead: 0.0,
            height: 0.9,
        },
        ..CourseFitConfig::default()
    };
    for lead in [1e9, -1e9, 0.15] {
        let f = CourseCurvature::fit(&s, &course, &v, &cfg, lead).unwrap();
        assert!(f.kappa.iter().all(|k| k.is_finite()), "{lead}");
    }
    assert!(CourseCurvature::fit(&s, &course, &v, &cfg, f64::NAN).is_err());
}
