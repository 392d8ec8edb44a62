//! Bad ride files: truncated, wrong checksum, no GPS, one point, all points
//! equal, time going backwards, for FIT, GPX and TCX. Each is a clear error
//! naming the file and what to do, or a reported repair. Fixtures are made
//! here: FIT files written byte by byte from the FIT protocol (header, one
//! definition, data messages, CRC-16), GPX/TCX as small texts.

use leanest_io::ride::{read_ride, Repair, Ride, RideError};
use std::path::PathBuf;

/// CRC-16 of the FIT protocol (polynomial 0xA001, nibble-wise table).
fn fit_crc(bytes: &[u8]) -> u16 {
    const T: [u16; 16] = [
        0x0000, 0xCC01, 0xD801, 0x1400, 0xF001, 0x3C00, 0x2800, 0xE401, 0xA001, 0x6C00, 0x7800,
        0xB401, 0x5000, 0x9C01, 0x8801, 0x4400,
    ];
    let mut crc = 0u16;
    for &b in bytes {
        for nib in [b & 0x0F, b >> 4] {
            let tmp = T[(crc & 0x0F) as usize];
            crc = (crc >> 4) & 0x0FFF;
            crc ^= tmp ^ T[nib as usize];
        }
    }
    crc
}

/// A FIT file of `record` messages `(timestamp, Some((lat_deg, lon_deg)))`;
/// `None` writes records with a timestamp only (no GPS).
fn fit_file(points: &[(u32, Option<(f64, f64)>)]) -> Vec<u8> {
    let with_pos = points.iter().any(|p| p.1.is_some());
    let mut data = vec![0x40, 0, 0, 20, 0]; // definition: local 0, little endian, global 20 (record)
    let fields: &[(u8, u8, u8)] = if with_pos {
        &[(253, 4, 0x86), (0, 4, 0x85), (1, 4, 0x85)]
    } else {
        &[(253, 4, 0x86)]
    };
    data.push(fields.len() as u8);
    for f in fields {
        data.extend([f.0, f.1, f.2]);
    }
    let semi = |deg: f64| ((deg / 180.0) * 2_147_483_648.0).round() as i32;
    for &(ts, pos) in points {
        data.push(0x00);
        data.extend(ts.to_le_bytes());
        if with_pos {
            let (lat, lon) = pos.unwrap_or((f64::NAN, f64::NAN));
            let (a, b) = if lat.is_finite() {
                (semi(lat), semi(lon))
            } else {
                (i32::MAX, i32::MAX) // the FIT "invalid" value of sint32
            };
            data.extend(a.to_le_bytes());
            data.extend(b.to_le_bytes());
        }
    }
    let mut out = vec![14, 0x10];
    out.extend(2093u16.to_le_bytes());
    out.extend((data.len() as u32).to_le_bytes());
    out.extend(b".FIT");
    let hcrc = fit_crc(&out);
    out.extend(hcrc.to_le_bytes());
    out.extend(&data);
    let crc = fit_crc(&out);
    out.extend(crc.to_le_bytes());
    out
}

/// A ride moving north about 11 m per second from 1 000 000 000 s (FIT epoch).
fn moving(n: u32) -> Vec<(u32, Option<(f64, f64)>)> {
    (0..n)
        .map(|k| (1_000_000_000 + k, Some((45.0 + 1e-4 * k as f64, 7.0))))
        .collect()
}

fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let d = std::env::temp_dir().join(format!("leanest-bad-rides-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    let p = d.join(name);
    std::fs::write(&p, bytes).expect("write");
    p
}

fn ride(name: &str, bytes: &[u8]) -> Result<Ride, RideError> {
    read_ride(write(name, bytes))
}

fn err(name: &str, bytes: &[u8]) -> RideError {
    match ride(name, bytes) {
        Err(e) => {
            let text = e.to_string();
            assert!(text.contains(name), "error does not name the file: {text}");
            eprintln!("{name}: {text}");
            e
        }
        Ok(r) => panic!(
            "{name}: read {} fixes, repairs {:?}",
            r.records.len(),
            r.repairs
        ),
    }
}

#[test]
fn handmade_fit_reads() {
    let r = ride("good.fit", &fit_file(&moving(20))).expect("good file");
    assert_eq!(r.records.len(), 20);
    assert!(r.repairs.is_empty(), "{:?}", r.repairs);
    assert!((r.records[5].lat_deg - 45.0005).abs() < 1e-7);
    assert_eq!(r.records[19].t, 19.0);
}

#[test]
fn fit_truncated_keeps_what_came_before() {
    let full = fit_file(&moving(20));
    // Cut inside the 11th data message (header 14 + definition 15 + 13 per message).
    let cut = 14 + 15 + 13 * 10 + 5;
    let r = ride("truncated.fit", &full[..cut]).expect("salvaged");
    assert_eq!(r.records.len(), 10);
    assert!(
        r.repairs.iter().any(|x| matches!(x, Repair::Truncated { offset, records_kept: 10, .. } if *offset == cut - 5)),
        "{:?}",
        r.repairs
    );
    // Cut before any fix: nothing to salvage, an error with the byte offset.
    let e = err("truncated-early.fit", &full[..20]);
    assert!(matches!(e, RideError::Fit { .. }), "{e:?}");
}

#[test]
fn fit_wrong_crc_is_reported_records_kept() {
    let mut bytes = fit_file(&moving(20));
    let n = bytes.len();
    bytes[n - 1] ^= 0x5A;
    let r = ride("badcrc.fit", &bytes).expect("records kept");
    assert_eq!(r.records.len(), 20);
    assert!(
        r.repairs
            .iter()
            .any(|x| matches!(x, Repair::BadChecksum { .. })),
        "{:?}",
        r.repairs
    );
}

#[test]
fn fit_without_gps_is_a_clear_error() {
    let pts: Vec<_> = (0..30).map(|k| (1_000_000_000 + k, None)).collect();
    let e = err("nogps.fit", &fit_file(&pts));
    assert!(
        matches!(e, RideError::TooFewFixes { count: 0, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("GPS"), "{e}");
    // Positions present but all "invalid" (no fix yet): the same.
    let pts: Vec<_> = (0..30)
        .map(|k| (1_000_000_000 + k, Some((f64::NAN, f64::NAN))))
        .collect();
    let e = err("nofix.fit", &fit_file(&pts));
    assert!(
        matches!(e, RideError::TooFewFixes { count: 0, .. }),
        "{e:?}"
    );
}

#[test]
fn fit_one_point_is_a_clear_error() {
    let e = err("one.fit", &fit_file(&moving(1)));
    assert!(
        matches!(e, RideError::TooFewFixes { count: 1, .. }),
        "{e:?}"
    );
}

#[test]
fn fit_all_points_equal_is_a_clear_error() {
    let pts: Vec<_> = (0..30)
        .map(|k| (1_000_000_000 + k, Some((45.0, 7.0))))
        .collect();
    let e = err("still.fit", &fit_file(&pts));
    assert!(
        matches!(e, RideError::NoMovement { count: 30, .. }),
        "{e:?}"
    );
}

#[test]
fn fit_time_going_back_is_repaired_and_reported() {
    let mut pts = moving(20);
    pts[10].0 = pts[3].0; // the clock jumps back 7 s for one record
    let r = ride("back.fit", &fit_file(&pts)).expect("repaired");
    assert_eq!(r.records.len(), 19);
    assert!(r.records.windows(2).all(|w| w[1].t > w[0].t));
    assert!(
        r.repairs.contains(&Repair::TimeWentBack {
            count: 1,
            first_t: 3.0
        }),
        "{:?}",
        r.repairs
    );
}

fn gpx(points: &[(f64, f64, &str)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\" creator=\"leanest-test\" xmlns=\"http://www.topografix.com/GPX/1/1\"><trk><trkseg>\n",
    );
    for (lat, lon, t) in points {
        s.push_str(&format!(
            "<trkpt lat=\"{lat}\" lon=\"{lon}\"><time>{t}</time></trkpt>\n"
        ));
    }
    s.push_str("</trkseg></trk></gpx>\n");
    s
}

fn times(n: usize) -> Vec<String> {
    (0..n)
        .map(|k| format!("2020-05-01T10:00:{k:02}Z"))
        .collect()
}

#[test]
fn gpx_cases() {
    let ts = times(20);
    let pts: Vec<(f64, f64, &str)> = (0..20)
        .map(|k| (45.0 + 1e-4 * k as f64, 7.0, ts[k].as_str()))
        .collect();
    let good = gpx(&pts);
    assert_eq!(
        ride("good.gpx", good.as_bytes())
            .expect("good")
            .records
            .len(),
        20
    );
    // Truncated: the XML does not close; an error naming the file.
    let e = err("truncated.gpx", &good.as_bytes()[..good.len() / 2]);
    assert!(matches!(e, RideError::Parse { .. }), "{e:?}");
    // No GPS: a GPX with no track points.
    let e = err("empty.gpx", gpx(&[]).as_bytes());
    assert!(
        matches!(e, RideError::TooFewFixes { count: 0, .. }),
        "{e:?}"
    );
    let e = err("one.gpx", gpx(&pts[..1]).as_bytes());
    assert!(
        matches!(e, RideError::TooFewFixes { count: 1, .. }),
        "{e:?}"
    );
    let still: Vec<_> = ts.iter().map(|t| (45.0, 7.0, t.as_str())).collect();
    let e = err("still.gpx", gpx(&still).as_bytes());
    assert!(matches!(e, RideError::NoMovement { .. }), "{e:?}");
    let mut back = pts.clone();
    back.swap(5, 6);
    let r = ride("back.gpx", gpx(&back).as_bytes()).expect("repaired");
    assert_eq!(r.records.len(), 19);
    assert!(
        r.repairs
            .iter()
            .any(|x| matches!(x, Repair::TimeWentBack { count: 1, .. })),
        "{:?}",
        r.repairs
    );
}

fn tcx(points: &[(Option<(f64, f64)>, &str)]) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<TrainingCenterDatabase xmlns=\"http://www.garmin.com/xmlschemas/TrainingCenterDatabase/v2\"><Activities><Activity Sport=\"Biking\"><Lap><Track>\n");
    for (pos, t) in points {
        s.push_str(&format!("<Trackpoint><Time>{t}</Time>"));
        if let Some((lat, lon)) = pos {
            s.push_str(&format!("<Position><LatitudeDegrees>{lat}</LatitudeDegrees><LongitudeDegrees>{lon}</LongitudeDegrees></Position>"));
        }
        s.push_str("<HeartRateBpm><Value>120</Value></HeartRateBpm></Trackpoint>\n");
    }
    s.push_str("</Track></Lap></Activity></Activities></TrainingCenterDatabase>\n");
    s
}

#[test]
fn tcx_cases() {
    let ts = times(20);
    let pts: Vec<_> = (0..20)
        .map(|k| (Some((45.0 + 1e-4 * k as f64, 7.0)), ts[k].as_str()))
        .collect();
    let good = tcx(&pts);
    assert_eq!(
        ride("good.tcx", good.as_bytes())
            .expect("good")
            .records
            .len(),
        20
    );
    let e = err("truncated.tcx", &good.as_bytes()[..good.len() * 2 / 3]);
    assert!(matches!(e, RideError::Parse { .. }), "{e:?}");
    let nogps: Vec<_> = ts.iter().map(|t| (None, t.as_str())).collect();
    let e = err("nogps.tcx", tcx(&nogps).as_bytes());
    assert!(
        matches!(e, RideError::TooFewFixes { count: 0, .. }),
        "{e:?}"
    );
    let e = err("one.tcx", tcx(&pts[..1]).as_bytes());
    assert!(
        matches!(e, RideError::TooFewFixes { count: 1, .. }),
        "{e:?}"
    );
    let still: Vec<_> = ts.iter().map(|t| (Some((45.0, 7.0)), t.as_str())).collect();
    let e = err("still.tcx", tcx(&still).as_bytes());
    assert!(matches!(e, RideError::NoMovement { .. }), "{e:?}");
    let mut back = pts.clone();
    back[12].1 = ts[2].as_str();
    let r = ride("back.tcx", tcx(&back).as_bytes()).expect("repaired");
    assert!(
        r.repairs.contains(&Repair::TimeWentBack {
            count: 1,
            first_t: 2.0
        }),
        "{:?}",
        r.repairs
    );
    // Not UTF-8 at all.
    let mut bad = good.into_bytes();
    bad[200] = 0xFF;
    let e = err("notutf8.tcx", &bad);
    assert!(e.to_string().contains("UTF-8"), "{e}");
}

/// The body of the `fit` and `gpx` fuzz targets (fuzz/fuzz_targets).
fn fuzz_body(name: &str, data: &[u8]) {
    if let Ok(ride) = leanest_io::ride::read_ride_bytes(name, data) {
        assert!(ride.records.len() >= 2);
        assert!(ride.records.windows(2).all(|w| w[1].t > w[0].t));
    }
}

/// Stable-Rust stand-in for the fuzz run, so CI exercises the targets: the
/// seed corpus and handmade files, then 2 000 deterministic mutations of each
/// (byte flips, cuts, duplicated spans; xorshift64, fixed seed).
#[test]
fn fuzz_seeds_and_mutations_do_not_panic() {
    let corpus = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus");
    let mut seeds: Vec<(&str, Vec<u8>)> = vec![
        ("s.fit", fit_file(&moving(12))),
        (
            "s.gpx",
            gpx(&[
                (45.0, 7.0, "2020-05-01T10:00:00Z"),
                (45.001, 7.0, "2020-05-01T10:00:05Z"),
            ])
            .into_bytes(),
        ),
    ];
    for (dir, name) in [("fit", "s.fit"), ("gpx", "s.gpx")] {
        if let Ok(rd) = std::fs::read_dir(corpus.join(dir)) {
            for e in rd.flatten() {
                if let Ok(b) = std::fs::read(e.path()) {
                    seeds.push((name, b));
                }
            }
        }
    }
    assert!(
        seeds.len() >= 4,
        "fuzz/corpus seeds missing: {}",
        corpus.display()
    );
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    for (name, seed) in &seeds {
        fuzz_body(name, seed);
        for _ in 0..2000 {
            let mut b = seed.clone();
            for _ in 0..1 + next() % 4 {
                if b.is_empty() {
                    break;
                }
                let i = (next() % b.len() as u64) as usize;
                match next() % 4 {
                    0 => b[i] ^= 1 << (next() % 8),
                    1 => b[i] = next() as u8,
                    2 => b.truncate(i),
                    _ => {
                        let j = (i + (next() % 16) as usize).min(b.len());
                        let span = b[i..j].to_vec();
                        b.splice(i..i, span);
                    }
                }
            }
            fuzz_body(name, &b);
        }
    }
}
