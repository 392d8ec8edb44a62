//! End-to-end tests of the IMU pipeline on short simulated rides.

use leanest_eval::bench::imu::{fit_on_ride, run_on_ride};
use leanest_io::log::{ColumnMapping, Log, LogReader, LogWriter};
use leanest_pipeline::imu_pipeline::warping_fit::{parse_warping, FitOptions};
use leanest_pipeline::imu_pipeline::{
    run_stream, EstimatorOptions, ImuError, ImuMethod, OUTPUT_COLUMNS,
};
use leanest_sim::config::SimConfig;
use leanest_sim::ride::{simulate, SimulatedRide};
use leanest_sim::scenario::find;

mod common;
use common::rmse_after_warmup;

fn ride(name: &str, seed: u64, rate: f64) -> SimulatedRide {
    let sc = find(name).unwrap();
    simulate(sc, &SimConfig::for_scenario(sc), seed, rate, &mut |_| ()).unwrap()
}

fn csv_of(r: &SimulatedRide, drop: &[&str]) -> Vec<u8> {
    let keep: Vec<usize> = (0..r.names.len())
        .filter(|&i| !drop.contains(&r.names[i].as_str()))
        .collect();
    let names = keep.iter().map(|&i| r.names[i].clone()).collect();
    let cols = keep.iter().map(|&i| r.columns[i].clone()).collect();
    let log = Log::from_columns("ride.csv", names, cols).unwrap();
    let mut buf = Vec::new();
    log.write_to(&mut buf).unwrap();
    buf
}

#[test]
fn estimate_streams_from_a_reader_and_writes_every_column() {
    let r = ride("motorcycle-city", 1, 50.0);
    let bytes = csv_of(&r, &[]);
    // The reader is a byte slice: the runner never sees a whole Log.
    let mut reader =
        LogReader::new(bytes.as_slice(), "ride.csv", &ColumnMapping::identity()).unwrap();
    let mut out = Vec::new();
    let mut writer = LogWriter::new(&mut out, &OUTPUT_COLUMNS).unwrap();
    let s = run_stream(
        &mut reader,
        &mut writer,
        EstimatorOptions::default(),
        &mut |_| (),
    )
    .unwrap();
    drop(writer);
    assert_eq!(s.rows_out, r.len() as u64);
    let w = s.window.unwrap();
    assert!(w.detected && w.end - w.start >= 3.0);
    let est = Log::from_reader(out.as_slice(), "est.csv", &ColumnMapping::identity()).unwrap();
    assert_eq!(est.names(), OUTPUT_COLUMNS);
    assert!(est.column("roll").unwrap().iter().all(|v| v.is_finite()));
}

#[test]
fn speed_method_without_gyro_z_says_what_is_missing() {
    let r = ride("motorcycle-city", 1, 20.0);
    let bytes = csv_of(&r, &["gyro_z"]);
    let mut reader =
        LogReader::new(bytes.as_slice(), "ride.csv", &ColumnMapping::identity()).unwrap();
    let mut out = Vec::new();
    let mut writer = LogWriter::new(&mut out, &OUTPUT_COLUMNS).unwrap();
    let opts = EstimatorOptions {
        method: ImuMethod::Speed,
        ..EstimatorOptions::default()
    };
    let e = run_stream(&mut reader, &mut writer, opts, &mut |_| ()).unwrap_err();
    assert!(
        matches!(&e, ImuError::MissingColumns { missing, .. } if missing == &["gyro_z".to_string()])
    );
    let text = e.to_string();
    assert!(text.contains("gyro_z") && text.contains("speed") && text.contains("gyro_x"));
}

