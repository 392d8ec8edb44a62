//! Handling figures on constructed data with known answers.

use leanest_track::handling::{acc_lat, acc_long, corners, friction_use, CornerConfig, RoadSlope};

#[test]
fn slope_of_a_constant_grade_with_noise_free_altitude() {
    let s: Vec<f64> = (0..500).map(|i| i as f64 * 4.0).collect();
    let alt: Vec<f64> = s.iter().map(|x| 100.0 + 0.05 * x).collect();
    let r = RoadSlope::fit(&s, &alt, 100.0).unwrap();
    for x in [0.0, 500.0, 1999.0] {
        assert!((r.slope(x) - 0.05f64.atan()).abs() < 1e-12);
    }
}

#[test]
fn constant_acceleration() {
    // v² = v0² + 2 a s is exactly quadratic in... v²/2 linear in s: central
    // differences are exact.
    let s: Vec<f64> = (0..50).map(|i| i as f64 * 3.0).collect();
    let v: Vec<f64> = s.iter().map(|x| (25.0 + 2.0 * 0.7 * x).sqrt()).collect();
    for a in acc_long(&s, &v).unwrap() {
        assert!((a - 0.7).abs() < 1e-12);
    }
    assert_eq!(acc_lat(10.0, 0.02), 2.0);
}

#[test]
fn one_right_corner_and_friction_shares() {
    // Straight, 50 m of radius 25 m right-hander at 8 m/s, straight.
    let s: Vec<f64> = (0..200).map(|i| i as f64).collect();
    let k: Vec<f64> = s
        .iter()
        .map(|&x| {
            if (75.0..125.0).contains(&x) {
                0.04
            } else {
                0.0
            }
        })
        .collect();
    let v = vec![8.0; 200];
    let roll: Vec<f64> = k
        .iter()
        .map(|k| (64.0 * k / leanest_core::G).atan())
        .collect();
    let c = corners(&s, &k, &v, Some(&roll), &CornerConfig::default()).unwrap();
    assert_eq!(c.len(), 1);
    let c = c[0];
    assert_eq!((c.start, c.end, c.direction), (75, 124, 1));
    assert!((c.radius - 25.0).abs() < 1e-12 && (c.peak_acc_lat - 2.56).abs() < 1e-12);
    assert!((c.peak_lean.unwrap() - (2.56 / leanest_core::G).atan()).abs() < 1e-12);
    // At 1 m/s... time per sample 1/8 s; 50 of 200 samples use 2.56/(0.8 g) = 0.326.
    let t: Vec<f64> = s.iter().map(|x| x / 8.0).collect();
    let ay: Vec<f64> = k.iter().map(|k| acc_lat(8.0, *k)).collect();
    let f = friction_use(&t, &vec![0.0; 200], &ay, 0.8, 0.8, &[0.2, 0.5]).unwrap();
    assert!((f.peak - 2.56 / (0.8 * leanest_core::G)).abs() < 1e-12);
    let share = f.above[0].1;
    assert!((share - 50.0 / 199.0).abs() < 1e-12, "{share}");
    assert_eq!(f.above[1].1, 0.0);
}
