//! `bench gps --split`: the GPS-only roll (`ocp`, the default, and
//! `steady`, beside the plain smoothing-spline baseline `spline`,
//! [`SPLINE_CUTOFF_HZ`]) on each family's draws (default: the bicycle families),
//! exactly as `estimate gps` runs on the draw's fixes: the Doppler course
//! fit when the drawn receiver logs course and speed, else the position
//! fit; the default course-fit settings (no antenna mount, the default
//! `speed_sigma`); no lean lead, no lean smoothing, no latency correction.
//! The one thing a user states is the vehicle: the preset of the drawn
//! machine's class ([`vehicle_preset`]).
//!
//! **What is scored.** As in the seed bench (`bench gps --seeds`), the
//! headline truth is the machine's absolute roll `roll_ref`, at every fix
//! the pipeline keeps. Two differences, both because nothing per ride is
//! told here:
//!
//! * `roll_ref` is taken at the fix's **time stamp**, the time a user's
//!   estimate carries. The seed bench scores at the instant the fix
//!   describes (stamp minus the receiver's latency), which a GPS-only user
//!   cannot know; that figure is given as `roll_rmse_described_deg`.
//! * GPS sees the lean of the combined centre of mass; with the drawn
//!   rider's body lean that differs from the machine's, so the RMSE against
//!   `roll_cog_ref` (at the stamp) is given too.
//!
//! Each family is summarised over all its draws, over its 1 Hz draws
//! (`FAMILY 1 Hz`: the bike computer and phone receivers), and over those
//! with and without Doppler course and speed.

use leanest_core::series::interp_clamped;
use std::time::Instant;

use leanest_pipeline::gps::{estimate, GpsOptions};
use leanest_sim::population::{family, Draw, GnssGrade, MachineClass, Split, FAMILIES};
use leanest_sim::ride::SimulatedRide;
use leanest_track::baseline::spline_lean;
use leanest_track::ocp::pipeline::GpsMethod;
use leanest_track::plane::local_track;
use leanest_track::ride::{Ride, RideRecord};
use leanest_track::vehicle::preset;

use super::{families, rmse_peak, run_draws, summarise, DrawScore, Metric, SplitError};
use super::{SplitOptions, SplitReport};

/// Output rate of the simulated rides, Hz: a multiple of every drawn fix
/// rate (1, 10, 25 Hz), so fixes land on rows.
pub const RATE_HZ: f64 = 50.0;

/// The `estimate gps --vehicle` preset for a machine class: a user knows
/// what they ride (not its drawn mass or tyre).
pub fn vehicle_preset(class: MachineClass) -> &'static str {
    match class {
        MachineClass::RoadBike => "road-bike",
        MachineClass::Mtb => "mtb",
        MachineClass::SportMotorcycle | MachineClass::Tourer | MachineClass::Scooter => {
            "motorcycle"
        }
    }
}

/// The methods run.
pub const METHODS: [(&str, GpsMethod); 2] =
    [("ocp", GpsMethod::Ocp), ("steady", GpsMethod::Steady)];

/// Cut-off of the plain smoothing-spline baseline ([`spline_lean`],
/// scored as method `spline`), Hz.
// Tuned: `cargo run --release -p leanest-eval --example gps_population`
// (tune seeds 1000-1019, the bicycle families): median RMSE 5.46 / 5.28 /
// 5.29 deg (criterium) at 0.2 / 0.35 / 0.5 Hz, 5.00 / 4.86 / 4.95
// (descent), 5.54 / 5.37 / 5.46 (mountain).
pub const SPLINE_CUTOFF_HZ: f64 = 0.35;

