//! Real recordings (`../shared/data/`, made by others) through `estimate
//! gps` with its defaults, as a user runs them: exit 0, a finite roll and a
//! `source` on every fix, the OCP on at least 95 % of the moving fixes,
//! and the run's account in `--json`. Skipped, with a note, where the data
//! folder is absent.

use leanest_io::log::{ColumnMapping, Log};
use std::path::{Path, PathBuf};
use std::process::Command;

fn data(rel: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("note: {} absent; skipped", p.display());
        None
    }
}

/// Run `estimate gps FILE` with `extra`, return the output log and the
/// JSON account.
fn estimate(file: &Path, extra: &[&str], tag: &str) -> (Log, serde_json::Value) {
    let out = std::env::temp_dir().join(format!("leanest-real-{}-{tag}.csv", std::process::id()));
    let run = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["estimate", "gps"])
        .arg(file)
        .arg("-o")
        .arg(&out)
        .args(extra)
        .arg("--json")
        .output()
        .expect("run leanest");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{}: {stderr}", file.display());
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).expect("--json");
    let log = Log::read_path(&out, &ColumnMapping::identity()).expect("output");
    let _ = std::fs::remove_file(&out);
    (log, json)
}

fn check(log: &Log, json: &serde_json::Value, what: &str) {
    let roll = log.column("roll").expect("roll");
    let source = log.column("source").expect("source");
    let speed = log.column("speed").expect("speed");
    assert!(roll.iter().all(|r| r.is_finite()), "{what}: NaN roll");
    assert!(source.iter().all(|s| [0.0, 1.0, 2.0].contains(s)), "{what}");
    let moving: Vec<usize> = (0..speed.len()).filter(|&i| speed[i] >= 2.0).collect();
    let ocp = moving.iter().filter(|&&i| source[i] == 2.0).count();
    let share = ocp as f64 / moving.len().max(1) as f64;
    println!(
        "{what}: OCP on {:.1} % of {} moving fixes",
        100.0 * share,
        moving.len()
    );
    assert!(share >= 0.95, "{what}: OCP on {share} of the moving fixes");
    let summary = &json["summary"];
    assert!(
        summary["ocp_coverage"].as_f64().is_some_and(|c| c >= 0.95),
        "{summary}"
    );
    // Standing fixes are upright.
    for i in 0..roll.len() {
        if source[i] == 0.0 {
            assert_eq!(roll[i], 0.0);
        }
    }
}

/// The Wahoo ELEMNT ride (5.8 h) holds its position for up to 40 s at
/// 1-4 m/s, stops 803 times below walking pace and has one stretch whose
/// warm start cannot be rolled out: it used to abort the whole ride.
#[test]
fn the_elemnt_ride_runs_with_the_defaults() {
    let Some(f) = data("rides/2019-02-17-062644-ELEMNT-297E-195-0.fit") else {
        return;
    };
    let (log, json) = estimate(&f, &[], "elemnt");
    check(&log, &json, "ELEMNT");
    assert!(json["summary"]["segments"]
        .as_array()
        .is_some_and(|s| s.len() > 1));
}

/// The GPX ride with a 69 s pause, which used to diverge in its last
/// window.
#[test]
fn the_gpx_ride_runs_with_the_defaults() {
    let Some(f) = data("rides/1292585194-20906.gpx") else {
        return;
    };
    let (log, json) = estimate(&f, &[], "gpx");
    check(&log, &json, "GPX");
}

/// The SpeedAngle motorcycle log at 10 Hz with the motorcycle preset:
/// the logger's lean comes out as `roll_ref`, in the same sign
/// convention (their correlation is strongly positive).
#[test]
fn the_motorcycle_log_runs_and_carries_its_lean() {
    let Some(f) = data("moto/GRATTAN 083020 140151.sa") else {
        return;
    };
    let (log, json) = estimate(&f, &["--vehicle", "motorcycle"], "sa");
    check(&log, &json, "Grattan");
    let roll = log.column("roll").expect("roll");
    let reference = log.column("roll_ref").expect("roll_ref");
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (x, y) in roll.iter().zip(reference) {
        if y.is_finite() {
            sxy += x * y;
            sxx += x * x;
            syy += y * y;
        }
    }
    let corr = sxy / (sxx * syy).sqrt();
    assert!(corr > 0.8, "correlation with the logger's lean {corr}");
}

/// `inspect` takes the motorsport traces as ride files and counts the
/// logger's lean.
#[test]
fn inspect_reads_the_motorsport_traces() {
    for name in ["moto/GRATTAN 083020 140151.sa", "moto/grattan.vbo"] {
        let Some(f) = data(name) else {
            return;
        };
        let run = Command::new(env!("CARGO_BIN_EXE_leanest"))
            .arg("inspect")
            .arg(&f)
            .output()
            .expect("run leanest");
        let out = String::from_utf8_lossy(&run.stdout);
        assert!(
            run.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        assert!(out.contains("ride file, 6080 fixes"), "{out}");
        assert!(out.contains("roll_ref      6080"), "{out}");
    }
}
