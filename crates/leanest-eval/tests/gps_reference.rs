//! The phone validation path (`--reference imu`) on simulated bicycle rides
//! with IMU + 1 Hz GNSS and a known injected GNSS latency.
//!
//! Latency tolerance: the simulator issues each fix at the fine step nearest
//! `t - L` (500 Hz: within 1 ms); the grid peak of the correlation is within
//! half an IMU period `h` of the continuous peak and the parabola moves it
//! by at most `h/2`, so a unimodal peak is found within `h`; on top, the
//! estimator's own least-squares standard error (3 sigma). The test also
//! requires that error bar to be below `h`, so the bound stays one IMU
//! period wide and cannot be met by a noisy, wide estimate.

use std::sync::OnceLock;

use leanest_core::series::{interp_within, trapezoid_cumulative};
use leanest_eval::gps_reference::{
    estimate_latency, prepare, validate, LatencyConfig, Prepared, ReferenceError, ReferenceOptions,
    RollScore, SpeedSource,
};
use leanest_io::log::Log;
use leanest_pipeline::imu_pipeline::ImuMethod;
use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;
use leanest_track::clothoid::FitMethod;
use leanest_track::ocp::pipeline::{estimate, GpsMethod};
use leanest_track::ocp::Params;

const RATE: f64 = 100.0;

fn sim(name: &str, latency: f64, seed: u64) -> Log {
    let sc = find(name).unwrap_or_else(|| panic!("no scenario {name}"));
    let mut cfg = SimConfig::for_scenario(sc);
    cfg.sensors.gnss.latency = latency;
    let ride = simulate(sc, &cfg, seed, RATE, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    Log::from_columns(name, ride.names, ride.columns).unwrap_or_else(|e| panic!("{e}"))
}

fn criterium() -> &'static Log {
    static L: OnceLock<Log> = OnceLock::new();
    L.get_or_init(|| sim("bicycle-criterium", 0.4, 3))
}

fn descent() -> &'static Log {
    static L: OnceLock<Log> = OnceLock::new();
    L.get_or_init(|| sim("bicycle-descent", 0.9, 5))
}

/// `log` with only the columns `keep` allows (`t` always kept).
fn only(log: &Log, keep: &dyn Fn(&str) -> bool) -> Log {
    let (names, cols): (Vec<String>, Vec<Vec<f64>>) = log
        .names()
        .iter()
        .zip(log.columns())
        .filter(|(n, _)| n.as_str() == "t" || keep(n))
        .map(|(n, c)| (n.clone(), c.clone()))
        .unzip();
    Log::from_columns(log.source(), names, cols).unwrap_or_else(|e| panic!("{e}"))
}

/// The options for a simulated bicycle: the antenna's known distance ahead
/// of the rear contact point (the simulator's GNSS lever arm, body x).
fn sim_opts() -> ReferenceOptions {
    let sc = find("bicycle-criterium").unwrap_or_else(|| panic!("scenario"));
    let a = SimConfig::for_scenario(sc).sensors.mount.gnss_lever_arm[0];
    let mut o = ReferenceOptions::default();
    o.latency.antenna_ahead = a;
    o
}

fn prep(log: &Log, opts: &ReferenceOptions) -> Prepared {
    prepare(log, opts).unwrap_or_else(|e| panic!("{e}"))
}

fn imu_vs_truth(log: &Log, p: &Prepared) -> RollScore {
    let truth = log.column("roll_ref").unwrap_or_else(|| panic!("no truth"));
    let est: Vec<f64> = p
        .imu
        .roll
        .iter()
        .zip(&p.imu.valid)
        .map(|(r, v)| if *v { *r } else { f64::NAN })
        .collect();
    let reference: Vec<f64> = p
        .imu
        .t
        .iter()
        .map(|&t| interp_within(log.t(), truth, t).unwrap_or(f64::NAN))
        .collect();
    RollScore::of(&est, &reference).unwrap_or_else(|| panic!("nothing to score"))
}

