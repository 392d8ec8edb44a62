//! Lap times of the Grattan Raceway session against the SpeedAngle
//! logger's own: its `<timer>` holds the cumulative times at which it
//! crossed the two lines of its `<trackplan>`, so a lap is the difference
//! of two successive crossings of one line.
//!
//! Skips (saying why) when `../shared/data` is not beside the repository.

use leanest_core::geodesy::{Geodetic, LocalNed};
use leanest_eval::laps::{auto_line, crossings, default_min_away, laps, line_on};
use leanest_io::ride::{read_ride, read_sa_track_plan};
use std::path::PathBuf;

fn session() -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/moto/GRATTAN 083020 140151.sa");
    p.exists().then_some(p)
}

#[test]
fn grattan_laps_agree_with_the_loggers_within_0_2_s() {
    let Some(path) = session() else {
        eprintln!("skipped: ../shared/data/moto/GRATTAN 083020 140151.sa is not there");
        return;
    };
    let plan = read_sa_track_plan(&path).unwrap();
    assert_eq!(
        plan.lines.len(),
        2,
        "the plan has a start/finish and a sector line"
    );
    let ride = read_ride(&path).unwrap();
    let r = &ride.records;
    let ned = LocalNed::new(Geodetic {
        lat_deg: r[0].lat_deg,
        lon_deg: r[0].lon_deg,
        alt: 0.0,
    });
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for rec in r {
        let p = ned.to_ned(Geodetic {
            lat_deg: rec.lat_deg,
            lon_deg: rec.lon_deg,
            alt: 0.0,
        });
        x.push(p.e);
        y.push(p.n);
    }
    let t: Vec<f64> = r.iter().map(|rec| rec.t).collect();
    for line in &plan.lines {
        let logged: Vec<f64> = plan
            .crossings
            .iter()
            .filter(|c| c.line == line.id)
            .map(|c| c.t)
            .collect();
        let want: Vec<f64> = laps(&logged).iter().map(|l| l.time()).collect();
        let l = line_on(&ned, line.a, line.b);
        let ours = crossings(&t, &x, &y, &l, default_min_away(&l));
        let got: Vec<f64> = laps(&ours).iter().map(|l| l.time()).collect();
        println!("line {}: logger {want:.3?}, ours {got:.3?}", line.id);
        assert_eq!(
            got.len(),
            want.len(),
            "line {}: {got:?} vs {want:?}",
            line.id
        );
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() < 0.2, "line {}: {got:?} vs {want:?}", line.id);
        }
    }
    // Without a plan, a line found from the track times as many laps.
    let speed: Vec<f64> = r.iter().map(|rec| rec.speed.unwrap_or(f64::NAN)).collect();
    let auto = auto_line(&x, &y, &speed, 15.0).expect("a line across the main straight");
    let c = crossings(&t, &x, &y, &auto, default_min_away(&auto));
    let auto_laps: Vec<f64> = laps(&c).iter().map(|l| l.time()).collect();
    println!("auto line: {auto_laps:.3?}");
    assert!(auto_laps.len() >= 4, "{auto_laps:?}");
}
