//! `bench imu|gps|car --split`: the command line and a small run.

use std::process::Command;

fn leanest(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_leanest"))
        .arg("--no-config")
        .args(args)
        .output()
        .expect("run leanest")
}

#[test]
fn split_on_two_car_draws_gives_finite_figures_of_the_right_shape() {
    let md_path = std::env::temp_dir().join(format!("leanest-split-{}.md", std::process::id()));
    let md_arg = md_path.to_string_lossy().to_string();
    let out = leanest(&[
        "--quiet",
        "bench",
        "car",
        "--split",
        "test",
        "--draws",
        "2",
        "--families",
        "car-hills",
        "--json",
        "--markdown",
        &md_arg,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["system"], "car");
    assert_eq!(v["split"], "test");
    // The test half's first two seeds.
    assert_eq!(v["seeds"], serde_json::json!([2000, 2001]));
    let draws = v["draws"].as_array().expect("draws");
    // Five observers on each of two draws.
    assert_eq!(draws.len(), 10);
    let summary = v["summary"].as_array().expect("summary");
    // Five observers x four metrics, one family.
    assert_eq!(summary.len(), 20);
    for s in summary {
        assert_eq!(s["family"], "car-hills", "{s}");
        assert_eq!(s["spread"]["n"], 2, "{s}");
        let f = |k: &str| s["spread"][k].as_f64().unwrap_or(f64::NAN);
        let (m, p, w) = (f("median"), f("p95"), f("worst"));
        assert!(m.is_finite() && m > 0.0, "{s}");
        // Two draws: the median is their mean, p95 and worst the larger.
        assert!(m <= p && p == w, "{s}");
    }
    // The same run's markdown names the half and the p95 definition.
    let text = std::fs::read_to_string(&md_path).expect("markdown written");
    let _ = std::fs::remove_file(&md_path);
    assert!(text.contains("--split test --draws 2"), "{text}");
    assert!(text.contains("nearest-rank"), "{text}");
    assert!(text.contains("| levant |"), "{text}");
}

#[test]
fn split_and_seeds_conflict_clearly() {
    for bench in ["imu", "car"] {
        let out = leanest(&["bench", bench, "--split", "test", "--seeds", "3"]);
        assert_eq!(out.status.code(), Some(2), "{bench}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--split")
                && err.contains("--seeds")
                && err.contains("cannot be used with"),
            "{bench}: {err}"
        );
    }
    let out = leanest(&["bench", "gps", "--split", "tune", "--seeds", "1,2"]);
    assert_eq!(out.status.code(), Some(2));
    // --draws and --families mean nothing without --split.
    for extra in [&["--draws", "2"][..], &["--families", "car-hills"][..]] {
        let out = leanest(&[&["bench", "car"][..], extra].concat());
        assert_eq!(out.status.code(), Some(2), "{extra:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--split"), "{err}");
    }
    // Only the two halves exist.
    let out = leanest(&["bench", "imu", "--split", "train"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("tune, test"));
}

#[test]
fn an_unknown_family_names_the_known_ones() {
    let out = leanest(&[
        "--quiet",
        "bench",
        "car",
        "--split",
        "test",
        "--families",
        "car-moon",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("car-moon") && err.contains("car-hills, car-banked, car-mixed"),
        "{err}"
    );
}
