//! The RaceChrono CSV v3 preset on a synthetic export written in that
//! format (preamble, names / units / sources rows, interleaved sources with
//! blank cells) from known motion and a known mounting, and its bad inputs.

use leanest_core::G;
use leanest_io::preset::{self, PresetError, PresetOptions};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::Command;

mod common;
use common::ride::{body, mount_error_deg, speed, to_phone, true_mount};

/// Unix time of the first row.
const T0: f64 = 1_740_175_925.0;
/// GNSS fixes every this many seconds (a 10 Hz receiver).
const FIX_STEP: f64 = 0.1;

const PREAMBLE: &str = "This file is created using RaceChrono v9.1.3 ( http://racechrono.com/ ).\n\
Format,3\n\
Session title,\"Synthetic\"\n\
Session type,Lap timing\n\
Track name,\"Test track\"\n\
Driver name,\n\
Created,21/02/2026,22:12\n\
Note,\n\
\n";

/// Lines before the names row.
const PREAMBLE_LINES: u64 = 9;

const NAMES: &str = "timestamp,fragment_id,lap_number,elapsed_time,distance_traveled,accuracy,altitude,bearing,device_update_rate,fix_type,latitude,longitude,satellites,speed,combined_acc,lateral_acc,lean_angle,longitudinal_acc,speed,device_update_rate,x_acc,y_acc,z_acc,device_update_rate,x_rate_of_rotation,y_rate_of_rotation,z_rate_of_rotation";
const UNITS: &str =
    "unix time,,,s,m,m,m,deg,Hz,,deg,deg,sats,km/h,G,G,deg,G,m/s,Hz,G,G,G,Hz,deg/s,deg/s,deg/s";
const SOURCES: &str = ",,,,,100: gps,100: gps,100: gps,100: gps,100: gps,100: gps,100: gps,100: gps,100: gps,calc,calc,calc,calc,calc,101: acc,101: acc,101: acc,101: acc,102: gyro,102: gyro,102: gyro,102: gyro";

/// North, east (m) and course (deg) at 1 ms steps: Euler integration of
/// the synthetic speed and yaw rate from a 30 deg course.
fn track() -> Vec<(f64, f64, f64)> {
    let (mut n, mut e, mut psi) = (0.0, 0.0, 30f64.to_radians());
    let mut out = Vec::with_capacity(61_000);
    for k in 0..61_000 {
        out.push((n, e, psi.to_degrees().rem_euclid(360.0)));
        let t = k as f64 * 1e-3;
        let v = speed(t).0;
        n += v * psi.cos() * 1e-3;
        e += v * psi.sin() * 1e-3;
        psi += body(t).2 * 1e-3;
    }
    out
}

