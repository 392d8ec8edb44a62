//! Scoring against metrics worked out by hand on small series.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use leanest_eval::evaluate::{evaluate, EvalError, EvalOptions, Metrics};
use leanest_io::log::Log;

const DEG: f64 = PI / 180.0;

fn log(source: &str, t: &[f64], cols: &[(&str, &[f64])]) -> Log {
    let mut l = Log::new(source, t.to_vec()).expect("valid time");
    for (name, v) in cols {
        l.push_column(name, v.to_vec()).expect("valid column");
    }
    l
}

fn opts(warmup: f64) -> EvalOptions {
    EvalOptions { warmup }
}

#[test]
fn five_samples_by_hand() {
    // truth  = 10, 12, 14, 12, 10         mean 11.6
    // error  =  1,  1,  3,  1, -1         mean 1 (bias)
    // sum e^2 = 13 -> RMSE = sqrt(13/5) = sqrt(2.6)
    // peak |e| = 3 at t = 2
    // var(e) = 13/5 - 1^2 = 1.6
    // var(truth) = (1.6^2 + 0.4^2 + 2.4^2 + 0.4^2 + 1.6^2)/5 = 11.2/5 = 2.24
    // ESR = 1.6 / 2.24 = 5/7
    let t = [0.0, 1.0, 2.0, 3.0, 4.0];
    let truth = [10.0, 12.0, 14.0, 12.0, 10.0];
    let est = [11.0, 13.0, 17.0, 13.0, 9.0];
    let ev = evaluate(
        &log("est", &t, &[("speed", &est)]),
        &log("truth", &t, &[("speed_ref", &truth)]),
        &opts(0.0),
    )
    .expect("scores");
    let p = ev.get("speed").expect("paired");
    assert_eq!(
        (p.reference.as_str(), p.unit.as_str()),
        ("speed_ref", "m/s")
    );
    let m = p.metrics.expect("samples");
    assert_eq!(m.n, 5);
    assert_relative_eq!(m.rmse, 2.6f64.sqrt(), max_relative = 1e-14);
    assert_relative_eq!(m.peak, 3.0, max_relative = 1e-14);
    assert_eq!(p.peak_t, Some(2.0));
    assert_relative_eq!(m.mean, 1.0, max_relative = 1e-14);
    assert_relative_eq!(
        m.esr.expect("truth varies"),
        5.0 / 7.0,
        max_relative = 1e-12
    );
}

#[test]
fn from_errors_skips_nan_and_handles_constant_truth() {
    let m = Metrics::from_errors(&[1.0, f64::NAN, -1.0], &[2.0, 2.0, 2.0]).expect("two usable");
    assert_eq!(m.n, 2);
    assert_eq!((m.rmse, m.peak, m.mean, m.esr), (1.0, 1.0, 0.0, None));
    assert!(matches!(
        Metrics::from_errors(&[f64::NAN], &[1.0]),
        Err(EvalError::NoSamples)
    ));
    assert!(matches!(
        Metrics::from_errors(&[1.0], &[1.0, 2.0]),
        Err(EvalError::LengthMismatch { .. })
    ));
}

#[test]
fn truth_interpolated_at_mid_points_and_angles_in_degrees() {
    // roll_ref at t = 0, 1, 2: 0, 0.2, 0.6 rad -> 0.1 at t = 0.5, 0.4 at 1.5.
    // Estimate errors +0.01 and -0.02 rad: mean -0.005 rad,
    // RMSE sqrt((1e-4 + 4e-4)/2) rad, both reported in degrees.
    let truth = log("truth", &[0.0, 1.0, 2.0], &[("roll_ref", &[0.0, 0.2, 0.6])]);
    let est = log("est", &[0.5, 1.5], &[("roll", &[0.11, 0.38])]);
    let ev = evaluate(&est, &truth, &opts(0.0)).expect("scores");
    let p = ev.get("roll").expect("paired");
    assert_eq!(p.unit, "deg");
    let m = p.metrics.expect("samples");
    assert_eq!(m.n, 2);
    assert_relative_eq!(m.rmse, (2.5e-4f64).sqrt() / DEG, max_relative = 1e-9);
    assert_relative_eq!(m.mean, -0.005 / DEG, max_relative = 1e-9);
    assert_relative_eq!(m.peak, 0.02 / DEG, max_relative = 1e-9);
    assert_eq!(p.peak_t, Some(1.5));
}

#[test]
fn warmup_excludes_the_start() {
    // Error 100 before t = 3, 1 from t = 3 on; the 3 s warm-up leaves
    // t = 3..9 (7 samples, the boundary included), all with error 1.
    let t: Vec<f64> = (0..10).map(f64::from).collect();
    let truth: Vec<f64> = t.iter().map(|x| x * x).collect();
    let est: Vec<f64> = t
        .iter()
        .zip(&truth)
        .map(|(x, r)| r + if *x < 3.0 { 100.0 } else { 1.0 })
        .collect();
    let est = log("est", &t, &[("speed", &est)]);
    let truth = log("truth", &t, &[("speed_ref", &truth)]);
    let m = evaluate(&est, &truth, &opts(3.0)).expect("scores").pairs[0]
        .metrics
        .expect("samples");
    assert_eq!(m.n, 7);
    assert_eq!((m.rmse, m.peak, m.mean), (1.0, 1.0, 1.0));
    let all = evaluate(&est, &truth, &opts(0.0)).expect("scores").pairs[0]
        .metrics
        .expect("samples");
    assert_eq!(all.n, 10);
    assert_eq!(all.peak, 100.0);
}

