//! Presets for real-world logs: a synthetic SensorLog / phyphox export made
//! from known motion and a known mounting (so the recovered mounting and
//! body rates can be checked against the maths), the real SensorLog file
//! from the shared data folder end to end, and the bad-input cases.

use leanest_core::G;
use leanest_io::log::{ColumnMapping, Log, LogReader, LogWriter};
use leanest_io::preset::{self, Mount, PresetError, PresetOptions, PresetReport};
use leanest_pipeline::imu_pipeline::{
    run_stream, CalibrationWindow, EstimatorOptions, OUTPUT_COLUMNS,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::ride::{body, course_deg, mount_error_deg, speed, to_phone, true_mount};

// ---- synthetic ride (motion and mounting in common/ride.rs) -----------

const OFFSET_1970: f64 = 1_470_000_000.0;
const T_REBOOT: f64 = 25_000.0;

/// A SensorLog-style CSV: one row per accelerometer tick (every 19.6 ms),
/// gyro on its own 20 ms clock (blank when no new sample), heading stamps on
/// the 1970 clock, a GNSS fix every second logged 0.4 s late.
fn sensorlog_csv(m: &Mount) -> String {
    let mut s = String::from(
        "loggingTime,locationTimestamp_since1970,locationLatitude,locationLongitude,locationAltitude,locationSpeed,locationCourse,locationHorizontalAccuracy,locationHeadingTimestamp_since1970,accelerometerTimestamp_sinceReboot,accelerometerAccelerationX,accelerometerAccelerationY,accelerometerAccelerationZ,gyroTimestamp_sinceReboot,gyroRotationX,gyroRotationY,gyroRotationZ,motionRoll\n",
    );
    let (mut next_gyro, mut next_fix) = (0.003, 0.0);
    let mut k = 0;
    while (k as f64) * 0.0196 < 60.0 {
        let t = k as f64 * 0.0196;
        let (_, f, _) = body(t);
        let a = to_phone(m, f).map(|x| -x / G);
        let mut gnss = ",,,,,,,".to_string();
        if t >= next_fix + 0.4 {
            let v = speed(next_fix).0;
            gnss = format!(
                "{:.6},51.0,13.0,200,{},{},5,",
                next_fix + T_REBOOT + OFFSET_1970,
                if next_fix < 1.0 { -1.0 } else { v },
                course_deg(next_fix)
            );
            next_fix += 1.0;
        }
        let mut gyro = ",,,".to_string();
        if next_gyro <= t {
            let w = to_phone(m, body(next_gyro).0);
            gyro = format!("{:.6},{},{},{}", next_gyro + T_REBOOT, w[0], w[1], w[2]);
            next_gyro += 0.02;
        }
        let _ = writeln!(
            s,
            "2016-08-09 13:00:00.000,{gnss}{:.6},{:.6},{},{},{},{gyro},",
            t + T_REBOOT + OFFSET_1970 - 0.005,
            t + T_REBOOT,
            a[0],
            a[1],
            a[2]
        );
        k += 1;
    }
    s
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("leanest-presets-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d.join(name)
}

/// Body rates in the log against the synthetic truth: a mounting off by
/// `delta` rad turns a rate vector `w` by at most `delta |w|`.
fn check_body_rates(log: &Log, report: &PresetReport, delta_deg: f64) {
    let delta = delta_deg.to_radians();
    let gx = log.column("gyro_x").expect("gyro_x");
    let gz = log.column("gyro_z").expect("gyro_z");
    for (i, &t) in log.t().iter().enumerate() {
        let (w, _, _) = body(t + report.t0 - T_REBOOT);
        let norm = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        // Timestamps are written to 1 us: 5e-7 s of rounding times an
        // angular acceleration below 2 rad/s^2.
        let tol = delta * norm + 1e-6;
        assert!(
            (gx[i] - w[0]).abs() <= tol,
            "t {t}: gyro_x {} vs {}",
            gx[i],
            w[0]
        );
        assert!(
            (gz[i] - w[2]).abs() <= tol,
            "t {t}: gyro_z {} vs {}",
            gz[i],
            w[2]
        );
    }
}

#[test]
fn synthetic_sensorlog_recovers_mounting_clock_and_rates() {
    let m = true_mount();
    let path = tmp("synthetic-sensorlog.csv");
    std::fs::write(&path, sensorlog_csv(&m)).expect("write");
    let (log, rep) = preset::load("sensorlog", &[path], &PresetOptions::default()).expect("load");
    eprint!("{rep}");
    let err = mount_error_deg(&rep.mount, &m);
    // The mean specific force is exactly along body -z (the ride starts and
    // ends at rest, roll is symmetric) and the roll/pitch rate axes are
    // uncorrelated over whole lean periods, so only the sampling limits it.
    assert!(err < 1.0, "mounting off by {err} deg");
    assert_eq!(rep.mount_estimate.nearest_axes, "-y,-x,-z");
    assert!(rep.mount_estimate.yaw_course_correlation.expect("moving") > 0.9);
    // Heading stamps were written 5 ms before their tick.
    let off = rep.clock_offset.expect("offset");
    assert!((off - (OFFSET_1970 - 0.005)).abs() < 1e-3, "{off}");
    assert_eq!(log.t()[0], 0.0);
    assert!((rep.t0 - (T_REBOOT + 0.003)).abs() < 1e-6);
    check_body_rates(&log, &rep, err);
    // GNSS: NaN before the first valid speed (the t = 0 fix has speed -1),
    // interpolated between fixes (a linear interpolant across one slope
    // change of 1 m/s^2 within a 1 s step is off by at most 0.25 m/s).
    // The fixes land 5 ms late on the IMU clock (the offset came from
    // heading stamps written 5 ms early), so compare on the GNSS clock.
    let v = log.column("gnss_speed").expect("gnss_speed");
    for (i, &t) in log.t().iter().enumerate() {
        let g = t + 0.003 - 0.005;
        if !(1.0 - 1e-6..=59.0 + 1e-6).contains(&g) {
            assert!(v[i].is_nan(), "t {t}: {} extrapolated", v[i]);
        } else {
            assert!((v[i] - speed(g).0).abs() <= 0.25 + 1e-6, "t {t}");
        }
    }
    assert!(rep
        .sensors
        .iter()
        .any(|s| s.sensor == "gnss" && s.invalid == 1));
    assert!(rep.notes.iter().any(|n| n.contains("motion")));
}

#[test]
fn given_mount_is_used_as_is() {
    let m = Mount::from_axes("-y,-x,-z").expect("mount");
    let path = tmp("synthetic-sensorlog-given.csv");
    std::fs::write(&path, sensorlog_csv(&m)).expect("write");
    let opts = PresetOptions { mount: Some(m) };
    let (log, rep) = preset::load("sensorlog", &[path], &opts).expect("load");
    assert!(rep.mount_estimate.given);
    assert_eq!(rep.mount, m);
    check_body_rates(&log, &rep, 0.0);
}

#[test]
fn synthetic_phyphox_directory() {
    let m = true_mount();
    let dir = tmp("phyphox");
    std::fs::create_dir_all(&dir).expect("dir");
    let (mut acc, mut gyr, mut loc) = (
        String::from("\"Time (s)\",\"Acceleration x (m/s^2)\",\"Acceleration y (m/s^2)\",\"Acceleration z (m/s^2)\",\"Absolute acceleration (m/s^2)\"\n"),
        String::from("\"Time (s)\",\"Gyroscope x (rad/s)\",\"Gyroscope y (rad/s)\",\"Gyroscope z (rad/s)\"\n"),
        String::from("\"Time (s)\",\"Latitude (°)\",\"Longitude (°)\",\"Height (m)\",\"Velocity (m/s)\",\"Direction (°)\",\"Horizontal Accuracy (m)\",\"Vertical Accuracy (m)\"\n"),
    );
    for k in 0..3000 {
        let t = k as f64 * 0.02;
        let w = to_phone(&m, body(t).0);
        let _ = writeln!(gyr, "{t:.9E},{:.9E},{:.9E},{:.9E}", w[0], w[1], w[2]);
        let ta = t + 0.007;
        let f2 = to_phone(&m, body(ta).1);
        let n = (f2[0] * f2[0] + f2[1] * f2[1] + f2[2] * f2[2]).sqrt();
        let _ = writeln!(
            acc,
            "{ta:.9E},{:.9E},{:.9E},{:.9E},{n:.9E}",
            f2[0], f2[1], f2[2]
        );
    }
    for s in 0..60 {
        let t = s as f64;
        let _ = writeln!(
            loc,
            "{t:.9E},51.0,13.0,200,{},{},5,8",
            speed(t).0,
            course_deg(t)
        );
    }
    for (name, text) in [
        ("Accelerometer.csv", acc),
        ("Gyroscope.csv", gyr),
        ("Location.csv", loc),
    ] {
        std::fs::write(dir.join(name), text).expect("write");
    }
    let (log, rep) = preset::load("phyphox", &[dir], &PresetOptions::default()).expect("load");
    eprint!("{rep}");
    let err = mount_error_deg(&rep.mount, &m);
    assert!(err < 1.0, "mounting off by {err} deg");
    assert_eq!(rep.sources.len(), 3);
    assert!(log.has("gnss_speed") && log.has("course") && log.has("lat"));
    // phyphox's accelerometer is the specific force as is: at rest, level
    // in body axes, acc_z = -g within the mounting error.
    let az = log.column("acc_z").expect("acc_z");
    assert!(
        (az[10] + G).abs() < G * (1.0 - err.to_radians().cos()) + 1e-9,
        "{}",
        az[10]
    );
}

// ---- the real SensorLog file ---------------------------------------------

fn real_file() -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/phone/2016-08-09-Motorbike-SensorLog.csv");
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("skipping: {} is absent", p.display());
        None
    }
}

