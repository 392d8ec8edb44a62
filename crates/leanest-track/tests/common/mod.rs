//! Simulated bicycle rides and the steady method on them, shared by the
//! OCP pipeline's tests on simulated rides (`ocp_sim.rs`, `ocp_lean.rs`).

use leanest_track::ocp::Params;

/// A simulated bicycle ride as the pipeline sees it, with the truth at the
/// instant each fix describes (the fix's time minus the receiver latency).
// Each test binary that includes this module reads only some fields.
#[allow(dead_code)]
pub struct SimRide {
    pub ride: leanest_track::ride::Ride,
    pub course: Vec<f64>,
    pub speed_sigma: f64,
    pub roll: Vec<f64>,
    pub acc_long: Vec<f64>,
    pub acc_lat: Vec<f64>,
}

/// Simulates scenario `name` with `seed` at 10 Hz and reads it back as
/// the pipeline's ride, the fixes shifted by the receiver latency.
pub fn sim_ride(name: &str, seed: u64) -> SimRide {
    use leanest_track::ride::{Ride, RideRecord};
    let scn = leanest_sim::scenario::find(name).expect("scenario");
    let cfg = leanest_sim::config::SimConfig::for_scenario(scn);
    let rate = 10.0;
    let lag = (cfg.sensors.gnss.latency * rate).round() as usize;
    let sim = leanest_sim::ride::simulate(scn, &cfg, seed, rate, &mut |_| {}).expect("simulate");
    let c = |n: &str| sim.column(n).expect("column");
    let (t, lat, lon, alt, gs) = (c("t"), c("lat"), c("lon"), c("alt"), c("gnss_speed"));
    let rows: Vec<usize> = (lag..t.len()).filter(|&i| lat[i].is_finite()).collect();
    let recs = rows
        .iter()
        .map(|&i| RideRecord {
            alt: Some(alt[i]),
            speed: Some(gs[i]),
            ..RideRecord::at(t[i], lat[i], lon[i])
        })
        .collect();
    let ride = Ride::from_records(name, recs, vec![]).expect("ride");
    assert_eq!(ride.records.len(), rows.len(), "{:?}", ride.repairs);
    let pick = |n: &str| rows.iter().map(|&i| c(n)[i - lag]).collect::<Vec<f64>>();
    SimRide {
        ride,
        course: rows.iter().map(|&i| c("course")[i]).collect(),
        speed_sigma: cfg.sensors.gnss.speed_sigma,
        roll: pick("roll_ref"),
        acc_long: pick("acc_long_ref"),
        acc_lat: pick("acc_lat_ref"),
    }
}

/// The steady method on `sr` with the simulated receiver's noise, the
/// antenna `mount` (ahead, height, m), its swing modelled or not, and the
/// rider's `lean_lead`.
pub fn steady_on(
    sr: &SimRide,
    mount: (f64, f64),
    swing: bool,
    lean_lead: f64,
) -> Result<leanest_track::ocp::pipeline::Estimate, leanest_track::ocp::pipeline::PipelineError> {
    steady_rider(sr, mount, swing, (lean_lead, 0.0))
}

/// [`steady_on`] for a rider with a lean (lead, smoothing), s.
pub fn steady_rider(
    sr: &SimRide,
    mount: (f64, f64),
    swing: bool,
    (lean_lead, lean_smoothing): (f64, f64),
) -> Result<leanest_track::ocp::pipeline::Estimate, leanest_track::ocp::pipeline::PipelineError> {
    use leanest_track::antenna::AntennaMount;
    use leanest_track::clothoid::{CourseFitConfig, FitMethod};
    use leanest_track::ocp::pipeline::{estimate_with_courses, Courses, GpsMethod};
    let courses = Courses {
        course: &sr.course,
        config: CourseFitConfig {
            speed_sigma: sr.speed_sigma,
            antenna: AntennaMount {
                ahead: mount.0,
                height: mount.1,
            },
            swing,
            ..CourseFitConfig::default()
        },
    };
    let p = Params {
        lean_lead,
        lean_smoothing,
        ..Params::default()
    };
    estimate_with_courses(
        &sr.ride,
        courses,
        GpsMethod::Steady,
        FitMethod::default(),
        0.5,
        &p,
        &mut |_, _| {},
    )
}

/// Root mean square of `a - b`.
pub fn rmse(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len().max(1) as f64).sqrt()
}