/// 60 s of rows: accelerometer at even 10 ms ticks, gyro at odd ones,
/// a GNSS fix row every 100 ms at +5 ms; every other cell blank. The
/// first fix has `fix_type` 0 (no fix); the calculated speed holds a
/// wrong value so a preset reading it instead of the GNSS speed shows.
fn racechrono_csv(body_to_file: impl Fn(usize, &str) -> String) -> String {
    let m = true_mount();
    let path = track();
    let mut s = format!("{PREAMBLE}{NAMES}\n{UNITS}\n{SOURCES}\n");
    let blank = |n: usize| ",".repeat(n);
    let mut rows: Vec<(f64, u8)> = (0..6000)
        .map(|k| (k as f64 * 0.01, (k % 2) as u8))
        .collect();
    rows.extend((0..600).map(|j| (j as f64 * FIX_STEP + 0.005, 2)));
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (i, (t, kind)) in rows.into_iter().enumerate() {
        let head = format!("{:.3},0,,{:.3},", T0 + t, t);
        let line = match kind {
            0 => {
                let a = to_phone(&m, body(t).1).map(|x| x / G);
                format!("{head}{},{},{},{}{}", blank(15), a[0], a[1], a[2], blank(4))
            }
            1 => {
                let w = to_phone(&m, body(t).0).map(f64::to_degrees);
                format!("{head}{},{},{},{}", blank(19), w[0], w[1], w[2])
            }
            _ => {
                let (n, e, course) = path[(t * 1000.0).round() as usize];
                let lat = 45.0 + n / 111_195.0;
                let lon = 7.0 + e / (111_195.0 * 45f64.to_radians().cos());
                let fix = if t < FIX_STEP { 0 } else { 3 };
                format!(
                    "{head}0,0.9,240,{course},10,{fix},{lat},{lon},12,{},0.1,0.1,0,0,99,10,{}",
                    speed(t).0 * 3.6,
                    blank(7)
                )
            }
        };
        let _ = writeln!(s, "{}", body_to_file(i, &line));
    }
    s
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("leanest-racechrono-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d.join(name)
}

fn load(
    text: &str,
    name: &str,
) -> Result<(leanest_io::log::Log, preset::PresetReport), PresetError> {
    let path = tmp(name);
    std::fs::write(&path, text).expect("write");
    preset::load("racechrono", &[path], &PresetOptions::default())
}

#[test]
fn synthetic_export_recovers_mounting_units_and_fixes() {
    let (log, rep) = load(&racechrono_csv(|_, l| l.to_string()), "ok.csv").expect("load");
    eprint!("{rep}");
    assert_eq!(rep.preset, "racechrono");
    // As in the SensorLog test: the mean specific force is along body -z
    // and the roll/pitch axes decorrelate over whole lean periods.
    let err = mount_error_deg(&rep.mount, &true_mount());
    assert!(err < 1.0, "mounting off by {err} deg");
    assert_eq!(rep.mount_estimate.nearest_axes, "-y,-x,-z");
    assert!(rep.clock_offset.is_none(), "one clock for every source");
    // Rows are on the gyro's own samples (odd 10 ms ticks), t from the first.
    assert!((rep.t0 - (T0 + 0.01)).abs() < 1e-6, "{}", rep.t0);
    let gyro = rep
        .sensors
        .iter()
        .find(|s| s.sensor == "gyroscope")
        .expect("gyro");
    assert_eq!(gyro.samples, 3000);
    assert!((gyro.rate_hz - 50.0).abs() < 0.01, "{}", gyro.rate_hz);
    // deg/s to rad/s through the mounting: a mounting off by `err` turns a
    // rate vector by at most err |w| (plus the 1e-7 s of float time stamps).
    let (gx, gz) = (
        log.column("gyro_x").expect("gx"),
        log.column("gyro_z").expect("gz"),
    );
    for (i, &t) in log.t().iter().enumerate() {
        let w = body(t + rep.t0 - T0).0;
        let tol = err.to_radians() * w.iter().map(|x| x * x).sum::<f64>().sqrt() + 1e-6;
        assert!((gx[i] - w[0]).abs() <= tol, "t {t}: {} vs {}", gx[i], w[0]);
        assert!((gz[i] - w[2]).abs() <= tol, "t {t}: {} vs {}", gz[i], w[2]);
    }
    // G to m/s^2: at rest the specific force is -g along body z; the
    // accelerometer is interpolated 10 ms off its samples, exact at rest.
    let az = log.column("acc_z").expect("acc_z");
    assert!(
        (az[10] + G).abs() < G * (1.0 - err.to_radians().cos()) + 1e-9,
        "{}",
        az[10]
    );
    // GNSS speed from the km/h column (not the calculated m/s one holding
    // 99), NaN before the second fix (the first has no fix), interpolated
    // between fixes: a linear interpolant across one 1 m/s^2 slope change
    // within a 0.1 s step is off by at most 0.1 / 4 m/s.
    let v = log.column("gnss_speed").expect("gnss_speed");
    let first_ok = FIX_STEP + 0.005;
    for (i, &t) in log.t().iter().enumerate() {
        let tt = t + rep.t0 - T0;
        if tt < first_ok - 1e-6 || tt > 59.905 + 1e-6 {
            assert!(v[i].is_nan(), "t {tt}: {} not NaN", v[i]);
        } else {
            assert!(
                (v[i] - speed(tt).0).abs() <= 0.025 + 1e-9,
                "t {tt}: {}",
                v[i]
            );
        }
    }
    let gnss = rep
        .sensors
        .iter()
        .find(|s| s.sensor == "gnss")
        .expect("gnss");
    assert_eq!((gnss.samples, gnss.invalid), (600, 1));
    assert!(log.column("course").is_some() && log.column("lat").is_some());
    assert!(rep.notes.iter().any(|n| n.contains("RaceChrono v9.1.3")));
    assert!(rep.notes.iter().any(|n| n.contains("lean_angle")));
}

#[test]
fn bad_exports_say_what_and_where() {
    let good = racechrono_csv(|_, l| l.to_string());
    // Another format version.
    let e = load(&good.replace("Format,3", "Format,2"), "v2.csv").expect_err("v2");
    assert!(e.to_string().contains("CSV v3"), "{e}");
    // No header block at all.
    let e = load("a,b\n1,2\n", "none.csv").expect_err("none");
    assert!(matches!(e, PresetError::MissingColumn { .. }), "{e}");
    assert!(e.to_string().contains("CSV v3"), "{e}");
    // No gyro source in the file.
    let no_gyro = good.replace("x_rate_of_rotation", "x_rot");
    let e = load(&no_gyro, "nogyro.csv").expect_err("no gyro");
    assert!(e.to_string().contains("x_rate_of_rotation (gyro)"), "{e}");
    // A unit the preset cannot convert names the column and the unit.
    let furlong = good.replace(",G,G,G,Hz,deg/s", ",furlong,G,G,Hz,deg/s");
    let e = load(&furlong, "unit.csv").expect_err("unit");
    assert!(
        e.to_string().contains("x_acc") && e.to_string().contains("furlong"),
        "{e}"
    );
    // A cell that is not a number: its line counted in the whole file.
    let bad = racechrono_csv(|i, l| {
        if i == 4 {
            // The fifth data row (a gyro row): its z rate made text.
            let (head, _) = l.rsplit_once(',').expect("cells");
            format!("{head},abc")
        } else {
            l.to_string()
        }
    });
    let e = load(&bad, "cell.csv").expect_err("cell");
    let line = PREAMBLE_LINES + 4 + 4;
    match &e {
        PresetError::Number { line: l, text, .. } => {
            assert_eq!((*l, text.as_str()), (line, "abc"), "{e}");
        }
        other => panic!("expected a number error, got {other}"),
    }
    // Two files for a one-file preset.
    let p = tmp("ok2.csv");
    std::fs::write(&p, &good).expect("write");
    let e = preset::load("racechrono", &[p.clone(), p], &PresetOptions::default())
        .expect_err("two files");
    assert!(matches!(e, PresetError::Inputs { .. }), "{e}");
}

#[test]
fn cli_inspect_reads_the_export() {
    let path = tmp("cli.csv");
    std::fs::write(&path, racechrono_csv(|_, l| l.to_string())).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["inspect", "--preset", "racechrono"])
        .arg(&path)
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("racechrono") && text.contains("gyroscope"),
        "{text}"
    );
}
