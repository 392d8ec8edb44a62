//! End to end: simulate a car ride, write it as a canonical log, run
//! `leanest estimate car` on it, and check the output.

use leanest_io::log::Log;
use std::path::PathBuf;
use std::process::Command;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("leanest-car-cli-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn write_ride(name: &str, path: &PathBuf) {
    let ride =
        leanest_sim::car::simulate_named(name, None, 1, 100.0, &mut |_| {}).expect("simulate");
    let log = Log::from_columns("ride", ride.names.clone(), ride.columns.clone()).expect("log");
    log.write_path(path).expect("write");
}

#[test]
fn estimate_car_writes_slope_and_bank_for_every_method() {
    let d = dir("methods");
    let ride = d.join("hills.csv");
    write_ride("car-hills", &ride);
    for m in ["smo", "super-twisting", "levant", "accel", "kalman"] {
        let out = d.join(format!("est-{m}.csv"));
        let status = Command::new(env!("CARGO_BIN_EXE_leanest"))
            .args(["--quiet", "estimate", "car"])
            .arg(&ride)
            .arg("-o")
            .arg(&out)
            .args(["--method", m])
            .status()
            .expect("run leanest");
        assert!(status.success(), "{m}");
        let est = Log::read_path(&out, &leanest_io::log::ColumnMapping::identity()).expect("read");
        for c in ["t", "slope", "bank", "speed", "accel", "fx", "valid"] {
            assert!(est.has(c), "{m}: no column {c}");
        }
        let slope = est.column("slope").expect("slope");
        assert!(slope.iter().all(|v| v.is_finite()), "{m}: NaN slope");
    }
    if std::env::var_os("LEANEST_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(&d);
    } else {
        eprintln!("kept {}", d.display());
    }
}

#[test]
fn faulty_wheel_speeds_give_finite_estimates_flagged_invalid() {
    // FL missing (empty cells) 25-27 s, a hard brake that locks the wheels
    // 40-41 s: the estimate holds (finite), says so (valid = 0), recovers.
    let faults = "[[faults.dropouts]]\nwheel = 0\nstart = 25.0\nduration = 2.0\nnan = true\n\
                  [[faults.torque]]\nstart = 40.0\nduration = 1.0\ntorque = -9000.0\n";
    let d = dir("faults");
    let path = d.join("hills-faults.csv");
    let ride = leanest_sim::car::simulate_named("car-hills", Some(faults), 1, 100.0, &mut |_| {})
        .expect("simulate");
    let log = Log::from_columns("ride", ride.names.clone(), ride.columns.clone()).expect("log");
    log.write_path(&path).expect("write");
    for m in ["smo", "super-twisting", "levant", "accel", "kalman"] {
        let out = d.join(format!("est-{m}.csv"));
        let status = Command::new(env!("CARGO_BIN_EXE_leanest"))
            .args(["--quiet", "estimate", "car"])
            .arg(&path)
            .arg("-o")
            .arg(&out)
            .args(["--method", m])
            .status()
            .expect("run leanest");
        assert!(status.success(), "{m}");
        let est = Log::read_path(&out, &leanest_io::log::ColumnMapping::identity()).expect("read");
        let (t, slope, valid) = (
            est.column("t").expect("t"),
            est.column("slope").expect("slope"),
            est.column("valid").expect("valid"),
        );
        assert!(slope.iter().all(|v| v.is_finite()), "{m}: NaN slope");
        let at = |a: f64, b: f64| {
            t.iter()
                .zip(valid)
                .filter(|(t, _)| **t >= a && **t < b)
                .map(|(_, v)| *v)
                .collect::<Vec<f64>>()
        };
        assert!(
            at(40.3, 41.0).iter().all(|v| *v == 0.0),
            "{m}: lock not flagged"
        );
        let tail = at(100.0, f64::INFINITY);
        assert!(
            tail.iter().filter(|v| **v == 1.0).count() * 10 > tail.len() * 9,
            "{m}: not recovered"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_bad_vehicle_is_a_clear_error() {
    let d = dir("vehicle");
    let ride = d.join("banked.csv");
    write_ride("car-banked", &ride);
    let out = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "estimate", "car"])
        .arg(&ride)
        .args(["-o", "/dev/null", "--vehicle", "no-such-car"])
        .output()
        .expect("run leanest");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bmw-320i"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bench_car_sweep_scores_every_method_at_every_bound() {
    let out = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "bench", "car", "--sweep", "--seeds", "1"])
        .args(["--rate", "50", "--bounds", "0.04,0.06", "--json"])
        .output()
        .expect("run leanest");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let points = v["points"].as_array().expect("points");
    // smo, super-twisting, levant at two bounds each.
    assert_eq!(points.len(), 6);
    for p in points {
        assert_eq!(p["rides"], 3, "{p}");
        for k in ["slope_rmse", "slope_tv", "bank_rmse", "bank_tv"] {
            let x = p[k].as_f64().unwrap_or(f64::NAN);
            assert!(x.is_finite() && x > 0.0, "{k} in {p}");
        }
    }
    // A two-state observer's slope moves by 1.1 L dt on every noisy
    // sample: its TV is the gain, 1.1 * bound * (slope per d), i.e. 1.5
    // times larger at 0.06 than at 0.04 within the drag term's share.
    let tv = |m: &str, b: f64| {
        points
            .iter()
            .find(|p| p["method"] == m && (p["bound"].as_f64().unwrap_or(0.0) - b).abs() < 1e-12)
            .and_then(|p| p["slope_tv"].as_f64())
            .unwrap_or(f64::NAN)
    };
    for m in ["smo", "super-twisting"] {
        let r = tv(m, 0.06) / tv(m, 0.04);
        assert!((r - 1.5).abs() < 0.01, "{m}: TV ratio {r}");
    }
    let bad = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "bench", "car", "--sweep", "--bounds", "0.05,-1"])
        .output()
        .expect("run leanest");
    assert!(!bad.status.success());
}