/// The metrics, in table order.
pub fn metrics() -> Vec<Metric> {
    vec![
        Metric::new(
            "roll_rmse_deg",
            "Roll RMSE, deg, vs `roll_ref` at the fix's time stamp",
            2,
        ),
        Metric::new(
            "roll_peak_deg",
            "Roll peak |error|, deg, vs `roll_ref` at the fix's time stamp",
            1,
        ),
        Metric::new(
            "roll_rmse_described_deg",
            "Roll RMSE, deg, vs `roll_ref` at the instant the fix describes (stamp minus the drawn latency; the seed bench's convention)",
            2,
        ),
        Metric::new(
            "roll_cog_rmse_deg",
            "Roll RMSE, deg, vs the combined centre of mass's lean `roll_cog_ref` at the stamp",
            2,
        ),
        Metric::new("seconds_per_km", "Wall time of the estimate, s per km", 3),
    ]
}

/// One line on what a draw is.
pub fn describe(d: &Draw) -> String {
    let g = &d.config.sensors.gnss;
    let r = &d.config.rider;
    format!(
        "{} ({}), {} {}, sigma {:.1} m, latency {:.2} s, lead {:.2} s, smoothing {:.2} s, body lean {:+.1} deg",
        d.machine.class.name(),
        vehicle_preset(d.machine.class),
        d.gnss.name(),
        if g.doppler { "with Doppler" } else { "positions only" },
        g.horizontal_sigma,
        g.latency,
        r.lean_lead,
        r.lean_smoothing,
        r.body_lean_deg
    )
}

/// The tune draws the GPS diagnostics (`examples/gps_*.rs`) ride: for
/// each family of `names` in turn, the draws of the first `n` tune seeds
/// that `keep` takes, in seed order. An unknown family is an error naming it.
pub fn tune_draws(
    names: &[impl AsRef<str>],
    n: usize,
    keep: impl Fn(&Draw) -> bool,
) -> Result<Vec<Draw>, String> {
    let mut out = Vec::new();
    for name in names {
        let name = name.as_ref();
        let fam = family(name).ok_or_else(|| format!("no family {name}"))?;
        out.extend(
            Split::Tune
                .seeds(n)
                .into_iter()
                .map(|s| fam.draw(s))
                .filter(&keep),
        );
    }
    Ok(out)
}

/// Whether the draw's receiver logs at 1 Hz (the bike computers and the
/// phones).
pub fn one_hz(d: &Draw) -> bool {
    matches!(d.gnss, GnssGrade::BikeComputer1Hz | GnssGrade::Phone1Hz)
}

/// The simulated log's fixes as the CSV reader takes them (`gnss_speed`
/// as the speed: a GPS-only file has no wheel speed; NaN course and speed,
/// a positions-only receiver's, become absent).
pub fn fixes_of(ride: &SimulatedRide, name: &str) -> Result<Ride, String> {
    let col = |n: &str| ride.column(n).ok_or_else(|| format!("no column {n}"));
    let (t, lat, lon, alt) = (col("t")?, col("lat")?, col("lon")?, col("alt")?);
    let (gs, course) = (col("gnss_speed")?, col("course")?);
    let finite = |x: f64| x.is_finite().then_some(x);
    let raw: Vec<RideRecord> = (0..t.len())
        .filter(|&i| lat[i].is_finite() && lon[i].is_finite())
        .map(|i| RideRecord {
            alt: finite(alt[i]),
            speed: finite(gs[i]),
            course: finite(course[i]),
            ..RideRecord::at(t[i], lat[i], lon[i])
        })
        .collect();
    Ride::from_records(name, raw, vec![]).map_err(|e| e.to_string())
}

