//! Every ride file in the shared data folder, read end to end.

use leanest_io::ride::{read_ride, Repair, RideError};
use std::path::PathBuf;

fn rides_dir() -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/rides");
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!("skipping: {} is absent", d.display());
        None
    }
}

/// Physical plausibility every readable ride must meet.
fn check_plausible(name: &str) -> leanest_io::ride::Ride {
    let Some(dir) = rides_dir() else {
        panic!("no data")
    };
    let ride = read_ride(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(ride.records.len() > 100, "{name}: {}", ride.records.len());
    assert_eq!(ride.records[0].t, 0.0);
    for w in ride.records.windows(2) {
        assert!(w[1].t > w[0].t, "{name}: time not increasing at {}", w[0].t);
    }
    for r in &ride.records {
        assert!(r.lat_deg.abs() <= 90.0 && r.lon_deg.abs() <= 180.0);
        assert!(!(r.lat_deg == 0.0 && r.lon_deg == 0.0));
        if let Some(v) = r.speed {
            assert!((0.0..40.0).contains(&v), "{name}: speed {v}");
        }
        if let Some(a) = r.alt {
            assert!((-500.0..9000.0).contains(&a), "{name}: alt {a}");
        }
    }
    for rep in &ride.repairs {
        eprintln!("{name}: {rep}");
    }
    ride
}

#[test]
fn fit_matches_golden_csv() {
    let Some(dir) = rides_dir() else { return };
    let ride = check_plausible("garmin-edge-500-activity.fit");
    let text = std::fs::read_to_string(dir.join("garmin-edge-500-activity-records.csv")).unwrap();
    let semi = 180.0 / 2f64.powi(31);
    let mut golden = Vec::new();
    for line in text.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let (Ok(lat), Ok(lon)) = (c[5].parse::<f64>(), c[6].parse::<f64>()) else {
            continue;
        };
        // "Sun Sep 25 06:00:22 PDT 2011": time of day is enough (one morning).
        let hms: Vec<f64> = c[0]
            .split(' ')
            .nth(3)
            .unwrap()
            .split(':')
            .map(|x| x.parse().unwrap())
            .collect();
        let tod = hms[0] * 3600.0 + hms[1] * 60.0 + hms[2];
        golden.push((
            tod,
            lat * semi,
            lon * semi,
            c[7].parse::<f64>().ok(),
            c[3].parse::<f64>().ok(),
        ));
    }
    // The golden file has one row per record message; it repeats a timestamp
    // 15 times (the reader keeps the first, reported) and forward-fills the
    // position of 9 records that have none (the reader skips them, reported).
    let count =
        |f: &dyn Fn(&Repair) -> Option<usize>| ride.repairs.iter().filter_map(f).sum::<usize>();
    let dups = count(&|r| match r {
        Repair::DuplicateTime { count, .. } => Some(*count),
        _ => None,
    });
    let nofix = count(&|r| match r {
        Repair::NoFix { count } => Some(*count),
        _ => None,
    });
    assert_eq!((dups, nofix), (15, 9));
    assert_eq!(ride.records.len() + dups + nofix, golden.len());
    let t0 = golden[0].0;
    let mut by_time = std::collections::HashMap::new();
    for row in golden.iter().rev() {
        by_time.insert((row.0 - t0) as i64, row); // first row of each time wins
    }
    for r in &ride.records {
        let row = by_time[&(r.t as i64)];
        assert_eq!(r.t, row.0 - t0);
        // Semicircle integers are exact in f64: the conversion agrees to 1e-12 deg.
        assert!((r.lat_deg - row.1).abs() < 1e-12 && (r.lon_deg - row.2).abs() < 1e-12);
        if let (Some(a), Some(b)) = (r.alt, row.3) {
            assert!((a - b).abs() < 1e-9, "alt {a} vs {b}");
        }
        if let (Some(a), Some(b)) = (r.speed, row.4) {
            assert!((a - b).abs() < 1e-9, "speed {a} vs {b}");
        }
    }
    assert!((ride.records[0].lat_deg - 43.713_393).abs() < 1e-6);
}

#[test]
fn other_fit_files() {
    if rides_dir().is_none() {
        return;
    }
    let a = check_plausible("Edge810-Vector-2013-08-16-15-35-10.fit");
    assert!(
        a.records.iter().any(|r| r.power.is_some()),
        "Vector power meter"
    );
    let b = check_plausible("2019-02-17-062644-ELEMNT-297E-195-0.fit");
    assert!(b.records.iter().any(|r| r.speed.is_some()));
}

#[test]
fn gpx_and_tcx() {
    if rides_dir().is_none() {
        return;
    }
    let g = check_plausible("1292585194-20906.gpx");
    assert!(g.records.iter().all(|r| r.alt.is_some()));
    let t = check_plausible("2008_12_28_08_13_27.tcx");
    // First trackpoint of the file.
    assert!((t.records[0].lat_deg - 33.274054).abs() < 1e-12);
    assert!((t.records[0].lon_deg + 116.643781).abs() < 1e-12);
    assert_eq!(t.records[0].alt, Some(928.290));
}