fn check_latency(p: &Prepared, truth: f64, what: &str) {
    let l = p.search.unwrap_or_else(|| panic!("no search"));
    let h = 1.0 / RATE;
    eprintln!(
        "{what}: latency {:.4} s (injected {truth}), std err {:.4} s, peak corr {:.4}, {} pairs",
        l.latency, l.std_err, l.peak_corr, l.pairs
    );
    assert!((l.step - h).abs() < 1e-9, "grid step {}", l.step);
    assert!(l.std_err < h, "{what}: error bar {} s", l.std_err);
    let tol = h + 3.0 * l.std_err;
    assert!(
        (l.latency - truth).abs() <= tol,
        "{what}: latency {} vs {truth} (tol {tol})",
        l.latency
    );
    assert!(l.peak_corr > 0.9, "{what}: peak {}", l.peak_corr);
}

#[test]
fn synthetic_latency_is_found_to_a_fraction_of_a_sample() {
    // Yaw rate r(t) = sum of sines; course = integral of r at t - L, at 1 Hz.
    let r = |t: f64| 0.5 * (0.21 * t).sin() + 0.3 * (0.53 * t + 1.0).sin() + 0.2 * (1.3 * t).cos();
    let imu_t: Vec<f64> = (0..30_000).map(|i| i as f64 / RATE).collect();
    let rate: Vec<f64> = imu_t.iter().map(|&t| r(t)).collect();
    let mut psi = vec![0.0; imu_t.len()];
    trapezoid_cumulative(&imu_t, &rate, &mut psi);
    let l = 0.373;
    let fix_t: Vec<f64> = (3..298).map(f64::from).collect();
    let course: Vec<f64> = fix_t
        .iter()
        .map(|&t| interp_within(&imu_t, &psi, t - l).unwrap_or(f64::NAN))
        .map(leanest_core::kinematics::wrap_pi)
        .collect();
    let speed = vec![10.0; fix_t.len()];
    let e = estimate_latency(
        &fix_t,
        &course,
        &speed,
        &imu_t,
        &rate,
        &[],
        &LatencyConfig::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    // Noise-free: only the parabola's error on a smooth peak, O(h^2) relative.
    assert!((e.latency - l).abs() < 0.1 / RATE, "{} vs {l}", e.latency);
    assert!(e.peak_corr > 0.999);
    // A negative latency (GNSS ahead of the IMU clock) is found too.
    let early: Vec<f64> = fix_t
        .iter()
        .map(|&t| interp_within(&imu_t, &psi, t + 0.25).unwrap_or(f64::NAN))
        .collect();
    let e = estimate_latency(
        &fix_t,
        &early,
        &speed,
        &imu_t,
        &rate,
        &[],
        &LatencyConfig::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!((e.latency + 0.25).abs() < 0.1 / RATE, "{}", e.latency);
}

#[test]
fn criterium_latency_and_imu_roll() {
    let log = criterium();
    let p = prep(log, &sim_opts());
    assert_eq!(p.imu.method, ImuMethod::Blend);
    assert_eq!(p.imu.speed_source, SpeedSource::Wheel);
    check_latency(&p, 0.4, "criterium");
    let s = imu_vs_truth(log, &p);
    eprintln!("criterium IMU vs truth: {s:?}");
    assert!(s.rmse_deg < 1.5, "IMU roll RMSE {} deg", s.rmse_deg);
}

#[test]
fn descent_latency_and_imu_roll() {
    let log = descent();
    let p = prep(log, &sim_opts());
    check_latency(&p, 0.9, "descent");
    let s = imu_vs_truth(log, &p);
    eprintln!("descent IMU vs truth: {s:?}");
    assert!(s.rmse_deg < 1.5, "IMU roll RMSE {} deg", s.rmse_deg);
}

#[test]
fn an_antenna_ahead_of_the_yaw_axis_shortens_the_uncompensated_latency() {
    // Course = heading + a r / v leads the heading by a / v: ignoring the
    // 0.3 m lever arm must read a shorter latency, by at most a / v_min
    // (the criterium never goes below 5 m/s in its scored pairs' corners).
    let log = criterium();
    let with = prep(log, &sim_opts())
        .search
        .unwrap_or_else(|| panic!("search"));
    let without = prep(log, &ReferenceOptions::default())
        .search
        .unwrap_or_else(|| panic!("search"));
    let a = sim_opts().latency.antenna_ahead;
    eprintln!(
        "antenna lead: {:.4} s uncompensated vs {:.4} s compensated (a = {a} m)",
        without.latency, with.latency
    );
    let lead = with.latency - without.latency;
    assert!(lead > 0.0 && lead < a / 5.0, "lead {lead} s");
}

#[test]
fn without_wheel_speed_the_split_runs_on_gnss_speed() {
    let log = only(criterium(), &|n| n != "speed");
    let p = prep(&log, &sim_opts());
    assert_eq!(p.imu.speed_source, SpeedSource::Gnss);
    assert_eq!(p.imu.method, ImuMethod::Speed);
    check_latency(&p, 0.4, "criterium, GNSS speed");
    let s = imu_vs_truth(&log, &p);
    eprintln!("criterium (GNSS speed) IMU vs truth: {s:?}");
    assert!(s.rmse_deg < 3.0, "IMU roll RMSE {} deg", s.rmse_deg);
}

fn steady(log: &Log, opts: &ReferenceOptions) -> leanest_eval::gps_reference::Validation {
    steady_led(log, opts, 0.0, 0.0)
}

fn steady_led(
    log: &Log,
    opts: &ReferenceOptions,
    lean_lead: f64,
    lean_smoothing: f64,
) -> leanest_eval::gps_reference::Validation {
    let params = Params {
        lean_lead,
        lean_smoothing,
        ..Params::default()
    };
    validate(log, opts, &mut |ride| {
        estimate(
            ride,
            GpsMethod::Steady,
            FitMethod::default(),
            0.5,
            &params,
            &mut |_, _| {},
        )
    })
    .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn correcting_the_latency_brings_the_gps_roll_closer_to_the_imu() {
    let log = criterium();
    let v = steady(log, &sim_opts());
    let n = v.estimate.t.len();
    assert_eq!(v.roll_imu.len(), n);
    for i in 0..n {
        let d = v.estimate.roll[i] - v.roll_imu[i];
        assert!(d.is_nan() && v.roll_err[i].is_nan() || (d - v.roll_err[i]).abs() < 1e-15);
    }
    let fixed = v.report.gps_vs_imu.unwrap_or_else(|| panic!("no score"));
    let raw = steady(
        log,
        &ReferenceOptions {
            fixed_latency: Some(0.0),
            ..sim_opts()
        },
    );
    let late = raw.report.gps_vs_imu.unwrap_or_else(|| panic!("no score"));
    eprintln!("steady vs IMU, latency corrected: {fixed:?}\n  uncorrected: {late:?}");
    eprintln!("report: {:?}", v.report);
    // Most fixes are scored (the IMU is valid after its calibration straight).
    assert!(fixed.n * 10 >= n * 9, "{} of {n}", fixed.n);
    assert!(fixed.rmse_deg < late.rmse_deg);
    assert!(fixed.corr > late.corr);
}

/// The simulated rider leans `lean_lead` = 0.15 s ahead of the balance.
/// The IMU roll and the yaw rate whose balance it is compared with pass
/// the same gyro filter, so its delay cancels. What is left: the blend's
/// own roll error and the rider's 0.4 deg roll oscillation, which the
/// balance does not share; on criterium seeds 2-5 and 1000 they put the lead at
/// 0.152-0.177 s, so 0.04 s is allowed. The rider also smooths the lean
/// over 0.12 s (a Gaussian's standard deviation); the gyro's noise rewards
/// smoothing too: the calibration rides of `bench gps` read 0.109 and
/// 0.129 s, this ride 0.137 s, so 0.04 s is allowed there too. Passing the measured lead
/// must bring the GPS roll closer to the truth. The smoothing is not
/// required to bring it closer still: without it the steady lean is the
/// machine's pendulum's (docs/methods.md section 2.7), whose kernel the
/// measured smoothing replaces, and on this ride's position-only fixes the
/// pendulum's wider kernel scores better (5.62 against 5.92 deg when
/// written). What the smoothing must do is bring the balance closer to the
/// IMU's roll, where it was measured (`rmse_smoothed_deg`).
#[test]
fn the_riders_lean_lead_is_measured_from_the_imu_and_helps_the_gps_roll() {
    let log = criterium();
    let sc = find("bicycle-criterium").unwrap_or_else(|| panic!("scenario"));
    let rider = SimConfig::for_scenario(sc).rider.lean_lead;
    let smoothing = SimConfig::for_scenario(sc).rider.lean_smoothing;
    let v = steady(log, &sim_opts());
    let lead = v
        .report
        .lean_lead
        .unwrap_or_else(|| panic!("no lead measured"));
    eprintln!("lean lead: {lead:?} (rider {rider} s)");
    assert!((lead.lead_s - rider).abs() < 0.04, "{lead:?}");
    assert!(lead.rmse_led_deg < 0.5 * lead.rmse_no_lead_deg, "{lead:?}");
    assert!((lead.smoothing_s - smoothing).abs() < 0.04, "{lead:?}");
    assert!(lead.rmse_smoothed_deg < lead.rmse_led_deg, "{lead:?}");
    let score = |v: &leanest_eval::gps_reference::Validation| {
        v.report
            .gps_vs_truth
            .unwrap_or_else(|| panic!("no truth score"))
    };
    let led = steady_led(log, &sim_opts(), lead.lead_s, 0.0);
    let smoothed = steady_led(log, &sim_opts(), lead.lead_s, lead.smoothing_s);
    let (before, after, both) = (score(&v), score(&led), score(&smoothed));
    eprintln!(
        "GPS roll vs truth: {before:?}\n  with the lead: {after:?}\n  and the smoothing: {both:?}"
    );
    assert!(after.rmse_deg < before.rmse_deg);
    assert!(both.rmse_deg.is_finite() && both.n == after.n, "{both:?}");
}

#[test]
fn a_log_without_imu_or_gnss_columns_is_refused_with_the_columns_named() {
    let gnss = ["lat", "lon", "alt", "gnss_speed", "course"];
    let log = only(criterium(), &|n| gnss.contains(&n));
    match prepare(&log, &ReferenceOptions::default()) {
        Err(e @ ReferenceError::MissingImu { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("gyro_x") && msg.contains("gyro_z"), "{msg}");
        }
        other => panic!("expected MissingImu, got {other:?}"),
    }
    let log = only(criterium(), &|n| n != "course");
    match prepare(&log, &ReferenceOptions::default()) {
        Err(ReferenceError::MissingGnss { missing, .. }) => assert_eq!(missing, ["course"]),
        other => panic!("expected MissingGnss, got {other:?}"),
    }
}

#[test]
fn a_course_unrelated_to_the_gyros_is_refused() {
    // The fixes' courses in reverse order: same values, no relation in time.
    let log = criterium();
    let course = log.column("course").unwrap_or_else(|| panic!("course"));
    let idx: Vec<usize> = (0..course.len())
        .filter(|&i| course[i].is_finite())
        .collect();
    let mut scrambled = course.to_vec();
    for (a, b) in idx.iter().zip(idx.iter().rev()) {
        scrambled[*a] = course[*b];
    }
    let mut bad = only(log, &|n| n != "course");
    bad.push_column("course", scrambled)
        .unwrap_or_else(|e| panic!("{e}"));
    match prepare(&bad, &ReferenceOptions::default()) {
        Err(ReferenceError::WeakCorrelation { peak, .. }) => assert!(peak < 0.6),
        other => panic!(
            "expected WeakCorrelation, got {:?}",
            other.map(|p| p.search)
        ),
    }
}