#[test]
fn real_sensorlog_loads_with_a_plausible_mounting() {
    let Some(path) = real_file() else { return };
    let (log, rep) = preset::load("sensorlog", &[path], &PresetOptions::default()).expect("load");
    eprint!("{rep}");
    let rate = |name: &str| {
        rep.sensors
            .iter()
            .find(|s| s.sensor == name)
            .map(|s| (s.samples, s.rate_hz))
    };
    let (n_gyro, r_gyro) = rate("gyroscope").expect("gyro");
    assert_eq!(n_gyro, 4455);
    assert!((r_gyro - 50.0).abs() < 1.0, "{r_gyro}");
    assert_eq!(rate("gnss").expect("gnss").0, 107);
    // The phone lies screen up with its top towards the rider.
    assert_eq!(rep.mount_estimate.nearest_axes, "-y,-x,-z");
    let yc = rep.mount_estimate.yaw_course_correlation.expect("moving");
    assert!(
        yc > 0.5,
        "yaw/course correlation {yc}: accelerometer sign convention wrong?"
    );
    // Gravity in body axes after mounting: mean acc_z is -|mean f|, about -g.
    let az = log.column("acc_z").expect("acc_z");
    let mean = az.iter().filter(|v| v.is_finite()).sum::<f64>()
        / az.iter().filter(|v| v.is_finite()).count() as f64;
    assert!((mean + G).abs() < 0.03 * G, "{mean}");
    let off = rep.clock_offset.expect("offset");
    assert!((1.470_486e9..1.470_487e9).contains(&off), "{off}");
}

