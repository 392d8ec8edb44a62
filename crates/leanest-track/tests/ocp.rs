//! The optimal-control tracker on analytic tracks: equilibria, signs, the
//! roll lead, the no-pedalling rule, the Jacobians and the convergence flag.
//! The pipeline on simulated rides is in `ocp_sim.rs` and `ocp_lean.rs`.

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