#[test]
fn heading_errors_wrap_and_interpolate_the_short_way() {
    // 359 deg against 1 deg is a -2 deg error, not 358.
    let t = [0.0, 1.0];
    let ev = evaluate(
        &log("est", &t, &[("yaw", &[359.0 * DEG, 359.0 * DEG])]),
        &log("truth", &t, &[("yaw_ref", &[DEG, DEG])]),
        &opts(0.0),
    )
    .expect("scores");
    let m = ev.get("yaw").expect("paired").metrics.expect("samples");
    assert_relative_eq!(m.mean, -2.0, max_relative = 1e-9);
    assert_relative_eq!(m.peak, 2.0, max_relative = 1e-9);
    // Truth 179 deg then -179 deg: half-way is 180 deg (through south), not
    // 0 deg; an estimate of 180 deg is exact.
    let ev = evaluate(
        &log("est", &[0.5], &[("yaw", &[PI])]),
        &log("truth", &t, &[("yaw_ref", &[179.0 * DEG, -179.0 * DEG])]),
        &opts(0.0),
    )
    .expect("scores");
    let m = ev.get("yaw").expect("paired").metrics.expect("samples");
    assert!(m.peak < 1e-9, "peak {} deg", m.peak);
}

#[test]
fn nan_gaps_are_never_interpolated_across() {
    // speed_ref: 1, gap, 3, 4 at t = 0, 1, 2, 3.
    // t = 0.5 and t = 1.5 border the gap: skipped. t = 1 is the gap: skipped.
    // t = 2 (exact, 3) and t = 2.5 (3.5) are used; the estimate's own empty
    // cell at t = 3 is skipped. Errors 0.5 and 0.5.
    let truth = log(
        "truth",
        &[0.0, 1.0, 2.0, 3.0],
        &[("speed_ref", &[1.0, f64::NAN, 3.0, 4.0])],
    );
    let est = log(
        "est",
        &[0.5, 1.0, 1.5, 2.0, 2.5, 3.0],
        &[("speed", &[9.0, 9.0, 9.0, 3.5, 4.0, f64::NAN])],
    );
    let m = evaluate(&est, &truth, &opts(0.0)).expect("scores").pairs[0]
        .metrics
        .expect("samples");
    assert_eq!(m.n, 2);
    assert_eq!((m.rmse, m.mean), (0.5, 0.5));
}

#[test]
fn only_ref_columns_pair_and_unpaired_are_listed() {
    let t = [0.0, 1.0];
    // The truth's bare `speed` is a sensor channel, not a reference.
    let ev = evaluate(
        &log("est", &t, &[("speed", &[1.0, 2.0]), ("roll", &[0.0, 0.0])]),
        &log(
            "truth",
            &t,
            &[("speed", &[1.0, 2.0]), ("roll_ref", &[0.0, 0.0])],
        ),
        &opts(0.0),
    )
    .expect("scores");
    assert_eq!(ev.pairs.len(), 1);
    assert_eq!(ev.unpaired, ["speed"]);
    let json = serde_json::to_value(&ev).expect("serialises");
    assert_eq!(json["pairs"][0]["metrics"]["rmse"], 0.0);
    assert!(json["pairs"][0]["metrics"].get("peak_index").is_none());
    let table = ev.to_table();
    assert!(table
        .lines()
        .next()
        .is_some_and(|h| h.starts_with("column")));
    assert!(
        table.contains("not scored (no reference): speed"),
        "{table}"
    );
    let md = ev.to_markdown();
    assert!(md.starts_with("| column | n | RMSE |"), "{md}");
    assert_eq!(md.lines().filter(|l| l.starts_with('|')).count(), 3);
}

#[test]
fn errors_name_the_problem() {
    let truth = log("truth.csv", &[0.0, 5.0], &[("roll_ref", &[0.0, 0.0])]);
    let late = log("est.csv", &[10.0, 20.0], &[("roll", &[0.0, 0.0])]);
    assert!(matches!(
        evaluate(&late, &truth, &opts(0.0)),
        Err(EvalError::NoOverlap { .. })
    ));
    // Overlap lost to the warm-up.
    let est = log("est.csv", &[0.0, 5.0], &[("roll", &[0.0, 0.0])]);
    assert!(matches!(
        evaluate(&est, &truth, &opts(6.0)),
        Err(EvalError::NoOverlap { .. })
    ));
    let unpaired = log("est.csv", &[0.0, 5.0], &[("bank", &[0.0, 0.0])]);
    let e = evaluate(&unpaired, &truth, &opts(0.0)).expect_err("nothing pairs");
    let msg = e.to_string();
    assert!(matches!(e, EvalError::NoPairs { .. }));
    assert!(msg.contains("bank") && msg.contains("roll_ref"), "{msg}");
    let gappy = log(
        "truth.csv",
        &[0.0, 1.0, 5.0],
        &[("roll_ref", &[f64::NAN, 0.0, f64::NAN])],
    );
    let est = log("est.csv", &[0.5, 3.0], &[("roll", &[0.0, 0.0])]);
    assert!(matches!(
        evaluate(&est, &gappy, &opts(0.0)),
        Err(EvalError::AllNan { .. })
    ));
    assert!(matches!(
        evaluate(&est, &gappy, &opts(f64::NAN)),
        Err(EvalError::BadWarmup { .. })
    ));
}