fn estimate(log: &Log) -> Vec<Vec<f64>> {
    let mut bytes = Vec::new();
    log.write_to(&mut bytes).expect("csv");
    let mut reader =
        LogReader::new(bytes.as_slice(), "real", &ColumnMapping::identity()).expect("reader");
    let mut out = Vec::new();
    let mut writer = LogWriter::with_name(&mut out, "est", &OUTPUT_COLUMNS).expect("writer");
    let opts = EstimatorOptions {
        calibration: CalibrationWindow::Fixed {
            start: 0.0,
            end: 3.0,
        },
        ..EstimatorOptions::default()
    };
    run_stream(&mut reader, &mut writer, opts, &mut |_| {}).expect("estimate");
    drop(writer);
    let est = Log::from_reader(out.as_slice(), "est", &ColumnMapping::identity()).expect("est");
    est.columns().to_vec()
}

#[test]
fn real_sensorlog_roll_is_plausible() {
    let Some(path) = real_file() else { return };
    let (mut log, _) = preset::load("sensorlog", &[path], &PresetOptions::default()).expect("load");
    assert!(preset::gnss_speed_as_wheel_speed(&mut log).expect("speed"));
    let cols = estimate(&log);
    let (t, roll) = (&cols[0], &cols[1]);
    let n = roll.iter().filter(|r| r.is_nan()).count();
    assert_eq!(n, 0, "{n} NaN in roll");
    let max = roll.iter().fold(0.0f64, |m, r| m.max(r.abs())).to_degrees();
    assert!(max < 60.0, "|roll| up to {max} deg");
    // motionRoll is blank in this file; the reference is the steady-turn
    // lean atan(v wz / g), which ignores roll dynamics: compare shapes.
    let (v, wz) = (
        log.column("speed").expect("v"),
        log.column("gyro_z").expect("wz"),
    );
    let mut steady = Vec::new();
    let mut state = 0.0;
    for i in 0..log.len() {
        let x = if v[i].is_finite() {
            (v[i] * wz[i] / G).atan()
        } else {
            0.0
        };
        state += (x - state) * 0.02 / 0.5; // 0.5 s low-pass against vibration
        steady.push(state);
    }
    let idx: Vec<usize> = (0..t.len()).collect();
    let (mut se, mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0, 0.0);
    for &i in &idx {
        let (a, b) = (roll[i], steady[i]);
        se += (a - b).powi(2);
        sab += a * b;
        saa += a * a;
        sbb += b * b;
    }
    let rmse = (se / idx.len() as f64).sqrt().to_degrees();
    let corr = sab / (saa * sbb).sqrt();
    eprintln!("real SensorLog: max |roll| {max:.1} deg, RMSE vs steady-turn lean {rmse:.1} deg, correlation {corr:.2}");
    assert!(
        corr > 0.5,
        "roll does not follow the turns: correlation {corr}"
    );
}

