//! `leanest estimate imu` end to end on a simulated ride: the blend-only
//! flags warn under another method, and the blend's settings travel in the
//! output's metadata.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use leanest_io::log::Log;
use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("leanest-imu-cli-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// The slalom (the shortest motorcycle scenario) at 50 Hz as a canonical
/// CSV log, truth columns kept (the estimators ignore them).
fn write_ride(path: &Path) {
    let sc = find("motorcycle-slalom").expect("scenario");
    let r = simulate(sc, &SimConfig::for_scenario(sc), 1, 50.0, &mut |_| ()).expect("simulate");
    let log = Log::from_columns("ride.csv", r.names.clone(), r.columns.clone()).expect("log");
    log.write_path(path).expect("write");
}

fn estimate(ride: &Path, out: &Path, flags: &[&str]) -> Output {
    let o = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--no-config", "estimate", "imu"])
        .arg(ride)
        .arg("-o")
        .arg(out)
        .args(flags)
        .output()
        .expect("run leanest");
    assert!(
        o.status.success(),
        "{flags:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// A blend-only prior `--FLAG` (metadata key `leanest.param.KEY`): under
/// another method it warns when asked for (> 0) and stays out of the
/// metadata; the blend uses it silently and records the value it ran with,
/// the default included.
fn blend_only_flag(tag: &str, flag: &str, key: &str, default: f64) {
    let d = dir(tag);
    let ride = d.join("slalom.csv");
    write_ride(&ride);
    let warning = format!("{flag} is used by the blend only");
    let stderr = |o: &Output| String::from_utf8_lossy(&o.stderr).into_owned();
    // Another method ignores the prior: said on stderr, not in its metadata.
    let speed = estimate(
        &ride,
        &d.join("speed.csv"),
        &["--method", "speed", flag, "0.03"],
    );
    let err = stderr(&speed);
    assert!(
        err.contains(&format!("{warning}; speed ignores it")),
        "{err}"
    );
    // 0 (not learnt) asks for nothing, so nothing to warn about.
    let zero = estimate(
        &ride,
        &d.join("speed0.csv"),
        &["--method", "speed", flag, "0"],
    );
    assert!(!stderr(&zero).contains(&warning), "{}", stderr(&zero));
    // The blend uses it, does not warn, and records the value it ran with.
    let blend = estimate(
        &ride,
        &d.join("blend.csv"),
        &["--method", "blend", flag, "0.03"],
    );
    assert!(!stderr(&blend).contains(&warning), "{}", stderr(&blend));
    estimate(&ride, &d.join("default.csv"), &["--method", "blend"]);
    let meta = |name: &str| {
        leanest_io::log::read_metadata(d.join(name))
            .expect("readable sidecar")
            .expect("a sidecar beside the CSV")
    };
    let value = |name: &str| -> Option<f64> {
        meta(name)
            .get(&format!("leanest.param.{key}"))
            .map(|v| v.parse().expect("a number"))
    };
    assert_eq!(value("blend.csv"), Some(0.03));
    assert_eq!(value("default.csv"), Some(default));
    assert_eq!(value("speed.csv"), None);
    if std::env::var_os("LEANEST_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(&d);
    } else {
        eprintln!("kept {}", d.display());
    }
}

#[test]
fn ratio_share_std_warns_off_the_blend_and_is_in_the_blends_metadata() {
    let off = leanest_pipeline::imu::ImuOptions::default().ratio_share_std;
    blend_only_flag("ratio-share", "--ratio-share-std", "ratio_share_std", off);
}

#[test]
fn roll_share_std_warns_off_the_blend_and_is_in_the_blends_metadata() {
    let off = leanest_pipeline::imu::ImuOptions::default().roll_share_std;
    blend_only_flag("roll-share", "--roll-share-std", "roll_share_std", off);
}

#[test]
fn blend_priors_out_of_range_are_refused_with_the_flag_named() {
    let d = dir("prior-range");
    let ride = d.join("slalom.csv");
    write_ride(&ride);
    for flag in ["--ratio-share-std", "--roll-share-std"] {
        for bad in ["-1", "NaN", "0.2"] {
            let o = Command::new(env!("CARGO_BIN_EXE_leanest"))
                .args(["--no-config", "estimate", "imu"])
                .arg(&ride)
                .arg("-o")
                .arg(d.join("bad.csv"))
                .arg(format!("{flag}={bad}"))
                .output()
                .expect("run leanest");
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(!o.status.success(), "{flag} {bad} accepted");
            assert!(err.contains(flag), "{flag} {bad}: {err}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}
