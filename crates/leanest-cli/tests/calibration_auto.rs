//! `estimate imu` with no calibration window given: standstills first, the
//! opening straight next, on-line learning when the log has neither, and
//! the real phone log through the CLI with its preset only.

use std::path::PathBuf;
use std::process::Command;

use parquet::file::reader::{FileReader, SerializedFileReader};

use leanest_io::log::{ColumnMapping, Log, LogReader, LogWriter};
use leanest_pipeline::imu_pipeline::{
    run_stream, CalibrationSource, CalibrationWindow, EstimatorOptions, RunSummary, OUTPUT_COLUMNS,
};
use leanest_sim::config::SimConfig;
use leanest_sim::ride::{simulate, SimulatedRide};
use leanest_sim::scenario::find;

const RATE: f64 = 100.0;

/// The simulator's gyro white-noise density, rad/s/sqrt(Hz)
/// (`SensorConfig::motorcycle`: 0.01 deg/s/sqrt(Hz)).
const NOISE_DENSITY: f64 = 0.01 * std::f64::consts::PI / 180.0;

fn ride(name: &str, seed: u64) -> SimulatedRide {
    let sc = find(name).unwrap();
    simulate(sc, &SimConfig::for_scenario(sc), seed, RATE, &mut |_| ()).unwrap()
}

fn col<'a>(r: &'a SimulatedRide, name: &str) -> &'a [f64] {
    r.column(name).unwrap_or_else(|| panic!("no {name}"))
}

/// Rows `from..` of the ride as a canonical CSV log (truth columns kept:
/// the estimators ignore them).
fn csv_from(r: &SimulatedRide, from: usize) -> Vec<u8> {
    let cols = r.columns.iter().map(|c| c[from..].to_vec()).collect();
    let log = Log::from_columns("ride.csv", r.names.clone(), cols).unwrap();
    let mut buf = Vec::new();
    log.write_to(&mut buf).unwrap();
    buf
}

fn run(bytes: &[u8], opts: EstimatorOptions) -> (RunSummary, Log) {
    let mut reader = LogReader::new(bytes, "ride.csv", &ColumnMapping::identity()).unwrap();
    let mut out = Vec::new();
    let mut writer = LogWriter::new(&mut out, &OUTPUT_COLUMNS).unwrap();
    let s = run_stream(&mut reader, &mut writer, opts, &mut |_| ()).unwrap();
    drop(writer);
    let est = Log::from_reader(out.as_slice(), "est.csv", &ColumnMapping::identity()).unwrap();
    (s, est)
}

/// First row at or after `t_min` where `pred(row)` holds.
fn first_row(r: &SimulatedRide, t_min: f64, pred: impl Fn(usize) -> bool) -> usize {
    let t = col(r, "t");
    (0..r.len())
        .find(|&i| t[i] >= t_min && pred(i))
        .expect("no such row")
}

/// The pooled zero rates of the standstills against the simulated bias over
/// the same samples. At a standstill the gyro reads `bias + noise`, so the
/// pooled mean of `N` samples of sigma `s` (the density `q` over the sample
/// step `T_s`: `s = q/sqrt(T_s)`) is off by `s/sqrt(N) = q/sqrt(T)`, `T`
/// the pooled duration (the gyro's 10 Hz filter correlates neighbouring
/// samples but keeps the density at low frequency, which is what a mean
/// sees). 5 sigma, plus the 16-bit quantisation's half step is far below.
fn check_standstill_biases(r: &SimulatedRide, from: usize, s: &RunSummary) {
    let w = s.window.as_ref().unwrap();
    let CalibrationSource::Standstill { windows, .. } = &w.source else {
        panic!("not a standstill calibration: {w}")
    };
    let t = &col(r, "t")[from..];
    let inside = |tt: f64| windows.iter().any(|w| tt >= w.start && tt <= w.end);
    for (axis, zero) in [("gyro_x", w.zero[0]), ("gyro_z", w.zero[2])] {
        let bias = &col(r, &format!("{axis}_bias_ref"))[from..];
        let b: Vec<f64> = (0..t.len())
            .filter(|&i| inside(t[i]))
            .map(|i| bias[i])
            .collect();
        let truth = b.iter().sum::<f64>() / b.len() as f64;
        let dur = b.len() as f64 / RATE;
        let tol = 5.0 * NOISE_DENSITY / dur.sqrt();
        let err = zero - truth;
        eprintln!(
            "{axis}: zero {:+.4} deg/s, simulated bias {:+.4} deg/s, error {:+.4} (tol {:.4}) over {dur:.1} s",
            zero.to_degrees(),
            truth.to_degrees(),
            err.to_degrees(),
            tol.to_degrees()
        );
        assert!(err.abs() < tol, "{axis}: {err} rad/s off, tolerance {tol}");
    }
}

