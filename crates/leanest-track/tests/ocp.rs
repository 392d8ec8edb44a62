//! The optimal-control tracker on analytic tracks: equilibria, signs, the
//! roll lead, the no-pedalling rule, the Jacobians and the convergence flag.

use leanest_track::ocp::integrate::{step, step_jac, Interval};
use leanest_track::ocp::model::{rhs, rhs_jac, rhs_sens, rotate, Control, Road, Sens, State, NX};
use leanest_track::ocp::{solve, OcpError, Params, Track};

fn solved(track: &Track, p: &Params) -> leanest_track::ocp::Solution {
    match solve(track, p, &mut |_, _| {}) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

/// On a long circle at constant speed the rider settles on the pendulum's
/// equilibrium phi = v^2 k / g, on the path, at the GPS speed.
#[test]
fn circle_settles_on_the_pendulum_equilibrium() {
    let (v, k) = (8.0, 1.0 / 30.0);
    let p = Params::default();
    let t = Track::sample(600.0, 0.5, |_| (k, 0.0, v)).unwrap();
    let sol = solved(&t, &p);
    assert!(sol.convergence.converged);
    let mid = sol.s.iter().position(|&s| s >= 300.0).unwrap();
    let phi_eq = v * v * k / p.gravity;
    // Exponential transients have died out after 300 m (time constants < 2 s).
    assert!(
        (sol.roll[mid] - phi_eq).abs() < 1e-3,
        "{} vs {phi_eq}",
        sol.roll[mid]
    );
    assert!((sol.acc_lat[mid] - v * v * k).abs() < 1e-2);
    assert!(sol.n[mid].abs() < 1e-2);
    assert!((sol.speed[mid] - v).abs() < 1e-2);
    assert!(sol.roll[mid] > 0.0, "a right turn leans right");
}

/// A left turn mirrors a right turn exactly.
#[test]
fn mirror_symmetry() {
    let p = Params::default();
    let prof = |s: f64| {
        if (100.0..160.0).contains(&s) {
            0.04
        } else {
            0.0
        }
    };
    let r = solved(
        &Track::sample(300.0, 0.5, |s| (prof(s), 0.0, 9.0)).unwrap(),
        &p,
    );
    let l = solved(
        &Track::sample(300.0, 0.5, |s| (-prof(s), 0.0, 9.0)).unwrap(),
        &p,
    );
    for k in 0..r.roll.len() {
        assert!((r.roll[k] + l.roll[k]).abs() < 1e-6);
        assert!((r.speed[k] - l.speed[k]).abs() < 1e-6);
    }
}

/// The bounded solution of the unstable pendulum leans before the path
/// bends (countersteering lead): roll is already into the turn before a
/// clothoid entry begins.
#[test]
fn roll_leads_the_curvature() {
    let p = Params::default();
    let v = 10.0;
    // Straight to 200 m, clothoid ramp over 20 m to k = 0.04, then the arc.
    let k = |s: f64| ((s - 200.0) / 20.0).clamp(0.0, 1.0) * 0.04;
    let sol = solved(&Track::sample(400.0, 0.5, |s| (k(s), 0.0, v)).unwrap(), &p);
    let before = sol.s.iter().position(|&s| s >= 198.0).unwrap();
    assert!(
        sol.roll[before] > 0.005,
        "roll {} before the entry",
        sol.roll[before]
    );
    // and the heading stays tracked: offset well under the 1 m weight
    assert!(sol.n.iter().all(|n| n.abs() < 0.5));
}

/// No pedalling above 15 degrees: through a 20-degree
/// turn the power stays at zero or below while the lean exceeds the limit.
#[test]
fn no_pedalling_while_leaning_hard() {
    let p = Params::default();
    let v: f64 = 8.0;
    let kk = (20f64.to_radians()).tan() * p.gravity / (v * v);
    let k = |s: f64| if (150.0..300.0).contains(&s) { kk } else { 0.0 };
    let sol = solved(&Track::sample(450.0, 0.5, |s| (k(s), 0.0, v)).unwrap(), &p);
    let mut checked = 0;
    for i in 0..sol.roll.len() {
        if sol.roll[i].abs() > p.no_pedal_roll + 0.5f64.to_radians() {
            assert!(
                sol.power[i] < 1e-2,
                "power {} at roll {}",
                sol.power[i],
                sol.roll[i]
            );
            checked += 1;
        }
    }
    assert!(checked > 100);
    // Without power, drag slows the rider in the turn.
    let mid = sol.s.iter().position(|&s| s >= 290.0).unwrap();
    assert!(sol.speed[mid] < v);
}

/// RK4's Jacobians agree with central finite differences.
#[test]
fn step_jacobian_matches_finite_differences() {
    let p = Params::default();
    let x = State::from_column_slice(&[0.3, 0.05, 9.0, 0.1, -0.2, 0.08, 0.2]);
    let u = Control::new(0.1, -0.05);
    let r = |c| Road::new(c, -0.03);
    let iv = Interval {
        start: r(0.02),
        mid: r(0.021),
        end: r(0.022),
        h: 0.5,
    };
    let (f0, a, b) = step_jac(&x, &u, &iv, &p);
    assert!((f0 - step(&x, &u, &iv, &p)).amax() < 1e-15);
    let eps = 1e-6;
    for j in 0..NX {
        let mut dx = State::zeros();
        dx[j] = eps;
        let fd = (step(&(x + dx), &u, &iv, &p) - step(&(x - dx), &u, &iv, &p)) / (2.0 * eps);
        // Central differences err by O(eps^2 f''') ~ 1e-12, rounding by ~1e-10.
        assert!((fd - a.column(j)).amax() < 1e-7, "column {j}");
    }
    for j in 0..2 {
        let mut du = Control::zeros();
        du[j] = eps;
        let fd = (step(&x, &(u + du), &iv, &p) - step(&x, &(u - du), &iv, &p)) / (2.0 * eps);
        assert!((fd - b.column(j)).amax() < 1e-7, "control column {j}");
    }
}

/// The value-only right-hand side of the rollouts is the one whose
/// Jacobians the sweep uses (same formula, written twice for speed).
#[test]
fn rhs_values_agree_with_rhs_jac() {
    let p = Params::default();
    for (i, w) in [0.2, -0.4, 0.0].into_iter().enumerate() {
        let x = State::from_column_slice(&[0.3, -0.05, 7.0 + i as f64, 0.1, -0.2, 0.08, w]);
        let u = Control::new(0.1, -0.05);
        let road = Road::new(0.02 * (i as f64 - 1.0), -0.04);
        let (a, b) = (rhs(&x, &u, &road, &p), rhs_jac(&x, &u, &road, &p).0);
        // Same operations in a different order: rounding only.
        assert!((a - b).amax() < 1e-12 * (1.0 + b.amax()), "{a} vs {b}");
    }
}

/// The stage points' heading rotated from the step's start is `sin_cos`
/// of the sum to rounding (the Taylor remainder is below 1e-19 for
/// `|d| <= 0.03`; beyond, `rotate` calls `sin_cos` itself).
#[test]
fn rotated_heading_is_sin_cos() {
    for i in -20..=20 {
        let alpha = 0.07 * i as f64;
        for j in -40..=40 {
            let d = 0.001 * j as f64;
            let (s, c) = rotate(alpha.sin_cos(), d, alpha + d);
            let (s0, c0) = (alpha + d).sin_cos();
            // A few ulps of the angle addition plus the rounding of alpha + d.
            assert!(
                (s - s0).abs() < 4e-16 && (c - c0).abs() < 4e-16,
                "{alpha} {d}"
            );
        }
    }
}

/// The sparse chain rule of the sweep's Jacobians is the dense one:
/// `rhs_sens(z, dz) = (rhs_jac_x dz + [0 | rhs_jac_u], rhs)` for any `dz`.
#[test]
fn rhs_sens_is_the_dense_chain_rule() {
    let p = Params::default();
    for (i, w) in [0.2, -0.4, 0.0].into_iter().enumerate() {
        let z = State::from_column_slice(&[0.3, -0.05, 7.0 + i as f64, 0.1, -0.2, 0.08, w]);
        let u = Control::new(0.1, -0.05);
        let road = Road::new(0.02 * (i as f64 - 1.0), -0.04);
        // A dense sensitivity with entries of either sign.
        let dz = Sens::from_fn(|r, c| ((3 * r + 5 * c + i) % 7) as f64 * 0.3 - 0.9);
        let (f, jx, ju) = rhs_jac(&z, &u, &road, &p);
        let mut dense = jx * dz;
        for c in 0..2 {
            for r in 0..NX {
                dense[(r, NX + c)] += ju[(r, c)];
            }
        }
        let (fs, sparse) = rhs_sens(&z, &dz, &u, &road, &p);
        // Same products summed in another order: rounding only.
        assert!((fs - f).amax() < 1e-12 * (1.0 + f.amax()));
        assert!(
            (sparse - dense).amax() < 1e-12 * (1.0 + dense.amax()),
            "{sparse} vs {dense}"
        );
    }
}

/// A rider braking from 16 to 9 m/s in 30 m (2.9 m/s^2, as the simulated
/// riders do before a hairpin) is followed: the default braking bound
/// allows 0.6 g up to 20 m/s, and only the power-rate penalty rounds the
/// profile (balancing `(u_W / 0.42)^2` against the speed error over a
/// ramp-in of ~0.6 s gives ~0.9 m/s). Under the paper's 1200 W the force
/// is at most `P / v`: the best a trajectory can do is to be `e` low at
/// the ramp's start and `e` high at its end with
/// `m ((16 - e)^3 - (9 + e)^3) / (3 P) = 30 m`, so `e` = 2.15 m/s without
/// drag; drag adds at most 30 % to the deceleration, so `e` > 1.5 m/s.
#[test]
fn hard_braking_is_followed() {
    let v = |s: f64| 16.0 - 7.0 * ((s - 150.0) / 30.0).clamp(0.0, 1.0);
    let t = Track::sample(300.0, 0.5, |s| (0.0, 0.0, v(s))).unwrap();
    let worst = |sol: &leanest_track::ocp::Solution| {
        sol.s
            .iter()
            .zip(&sol.speed)
            .fold(0.0f64, |a, (&s, &u)| a.max((u - v(s)).abs()))
    };
    let fast = worst(&solved(&t, &Params::default()));
    // The power-rate penalty rounds the speed profile's corners.
    assert!(fast < 1.2, "{fast}");
    let paper = Params {
        brake_power_max: 1200.0,
        ..Params::default()
    };
    let slow = worst(&solved(&t, &paper));
    assert!(slow > 1.5, "{slow}");
}

/// The timing road is what its documentation says.
#[test]
fn synthetic_track_shape() {
    let t = Track::synthetic(2000.0, 0.5).unwrap();
    assert_eq!(t.intervals(), 4000);
    let kmax = t.curvature.iter().fold(0.0f64, |a, k| a.max(k.abs()));
    assert!(kmax <= 1.0 / 25.0 + 1e-12 && kmax > 1.0 / 106.0);
    assert!(t
        .speed
        .iter()
        .all(|&v| (9.0 - 1e-12..=15.0 + 1e-12).contains(&v)));
    // Straights at 15 m/s at the start of each 400 m block.
    assert_eq!(t.curvature[100], 0.0);
    assert_eq!(t.speed[100], 15.0);
}

/// A capped iteration count is reported, never passed off as converged.
#[test]
fn iteration_limit_is_an_error_with_the_iterate() {
    let mut p = Params::default();
    p.solver.max_iterations = 1;
    let t = Track::sample(300.0, 0.5, |s| {
        (if s > 100.0 { 0.05 } else { 0.0 }, 0.0, 9.0)
    })
    .unwrap();
    match solve(&t, &p, &mut |_, _| {}) {
        Err(OcpError::NotConverged(sol)) => {
            assert!(!sol.convergence.converged);
            assert_eq!(sol.roll.len(), t.curvature.len());
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

/// Parameter files override only what they name; typos are errors.
#[test]
fn params_from_toml() {
    let p = Params::from_toml("mass = 70.0\n[weights]\nlateral = 2.0\n").unwrap();
    assert_eq!(p.mass, 70.0);
    assert_eq!(p.weights.lateral, 2.0);
    assert_eq!(p.roll_inertia, 77.0);
    assert!(Params::from_toml("mas = 70.0").is_err());
    assert!(Params::from_toml("mass = -1.0").is_err());
}

/// Bad tracks are typed errors.
#[test]
fn bad_tracks_are_rejected() {
    assert!(Track::sample(0.4, 0.5, |_| (0.0, 0.0, 5.0)).is_err());
    assert!(Track::sample(100.0, 0.5, |_| (f64::NAN, 0.0, 5.0)).is_err());
    assert!(Track::sample(100.0, 0.5, |_| (2.0, 0.0, 5.0)).is_err());
}

/// A simulated bicycle ride as the pipeline sees it, with the truth at the
/// instant each fix describes (the fix's time minus the receiver latency).
struct SimRide {
    ride: leanest_track::ride::Ride,
    course: Vec<f64>,
    speed_sigma: f64,
    roll: Vec<f64>,
    acc_long: Vec<f64>,
    acc_lat: Vec<f64>,
}

fn sim_ride(name: &str, seed: u64) -> SimRide {
    use leanest_track::ride::{Ride, RideRecord};
    let scn = leanest_sim::scenario::find(name).expect("scenario");
    let cfg = leanest_sim::config::SimConfig::for_scenario(scn);
    let rate = 10.0;
    let lag = (cfg.sensors.gnss.latency * rate).round() as usize;
    let sim = leanest_sim::ride::simulate(scn, &cfg, seed, rate, &mut |_| {}).expect("simulate");
    let c = |n: &str| sim.column(n).expect("column");
    let (t, lat, lon, alt, gs) = (c("t"), c("lat"), c("lon"), c("alt"), c("gnss_speed"));
    let rows: Vec<usize> = (lag..t.len()).filter(|&i| lat[i].is_finite()).collect();
    let recs = rows
        .iter()
        .map(|&i| RideRecord {
            alt: Some(alt[i]),
            speed: Some(gs[i]),
            ..RideRecord::at(t[i], lat[i], lon[i])
        })
        .collect();
    let ride = Ride::from_records(name, recs, vec![]).expect("ride");
    assert_eq!(ride.records.len(), rows.len(), "{:?}", ride.repairs);
    let pick = |n: &str| rows.iter().map(|&i| c(n)[i - lag]).collect::<Vec<f64>>();
    SimRide {
        ride,
        course: rows.iter().map(|&i| c("course")[i]).collect(),
        speed_sigma: cfg.sensors.gnss.speed_sigma,
        roll: pick("roll_ref"),
        acc_long: pick("acc_long_ref"),
        acc_lat: pick("acc_lat_ref"),
    }
}

/// The steady method on `sr` with the simulated receiver's noise, the
/// antenna `mount` (ahead, height, m), its swing modelled or not, and the
/// rider's `lean_lead`.
fn steady_on(
    sr: &SimRide,
    mount: (f64, f64),
    swing: bool,
    lean_lead: f64,
) -> Result<leanest_track::ocp::pipeline::Estimate, leanest_track::ocp::pipeline::PipelineError> {
    steady_rider(sr, mount, swing, (lean_lead, 0.0))
}

/// [`steady_on`] for a rider with a lean (lead, smoothing), s.
fn steady_rider(
    sr: &SimRide,
    mount: (f64, f64),
    swing: bool,
    (lean_lead, lean_smoothing): (f64, f64),
) -> Result<leanest_track::ocp::pipeline::Estimate, leanest_track::ocp::pipeline::PipelineError> {
    use leanest_track::antenna::AntennaMount;
    use leanest_track::clothoid::{CourseFitConfig, FitMethod};
    use leanest_track::ocp::pipeline::{estimate_with_courses, Courses, GpsMethod};
    let courses = Courses {
        course: &sr.course,
        config: CourseFitConfig {
            speed_sigma: sr.speed_sigma,
            antenna: AntennaMount {
                ahead: mount.0,
                height: mount.1,
            },
            swing,
            ..CourseFitConfig::default()
        },
    };
    let p = Params {
        lean_lead,
        lean_smoothing,
        ..Params::default()
    };
    estimate_with_courses(
        &sr.ride,
        courses,
        GpsMethod::Steady,
        FitMethod::default(),
        0.5,
        &p,
        &mut |_, _| {},
    )
}

fn rmse(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len().max(1) as f64).sqrt()
}

/// With the default parameters (the paper's, but 10 kW braking; no
/// pedalling above 15 degrees) the tracker converges on both simulated
/// bicycle rides (the accuracy is `leanest bench gps`'s business).
#[test]
fn converges_on_the_bicycle_scenarios() {
    use leanest_track::clothoid::{CourseFitConfig, FitMethod};
    use leanest_track::ocp::pipeline::{estimate_with_courses, Courses, GpsMethod};
    let mut failed = Vec::new();
    for name in ["bicycle-descent", "bicycle-criterium"] {
        let sr = sim_ride(name, 1);
        let courses = Courses {
            course: &sr.course,
            config: CourseFitConfig {
                speed_sigma: sr.speed_sigma,
                ..CourseFitConfig::default()
            },
        };
        let p = Params::default();
        let t0 = std::time::Instant::now();
        let est = estimate_with_courses(
            &sr.ride,
            courses,
            GpsMethod::Ocp,
            FitMethod::default(),
            0.5,
            &p,
            &mut |_, _| {},
        )
        .expect("estimate");
        let secs = t0.elapsed().as_secs_f64();
        let conv = est.convergence.expect("ocp report");
        let g = leanest_core::G;
        eprintln!(
            "{name}: {} iterations, converged {}, KKT {:.2e}, {secs:.2} s; roll RMSE ocp {:.2} steady {:.2} deg; acc_long {:.3} g, acc_lat ocp {:.3} steady {:.3} g; warnings {:?}",
            conv.iterations, conv.converged, conv.kkt_residual,
            rmse(&est.roll, &sr.roll).to_degrees(), rmse(&est.roll_steady, &sr.roll).to_degrees(),
            rmse(&est.acc_long, &sr.acc_long) / g,
            rmse(&est.acc_lat, &sr.acc_lat) / g,
            rmse(&est.speed.iter().zip(&est.curvature).map(|(v, k)| v * v * k).collect::<Vec<_>>(), &sr.acc_lat) / g,
            est.warnings
        );
        if !conv.converged {
            failed.push(format!("{name}: {conv:?}"));
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

/// `lean_lead` is checked like every parameter: finite, within a second.
#[test]
fn lean_lead_is_validated() {
    assert_eq!(
        Params::from_toml("lean_lead = -0.2").unwrap().lean_lead,
        -0.2
    );
    for bad in ["lean_lead = 1.5", "lean_lead = nan", "lean_lead = -inf"] {
        let e = Params::from_toml(bad).unwrap_err().to_string();
        assert!(e.contains("lean_lead"), "{bad}: {e}");
    }
}

/// The simulated rider leans 0.15 s ahead of the balance. Told that lead,
/// the steady method reads its roll that far ahead along the path and
/// comes closer to the truth. Without an antenna mount nothing but the
/// roll changes. With the simulated mount the lead also places the
/// antenna's swing in the course fit, so the curvature moves; and the
/// swing modelled beats the swing left in the courses.
#[test]
fn a_lean_lead_moves_the_roll_and_with_a_mount_the_swing() {
    let sr = sim_ride("bicycle-criterium", 2);
    let run = |mount: (f64, f64), swing: bool, lead: f64| {
        steady_on(&sr, mount, swing, lead).expect("estimate")
    };
    let (bare, bare_led) = (run((0.0, 0.0), true, 0.0), run((0.0, 0.0), true, 0.15));
    assert_eq!(bare.curvature, bare_led.curvature);
    assert_eq!(bare.acc_lat, bare_led.acc_lat);
    assert_eq!(bare.acc_long, bare_led.acc_long);
    assert_eq!(bare_led.roll, bare_led.roll_steady);
    let mount = (0.3, 0.9);
    let (plain, led, unmodelled) = (
        run(mount, true, 0.0),
        run(mount, true, 0.15),
        run(mount, false, 0.15),
    );
    assert_ne!(plain.curvature, led.curvature);
    let err = |e: &leanest_track::ocp::pipeline::Estimate| rmse(&e.roll, &sr.roll).to_degrees();
    let (a, b, c, d) = (err(&bare), err(&bare_led), err(&unmodelled), err(&led));
    eprintln!(
        "criterium seed 2 steady roll RMSE: {a:.2} deg, led 0.15 s {b:.2}; with the mount, led, swing left in {c:.2}, modelled {d:.2}"
    );
    assert!(b < a, "{a} -> {b}");
    assert!(d < c, "swing modelled {d} vs left in {c}");
}

/// The simulated rider also smooths the lean over 0.12 s (a Gaussian's
/// standard deviation). Told it with the lead, the steady method averages
/// its led balance so and comes closer to the truth still; without an
/// antenna mount only the roll changes, with one the antenna's offset
/// correction (and so the curvature) too. `lean_smoothing` is checked: at
/// least 0, at most a second.
#[test]
fn a_lean_smoothing_moves_the_roll_and_with_a_mount_the_offset() {
    let sr = sim_ride("bicycle-criterium", 2);
    let run = |mount: (f64, f64), sigma: f64| {
        steady_rider(&sr, mount, true, (0.15, sigma)).expect("estimate")
    };
    let (led, smoothed) = (run((0.0, 0.0), 0.0), run((0.0, 0.0), 0.12));
    assert_eq!(led.curvature, smoothed.curvature);
    assert_eq!(led.acc_lat, smoothed.acc_lat);
    assert_ne!(led.roll, smoothed.roll);
    let err = |e: &leanest_track::ocp::pipeline::Estimate| rmse(&e.roll, &sr.roll).to_degrees();
    let (a, b) = (err(&led), err(&smoothed));
    let mount = (0.3, 0.9);
    let (with, smoothed_with) = (run(mount, 0.0), run(mount, 0.12));
    // With a mount the smoothed lean places the antenna's offset.
    assert_ne!(with.curvature, smoothed_with.curvature);
    let (c, d) = (err(&with), err(&smoothed_with));
    eprintln!(
        "criterium seed 2 steady roll RMSE led 0.15 s: {a:.2} deg, smoothed 0.12 s {b:.2}; with the mount {c:.2} -> {d:.2}"
    );
    assert!(b < a, "{a} -> {b}");
    assert!(d < c, "{c} -> {d}");
    assert_eq!(
        Params::from_toml("lean_smoothing = 0.2")
            .unwrap()
            .lean_smoothing,
        0.2
    );
    for bad in [
        "lean_smoothing = -0.1",
        "lean_smoothing = 2.0",
        "lean_smoothing = nan",
    ] {
        let e = Params::from_toml(bad).unwrap_err().to_string();
        assert!(e.contains("lean_smoothing"), "{bad}: {e}");
    }
}

/// The simulated receiver sits 0.3 m ahead of the rear contact point and
/// 0.9 m up: in a corner it runs on the inside and its course leads the
/// road's by `ahead k`. Told the mount, the pipeline takes that out of the
/// courses and speeds, and the steady lateral acceleration (the road's
/// `v^2 k`) comes closer to the truth on the descent.
#[test]
fn the_antenna_mount_is_taken_out_of_the_courses() {
    let sr = sim_ride("bicycle-descent", 4);
    let plain = steady_on(&sr, (0.0, 0.0), true, 0.0).expect("estimate");
    let told = steady_on(&sr, (0.3, 0.9), true, 0.0).expect("estimate");
    let g = leanest_core::G;
    let (a, b) = (
        rmse(&plain.acc_lat, &sr.acc_lat) / g,
        rmse(&told.acc_lat, &sr.acc_lat) / g,
    );
    eprintln!("descent seed 4 steady acc_lat RMSE: {a:.4} g, antenna told {b:.4} g");
    assert!(b < a, "{a} -> {b}");
    // A mount off the bike is refused, naming the antenna.
    let err = steady_on(&sr, (0.0, -1.0), true, 0.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("antenna height"), "{err}");
}

/// A 1 Hz positions-only ride of `name`, its receiver smoothing its fixes
/// with `alpha` (1: raw).
fn one_hz_ride(name: &str, seed: u64, alpha: f64) -> leanest_track::ride::Ride {
    use leanest_track::ride::{Ride, RideRecord};
    let scn = leanest_sim::scenario::find(name).expect("scenario");
    let mut cfg = leanest_sim::config::SimConfig::for_scenario(scn);
    cfg.sensors.gnss.rate = 1.0;
    cfg.sensors.gnss.smoothing_alpha = alpha;
    cfg.sensors.gnss.doppler = false;
    let sim = leanest_sim::ride::simulate(scn, &cfg, seed, 10.0, &mut |_| {}).expect("simulate");
    let c = |n: &str| sim.column(n).expect("column");
    let (t, lat, lon, alt) = (c("t"), c("lat"), c("lon"), c("alt"));
    let recs = (0..t.len())
        .filter(|&i| lat[i].is_finite())
        .map(|i| RideRecord {
            alt: Some(alt[i]),
            ..RideRecord::at(t[i], lat[i], lon[i])
        })
        .collect();
    Ride::from_records(name, recs, vec![]).expect("ride")
}

/// `smoothed_fix_lead` is added to the lead exactly when the fixes look
/// smoothed: on a bike computer's fixes (alpha 0.4) the roll read with
/// lead 0.25 plus 0.5 is the roll read with lead 0.75 (sums exact in
/// binary), on a phone's raw fixes it changes nothing.
#[test]
fn smoothed_fixes_are_read_further_ahead() {
    use leanest_track::clothoid::FitMethod;
    use leanest_track::fix_smoothing::receiver_smoothed;
    use leanest_track::ocp::pipeline::{estimate, GpsMethod};
    use leanest_track::plane::local_track;
    let steady = |ride: &leanest_track::ride::Ride, lead: f64, extra: f64| {
        let p = Params {
            lean_lead: lead,
            smoothed_fix_lead: extra,
            ..Params::default()
        };
        estimate(
            ride,
            GpsMethod::Steady,
            FitMethod::default(),
            0.5,
            &p,
            &mut |_, _| {},
        )
        .expect("estimate")
        .roll
    };
    let verdict = |ride: &leanest_track::ride::Ride| {
        let t: Vec<f64> = ride.records.iter().map(|r| r.t).collect();
        receiver_smoothed(&local_track(ride).points, &t)
    };
    let smoothed = one_hz_ride("bicycle-criterium", 3, 0.4);
    assert!(verdict(&smoothed));
    assert_eq!(steady(&smoothed, 0.25, 0.5), steady(&smoothed, 0.75, 0.0));
    assert_ne!(steady(&smoothed, 0.25, 0.5), steady(&smoothed, 0.25, 0.0));
    let raw = one_hz_ride("bicycle-criterium", 3, 1.0);
    assert!(!verdict(&raw));
    assert_eq!(steady(&raw, 0.25, 0.5), steady(&raw, 0.25, 0.0));
}