#[test]
fn cli_inspect_and_estimate_on_the_real_file() {
    let Some(path) = real_file() else { return };
    let exe = env!("CARGO_BIN_EXE_leanest");
    let out = Command::new(exe)
        .args(["inspect", "--preset", "sensorlog"])
        .arg(&path)
        .output()
        .expect("run");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("mounting (estimated)") && text.contains("gyroscope"),
        "{text}"
    );
    assert!(text.contains("yes  estimate imu --method blend"), "{text}");
    let est = tmp("real-est.csv");
    let out = Command::new(exe)
        .args([
            "estimate",
            "imu",
            "--preset",
            "sensorlog",
            "--calibration",
            "0:3",
        ])
        .arg(&path)
        .arg("-o")
        .arg(&est)
        .output()
        .expect("run");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = Log::read_path(&est, &ColumnMapping::identity()).expect("est");
    assert!(log
        .column("roll")
        .expect("roll")
        .iter()
        .all(|r| r.is_finite()));
}

// ---- bad input -----------------------------------------------------------

fn write(name: &str, text: &str) -> PathBuf {
    let p = tmp(name);
    std::fs::write(&p, text).expect("write");
    p
}

fn load_err(preset: &str, paths: &[PathBuf]) -> PresetError {
    match preset::load(preset, paths, &PresetOptions::default()) {
        Err(e) => e,
        Ok((log, _)) => panic!("loaded {} rows", log.len()),
    }
}

