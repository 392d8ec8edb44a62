//! Foreign logs through a column mapping: units converted to SI, axes
//! flipped, unmapped columns passed through, and mapping errors that name
//! what is wrong.

use std::f64::consts::PI;
use std::path::PathBuf;

use leanest_io::log::{ColumnMapping, Log, LogError, MappingError};

fn data(name: &str) -> PathBuf {
    [env!("CARGO_MANIFEST_DIR"), "tests", "data", name]
        .iter()
        .collect()
}

#[test]
fn foreign_log_through_toml_mapping() {
    let m = ColumnMapping::from_toml_path(data("foreign_map.toml")).expect("valid mapping");
    let log = Log::read_path(data("foreign.csv"), &m).expect("reads");
    // Header order with targets in place of their sources, t moved first.
    assert_eq!(
        log.names(),
        ["t", "gyro_x", "speed", "acc_y", "roll_ref", "note"]
    );
    // 0, 10, 20 ms.
    assert_eq!(log.t(), [0.0, 0.01, 0.02]);
    let gx = log.column("gyro_x").expect("gyro_x");
    // 90 deg/s = pi/2 rad/s, -180 deg/s = -pi rad/s.
    assert!((gx[1] - PI / 2.0).abs() < 1e-15 && (gx[2] + PI).abs() < 1e-15);
    let v = log.column("speed").expect("speed");
    // 36 km/h = 10 m/s, 72 km/h = 20 m/s; the empty cell stays a gap.
    assert!((v[0] - 10.0).abs() < 1e-12 && (v[1] - 20.0).abs() < 1e-12 && v[2].is_nan());
    let ay = log.column("acc_y").expect("acc_y");
    // 0.5 g on a flipped axis: -0.5 * 9.80665 m/s^2.
    assert!((ay[0] + 0.5 * 9.80665).abs() < 1e-12 && ay[1].is_nan());
    assert_eq!(log.column("roll_ref").expect("roll_ref")[..2], [0.1, 0.2]);
    assert_eq!(log.column("note"), Some(&[7.0, 8.0, 9.0][..]));
}

#[test]
fn flags_override_the_file() {
    let m = ColumnMapping::from_toml_path(data("foreign_map.toml"))
        .expect("valid")
        .with_flags(&["speed=v:m/s", "lat=note:rad"])
        .expect("valid flags");
    let log = Log::read_path(data("foreign.csv"), &m).expect("reads");
    assert_eq!(log.column("speed").expect("speed")[0], 36.0);
    // Latitude is stored in degrees: 7 rad = 7 * 180/pi deg.
    assert!((log.column("lat").expect("lat")[0] - 7.0 * 180.0 / PI).abs() < 1e-12);
    assert!(!log.has("note"));
}

#[test]
fn one_source_may_feed_two_targets() {
    let m = ColumnMapping::identity()
        .with_flags(&["t=time:ms", "roll=phi:deg", "roll_ref=phi"])
        .expect("valid");
    let log = Log::from_reader("time,phi\n0,90\n".as_bytes(), "mem", &m).expect("reads");
    assert!((log.column("roll").expect("roll")[0] - PI / 2.0).abs() < 1e-15);
    assert_eq!(log.column("roll_ref").expect("roll_ref")[0], 90.0);
}

#[test]
fn mapping_errors_say_what_and_where() {
    let e = ColumnMapping::identity()
        .with_flags(&["speed=v:deg/s"])
        .expect_err("a rate is not a speed");
    assert!(matches!(e, MappingError::IncompatibleUnit { .. }));
    let msg = e.to_string();
    assert!(msg.contains("speed") && msg.contains("deg/s"), "{msg}");

    let e = ColumnMapping::parse_flag("speed=v:parsec").expect_err("unknown unit");
    assert!(e.to_string().contains("km/h"), "lists known units: {e}");

    let toml = "[columns]\nspeed = { from = \"v\", units = \"km/h\" }\n";
    assert!(matches!(
        ColumnMapping::from_toml_str(toml, "m.toml"),
        Err(MappingError::Schema { .. })
    ));
    assert!(matches!(
        ColumnMapping::from_toml_str("[colums]\n", "m.toml"),
        Err(MappingError::Schema { .. })
    ));
    assert!(matches!(
        ColumnMapping::from_toml_str("[columns\n", "m.toml"),
        Err(MappingError::Toml { .. })
    ));
    assert!(matches!(
        ColumnMapping::from_toml_str("[columns]\nacc_y = { from = \"ay\", scale = 0 }\n", "m"),
        Err(MappingError::BadParameter { name: "scale", .. })
    ));

    let m = ColumnMapping::identity()
        .with_flags(&["gyro_x=wz"])
        .expect("valid");
    let e = Log::read_path(data("foreign.csv"), &m).expect_err("no wz column");
    match &e {
        LogError::UnknownSourceColumn { available, .. } => {
            assert!(available.contains(&"wx".to_string()))
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("foreign.csv"));
}

#[test]
fn conversion_overflow_is_refused_not_infinite() {
    let m = ColumnMapping::identity()
        .with_flags(&["alt=h:km"])
        .expect("valid");
    let e = Log::from_reader("t,h\n0,1e306\n".as_bytes(), "mem", &m).expect_err("overflows");
    assert!(matches!(e, LogError::NonFinite { row: 1, .. }), "{e:?}");
}
