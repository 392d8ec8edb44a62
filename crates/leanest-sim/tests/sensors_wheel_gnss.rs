//! Wheel encoder and GNSS against the physics they claim: count resolution,
//! lean-induced radius bias, slip, latency, antenna lever arm, course.

mod sensors_common;

use leanest_core::geodesy::{Geodetic, LocalNed};
use leanest_core::kinematics::{wrap_pi, Attitude, Ned};
use leanest_sim::sensors::encoder::rolling_radius;
use leanest_sim::sensors::noise::mean_std;
use leanest_sim::sensors::{SensorConfig, Sensors};
use leanest_sim::truth::TruthSample;
use sensors_common::{run, turn, DT, ORIGIN};

#[test]
fn encoder_speed_is_exact_to_one_count_per_window_on_a_straight() {
    let cfg = SensorConfig::ideal();
    let v = 23.7;
    let mut s = Sensors::new(&cfg, 1, DT, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
    let res = s.encoder().resolution();
    assert!((res - std::f64::consts::TAU * 0.30 / (100.0 * 0.1)).abs() < 1e-12);
    for k in 0..=5000 {
        let tr = turn(k as f64 * DT, v, 0.0);
        s.step(&tr);
        if k >= 100 && k % 10 == 0 {
            let m = s.read(&tr).speed;
            assert!((m - v).abs() <= res + 1e-9, "t {} speed {m}", tr.t);
        }
    }
}

#[test]
fn encoder_over_reads_at_lean_by_the_radius_ratio() {
    // Road roll 45 degrees on a straight: (v_m - v)/v_m = (R0 - R)/R0.
    // Reading every window (non-overlapping) and averaging over T = 20 s
    // telescopes the counts: the mean is exact to one count over T.
    let cfg = SensorConfig::ideal();
    let (v, phi) = (20.0, 45f64.to_radians());
    let lean = |t: f64| TruthSample {
        road_roll: phi,
        ..turn(t, v, 0.0)
    };
    let rows = run(&cfg, 1, 20.0, 100, lean);
    let speeds: Vec<f64> = rows.iter().skip(1).map(|r| r.1.speed).collect();
    let (m, _) = mean_std(&speeds);
    let (r0, ct) = (cfg.encoder.radius, cfg.encoder.ct);
    let deficit = (r0 - rolling_radius(r0, ct, phi)) / r0;
    assert!((deficit - ct * (1.0 - phi.cos()) / r0).abs() < 1e-15);
    let tol = std::f64::consts::TAU * r0 / 100.0 / 20.0 / m;
    assert!(
        ((m - v) / m - deficit).abs() < tol,
        "{} vs {deficit}",
        (m - v) / m
    );
    assert!(deficit > 0.07 && deficit < 0.09);
    // Slip: the wheel surface runs (1 + s) faster.
    let slip = |t: f64| TruthSample {
        wheel_slip: 0.05,
        ..turn(t, v, 0.0)
    };
    let rows = run(&cfg, 1, 20.0, 100, slip);
    let (m, _) = mean_std(&rows.iter().skip(1).map(|r| r.1.speed).collect::<Vec<_>>());
    assert!((m / (v * 1.05) - 1.0).abs() < tol);
}

#[test]
fn gnss_fix_is_the_truth_one_latency_ago_when_errors_are_off() {
    let mut cfg = SensorConfig::ideal();
    cfg.gnss.latency = 0.1;
    cfg.mount.gnss_lever_arm = [0.0; 3];
    let (v, r) = (15.0, 0.3);
    let rows = run(&cfg, 1, 5.0, 10, |t| turn(t, v, r));
    let plane = LocalNed::new(ORIGIN);
    let mut fixes = 0;
    for (tr, row) in &rows {
        let k = (tr.t * 10.0).round();
        let on_grid = (tr.t * 10.0 - k).abs() < 1e-6;
        match row.gnss {
            None => assert!(!on_grid || tr.t < 0.1 - 1e-9, "missing fix at {}", tr.t),
            Some(f) => {
                assert!(on_grid, "fix off the 10 Hz grid at {}", tr.t);
                fixes += 1;
                let then = turn(tr.t - 0.1, v, r);
                let p = plane.to_ned(Geodetic {
                    lat_deg: f.lat,
                    lon_deg: f.lon,
                    alt: ORIGIN.alt,
                });
                assert!((p.n - then.pos.n).abs() < 1e-6 && (p.e - then.pos.e).abs() < 1e-6);
                assert!((f.alt - (ORIGIN.alt - then.pos.d)).abs() < 1e-9);
                assert!((f.gnss_speed - v).abs() < 1e-9);
                assert!((wrap_pi(f.course - then.att.yaw)).abs() < 1e-9);
                // Not the current position: 1.5 m behind at 15 m/s.
                let now = turn(tr.t, v, r);
                assert!((p.n - now.pos.n).hypot(p.e - now.pos.e) > 1.4);
            }
        }
    }
    assert_eq!(fixes, 50); // t = 0.1, 0.2, ..., 5.0
}

#[test]
fn gnss_antenna_swings_with_the_lean() {
    // Standing still facing north at 30 degrees of lean (right), antenna
    // 1 m up: R (0, 0, -1) = (0, sin(phi), -cos(phi)), so it sits 0.5 m
    // east of the contact point and cos(30 deg) m up.
    let mut cfg = SensorConfig::ideal();
    cfg.mount.gnss_lever_arm = [0.0, 0.0, -1.0];
    let phi = 30f64.to_radians();
    let lean = |t: f64| TruthSample {
        t,
        att: Attitude {
            roll: phi,
            ..Default::default()
        },
        ..Default::default()
    };
    let rows = run(&cfg, 1, 0.2, 10, lean);
    let f = rows[0].1.gnss.unwrap_or_else(|| panic!("no fix at t = 0"));
    let p = LocalNed::new(ORIGIN).to_ned(Geodetic {
        lat_deg: f.lat,
        lon_deg: f.lon,
        alt: ORIGIN.alt,
    });
    assert!(p.n.abs() < 1e-6 && (p.e - phi.sin()).abs() < 1e-6, "{p:?}");
    assert!((f.alt - ORIGIN.alt - phi.cos()).abs() < 1e-9);
}

#[test]
fn course_is_frozen_below_the_minimum_speed() {
    let cfg = SensorConfig::ideal();
    let rows = run(&cfg, 1, 2.0, 100, |t| {
        // Heading east at 10 m/s for 1 s, then crawling north at 0.2 m/s.
        let mut tr = turn(t, 0.0, 0.0);
        tr.vel = if t <= 1.0 {
            Ned {
                n: 0.0,
                e: 10.0,
                d: 0.0,
            }
        } else {
            Ned {
                n: 0.2,
                e: 0.0,
                d: 0.0,
            }
        };
        tr
    });
    for (tr, row) in rows {
        let f = row
            .gnss
            .unwrap_or_else(|| panic!("ideal 10 Hz GNSS must fix at {}", tr.t));
        assert!((f.course - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}
