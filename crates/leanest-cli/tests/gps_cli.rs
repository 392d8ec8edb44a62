//! End to end: simulate a bicycle ride, write it as a canonical log, run
//! `leanest estimate gps` on it and score the estimate with `evaluate`.
//!
//! `estimate gps` counts `t` from the first fix (the contract) and
//! carries the log's own clock as `t_log`; `evaluate` lines the two logs up
//! by it. The simulator's first fix is not at its `t = 0`, so scoring by `t`
//! alone compares each fix with the truth of another instant.

use leanest_eval::evaluate::{evaluate, EvalOptions};
use leanest_io::log::{ColumnMapping, Log};
use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;
use std::path::PathBuf;
use std::process::Command;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("leanest-gps-cli-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// The simulated criterium (seed `seed`, 10 Hz) as a canonical log, and
/// the file it was written to in `d`.
fn criterium_log(d: &std::path::Path, seed: u64) -> (Log, PathBuf) {
    let sc = find("bicycle-criterium").expect("scenario");
    let sim =
        simulate(sc, &SimConfig::for_scenario(sc), seed, 10.0, &mut |_| {}).expect("simulate");
    let truth = Log::from_columns("truth", sim.names, sim.columns).expect("log");
    let ride = d.join("ride.csv");
    truth.write_path(&ride).expect("write");
    (truth, ride)
}

#[test]
fn estimate_gps_keeps_the_log_clock_and_evaluate_uses_it() {
    let d = dir("t-log");
    let (truth, ride) = criterium_log(&d, 1);
    let first_fix = {
        let lat = truth.column("lat").expect("lat");
        let i = lat.iter().position(|x| x.is_finite()).expect("a fix");
        truth.t()[i]
    };

    let out = d.join("est.csv");
    let status = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "--no-config", "estimate", "gps"])
        .arg(&ride)
        .arg("-o")
        .arg(&out)
        .args(["--method", "steady"])
        .status()
        .expect("run leanest");
    assert!(status.success());
    let est = Log::read_path(&out, &ColumnMapping::identity()).expect("read");
    let (t, t_log) = (est.t(), est.column("t_log").expect("t_log column"));
    assert_eq!(t[0], 0.0);
    // CSV round trip keeps about 1e-9 s of a time stamp.
    for (a, b) in t.iter().zip(t_log) {
        assert!((b - a - first_fix).abs() < 1e-6, "t_log - t = {} s", b - a);
    }

    let opts = EvalOptions { warmup: 5.0 };
    let aligned = evaluate(&est, &truth, &opts).expect("evaluate");
    let roll = aligned.get("roll").and_then(|p| p.metrics).expect("roll");
    // The same estimate without its clock: lined up by `t` from the first fix.
    let keep: Vec<usize> = (0..est.names().len())
        .filter(|&i| est.names()[i] != "t_log")
        .collect();
    let bare = Log::from_columns(
        "bare",
        keep.iter().map(|&i| est.names()[i].clone()).collect(),
        keep.iter().map(|&i| est.columns()[i].clone()).collect(),
    )
    .expect("log");
    let shifted = evaluate(&bare, &truth, &opts).expect("evaluate");
    let roll_shifted = shifted.get("roll").and_then(|p| p.metrics).expect("roll");
    assert!(
        roll.rmse < roll_shifted.rmse,
        "aligned {:.2} deg vs shifted {:.2} deg",
        roll.rmse,
        roll_shifted.rmse
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// `--course-fit FILE` reaches the course fit: switching the Huber penalty
/// and the station refinement off changes the curvature, and an unknown key
/// is refused with the file's name rather than ignored.
#[test]
fn course_fit_settings_are_read_and_checked() {
    let d = dir("course-fit");
    let (_, ride) = criterium_log(&d, 2);
    let run = |out: &PathBuf, fit: Option<&PathBuf>| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_leanest"));
        cmd.args(["--quiet", "--no-config", "estimate", "gps"])
            .arg(&ride)
            .arg("-o")
            .arg(out)
            .args(["--method", "steady"]);
        if let Some(f) = fit {
            cmd.arg("--course-fit").arg(f);
        }
        cmd.output().expect("run leanest")
    };
    let curvature = |p: &PathBuf| {
        let est = Log::read_path(p, &ColumnMapping::identity()).expect("read");
        est.column("curvature").expect("curvature").to_vec()
    };
    let default_out = d.join("default.csv");
    assert!(run(&default_out, None).status.success());
    let plain = d.join("plain.toml");
    std::fs::write(&plain, "huber_rate = 0.0\nstation_sigma = 0.0\n").expect("write");
    let plain_out = d.join("plain.csv");
    assert!(run(&plain_out, Some(&plain)).status.success());
    // Fixes whose curvature moved by more than 1e-4 1/m, asserted to be
    // over a tenth of them.
    let assert_moved = |a: &[f64], b: &[f64], what: &str| {
        assert_eq!(a.len(), b.len());
        let moved = a
            .iter()
            .zip(b)
            .filter(|(x, y)| (*x - *y).abs() > 1e-4)
            .count();
        assert!(
            moved > a.len() / 10,
            "{what} moved only {moved} of {} fixes",
            a.len()
        );
    };
    let (a, b) = (curvature(&default_out), curvature(&plain_out));
    assert_moved(&a, &b, "the penalty and stations");
    // With a mount the swing is modelled; `swing = false` leaves it in the
    // courses, which moves the curvature.
    let curvature_with = |name: &str, text: &str| {
        let (toml, out) = (
            d.join(format!("{name}.toml")),
            d.join(format!("{name}.csv")),
        );
        std::fs::write(&toml, text).expect("write");
        assert!(run(&out, Some(&toml)).status.success(), "{name}");
        curvature(&out)
    };
    let mount = "[antenna]\nahead = 0.3\nheight = 0.9\n";
    let (on, off) = (
        curvature_with("swing", mount),
        curvature_with("no-swing", &format!("swing = false\n{mount}")),
    );
    assert_moved(&on, &off, "the swing");

    let typo = d.join("typo.toml");
    std::fs::write(&typo, "huber = 0.0\n").expect("write");
    let bad = run(&d.join("typo.csv"), Some(&typo));
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("typo.toml") && err.contains("unknown field `huber`"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// `--lean-lead S` and `--lean-smoothing S` reach the estimate (without
/// an antenna mount the roll moves, the curvature does not) and
/// out-of-range values are refused with the option named.
#[test]
fn lean_lead_and_smoothing_reach_the_roll_and_are_checked() {
    let d = dir("lean-lead");
    let (_, ride) = criterium_log(&d, 3);
    // The steady estimate with the rider options `rider`.
    let run = |out: &PathBuf, rider: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_leanest"))
            .args(["--quiet", "--no-config", "estimate", "gps"])
            .arg(&ride)
            .arg("-o")
            .arg(out)
            .args(["--method", "steady"])
            .args(rider)
            .output()
            .expect("run leanest")
    };
    // A bad value is refused, naming the option and the parameter.
    let refused = |rider: &[&str], option: &str, param: &str| {
        let bad = run(&d.join("bad.csv"), rider);
        assert!(!bad.status.success(), "{rider:?}");
        let err = String::from_utf8_lossy(&bad.stderr);
        assert!(err.contains(option) && err.contains(param), "{err}");
    };
    let read = |p: &PathBuf| Log::read_path(p, &ColumnMapping::identity()).expect("read");
    let (plain, led) = (d.join("plain.csv"), d.join("led.csv"));
    assert!(run(&plain, &["--lean-lead", "0"]).status.success());
    assert!(run(&led, &["--lean-lead", "0.15"]).status.success());
    let (a, b) = (read(&plain), read(&led));
    assert_eq!(a.column("curvature"), b.column("curvature"));
    assert_ne!(a.column("roll"), b.column("roll"));
    refused(&["--lean-lead", "-2"], "--lean-lead", "lean_lead");
    // `--lean-smoothing S` smooths that roll (the curvature stays), and a
    // negative smoothing is refused.
    let smoothed = d.join("smoothed.csv");
    let smooth = ["--lean-lead", "0.15", "--lean-smoothing", "0.12"];
    assert!(run(&smoothed, &smooth).status.success());
    let c = read(&smoothed);
    assert_eq!(b.column("curvature"), c.column("curvature"));
    assert_ne!(b.column("roll"), c.column("roll"));
    refused(
        &["--lean-lead", "0.15", "--lean-smoothing", "-0.1"],
        "--lean-smoothing",
        "lean_smoothing",
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// `--dump-problem` writes every window the optimal control solved, each
/// a self-contained problem whose solution has the recorded cost (what
/// `tools/ocp_ipopt.py` reads).
#[test]
fn estimate_gps_dumps_its_window_problems() {
    let d = dir("dump-problem");
    let (_, ride) = criterium_log(&d, 2);
    let (out, dump) = (d.join("est.csv"), d.join("problems.json"));
    let status = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "--no-config", "estimate", "gps"])
        .arg(&ride)
        .arg("-o")
        .arg(&out)
        .arg("--dump-problem")
        .arg(&dump)
        .status()
        .expect("run leanest");
    assert!(status.success());
    let text = std::fs::read_to_string(&dump).expect("dump written");
    let set: leanest_track::ocp::dump::ProblemSet = serde_json::from_str(&text).expect("parse");
    assert_eq!(set.format, leanest_track::ocp::dump::FORMAT);
    assert!(!set.problems.is_empty());
    for p in &set.problems {
        let r = p.rust.as_ref().expect("solved");
        assert!(r.converged, "{}: {}", p.name, r.status);
        let sol = r.solution.as_ref().expect("solution");
        assert_eq!(sol.xs.len(), p.curvature.len());
        assert_eq!(sol.xs[0], p.x0);
        assert!((p.cost(sol) - r.cost).abs() <= 1e-12 * r.cost, "{}", p.name);
    }
}

#[test]
fn the_csv_estimates_sidecar_carries_the_method_into_the_reports_header() {
    let d = dir("sidecar-report");
    let (_, ride) = criterium_log(&d, 2);
    let out = d.join("est.csv");
    let status = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "--no-config", "estimate", "gps"])
        .arg(&ride)
        .arg("-o")
        .arg(&out)
        .args(["--method", "steady"])
        .status()
        .expect("run leanest");
    assert!(status.success());
    let meta = leanest_io::log::read_metadata(&out)
        .expect("readable sidecar")
        .expect("a sidecar beside the CSV");
    assert_eq!(meta.get("leanest.method"), Some("steady"));
    assert_eq!(meta.get("leanest.unit.roll"), Some("rad"));
    assert!(
        meta.get("leanest.param.mass").is_some(),
        "the vehicle's parameters"
    );
    let html = d.join("report.html");
    let status = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "--no-config", "report"])
        .arg(&out)
        .arg("-o")
        .arg(&html)
        .status()
        .expect("run leanest");
    assert!(status.success());
    let text = std::fs::read_to_string(&html).unwrap();
    assert!(
        text.contains("<tr><th>method</th><td>steady</td></tr>"),
        "the header names the method"
    );
    assert!(text.contains("<th>mass</th>"), "and its parameters");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn report_compares_a_csv_and_a_parquet_estimate_and_refuses_logs_that_do_not_overlap() {
    let d = dir("compare");
    let (truth, ride) = criterium_log(&d, 2);
    let leanest = || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_leanest"));
        c.args(["--quiet", "--no-config"]);
        c
    };
    let (a, b) = (d.join("a.csv"), d.join("b.parquet"));
    for (out, vehicle) in [(&a, "road-bike"), (&b, "city-bike")] {
        let status = leanest()
            .args(["estimate", "gps"])
            .arg(&ride)
            .arg("-o")
            .arg(out)
            .args(["--method", "steady", "--vehicle", vehicle])
            .status()
            .expect("run leanest");
        assert!(status.success());
    }
    let html = d.join("compare.html");
    let out = leanest()
        .arg("report")
        .arg(&a)
        .arg(&b)
        .arg("-o")
        .arg(&html)
        .output()
        .expect("run leanest");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&html).unwrap();
    // Both say `steady` in their metadata: the file stems tell them apart.
    assert!(
        text.contains(
            "<span class=\"swatch\" style=\"background:#1f5fbf\"></span>steady (a)</span>"
        ) && text.contains("</span>steady (b)</span>"),
        "the legend names both inputs"
    );
    assert!(text.contains("<th>input 2</th><td>steady (b) ("));
    assert!(text.contains("<th>alignment of input 2</th><td>by time (the clocks overlap 100 %"));
    assert!(text.contains("id=\"corners-compared\""));
    // The same ride 10,000 s later (no t_log, so its t is its clock).
    let names = vec!["t".to_string(), "roll".to_string()];
    let t: Vec<f64> = truth.t().iter().map(|t| t + 10_000.0).collect();
    let roll = truth.column("roll_ref").expect("roll").to_vec();
    let late = d.join("late.csv");
    Log::from_columns("late", names, vec![t, roll])
        .unwrap()
        .write_path(&late)
        .unwrap();
    for (align, says) in [("time", "do not overlap"), ("auto", "needs positions")] {
        let out = leanest()
            .arg("report")
            .arg(&a)
            .arg(&late)
            .args(["--align", align])
            .arg("-o")
            .arg(d.join("no.html"))
            .output()
            .expect("run leanest");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success());
        assert!(
            err.contains("a.csv") && err.contains("late.csv") && err.contains(says),
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn report_aligns_by_distance_two_rides_on_clocks_that_do_not_overlap() {
    let d = dir("compare-distance");
    let (_, ride) = criterium_log(&d, 3);
    let leanest = || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_leanest"));
        c.args(["--quiet", "--no-config"]);
        c
    };
    let a = d.join("a.csv");
    let status = leanest()
        .args(["estimate", "gps"])
        .arg(&ride)
        .arg("-o")
        .arg(&a)
        .args(["--method", "steady"])
        .status()
        .expect("run leanest");
    assert!(status.success());
    // The same ride a session later: every clock 10,000 s on, roll 10 % larger.
    let est = Log::read_path(&a, &ColumnMapping::identity()).unwrap();
    assert!(est.has("lat") && est.has("lon"), "{:?}", est.names());
    let cols: Vec<Vec<f64>> = est
        .names()
        .iter()
        .zip(est.columns())
        .map(|(n, c)| match n.as_str() {
            "t" | "t_log" => c.iter().map(|t| t + 10_000.0).collect(),
            "roll" => c.iter().map(|r| 1.1 * r).collect(),
            _ => c.clone(),
        })
        .collect();
    let later = d.join("later.csv");
    Log::from_columns("later", est.names().to_vec(), cols)
        .unwrap()
        .write_path(&later)
        .unwrap();
    let html = d.join("compare.html");
    let out = leanest()
        .arg("report")
        .arg(&a)
        .arg(&later)
        .arg("-o")
        .arg(&html)
        .output()
        .expect("run leanest");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&html).unwrap();
    assert!(
        text.contains(
            "<th>alignment of input 2</th><td>by distance (the clocks overlap 0 % of the shorter span (under 50 %)): its positions (lat/lon)"
        ),
        "the header says distance and why"
    );
    assert!(text.contains("median distance to the track 0.0 m"));
    assert!(text.contains("id=\"corners-compared\""));
    // The same places: each corner's max lean is 10 % larger, never absent.
    let table = &text[text.find("id=\"corners-compared\"").unwrap()..];
    let table = &table[..table.find("</table>").unwrap()];
    assert!(
        table.contains("<td>") && !table.contains("<td>-</td>"),
        "{table}"
    );
    let _ = std::fs::remove_dir_all(&d);
}