#[test]
fn warping_fit_on_circles_round_trips() {
    let r = ride("motorcycle-circles", 1001, 50.0);
    let fit = fit_on_ride(&r, FitOptions::default()).unwrap();
    assert_eq!(fit.segments.len(), 10);
    // Residual budget: per segment the yaw-bias error after calibration is
    // the bias random walk 0.005 deg/s/sqrt(s) over <= 600 s (0.12 deg/s),
    // i.e. v*db/g <= 25*0.002/9.8 = 0.3 degrees of lean times the warping
    // slope (<= 2 up to 56 degrees): 0.6 degrees at the worst segment, plus
    // the 0.5 % gyro scale error (0.3 degrees at 56). Bound: 1 degree.
    assert!(
        fit.max_abs.to_degrees() < 1.0,
        "{}",
        fit.max_abs.to_degrees()
    );
    let w = parse_warping(&fit.to_toml(3)).unwrap();
    assert_eq!(w, fit.warping());
    // And the fitted warping runs: speed method on the same circles.
    let est = run_on_ride(
        &r,
        EstimatorOptions {
            method: ImuMethod::Speed,
            warping: w,
            ..EstimatorOptions::default()
        },
    )
    .unwrap();
    assert!(est.iter().all(|e| e[1].is_finite()));
}

#[test]
fn learnt_balance_lead_beats_the_steady_balance_on_a_slalom() {
    // The slalom is all lean-ins and lean-outs: the steady balance misses
    // the lean's lead on every one (tau*A*phi' with phi' up to ~60 deg/s),
    // which dominates its error; the learnt lead removes that first-order
    // term, so it must at least halve the RMSE.
    use leanest_core::roll::LeanLeadMode;
    let r = ride("motorcycle-slalom", 7, 50.0);
    let run = |lag: LeanLeadMode| {
        let opts = EstimatorOptions {
            method: ImuMethod::Speed,
            lean_lead: lag,
            ..EstimatorOptions::default()
        };
        rmse_after_warmup(&r, &run_on_ride(&r, opts).unwrap())
    };
    let steady = run(LeanLeadMode::Fixed(0.0));
    let learnt = run(LeanLeadMode::default());
    assert!(learnt < 0.5 * steady, "learnt {learnt} vs steady {steady}");
}

#[test]
fn speed_and_blend_report_a_learnt_lead_of_the_riders_order() {
    // The simulated rider leans 0.15 s ahead of the balance, then the lean
    // is smoothed, so the lead the data show is of that order but not
    // exactly it: both methods must report it in `lean_lead` within a
    // factor of two, and the fixed setting must come back unchanged.
    use leanest_core::roll::LeanLeadMode;
    use leanest_pipeline::imu_pipeline::Pipeline;
    let r = ride("motorcycle-city", 3, 50.0);
    let last_lead = |method: ImuMethod, lag: LeanLeadMode| {
        let opts = EstimatorOptions {
            method,
            lean_lead: lag,
            ..EstimatorOptions::default()
        };
        let mut p = Pipeline::new(opts, &r.names, &r.scenario).unwrap();
        let mut last = f64::NAN;
        let mut sink = |row: &[f64; 12]| -> Result<(), ImuError> {
            assert_eq!(OUTPUT_COLUMNS[11], "lean_lead");
            last = row[11];
            Ok(())
        };
        let mut row = vec![0.0; r.names.len()];
        for i in 0..r.len() {
            for (c, col) in row.iter_mut().zip(&r.columns) {
                *c = col[i];
            }
            p.push(row[0], &row, &mut sink).unwrap();
        }
        p.finish(&mut sink).unwrap();
        last
    };
    for m in [ImuMethod::Speed, ImuMethod::Blend] {
        let tau = last_lead(m, LeanLeadMode::default());
        assert!((0.075..=0.3).contains(&tau), "{m:?}: learnt {tau} s");
        assert_eq!(last_lead(m, LeanLeadMode::Fixed(0.1)), 0.1, "{m:?}");
    }
    // A method without a lead leaves the cell empty.
    assert!(last_lead(ImuMethod::Gyro, LeanLeadMode::default()).is_nan());
}