#[test]
fn bad_inputs_say_what_and_where() {
    let p = write("x.csv", "a,b\n1,2\n");
    let e = load_err("nope", std::slice::from_ref(&p));
    assert!(e.to_string().contains("sensorlog, phyphox"), "{e}");
    let e = load_err("sensorlog", &[p.clone(), p.clone()]);
    assert!(matches!(e, PresetError::Inputs { .. }), "{e}");
    let e = load_err("sensorlog", &[p]);
    assert!(
        matches!(e, PresetError::MissingColumn { ref column, .. } if column == "gyroTimestamp_sinceReboot"),
        "{e}"
    );
    let text = "gyroTimestamp_sinceReboot,gyroRotationX,gyroRotationY,gyroRotationZ,accelerometerTimestamp_sinceReboot,accelerometerAccelerationX,accelerometerAccelerationY,accelerometerAccelerationZ\n1,0,0,0,1,0,0,-1\n2,0,zero,0,2,0,0,-1\n";
    let e = load_err("sensorlog", &[write("bad.csv", text)]);
    match &e {
        PresetError::Number {
            line, column, text, ..
        } => {
            assert_eq!(
                (*line, column.as_str(), text.as_str()),
                (3, "gyroRotationY", "zero")
            )
        }
        other => panic!("{other}"),
    }
    let e = load_err(
        "sensorlog",
        &[write(
            "short.csv",
            &text[..text.find('\n').map_or(0, |i| i + 1)],
        )],
    );
    assert!(matches!(e, PresetError::NoSamples { .. }), "{e}");
    // No GNSS, so the forward direction cannot be told from backward.
    let mut rows = String::from(&text[..text.find('\n').map_or(0, |i| i + 1)]);
    for k in 0..100 {
        let _ = writeln!(rows, "{k},0.01,0,0,{k},0,0,-1");
    }
    let e = load_err("sensorlog", &[write("nognss.csv", &rows)]);
    assert!(e.to_string().contains("--mount"), "{e}");
    let e = load_err(
        "phyphox",
        &[PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/presets/phyphox-linear")],
    );
    assert!(e.to_string().contains("Acceleration with g"), "{e}");
    assert!(Mount::from_axes("y,x,z").is_err());
    let _ = Path::new("");
}

// ---- stable-Rust smoke test of the csv_log fuzz target -------------------

/// The body of fuzz/fuzz_targets/csv_log.rs.
fn csv_fuzz_body(data: &[u8]) {
    let mapping = ColumnMapping::identity();
    if let Ok(log) = Log::from_reader(data, "fuzz.csv", &mapping) {
        let mut out = Vec::new();
        log.write_to(&mut out).expect("a log that was read writes");
        let again = Log::from_reader(out.as_slice(), "fuzz.csv", &mapping).expect("reads back");
        assert_eq!(again.names(), log.names());
        assert_eq!(again.len(), log.len());
    }
}

fn csv_seeds() -> Vec<Vec<u8>> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/csv_log");
    let mut seeds: Vec<Vec<u8>> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.flatten()
                .filter_map(|e| std::fs::read(e.path()).ok())
                .collect()
        })
        .unwrap_or_default();
    seeds.push(b"t,gyro_x\n0,1\n1,2\n".to_vec());
    seeds
}

#[test]
fn csv_fuzz_seeds_read() {
    let seeds = csv_seeds();
    assert!(seeds.len() >= 3, "fuzz/corpus/csv_log seeds missing");
    for s in &seeds {
        csv_fuzz_body(s);
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(512))]
    #[test]
    fn csv_fuzz_body_never_panics(seed in 0usize..8, edits in proptest::collection::vec((0usize..4096, proptest::prelude::any::<u8>()), 0..6), cut in 0usize..4096) {
        let seeds = csv_seeds();
        let mut b = seeds[seed % seeds.len()].clone();
        for (i, v) in edits {
            if !b.is_empty() {
                let n = b.len();
                b[i % n] = v;
            }
        }
        let n = b.len();
        b.truncate(cut % (n + 1));
        csv_fuzz_body(&b);
    }
}
