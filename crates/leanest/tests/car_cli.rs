//! End to end: simulate a car ride, write it as a canonical log, run
//! `leanest estimate car` on it, and check the output.

use leanest::log::Log;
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
    for m in ["smo", "super-twisting", "accel", "kalman"] {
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
        let est = Log::read_path(&out, &leanest::log::ColumnMapping::identity()).expect("read");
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
