//! The HTML report: self-contained, and every chart has something drawn.

use leanest::log::Log;
use leanest::report::{find_corners, render, ReportInput};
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
    for forbidden in ["<script", "http://", "https://", "@import", "url("] {
        // The SVG namespace is the one allowed URI: it is an identifier, not a fetch.
        let n = html.matches(forbidden).count()
            - if forbidden == "http://" {
                html.matches("http://www.w3.org/2000/svg").count()
            } else {
                0
            };
        assert_eq!(n, 0, "report must be self-contained, found {forbidden}");
    }
    for section in [
        "Roll",
        "Track, coloured by lean",
        "g-g diagram",
        "Lean histogram",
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
}

#[test]
fn the_slalom_has_one_corner_per_swing() {
    let log = ride_log("motorcycle-slalom");
    let corners = find_corners(&log, "roll_ref", 10f64.to_radians(), 0.3);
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