/// Score both methods and the spline baseline on one simulated draw.
fn score_ride(ride: &SimulatedRide, d: &Draw) -> Result<Vec<DrawScore>, SplitError> {
    let fail = |reason: String| SplitError::Draw {
        family: d.family.to_string(),
        seed: d.seed,
        reason,
    };
    let col = |n: &str| ride.column(n).ok_or_else(|| fail(format!("no column {n}")));
    let t = col("t")?;
    let (roll, cog, dist) = (col("roll_ref")?, col("roll_cog_ref")?, col("distance_ref")?);
    let fixes = fixes_of(ride, d.family).map_err(fail)?;
    let km = dist.last().copied().unwrap_or(0.0) / 1000.0;
    let latency = d.config.sensors.gnss.latency;
    let params = preset(vehicle_preset(d.machine.class))
        .ok_or_else(|| fail("unknown vehicle preset".into()))?;
    let what = describe(d);
    let mut out = Vec::new();
    let score = |name: &str, e: &[f64], ts: &[f64], secs: f64, fixes_n: usize| {
        // Each estimate row at its log time; the truth there and at the
        // instant the fix describes.
        let at = |c: &[f64], dt: f64| -> Vec<f64> {
            ts.iter().map(|&x| interp_clamped(t, c, x + dt)).collect()
        };
        let (r_stamp, r_desc, r_cog) = (at(roll, 0.0), at(roll, -latency), at(cog, 0.0));
        let none = || fail(format!("{name}: no fix scored"));
        let (rmse, peak) = rmse_peak(e, &r_stamp).ok_or_else(none)?;
        let (desc, _) = rmse_peak(e, &r_desc).ok_or_else(none)?;
        let (cog_rmse, _) = rmse_peak(e, &r_cog).ok_or_else(none)?;
        Ok::<_, SplitError>(DrawScore {
            family: d.family.to_string(),
            seed: d.seed,
            draw: what.clone(),
            method: name.to_string(),
            values: vec![
                ("roll_rmse_deg".into(), rmse.to_degrees()),
                ("roll_peak_deg".into(), peak.to_degrees()),
                ("roll_rmse_described_deg".into(), desc.to_degrees()),
                ("roll_cog_rmse_deg".into(), cog_rmse.to_degrees()),
                ("seconds_per_km".into(), secs / km.max(1e-9)),
                ("fix_rate_hz".into(), d.config.sensors.gnss.rate),
                (
                    "doppler".into(),
                    f64::from(u8::from(d.config.sensors.gnss.doppler)),
                ),
                ("fixes".into(), fixes_n as f64),
                ("km".into(), km),
            ],
        })
    };
    for (name, method) in METHODS {
        let opts = GpsOptions {
            method,
            params,
            ..GpsOptions::default()
        };
        let clock = Instant::now();
        let est = estimate(&fixes, &opts).map_err(|e| fail(format!("{name}: {e}")))?;
        let secs = clock.elapsed().as_secs_f64();
        let ts: Vec<f64> = est.t.iter().map(|x| x + fixes.time_origin).collect();
        out.push(score(name, &est.roll, &ts, secs, est.t.len())?);
    }
    // The plain baseline a user would write: the fixes smoothed against
    // time, differentiated twice, `atan(a_lat / g)`.
    let clock = Instant::now();
    let tf: Vec<f64> = fixes.records.iter().map(|r| r.t).collect();
    let lean = spline_lean(&tf, &local_track(&fixes).points, SPLINE_CUTOFF_HZ);
    let secs = clock.elapsed().as_secs_f64();
    let ts: Vec<f64> = tf.iter().map(|x| x + fixes.time_origin).collect();
    out.push(score("spline", &lean, &ts, secs, tf.len())?);
    Ok(out)
}

/// The groups a draw counts in: its family; for a 1 Hz receiver also
/// `FAMILY 1 Hz` and, by what it logs, `FAMILY 1 Hz Doppler` or
/// `FAMILY 1 Hz positions` (a GPX of positions only, no course or speed).
pub fn groups(d: &DrawScore) -> Vec<String> {
    let mut g = vec![d.family.clone()];
    if d.get("fix_rate_hz") == Some(1.0) {
        g.push(format!("{} 1 Hz", d.family));
        let what = if d.get("doppler") == Some(1.0) {
            "Doppler"
        } else {
            "positions"
        };
        g.push(format!("{} 1 Hz {what}", d.family));
    }
    g
}

