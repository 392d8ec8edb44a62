//! The rider's lean as the OCP pipeline reads it on simulated rides: the
//! lean lead, the lean smoothing, and the extra lead on smoothed fixes.

mod common;

use common::{rmse, sim_ride, steady_on, steady_rider};
use leanest_track::ocp::Params;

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
