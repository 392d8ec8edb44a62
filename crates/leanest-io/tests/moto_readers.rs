//! The two motorsport formats on the real Grattan Raceway session
//! (`../shared/data/moto/`, CC BY-NC-SA 4.0, torqu3e/speedangle-to-racechrono:
//! a SpeedAngle trace and its VBO conversion), read end to end, against each
//! other, and broken on purpose (cut mid-row, header only, garbage cells).

use leanest_core::geodesy::{Geodetic, LocalNed};
use leanest_io::ride::{read_ride, read_ride_bytes, Repair, Ride};
use std::path::PathBuf;

const SA: &str = "GRATTAN 083020 140151.sa";
const VBO: &str = "grattan.vbo";

fn moto(name: &str) -> Option<PathBuf> {
    let p = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/moto/"
    ))
    .join(name);
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("skipping: {} is absent", p.display());
        None
    }
}

fn both() -> Option<(Ride, Ride)> {
    let (sa, vbo) = (moto(SA)?, moto(VBO)?);
    let read = |p: &PathBuf| read_ride(p).unwrap_or_else(|e| panic!("{e}"));
    Some((read(&sa), read(&vbo)))
}

/// Pearson correlation.
fn corr(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    sab / (saa * sbb).sqrt()
}

#[test]
fn the_real_files_read_and_agree() {
    let Some((sa, vbo)) = both() else { return };
    for r in [&sa, &vbo] {
        eprintln!(
            "{}: {} fixes, repairs {:?}",
            r.source,
            r.records.len(),
            r.repairs
        );
    }
    let (n, m) = (sa.records.len(), vbo.records.len());
    assert!(n > 6000 && n.abs_diff(m) <= 3, "{n} vs {m}");
    let dur = sa.records[n - 1].t;
    assert!((590.0..620.0).contains(&dur), "duration {dur} s");
    // Same fixes at the same times: positions to 1e-5 deg, lean exactly.
    for (a, b) in sa.records.iter().zip(&vbo.records) {
        assert!((a.t - b.t).abs() < 1e-6, "t {} vs {}", a.t, b.t);
        assert!((a.lat_deg - b.lat_deg).abs() < 1e-5 && (a.lon_deg - b.lon_deg).abs() < 1e-5);
        assert_eq!(a.roll_ref, b.roll_ref, "at t = {}", a.t);
    }
    // The SA's start time (2020-08-30T14:01:51, read as UTC) and the VBO's
    // time of day are the same clock.
    assert_eq!(sa.time_origin, 1_598_796_111.0);
    assert_eq!(vbo.time_origin, 14.0 * 3600.0 + 60.0 + 51.0);
    let max = |r: &Ride| r.records.iter().filter_map(|x| x.speed).fold(0.0, f64::max);
    let (vmax_sa, vmax_vbo) = (max(&sa), max(&vbo));
    eprintln!("max speed: sa {vmax_sa:.1} m/s, vbo {vmax_vbo:.1} m/s");
    assert!((55.0..65.0).contains(&vmax_sa), "{vmax_sa}");
    // The VBO's velocity column holds the SA's mph numbers under a km/h
    // label (the converter copied them): the reader follows the format,
    // and the cleaner finds the speed 1 / 1.609 of the fixes' own and
    // sets it aside.
    assert_eq!(vmax_vbo, 0.0, "{vmax_vbo}");
    let ratio = vbo.repairs.iter().find_map(|r| match r {
        Repair::SpeedMismatch { ratio, .. } => Some(*ratio),
        _ => None,
    });
    assert!(
        ratio.is_some_and(|q| (q - 1.0 / (3.6 * 0.44704)).abs() < 0.02),
        "{:?}",
        vbo.repairs
    );
    let leans: Vec<f64> = sa.records.iter().filter_map(|r| r.roll_ref).collect();
    let (lo, hi) = leans
        .iter()
        .fold((0f64, 0f64), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    eprintln!("lean {:.0}..{:.0} deg", lo.to_degrees(), hi.to_degrees());
    assert!(lo.to_degrees() < -35.0 && hi.to_degrees() > 35.0);
    assert!(lo.to_degrees() > -60.0 && hi.to_degrees() < 60.0);
}

/// The lean channel is roll > 0 right: it follows v * yaw rate, the
/// yaw rate from the heading of the positions (clockwise from north, so
/// > 0 turning right), over the moving fixes.
#[test]
fn the_lean_sign_follows_the_turns() {
    let Some((sa, vbo)) = both() else { return };
    for ride in [&sa, &vbo] {
        let rec = &ride.records;
        let plane = LocalNed::new(Geodetic {
            lat_deg: rec[0].lat_deg,
            lon_deg: rec[0].lon_deg,
            alt: 0.0,
        });
        let p: Vec<(f64, f64)> = rec
            .iter()
            .map(|r| {
                let q = plane.to_ned(Geodetic {
                    lat_deg: r.lat_deg,
                    lon_deg: r.lon_deg,
                    alt: 0.0,
                });
                (q.n, q.e)
            })
            .collect();
        let heading = |i: usize| (p[i + 1].1 - p[i - 1].1).atan2(p[i + 1].0 - p[i - 1].0);
        let (mut lean, mut ay) = (Vec::new(), Vec::new());
        for i in 2..rec.len() - 2 {
            let v = ((p[i + 1].0 - p[i - 1].0).hypot(p[i + 1].1 - p[i - 1].1))
                / (rec[i + 1].t - rec[i - 1].t);
            if v < 5.0 {
                continue;
            }
            let dpsi = (heading(i + 1) - heading(i - 1) + std::f64::consts::PI)
                .rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            ay.push(v * dpsi / (rec[i + 1].t - rec[i - 1].t));
            lean.push(rec[i].roll_ref.expect("lean"));
        }
        let c = corr(&lean, &ay);
        eprintln!(
            "{}: corr(lean, v * yaw rate) = {c:.3} over {} fixes",
            ride.source,
            lean.len()
        );
        assert!(c > 0.5, "{c}");
    }
}

/// Every cut of the real bytes mid-row reads with the rows before it and
/// a truncation repair.
#[test]
fn truncated_copies_keep_the_rows_before_the_cut() {
    let (Some(sa), Some(vbo)) = (moto(SA), moto(VBO)) else {
        return;
    };
    for path in [sa, vbo] {
        let bytes = std::fs::read(&path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        for frac in [0.3, 0.77] {
            let mut cut = (bytes.len() as f64 * frac) as usize;
            // Mid-row: not just after a line end.
            while bytes[cut - 1] == b'\n' || bytes[cut] == b'\n' {
                cut += 1;
            }
            let dir = std::env::temp_dir().join(format!("leanest-moto-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let p = dir.join(&name);
            std::fs::write(&p, &bytes[..cut]).unwrap();
            let ride = read_ride(&p).unwrap_or_else(|e| panic!("{name} cut at {cut}: {e}"));
            let line_start = bytes[..cut].iter().rposition(|&b| b == b'\n').unwrap() + 1;
            let rep = ride.repairs.iter().find_map(|r| match r {
                Repair::Truncated {
                    offset,
                    records_kept,
                    ..
                } => Some((*offset, *records_kept)),
                _ => None,
            });
            assert_eq!(
                rep.map(|r| r.0),
                Some(line_start),
                "{name}: {:?}",
                ride.repairs
            );
            let tag = if name.ends_with(".sa") {
                "<trace"
            } else {
                "[data]"
            };
            let data = String::from_utf8_lossy(&bytes).find(tag).unwrap();
            let rows_before = bytes[data..line_start]
                .split(|&b| b == b'\n')
                .filter(|l| l.first().is_some_and(|c| c.is_ascii_digit()))
                .count();
            // Past the tag, VBO rows start with the satellite count, SA
            // rows with the latitude.
            assert_eq!(rep.map(|r| r.1), Some(rows_before), "{name}");
            assert!(ride.records.len() <= rows_before, "{name}");
        }
    }
}

#[test]
fn a_header_only_file_is_a_clear_error() {
    let (Some(sa), Some(vbo)) = (moto(SA), moto(VBO)) else {
        return;
    };
    for (path, tag) in [(sa, "<trace"), (vbo, "[data]")] {
        let bytes = std::fs::read(&path).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        let head_end = text.find(tag).unwrap();
        let line_end = head_end + text[head_end..].find('\n').unwrap() + 1;
        let e = read_ride_bytes(&path, &text.as_bytes()[..line_end]).unwrap_err();
        eprintln!("{e}");
        let msg = e.to_string();
        assert!(msg.contains("no rows") && msg.contains("no fixes"), "{msg}");
        assert!(msg.contains(&path.display().to_string()), "{msg}");
    }
}

#[test]
fn a_garbage_number_names_its_line() {
    let (Some(sa), Some(vbo)) = (moto(SA), moto(VBO)) else {
        return;
    };
    for (path, column, want) in [(sa, 7, "column 7 (speed)"), (vbo, 2, "column 2 (time)")] {
        let text = String::from_utf8(std::fs::read(&path).unwrap()).unwrap();
        let mut lines: Vec<String> = text.split('\n').map(str::to_string).collect();
        let k = 3000; // a data row in both files
        let sep = if lines[k].contains(',') { ',' } else { ' ' };
        let mut cells: Vec<String> = lines[k].split(sep).map(str::to_string).collect();
        cells[column - 1] = "12O".into();
        lines[k] = cells.join(&sep.to_string());
        let e = read_ride_bytes(&path, lines.join("\n").as_bytes()).unwrap_err();
        let msg = e.to_string();
        eprintln!("{msg}");
        assert!(
            msg.contains(&format!("line {}, {want}: '12O'", k + 1)),
            "{msg}"
        );
    }
}