/// Both small broken files hold the same 14 one-second records of a rider
/// starting off. `unexpected-eof` ends 3 bytes short of its declared size;
/// `corruptheader` has 83 bytes after its checksum that are not a valid
/// chained header. Decision: keep the records before the break (they decoded
/// as valid messages) and report the break with its byte offset.
#[test]
fn broken_fit_files_are_salvaged_with_the_offset() {
    let Some(dir) = rides_dir() else { return };
    for (name, at) in [
        ("activity-unexpected-eof.fit", 751),
        ("activity-settings-corruptheader.fit", 771),
    ] {
        let ride = read_ride(dir.join(name)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(ride.records.len(), 14, "{name}");
        let cut = ride.repairs.iter().find_map(|r| match r {
            Repair::Truncated {
                offset,
                records_kept,
                ..
            } => Some((*offset, *records_kept)),
            _ => None,
        });
        assert_eq!(cut, Some((at, 14)), "{name}: {:?}", ride.repairs);
        eprintln!("{name}: {}", ride.repairs[0]);
    }
}

#[test]
fn garbage_is_a_clear_error() {
    let tmp = std::env::temp_dir().join(format!("leanest-garbage-{}.fit", std::process::id()));
    std::fs::write(&tmp, b"\x0e\x10this is not a fit file at all").unwrap();
    let res = read_ride(&tmp);
    let _ = std::fs::remove_file(&tmp);
    match res {
        Err(e @ RideError::Fit { .. }) => assert!(e.to_string().contains("leanest-garbage")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn truncated_copy_is_salvaged() {
    let Some(dir) = rides_dir() else { return };
    let bytes = std::fs::read(dir.join("garmin-edge-500-activity.fit")).unwrap();
    let tmp = std::env::temp_dir().join(format!("leanest-trunc-{}.fit", std::process::id()));
    std::fs::write(&tmp, &bytes[..bytes.len() / 2]).unwrap();
    let ride = read_ride(&tmp);
    let _ = std::fs::remove_file(&tmp);
    let ride = ride.unwrap();
    let full = read_ride(dir.join("garmin-edge-500-activity.fit")).unwrap();
    let cut = ride.repairs.iter().find_map(|r| match r {
        Repair::Truncated { offset, .. } => Some(*offset),
        _ => None,
    });
    assert!(
        cut.is_some_and(|o| o <= bytes.len() / 2),
        "{:?}",
        ride.repairs
    );
    // Half the bytes hold roughly half the records, each identical to the full file's.
    let n = ride.records.len();
    assert!(
        n > full.records.len() / 3 && n < full.records.len() * 2 / 3,
        "{n}"
    );
    assert_eq!(&ride.records[..], &full.records[..n]);
}

#[test]
fn csv_log_reads_fixes_only() {
    let tmp = std::env::temp_dir().join(format!("leanest-log-{}.csv", std::process::id()));
    std::fs::write(
        &tmp,
        "t,speed,lat,lon,alt\n10.0,5,45.0,7.0,100\n10.5,5,,,\n11.0,5,45.0001,7.0,101\n11.5,5,0,0,0\n12.0,5,45.0002,7.0,102\n",
    )
    .unwrap();
    let ride = read_ride(&tmp);
    let _ = std::fs::remove_file(&tmp);
    let ride = ride.unwrap();
    let ts: Vec<f64> = ride.records.iter().map(|r| r.t).collect();
    assert_eq!(ts, vec![0.0, 1.0, 2.0]);
    assert_eq!(ride.records[2].alt, Some(102.0));
    assert!(ride.repairs.contains(&Repair::ZeroFix { count: 1 }));
}

/// The golden parse read as a ride in its own right: the same fixes as the
/// FIT file it was dumped from, on the same clock (the dump's local time
/// with its zone, the FIT's UTC), to the semicircle.
#[test]
fn fit_record_dump_is_a_ride_equal_to_its_fit() {
    if rides_dir().is_none() {
        return;
    }
    let csv = check_plausible("garmin-edge-500-activity-records.csv");
    let fit = check_plausible("garmin-edge-500-activity.fit");
    assert_eq!(csv.time_origin, fit.time_origin);
    // The dump forward-fills the position of the 9 records that have none in
    // the FIT file (see `fit_matches_golden_csv`): repeats of a position
    // while the logged speed moves, which the cleaner drops as stale.
    assert_eq!(csv.records.len(), fit.records.len());
    assert!(
        csv.repairs
            .iter()
            .any(|r| matches!(r, Repair::StaleFix { count: 9, .. })),
        "{:?}",
        csv.repairs
    );
    let by_t: std::collections::HashMap<i64, _> =
        csv.records.iter().map(|r| (r.t as i64, r)).collect();
    for b in &fit.records {
        let a = by_t[&(b.t as i64)];
        assert_eq!(a.t, b.t);
        assert!((a.lat_deg - b.lat_deg).abs() < 1e-12 && (a.lon_deg - b.lon_deg).abs() < 1e-12);
    }
}