fn roll_rmse_deg(r: &SimulatedRide, from: usize, est: &Log, t_after: f64) -> f64 {
    let (t, roll) = (est.column("t").unwrap(), est.column("roll").unwrap());
    let truth = &col(r, "roll_ref")[from..];
    let (mut se, mut n) = (0.0, 0usize);
    for i in 0..t.len() {
        if t[i] >= t_after {
            se += (roll[i] - truth[i]).powi(2);
            n += 1;
        }
    }
    (se / n as f64).sqrt().to_degrees()
}

#[test]
fn a_ride_that_starts_stopped_calibrates_on_the_standstill() {
    // The city ride from the moment it first stands still at a light.
    let r = ride("motorcycle-city", 1);
    let v = col(&r, "speed_ref");
    let from = first_row(&r, 5.0, |i| v[i] < 1e-3);
    let bytes = csv_from(&r, from);
    let (s, est) = run(&bytes, EstimatorOptions::default());
    let w = s.window.as_ref().unwrap();
    eprintln!("{w}");
    let CalibrationSource::Standstill { windows, .. } = &w.source else {
        panic!("{w}")
    };
    let t0 = col(&r, "t")[from];
    // The first window opens within a sub-block (1 s) of the log's start,
    // plus the wheel encoder's lag (its speed is a count over a window, so
    // it reads 0 a little after the machine stops).
    assert!(windows[0].start - t0 < 2.0, "{w}");
    check_standstill_biases(&r, from, &s);
    assert!(est.column("roll").unwrap().iter().all(|v| v.is_finite()));
}

#[test]
fn a_stop_mid_ride_without_an_opening_straight_calibrates_on_the_stop() {
    // The city ride from inside the turn after its first stop: it opens in
    // a corner, and the next light comes later.
    let r = ride("motorcycle-city", 2);
    let (v, roll) = (col(&r, "speed_ref"), col(&r, "roll_ref"));
    let stop = first_row(&r, 5.0, |i| v[i] < 1e-3);
    let t_stop = col(&r, "t")[stop];
    let from = first_row(&r, t_stop, |i| roll[i].abs() > 15f64.to_radians());
    let bytes = csv_from(&r, from);
    let (s, est) = run(&bytes, EstimatorOptions::default());
    let w = s.window.as_ref().unwrap();
    eprintln!("{w}");
    assert!(
        matches!(w.source, CalibrationSource::Standstill { .. }),
        "{w}"
    );
    let t0 = col(&r, "t")[from];
    assert!(w.start > t0 + 5.0, "the stop is mid-ride: {w}");
    check_standstill_biases(&r, from, &s);
    let rmse = roll_rmse_deg(&r, from, &est, t0);
    eprintln!("roll RMSE from the first sample: {rmse:.2} deg");
    // The bench's city blend: 0.21 deg RMSE, 1.6 peak with its straight.
    assert!(rmse < 1.0, "{rmse}");
}

