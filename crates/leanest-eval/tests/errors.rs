//! The bench and reference errors are structured: a caller matches on
//! what went wrong.

use leanest_eval::bench::gps::{scaling, GpsBenchError};
use leanest_eval::bench::gps_lead::calibrate_lean_lead;
use leanest_eval::gps_reference::{
    estimate_latency, LatencyConfig, LatencyOptionError, ReferenceError,
};
use leanest_track::clothoid::CourseFitConfig;
use leanest_track::ocp::{OcpError, Params, TrackError};

#[test]
fn an_unknown_scenario_is_named() {
    let e = calibrate_lean_lead("nowhere", 1, &CourseFitConfig::default()).unwrap_err();
    assert!(
        matches!(e, GpsBenchError::Scenario { ref name } if name == "nowhere"),
        "{e}"
    );
    assert_eq!(e.to_string(), "unknown scenario nowhere");
}

#[test]
fn a_scaling_road_too_short_keeps_the_track_error() {
    let e = scaling(&[0.0], &Params::default()).unwrap_err();
    assert!(
        matches!(
            e,
            GpsBenchError::Scaling {
                source: OcpError::Track(TrackError::TooShort { .. }),
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn a_bad_latency_option_is_typed() {
    let cfg = LatencyConfig {
        max_lag: -1.0,
        ..LatencyConfig::default()
    };
    let e = estimate_latency(&[], &[], &[], &[], &[], &[], &cfg).unwrap_err();
    assert!(
        matches!(e, ReferenceError::BadOption(LatencyOptionError::MaxLag(v)) if v == -1.0),
        "{e}"
    );
}
