//! The HTML report: self-contained, and every chart has something drawn.

use leanest_eval::report::{find_corners, render, ReportInput};
use leanest_io::log::Log;
use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;

fn ride_log(name: &str) -> Log {
    let sc = find(name).unwrap();
    let ride = simulate(sc, &SimConfig::for_scenario(sc), 1, 50.0, &mut |_| {}).unwrap();
    Log::from_columns(name, ride.names, ride.columns).unwrap()
}

#[test]
fn a_simulated_ride_reports_with_every_chart_drawn_and_nothing_external() {
    let log = ride_log("motorcycle-slalom");
    let html = render(&ReportInput {
        title: "slalom".into(),
        est: Some(&log),
        mu: (1.0, 1.0),
        ..Default::default()
    });
    assert!(html.starts_with("<!DOCTYPE html>"));
    // Nothing is fetched: no element loads a file, no style imports one,
    // no script asks the network.
    for forbidden in [
        "<script src",
        "<link",
        "<img",
        "<iframe",
        "@import",
        "url(",
        "fetch(",
        "XMLHttpRequest",
        "WebSocket",
    ] {
        assert!(
            !html.contains(forbidden),
            "report must be self-contained, found {forbidden}"
        );
    }
    // uPlot is inlined with its licence.
    assert!(html.contains("var uPlot=") && html.contains("The MIT License"));
    for section in [
        "Plots",
        "Track, coloured by lean",
        "g-g diagram",
        "Lean histogram, cornering only",
        "Corners",
        "Scores",
    ] {
        assert!(
            html.contains(&format!("<h2>{section}</h2>")),
            "missing section {section}"
        );
    }
    assert!(html.matches("<path").count() >= 10, "charts drew lines");
    assert!(!html.contains("no data for this chart"));
    // The plots' data: one JSON object with a roll panel.
    let json = html
        .split("<script type=\"application/json\" id=\"leanest-data\">")
        .nth(1)
        .and_then(|r| r.split("</script>").next())
        .expect("the plots' data");
    let v: serde_json::Value = serde_json::from_str(json).expect("valid JSON");
    let panels = v["panels"].as_array().unwrap();
    assert!(panels.iter().any(|p| p["id"] == "roll"), "{panels:?}");
    let rows = v["rows"].as_u64().unwrap() as usize;
    assert_eq!(v["t"].as_array().unwrap().len(), rows);
    assert_eq!(
        v["mx"].as_array().unwrap().len(),
        rows,
        "a map position per row"
    );
}

#[test]
fn the_slalom_has_one_corner_per_swing() {
    let log = ride_log("motorcycle-slalom");
    let corners = find_corners(&log, log.t(), "roll_ref", 10f64.to_radians(), 0.3);
    // two sets of 12 turns (half, ten full, half): the half turns at each end
    // merge with their neighbours, so 11 swings per set.
    assert_eq!(corners.len(), 22, "{corners:?}");
    for w in corners.windows(2) {
        assert!(
            w[0].peak_roll * w[1].peak_roll < 0.0 || w[1].start - w[0].end > 5.0,
            "alternating sides"
        );
    }
}

#[test]
fn with_a_truth_log_the_corner_table_counts_on_the_files_clock() {
    // An estimate whose `t` starts at its first fix, 1000 s into the
    // file's clock `t_log`: beside a truth log, the corners are timed on
    // `t_log` like the plots, so a reader finds them in the truth.
    let truth = ride_log("motorcycle-slalom");
    let mut est = ride_log("motorcycle-slalom");
    let t_log: Vec<f64> = est.t().iter().map(|t| t + 1000.0).collect();
    est.push_column(leanest_core::columns::T_LOG, t_log)
        .unwrap();
    // The estimated roll (here the truth's own), which the table prefers.
    let roll = est.column("roll_ref").unwrap().to_vec();
    est.push_column("roll", roll).unwrap();
    let first = find_corners(&est, est.t(), "roll_ref", 10f64.to_radians(), 1.0)[0].start;
    let cell = |html: &str| {
        // The first data row's start cell.
        let row = html
            .split("data-corner=\"1\"><td>1</td><td>")
            .nth(1)
            .expect("a corner row");
        row.split("</td>").next().unwrap().parse::<f64>().unwrap()
    };
    let alone = render(&ReportInput {
        est: Some(&est),
        ..Default::default()
    });
    assert!((cell(&alone) - first).abs() < 0.051, "{}", cell(&alone));
    let with_truth = render(&ReportInput {
        est: Some(&est),
        truth: Some(&truth),
        ..Default::default()
    });
    assert!(
        (cell(&with_truth) - (first + 1000.0)).abs() < 0.051,
        "{}",
        cell(&with_truth)
    );
}