#[test]
fn a_ride_that_neither_stops_nor_opens_straight_learns_on_line() {
    // The country road from inside its first corner: no stop anywhere.
    let r = ride("motorcycle-country", 1);
    let roll = col(&r, "roll_ref");
    let from = first_row(&r, 12.0, |i| roll[i].abs() > 15f64.to_radians());
    let bytes = csv_from(&r, from);
    let (s, est) = run(&bytes, EstimatorOptions::default());
    let w = s.window.as_ref().unwrap();
    eprintln!("{w}");
    assert_eq!(w.source, CalibrationSource::Online, "{w}");
    assert!(est.column("roll").unwrap().iter().all(|v| v.is_finite()));
    let t0 = col(&r, "t")[from];
    let settle = 60.0;
    let rmse = roll_rmse_deg(&r, from, &est, t0 + settle);
    eprintln!("on-line: roll RMSE after {settle} s: {rmse:.2} deg");
    // roll_std is larger while the biases settle than after.
    let (t, sd) = (est.column("t").unwrap(), est.column("roll_std").unwrap());
    let mean_sd = |a: f64, b: f64| {
        let v: Vec<f64> = (0..t.len())
            .filter(|&i| t[i] >= t0 + a && t[i] < t0 + b)
            .map(|i| sd[i])
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (early, late) = (mean_sd(1.0, 10.0), mean_sd(settle, settle + 60.0));
    eprintln!(
        "roll_std early {:.2} deg, late {:.2} deg",
        early.to_degrees(),
        late.to_degrees()
    );
    assert!(early > 1.5 * late, "{early} vs {late}");
    // After settling the filter is consistent: its error is about its own
    // sigma (a filter whose biases had not settled would be off by their
    // residual over its 1 rad/s bandwidth, growing past it). 1.5 sigma of
    // margin for the model errors its sigma does not carry (warping, lead).
    assert!(
        rmse < 1.5 * late.to_degrees(),
        "RMSE {rmse} deg against roll_std {} deg",
        late.to_degrees()
    );
    // Given windows still win.
    let given = EstimatorOptions {
        calibration: CalibrationWindow::None,
        ..EstimatorOptions::default()
    };
    let (s, _) = run(&bytes, given);
    assert_eq!(s.window.unwrap().source, CalibrationSource::None);
}

#[test]
fn an_opening_straight_is_still_used_when_nothing_stands_still() {
    let r = ride("motorcycle-country", 1);
    let (s, _) = run(&csv_from(&r, 0), EstimatorOptions::default());
    let w = s.window.unwrap();
    assert_eq!(w.source, CalibrationSource::OpeningStraight, "{w}");
    assert!(w.end - w.start >= 3.0, "{w}");
}

fn real_file() -> Option<PathBuf> {
    let p = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/phone/2016-08-09-Motorbike-SensorLog.csv"
    ));
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("skipping: {} is absent", p.display());
        None
    }
}

#[test]
fn the_real_phone_log_runs_with_its_preset_alone() {
    let Some(path) = real_file() else { return };
    let dir = std::env::temp_dir().join(format!("leanest-cal-auto-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let est = dir.join("est.parquet");
    let out = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["estimate", "imu", "--preset", "sensorlog"])
        .arg(&path)
        .arg("-o")
        .arg(&est)
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    eprintln!("{err}");
    assert!(err.contains("calibration: "), "{err}");
    let log = Log::read_path(&est, &ColumnMapping::identity()).expect("est");
    let roll = log.column("roll").unwrap();
    assert!(roll.iter().all(|r| r.is_finite()));
    let peak = roll.iter().fold(0.0f64, |m, r| m.max(r.abs())).to_degrees();
    eprintln!("peak |roll| {peak:.1} deg");
    assert!(peak > 5.0 && peak < 60.0, "{peak}");
    let reader = SerializedFileReader::try_from(est.as_path()).expect("parquet file");
    let used = reader
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .and_then(|kv| {
            kv.iter()
                .find(|k| k.key == "leanest.param.calibration_used")
                .and_then(|k| k.value.clone())
        })
        .expect("calibration_used in the footer");
    assert!(
        used.contains("standstill") || used.contains("on-line"),
        "{used}"
    );
}