/// Run the split bench; `progress(done, total, what)` after each draw.
pub fn run(
    opts: &SplitOptions,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<SplitReport, SplitError> {
    let known: Vec<&'static str> = FAMILIES.iter().map(|f| f.name).collect();
    let default: Vec<&'static str> = known
        .iter()
        .copied()
        .filter(|f| f.starts_with("bicycle-"))
        .collect();
    let fams = families("gps", opts, &known, &default)?;
    let seeds = opts.split.seeds(opts.draws);
    let job = |name: &'static str, seed: u64| -> Result<Vec<DrawScore>, SplitError> {
        let fail = |reason: String| SplitError::Draw {
            family: name.into(),
            seed,
            reason,
        };
        let d = family(name)
            .ok_or_else(|| fail("no such family".into()))?
            .draw(seed);
        let ride = d
            .simulate(RATE_HZ, &mut |_| ())
            .map_err(|e| fail(format!("simulating: {e}")))?;
        score_ride(&ride, &d)
    };
    let draws = run_draws(&fams, &seeds, opts.threads, &job, progress)?;
    let metrics = metrics();
    let summary = summarise(&draws, &metrics, &groups);
    Ok(SplitReport {
        system: "gps".into(),
        split: opts.split.name().into(),
        seeds,
        notes: vec![
            "Every method as `estimate gps --vehicle PRESET` runs it on the draw's fixes (PRESET from the machine class: road-bike, mtb, motorcycle); no lean lead, smoothing, antenna mount or latency is told; the Doppler course fit when the receiver logs course, else the position fit. `spline`: the plain baseline, the fixes smoothed against time (quintic smoothing spline, cut-off 0.35 Hz), differentiated twice, atan(a_lat / g).".into(),
            "Scored at every fix the pipeline keeps (standing fixes included, roll 0), against the machine's `roll_ref` at the fix's time stamp unless the table says otherwise. `FAMILY 1 Hz`: that family's draws with a 1 Hz receiver (bike computer or phone), split into those that log Doppler course and speed (`Doppler`) and those that log positions only (`positions`). `n`: draws in the group.".into(),
        ],
        metrics,
        summary,
        draws,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Family by family, seed by seed, the kept draws only; an unknown
    /// family is named.
    #[test]
    fn tune_draws_are_each_familys_kept_tune_draws() {
        let names = ["bicycle-criterium", "bicycle-descent"];
        let all = tune_draws(&names, 4, |_| true).unwrap();
        let seeds = Split::Tune.seeds(4);
        let want: Vec<(&str, u64)> = names
            .iter()
            .flat_map(|n| seeds.iter().map(move |&s| (*n, s)))
            .collect();
        let got: Vec<(&str, u64)> = all.iter().map(|d| (d.family, d.seed)).collect();
        assert_eq!(got, want);
        let kept = tune_draws(&names, 4, one_hz).unwrap();
        let pairs =
            |v: &[Draw]| -> Vec<(&str, u64)> { v.iter().map(|d| (d.family, d.seed)).collect() };
        let one: Vec<Draw> = all.iter().filter(|d| one_hz(d)).cloned().collect();
        assert_eq!(pairs(&kept), pairs(&one));
        // The filter did something: these eight draws mix 1 Hz and faster receivers.
        assert!(!kept.is_empty() && kept.len() < all.len(), "{}", kept.len());
        let err = tune_draws(&["bicycle-nowhere"], 1, |_| true).unwrap_err();
        assert!(err.contains("bicycle-nowhere"), "{err}");
    }

    #[test]
    fn one_hz_draws_form_a_subset() {
        let d = DrawScore {
            family: "bicycle-descent".into(),
            seed: 2000,
            draw: String::new(),
            method: "ocp".into(),
            values: vec![("fix_rate_hz".into(), 1.0)],
        };
        assert_eq!(
            groups(&d),
            [
                "bicycle-descent",
                "bicycle-descent 1 Hz",
                "bicycle-descent 1 Hz positions"
            ]
        );
        let d10 = DrawScore {
            values: vec![("fix_rate_hz".into(), 10.0)],
            ..d
        };
        assert_eq!(groups(&d10), ["bicycle-descent"]);
    }
}
